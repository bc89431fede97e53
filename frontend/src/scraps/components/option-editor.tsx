import { errorText } from '@/common/api-client'
import { useState } from 'react'
import { len } from '../api/sets'
import {
  type InventoryScrap,
  type Revision,
  type Session,
  type StripOption,
  listSwaps,
  moveItem,
  reviseOption,
} from '../api/sessions'
import { StripThumb } from './option-list'

/**
 * The chosen option before it is sewn: drag (or move) its fabrics into another order, turn one 90°,
 * swap one for another scrap of suitable length; every edit is re-checked by the server.
 */
export function OptionEditor({
  session,
  option,
  lookup,
  setId,
  bins,
  onChange,
  onPlace,
  onPreview,
  busy,
}: {
  session: Session
  option: StripOption
  lookup: (id: string) => InventoryScrap | undefined
  setId: string
  bins: string[]
  onChange: (o: StripOption) => void
  onPlace: (o: StripOption) => void
  onPreview: (o: StripOption | null) => void
  busy: boolean
}) {
  const [dragFrom, setDragFrom] = useState<number | null>(null)
  const [problem, setProblem] = useState<string | null>(null)
  const [swapFor, setSwapFor] = useState<string | null>(null)
  const [swaps, setSwaps] = useState<{ scrap: InventoryScrap; option: StripOption }[] | null>(null)
  const [working, setWorking] = useState(false)
  const sa = session.settings.seam_allowance_in
  const ids = option.pieces.map((p) => p.scrap_id)

  const revise = async (change: Revision) => {
    setWorking(true)
    setProblem(null)
    try {
      onChange(await reviseOption(session, option, change))
      setSwapFor(null)
      setSwaps(null)
    } catch (e) {
      setProblem(errorText(e))
    } finally {
      setWorking(false)
    }
  }

  const reorder = (from: number, to: number) => {
    if (from === to) return
    void revise({ order: moveItem(ids, from, to) })
  }

  const openSwaps = async (scrapId: string) => {
    setSwapFor(scrapId)
    setSwaps(null)
    setProblem(null)
    try {
      setSwaps((await listSwaps(session, option, scrapId, bins)).candidates)
    } catch (e) {
      setProblem(errorText(e))
    }
  }

  return (
    <section className="option-editor" aria-label="Chosen strip">
      <h4>Chosen strip</h4>
      <StripThumb option={option} lookup={lookup} setId={setId} pxPerIn={Math.min(30, 420 / option.length_in)} sa={sa} />
      <p className="option-facts" data-testid="chosen-facts">
        {len(option.thickness_in)} thick · {option.fabric_count} fabrics · {option.wasted_in2.toFixed(2)} in² wasted
        {option.preview?.leftovers.length
          ? ` · ${option.preview.leftovers.length} cut-off${option.preview.leftovers.length > 1 ? 's' : ''} back to the library`
          : ''}
      </p>
      {problem && (
        <p role="alert" className="upload-error">
          {problem}
        </p>
      )}
      <ol className="piece-order" aria-label="Sewing order">
        {option.pieces.map((p, k) => {
          const s = lookup(p.scrap_id)
          return (
            <li
              key={p.scrap_id}
              draggable
              data-testid={`piece-${k}`}
              className={dragFrom === k ? 'dragging' : ''}
              onDragStart={(e) => {
                setDragFrom(k)
                e.dataTransfer.setData('text/plain', String(k))
              }}
              onDragOver={(e) => e.preventDefault()}
              onDrop={(e) => {
                e.preventDefault()
                const from = Number(e.dataTransfer.getData('text/plain'))
                setDragFrom(null)
                reorder(from, k)
              }}
              onDragEnd={() => setDragFrom(null)}
            >
              <span className="grip" aria-hidden="true">
                ⠿
              </span>
              <span className="piece-name">
                {k + 1}. {s?.name ?? p.scrap_id}
                {s?.directional ? ' (directional)' : ''}
                {p.rotated ? ' — turned' : ''}: {len(p.along_in)} × {len(p.across_in)}
              </span>
              <span className="piece-actions">
                <button
                  type="button"
                  className="secondary"
                  aria-label={`Move ${s?.name ?? p.scrap_id} earlier`}
                  disabled={k === 0 || working}
                  onClick={() => reorder(k, k - 1)}
                >
                  ↑
                </button>
                <button
                  type="button"
                  className="secondary"
                  aria-label={`Move ${s?.name ?? p.scrap_id} later`}
                  disabled={k === option.pieces.length - 1 || working}
                  onClick={() => reorder(k, k + 1)}
                >
                  ↓
                </button>
                <button
                  type="button"
                  className="secondary"
                  aria-label={`Turn ${s?.name ?? p.scrap_id} 90°`}
                  disabled={working}
                  onClick={() => void revise({ turn: p.scrap_id })}
                >
                  Turn
                </button>
                <button
                  type="button"
                  className="secondary"
                  aria-label={`Swap ${s?.name ?? p.scrap_id}`}
                  disabled={working}
                  onClick={() => void openSwaps(p.scrap_id)}
                >
                  Swap
                </button>
              </span>
            </li>
          )
        })}
      </ol>
      {swapFor && (
        <div className="swap-list">
          <h5>Replace {lookup(swapFor)?.name ?? swapFor} with</h5>
          {swaps === null ? (
            <p>Looking for scraps of a suitable length…</p>
          ) : swaps.length === 0 ? (
            <p>No other scrap fits this strip{bins.length ? ' in this bin' : ''}.</p>
          ) : (
            <ul aria-label="Replacement fabrics">
              {swaps.slice(0, 12).map((c) => (
                <li key={c.scrap.id}>
                  <button
                    type="button"
                    className="secondary"
                    aria-label={`Use ${lookup(c.scrap.id)?.name ?? c.scrap.name} instead`}
                    onMouseEnter={() => onPreview(c.option)}
                    onMouseLeave={() => onPreview(null)}
                    onClick={() => void revise({ swap: { out: swapFor, in: c.scrap.id } })}
                  >
                    {lookup(c.scrap.id)?.name ?? c.scrap.name} {len(c.scrap.width_in)} × {len(c.scrap.height_in)} →{' '}
                    {c.option.wasted_in2.toFixed(2)} in² wasted
                  </button>
                </li>
              ))}
            </ul>
          )}
          <button type="button" className="secondary" onClick={() => setSwapFor(null)}>
            Close
          </button>
        </div>
      )}
      <button type="button" className="place" disabled={busy || working} onClick={() => onPlace(option)}>
        Sew this strip on
      </button>
    </section>
  )
}
