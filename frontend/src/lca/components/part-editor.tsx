import { useEffect, useRef, useState } from 'react'
import type { components } from '@/common/api-types'
import type { Component } from '../api/lca'
import { EDITABLE, type PartChanges, changedFields } from '../model/part-changes'

type PartEdit = components['schemas']['PartEdit']
type PartClass = NonNullable<PartEdit['cls']>

/** The classes the API accepts (schemas.py PartEdit.cls): the compiler checks this list against the schema. */
const CLASSES = [
  'ic', 'resistor', 'capacitor', 'inductor', 'ferrite', 'fuse', 'diode', 'led', 'transistor', 'connector', 'crystal',
  'electromechanical', 'mechanical', 'unknown',
] as const satisfies readonly PartClass[]
const _everyClassListed: Exclude<PartClass, (typeof CLASSES)[number]> extends never ? true : never = true
void _everyClassListed

/** The part editor: a dialog over the page (the inventory table's column was too narrow for it). */
export function PartEditor({
  component,
  label,
  saving,
  error,
  onSave,
  onClose,
  needed = [],
}: {
  component: Component
  label: 'A' | 'B'
  /** the values a verdict's "settle this" asks for: marked, and the first of them focused */
  needed?: string[]
  saving: boolean
  error: string | null
  onSave: (changes: PartChanges) => void
  onClose: () => void
}) {
  const ref = component.ref
  const initial = Object.fromEntries(
    EDITABLE.map(([k]) => [k, component.attrs[k] === undefined ? '' : String(component.attrs[k])]),
  )
  const [draft, setDraft] = useState<Record<string, string>>(initial)
  const [cls, setCls] = useState(component.cls)
  const [problem, setProblem] = useState<string | null>(null)
  const first = useRef<HTMLSelectElement>(null)
  const firstNeeded = useRef<HTMLInputElement>(null)
  const firstNeededKey = EDITABLE.find(([k]) => needed.includes(k))?.[0]
  useEffect(() => {
    ;(firstNeeded.current ?? first.current)?.focus()
    const onKey = (e: KeyboardEvent) => e.key === 'Escape' && onClose()
    window.addEventListener('keydown', onKey)
    return () => window.removeEventListener('keydown', onKey)
  }, [onClose])

  const save = () => {
    setProblem(null)
    let changes: PartChanges
    try {
      changes = changedFields(initial, draft)
    } catch (e) {
      setProblem((e as Error).message)
      return
    }
    if (cls !== component.cls) changes.cls = cls
    if (!Object.keys(changes).length) onClose()
    else onSave(changes)
  }
  const origin = (k: string) =>
    component.attrs[k] === undefined ? '' : component.inferred.includes(k) ? 'inferred' : component.sources[k] === 'user' ? 'yours' : 'read'
  return (
    // a press beside the dialog closes it, as Esc does
    <div className="dialog-backdrop" onMouseDown={(e) => e.target === e.currentTarget && onClose()}>
      <div className="dialog" role="dialog" aria-modal="true" aria-labelledby="part-editor-title">
        <h3 id="part-editor-title">
          Edit {ref} of design {label}
        </h3>
        <p className="muted">
          {component.mpn || component.value || 'no part number'} · {component.package_norm || component.package}
        </p>
        {needed.length > 0 && (
          <p className="notice" data-testid="settle-needed">
            The verdict asks for {needed.map((k) => EDITABLE.find(([f]) => f === k)?.[1] ?? k).join(' or ')}: give
            what you know (a datasheet, a teardown), save, and press Update.
          </p>
        )}
        <form
          className="part-form"
          onSubmit={(e) => {
            e.preventDefault()
            save()
          }}
        >
          <label>
            <span>class</span>
            <select ref={first} aria-label={`class of ${ref}`} value={cls} onChange={(e) => setCls(e.target.value)}>
              {CLASSES.map((c) => (
                <option key={c} value={c}>
                  {c === 'mechanical' ? 'mechanical (not a part: leave it out)' : c}
                </option>
              ))}
            </select>
          </label>
          {EDITABLE.map(([k, name]) => (
            <label key={k} className={needed.includes(k) ? 'needed' : undefined}>
              <span>
                {name}
                {needed.includes(k) ? ' — asked' : ''}
              </span>
              <input
                ref={k === firstNeededKey ? firstNeeded : undefined}
                aria-label={`${name} of ${ref}`}
                value={draft[k] ?? ''}
                inputMode={k === 'core' ? 'text' : 'decimal'}
                onChange={(e) => setDraft((d) => ({ ...d, [k]: e.target.value }))}
              />
              <span className="muted origin">{(draft[k] ?? '') === initial[k] ? origin(k) : 'changed'}</span>
            </label>
          ))}
          <p className="muted">
            Only the values you change become yours; an inferred value you leave as it is stays inferred and follows the
            factor tables. Empty a field to clear it.
          </p>
          {(problem || error) && (
            <p role="alert" className="upload-error">
              {problem ?? error}
            </p>
          )}
          <div className="dialog-buttons">
            <button type="submit" disabled={saving}>
              {saving ? 'Saving…' : `Save ${ref}`}
            </button>
            <button type="button" className="secondary" onClick={onClose}>
              Cancel
            </button>
          </div>
        </form>
      </div>
    </div>
  )
}
