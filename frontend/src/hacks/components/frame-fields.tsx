import { useState } from 'react'
import type { ProgramCheck } from '../api/hacks'

type Placed = NonNullable<ProgramCheck['end']>

const AXES = ['x', 'y', 'z'] as const
const TURNS = ['roll (x)', 'pitch (y)', 'yaw (z)'] as const

/** Where the design starts and where its target should end: position (mm) and roll / pitch / yaw (degrees, XYZ
 * Euler as FabHaL writes them). A change rewrites the Frame(…) of that line. The parent keys it by the frame, so an
 * edit of the text shows here at once. */
export function FrameFields({ label, placed, onChange }: {
  label: string
  placed: Placed
  onChange: (line: number, pos: number[], rot: number[]) => void
}) {
  const frame = placed.frame ?? { pos: [0, 0, 0], rot: [0, 0, 0] }
  const [pos, setPos] = useState(frame.pos.map(String))
  const [rot, setRot] = useState(frame.rot.map(String))
  const commit = (p: string[], r: string[]) => {
    const np = p.map(Number), nr = r.map(Number)
    if ([...np, ...nr].every(Number.isFinite) && placed.line) onChange(placed.line, np, nr)
  }
  return (
    <fieldset className="frame-fields">
      <legend>
        {label}: <code>{placed.ref}</code>
      </legend>
      {AXES.map((a, i) => (
        <label key={a} className="field">
          {a} mm
          <input type="number" step="any" value={pos[i]} aria-label={`${label} ${a} (mm)`}
            onChange={(e) => setPos(pos.map((v, j) => (j === i ? e.target.value : v)))}
            onBlur={() => commit(pos, rot)} onKeyDown={(e) => e.key === 'Enter' && commit(pos, rot)} />
        </label>
      ))}
      {TURNS.map((t, i) => (
        <label key={t} className="field">
          {t}°
          <input type="number" step="any" value={rot[i]} aria-label={`${label} ${t} (degrees)`}
            onChange={(e) => setRot(rot.map((v, j) => (j === i ? e.target.value : v)))}
            onBlur={() => commit(pos, rot)} onKeyDown={(e) => e.key === 'Enter' && commit(pos, rot)} />
        </label>
      ))}
    </fieldset>
  )
}
