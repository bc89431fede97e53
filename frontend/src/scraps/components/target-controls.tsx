import { useState } from 'react'
import { len } from '../api/sets'
import { type Session, TARGET_PRESETS, clearTarget, putTarget } from '../api/sessions'

/** The block's target size: a preset, none, or the person's own width × height. */
export function TargetControls({ session, maxIn, act }: {
  session: Session
  maxIn: number
  act: (label: string, run: (s: Session) => Promise<Session>) => Promise<Session | null>
}) {
  // the custom fields start at the cushion front's size
  const [customTarget, setCustomTarget] = useState(() => {
    const { width_in, height_in } = TARGET_PRESETS.find((t) => t.label === 'Cushion front')!
    return { width_in, height_in }
  })
  return (
    <fieldset className="target-controls">
      <legend>Target size</legend>
      <select
        aria-label="Target preset"
        value={session.target?.label ?? ''}
        onChange={(e) => {
          const preset = TARGET_PRESETS.find((t) => t.label === e.target.value)
          if (preset) void act('set the target size', (s) => putTarget(s, preset))
          else if (!e.target.value) void act('clear the target size', (s) => clearTarget(s))
        }}
      >
        <option value="">no target</option>
        {TARGET_PRESETS.map((t) => (
          <option key={t.label} value={t.label}>
            {t.label} ({len(t.width_in)} × {len(t.height_in)})
          </option>
        ))}
        {session.target && !TARGET_PRESETS.some((t) => t.label === session.target!.label) && (
          <option value={session.target.label}>{session.target.label}</option>
        )}
      </select>{' '}
      <label>
        or{' '}
        <input
          type="number"
          min={1}
          max={maxIn}
          aria-label="Target width (inches)"
          value={customTarget.width_in}
          onChange={(e) => setCustomTarget((c) => ({ ...c, width_in: Number(e.target.value) }))}
        />
      </label>{' '}
      ×{' '}
      <input
        type="number"
        min={1}
        max={maxIn}
        aria-label="Target height (inches)"
        value={customTarget.height_in}
        onChange={(e) => setCustomTarget((c) => ({ ...c, height_in: Number(e.target.value) }))}
      />{' '}
      in{' '}
      <button
        type="button"
        className="secondary"
        onClick={() => void act('set the target size', (s) => putTarget(s, { label: 'Custom', ...customTarget }))}
      >
        Set target
      </button>
    </fieldset>
  )
}
