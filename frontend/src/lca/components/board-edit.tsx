import { useEffect, useRef, useState } from 'react'
import { errorText } from '@/common/api-client'
import { type BoardChanges, type Design, editDesign } from '../api/lca'

/**
 * The board of an uploaded design, editable: a BOM's size (a board file's outline is its own) and any design's
 * copper layers. Saved with the design's version; the comparison using it becomes stale.
 */
export function BoardEdit({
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
