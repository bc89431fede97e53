import { errorText } from '@/common/api-client'
import { FileDrop } from '@/common/file-drop'
import { useMutation } from '@tanstack/react-query'
import { useEffect, useRef, useState } from 'react'
import { type BoardChanges, type Design, editDesign, editPart, kg } from '../api/lca'
import { useDesignUpload } from '../hooks/use-design-upload'
import { type PartChanges } from '../model/part-changes'
import { type SettleRequest, componentFor } from '../model/settle'
import { PartEditor } from './part-editor'

const CLASS_COLOURS: Record<string, string> = {
  ic: '#3b5bdb',
  resistor: '#c2a05a',
  capacitor: '#d9b36c',
  inductor: '#a07040',
  ferrite: '#705030',
  fuse: '#8f6a2e',
  diode: '#d6336c',
  led: '#f08c00',
  transistor: '#ae3ec9',
  connector: '#2b8a3e',
  crystal: '#1098ad',
  electromechanical: '#5c940d',
  unknown: '#868e96',
}

/** The board outline (mm, y up) with every part drawn at its placement and body size, coloured by class. */
export function BoardDrawing({ design, label }: { design: Design; label: string }) {
  const loops = design.board.outline
  const pts = loops.flat()
  const placed = design.components.filter((c) => !c.excluded && c.x_mm !== null && c.y_mm !== null)
  const xs = [...pts.map((p) => p[0]), ...placed.map((c) => c.x_mm as number)]
  const ys = [...pts.map((p) => p[1]), ...placed.map((c) => c.y_mm as number)]
  if (!xs.length) return <p className="notice">No outline or placements to draw (a BOM has none).</p>
  const x0 = Math.min(...xs) - 2
  const x1 = Math.max(...xs) + 2
  const y0 = Math.min(...ys) - 2
  const y1 = Math.max(...ys) + 2
  return (
    <svg
      className="board-drawing"
      role="img"
      aria-label={`Board of design ${label}: ${design.board.width_mm.toFixed(1)} × ${design.board.height_mm.toFixed(1)} mm with ${placed.length} parts`}
      viewBox={`${x0} ${-y1} ${x1 - x0} ${y1 - y0}`}
    >
      {loops.map((loop, k) => (
        <polygon
          key={k}
          points={loop.map(([x, y]) => `${x},${-y}`).join(' ')}
          fill={k === 0 ? '#1e5631' : '#f4f2ec'}
          stroke="#0b2e13"
          strokeWidth={0.3}
        />
      ))}
      {placed.map((c) => {
        const [w, h] = c.body_mm ?? [1, 1]
        const x = c.x_mm as number
        const y = -(c.y_mm as number)
        return (
          <rect
            key={c.ref}
            data-ref={c.ref}
            x={x - w / 2}
            y={y - h / 2}
            width={w}
            height={h}
            fill={CLASS_COLOURS[c.cls] ?? '#868e96'}
            opacity={c.layer === 'bottom' ? 0.45 : 0.9}
            transform={`rotate(${-c.rotation_deg} ${x} ${y})`}
          >
            <title>{`${c.ref} ${c.cls} ${c.mpn || c.value} (${c.package_norm || c.package})`}</title>
          </rect>
        )
      })}
    </svg>
  )
}

/**
 * The board of an uploaded design, editable: a BOM's size (a board file's outline is its own) and any design's
 * copper layers. Saved with the design's version; the comparison using it becomes stale.
 */
