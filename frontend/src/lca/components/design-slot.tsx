import { errorText } from '@/common/api-client'
import { FileDrop } from '@/common/file-drop'
import { useMutation } from '@tanstack/react-query'
import { useEffect, useState } from 'react'
import { type Design, editPart, kg } from '../api/lca'
import { useDesignUpload } from '../hooks/use-design-upload'
import { type PartChanges } from '../model/part-changes'
import { type SettleRequest, componentFor } from '../model/settle'
import { BoardDrawing } from './board-drawing'
import { BoardEdit } from './board-edit'
import { PartEditor } from './part-editor'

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