function BoardEdit({
  design,
  label,
  focus,
  onChange,
}: {
  design: Design
  label: 'A' | 'B'
  /** grows when a verdict's "settle this" asks for the board: the form opens with its first field focused */
  focus: number
  onChange: (d: Design) => void
}) {
  const bom = design.source_format === 'bom'
  const [open, setOpen] = useState(false)
  const [draft, setDraft] = useState({ w: '', h: '', layers: '' })
  const [error, setError] = useState<string | null>(null)
  const [saving, setSaving] = useState(false)
  const first = useRef<HTMLInputElement>(null)
  const start = () => {
    const b = design.board
    // a BOM with no size given has a 0 × 0 board: the fields start empty then
    setDraft({ w: b.width_mm ? String(b.width_mm) : '', h: b.height_mm ? String(b.height_mm) : '', layers: String(b.copper_layers) })
    setError(null)
    setOpen(true)
  }
  useEffect(() => {
    if (focus > 0) start()
    // start reads the design shown now; only a new request opens the form
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [focus])
  useEffect(() => {
    if (open && focus > 0) {
      first.current?.focus()
      first.current?.scrollIntoView({ block: 'center' })
    }
  }, [open, focus])
  const save = async () => {
    const changes: BoardChanges = {}
    const num = (v: string, name: string) => {
      const x = Number(v.trim())
      if (!v.trim() || !Number.isFinite(x)) throw new Error(`${name}: give a number`)
      return x
    }
    try {
      if (bom) {
        const w = num(draft.w, 'width (mm)')
        const h = num(draft.h, 'height (mm)')
        if (w !== design.board.width_mm || h !== design.board.height_mm) Object.assign(changes, { board_width_mm: w, board_height_mm: h })
      }
      const layers = num(draft.layers, 'copper layers')
      if (layers !== design.board.copper_layers) changes.layers = layers
    } catch (e) {
      setError((e as Error).message)
      return
    }
    if (!Object.keys(changes).length) {
      setOpen(false)
      return
    }
    setSaving(true)
    setError(null)
    try {
      onChange(await editDesign(design.id, { ...changes, version: design.version }))
      setOpen(false)
    } catch (e) {
      setError(errorText(e))
    } finally {
      setSaving(false)
    }
  }
  if (!open)
    return (
      <button type="button" className="linklike" aria-label={`Edit the board of design ${label}`} onClick={start}>
        {bom ? 'edit size and layers' : 'edit layers'}
      </button>
    )
  return (
    <form
      className="board-edit"
      aria-label={`Board of design ${label}`}
      onSubmit={(e) => {
        e.preventDefault()
        void save()
      }}
    >
      {bom ? (
        <>
          <input
            ref={first}
            aria-label={`Board width (mm) of design ${label}, after upload`}
            inputMode="decimal"
            placeholder="width mm"
            value={draft.w}
            onChange={(e) => setDraft((d) => ({ ...d, w: e.target.value }))}
          />{' '}
          ×{' '}
          <input
            aria-label={`Board height (mm) of design ${label}, after upload`}
            inputMode="decimal"
            placeholder="height mm"
            value={draft.h}
            onChange={(e) => setDraft((d) => ({ ...d, h: e.target.value }))}
          />{' '}
          mm,{' '}
        </>
      ) : (
        <span className="muted">the size is the outline's; </span>
      )}
      <input
        ref={bom ? undefined : first}
        aria-label={`Copper layers of design ${label}, after upload`}
        inputMode="numeric"
        value={draft.layers}
        onChange={(e) => setDraft((d) => ({ ...d, layers: e.target.value }))}
      />{' '}
      layers{' '}
      <button type="submit" disabled={saving}>
        {saving ? 'Saving…' : 'Save board'}
      </button>{' '}
      <button type="button" className="secondary" onClick={() => setOpen(false)}>
        Cancel
      </button>
      {error && (
        <p role="alert" className="upload-error">
          {error}
        </p>
      )}
    </form>
  )
}

/** Design A or B: upload (EAGLE, KiCad, BOM), board summary and drawing, the inventory with part editing. */
export function DesignSlot({
  label,
  design,
  onChange,
  onStart,
  onDone,
  settle,
}: {
  label: 'A' | 'B'
  design: Design | null
  /** a verdict's "settle this" for a part of this design: the part editor or the board edit opens */
  settle?: SettleRequest | null
  onChange: (d: Design) => void
  onStart?: () => void
  onDone?: () => void
}) {
  const { progress, error, bom, setBom, send } = useDesignUpload(onChange, onStart, onDone)
  const [editing, setEditing] = useState<string | null>(null)

  // a part edit is a mutation of the design on the server: its answer replaces the design shown (the page then
  // drops the cached comparison, which the edit made stale)
  const partEdit = useMutation({
    // the edit names the design's version it was made for: a design changed in another tab since is a 409
    mutationFn: ({ ref, changes }: { ref: string; changes: PartChanges }) =>
      editPart(design!.id, ref, { ...changes, version: design!.version }),
    onSuccess: (d) => {
      onChange(d)
      setEditing(null)
    },
  })

  // "settle this" from the verdict: open the editor it names, pre-filled, with the fields it asks for marked
  const [needed, setNeeded] = useState<string[]>([])
  const [boardFocus, setBoardFocus] = useState(0)
  const settleN = settle?.n
  useEffect(() => {
    if (!settle || !design) return
    if (settle.open === 'board') setBoardFocus((n) => n + 1)
    else if (settle.open === 'values') {
      const comp = componentFor(design.components, settle.part)
      if (comp) {
        partEdit.reset()
        setNeeded(settle.fields)
        setEditing(comp.ref)
      }
    }
    // one request per press (settle.n)
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [settleN])

  const lci = new Map(design?.lci.map((p) => [p.id, p]) ?? [])
  // a module is several parts of the comparison ("M1.board", "M1.ATA8520E", …), listed under its reference
  const moduleParts = (ref: string) => design?.lci.filter((p) => p.id.startsWith(`${ref}.`)) ?? []
  const editingPart = design?.components.find((c) => c.ref === editing)
  return (
    <section className="card design-slot" aria-label={`Design ${label}`}>
      <h2>Design {label}{design ? `: ${design.name}` : ''}</h2>
      <FileDrop accept=".brd,.kicad_pcb,.csv" onFiles={([f]) => void send(f)}>
        Drop or choose design {label} (EAGLE .brd, KiCad .kicad_pcb or BOM .csv)
      </FileDrop>
      <p className="bom-board">
        For a BOM CSV, the board:{' '}
        <input
          aria-label={`Board width (mm) of design ${label}`}
          placeholder="width mm"
          value={bom.board_width_mm}
          onChange={(e) => setBom((b) => ({ ...b, board_width_mm: e.target.value }))}
        />{' '}
        ×{' '}
        <input
          aria-label={`Board height (mm) of design ${label}`}
          placeholder="height mm"
          value={bom.board_height_mm}
          onChange={(e) => setBom((b) => ({ ...b, board_height_mm: e.target.value }))}
        />{' '}
        mm,{' '}
        <input
          aria-label={`Copper layers of design ${label}`}
          // empty: the server's own default (the upload leaves the field out)
          placeholder="default"
          value={bom.layers}
          onChange={(e) => setBom((b) => ({ ...b, layers: e.target.value }))}
        />{' '}
        layers
      </p>
      {progress !== null && <progress aria-label={`Upload of design ${label}`} max={1} value={progress} />}
      {error && (
        <p role="alert" className="upload-error">
          {error}
        </p>
      )}
      {design && (
        <>
          <div className="design-summary">
            <BoardDrawing design={design} label={label} />
            <dl>
              <dt>Board</dt>
              <dd data-testid={`board-${label}`}>
                {design.board.width_mm.toFixed(1)} × {design.board.height_mm.toFixed(1)} mm, {design.board.area_mm2.toFixed(0)}{' '}
                mm², {design.board.copper_layers} copper layers
              </dd>
              <dd>
                <BoardEdit design={design} label={label} focus={boardFocus} onChange={onChange} />
              </dd>
              <dt>Parts</dt>
              <dd>
                {Object.entries(design.counts_by_class)
                  .filter(([k, v]) => v && k !== 'excluded')
                  .map(([k, v]) => `${v} ${k}`)
                  .join(', ')}
                {design.counts_by_class.excluded ? ` (${design.counts_by_class.excluded} left out: test points, fiducials, DNP…)` : ''}
              </dd>
              <dt>Footprint</dt>
              <dd>
                {kg(design.footprint.total_kg[1])} ({kg(design.footprint.total_kg[0])}–{kg(design.footprint.total_kg[2])})
              </dd>
            </dl>
          </div>
          {design.warnings.map((w) => (
            <p key={w} className="notice">
              {w}
            </p>
          ))}
          <div className="table-scroll">
            <table className="inventory" aria-label={`Inventory of design ${label}`}>
              <thead>
                <tr>
                  <th>ref</th>
                  <th>class</th>
                  <th>package</th>
                  <th>value / MPN</th>
                  <th>attributes (* inferred)</th>
                  <th>footprint</th>
                </tr>
              </thead>
              <tbody>
                {design.components
                  // a part the user left out stays listed, so it can be put back
                  .filter((c) => !c.excluded || c.excluded.startsWith('left out by the user'))
                  .map((c) => {
                    const part = lci.get(c.ref)
                    const inModule = moduleParts(c.ref)
                    const attrs = Object.entries(c.attrs)
                      .map(([k, v]) => `${k}=${v}${c.inferred.includes(k) ? '*' : ''}`)
                      .join(', ')
                    return (
                      <tr key={c.ref} className={c.excluded ? 'left-out' : ''}>
                        <td>
                          <button
                            type="button"
                            className="linklike"
                            aria-label={`Edit ${c.ref} of design ${label}`}
                            onClick={() => {
                              partEdit.reset()
                              setNeeded([])
                              setEditing(c.ref)
                            }}
                          >
                            {c.ref}
                          </button>
                        </td>
                        <td>{c.excluded ? `${c.cls} (left out)` : c.cls}</td>
                        <td>{c.package_norm || c.package}</td>
                        <td>{c.mpn || c.value}</td>
                        <td>{attrs}</td>
                        <td>
                          {part?.cf_kg
                            ? kg(part.cf_kg[1])
                            : inModule.length
                              ? `module: ${inModule.map((p) => p.id.slice(c.ref.length + 1)).join(', ')}`
                              : c.cls.match(/resistor|capacitor|inductor|ferrite|fuse/)
                                ? 'in NonICs'
                                : 'partial'}
                        </td>
                      </tr>
                    )
                  })}
              </tbody>
            </table>
          </div>
          {editingPart && (
            <PartEditor
              key={editingPart.ref}
              component={editingPart}
              needed={needed}
              label={label}
              saving={partEdit.isPending}
              error={partEdit.error ? errorText(partEdit.error) : null}
              onSave={(changes) => partEdit.mutate({ ref: editingPart.ref, changes })}
              onClose={() => setEditing(null)}
            />
          )}
        </>
      )}
    </section>
  )
}
