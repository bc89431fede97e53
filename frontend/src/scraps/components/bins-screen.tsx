import { toApiError } from '@/common/api-client'
import { useState } from 'react'
import type { ApiError } from '@/common/api-client'
import { ErrorBanner } from '@/common/error-banner'
import {
  type AutoBinRequest,
  type Scrap,
  type ScrapSet,
  autoBin,
  len,
  moveScrap,
  putBins,
  renameBin,
  rgbCss,
  scrapImageUrl,
} from '../api/sets'
import { useDesignLimits } from '../hooks/use-limits'

const UNSORTED = '__unsorted__'

/** Screen 2: colour bins as columns of thumbnails; drag (or choose) to move, rename, add, remove, meta-bins. */
export function BinsScreen({ set, onChange }: { set: ScrapSet; onChange: (s: ScrapSet) => void }) {
  const [form, setForm] = useState<AutoBinRequest>({ criterion: 'colour', colour_mode: 'dominant', n_bins: 3 })
  const [suggest, setSuggest] = useState(false)
  const limits = useDesignLimits()
  const [error, setError] = useState<ApiError | null>(null)
  const [metaName, setMetaName] = useState('')
  const [metaPick, setMetaPick] = useState<string[]>([])
  const byId = new Map(set.scraps.map((s) => [s.id, s]))
  const binned = new Set(Object.values(set.bins).flat())
  const unsorted = set.scraps.filter((s) => !binned.has(s.id))

  const save = async (bins: Record<string, string[]>, metaBins = set.meta_bins) => {
    try {
      onChange(await putBins(set, bins, metaBins))
    } catch (e) {
      setError(toApiError(e))
    }
  }
  const sort = async () => {
    try {
      onChange(await autoBin(set.id, { ...form, n_bins: suggest ? null : form.n_bins }))
    } catch (e) {
      setError(toApiError(e))
    }
  }
  const move = (scrapId: string, target: string) =>
    void save(moveScrap(set.bins, scrapId, target === UNSORTED ? null : target))
  const addBin = () => {
    let k = Object.keys(set.bins).length + 1
    while (`bin ${k}` in set.bins) k++
    void save({ ...set.bins, [`bin ${k}`]: [] })
  }
  const removeBin = (name: string) => {
    const { [name]: _gone, ...rest } = set.bins
    const meta = Object.fromEntries(Object.entries(set.meta_bins).map(([m, bs]) => [m, bs.filter((b) => b !== name)]))
    void save(rest, meta)
  }
  const rename = (from: string, to: string) => {
    if (!to.trim() || to === from || to in set.bins) return
    const [b, m] = renameBin(set.bins, set.meta_bins, from, to.trim())
    void save(b, m)
  }

  const column = (name: string, title: string, scraps: Scrap[]) => (
    <div
      key={name}
      className="bin-column"
      role="group"
      aria-label={`Bin ${title}`}
      onDragOver={(e) => e.preventDefault()}
      onDrop={(e) => {
        e.preventDefault()
        const id = e.dataTransfer.getData('text/plain')
        if (id) move(id, name)
      }}
    >
      {name === UNSORTED ? (
        <h4>Not in a bin</h4>
      ) : (
        <div className="bin-head">
          <input
            aria-label={`Name of bin ${title}`}
            defaultValue={title}
            onBlur={(e) => rename(name, e.target.value)}
            onKeyDown={(e) => e.key === 'Enter' && (e.target as HTMLInputElement).blur()}
          />
          <button type="button" aria-label={`Remove bin ${title}`} onClick={() => removeBin(name)}>
            ×
          </button>
        </div>
      )}
      <ul>
        {scraps.map((s) => (
          <li key={s.id} draggable onDragStart={(e) => e.dataTransfer.setData('text/plain', s.id)} className="bin-item">
            {s.image ? (
              <img src={scrapImageUrl(set.id, s.id)} alt={s.name} width={44} height={44} />
            ) : (
              <span className="swatch small" style={{ background: rgbCss(s.dominant_rgb) }} aria-hidden="true" />
            )}
            <span>
              {s.name}
              <br />
              {len(s.width_in)} × {len(s.height_in)}
            </span>
            <select aria-label={`Move ${s.name} to`} value={name} onChange={(e) => move(s.id, e.target.value)}>
              {Object.keys(set.bins).map((b) => (
                <option key={b} value={b}>
                  {b}
                </option>
              ))}
              <option value={UNSORTED}>not in a bin</option>
            </select>
          </li>
        ))}
      </ul>
    </div>
  )

  return (
    <section className="card" aria-labelledby="bins-title">
      <h2 id="bins-title">Bins</h2>
      <ErrorBanner error={error} onDismiss={() => setError(null)} />
      <div className="bin-controls">
        <label>
          Sort by{' '}
          <select
            value={form.criterion}
            onChange={(e) => setForm({ ...form, criterion: e.target.value as AutoBinRequest['criterion'] })}
          >
            <option value="colour">colour (CIE94)</option>
            <option value="tone">tone (hue)</option>
            <option value="brightness">brightness (value)</option>
          </select>
        </label>
        <label>
          using the{' '}
          <select
            value={form.colour_mode}
            onChange={(e) => setForm({ ...form, colour_mode: e.target.value as AutoBinRequest['colour_mode'] })}
          >
            <option value="dominant">dominant colour</option>
            <option value="average">average colour</option>
          </select>
        </label>
        <label>
          Number of bins{' '}
          <input
            type="number"
            min={1}
            max={limits.data?.max_bins}
            disabled={suggest}
            value={form.n_bins ?? 3}
            onChange={(e) => setForm({ ...form, n_bins: Number(e.target.value) })}
          />
        </label>
        <label>
          <input type="checkbox" checked={suggest} onChange={(e) => setSuggest(e.target.checked)} /> suggest a number
        </label>
        <button type="button" onClick={() => void sort()} disabled={!set.scraps.length}>
          Sort into bins
        </button>
        <button type="button" onClick={addBin}>
          Add bin
        </button>
      </div>
      <div className="bin-columns">
        {Object.entries(set.bins).map(([name, ids]) =>
          column(name, name, ids.map((id) => byId.get(id)).filter((s): s is Scrap => !!s)),
        )}
        {unsorted.length > 0 && column(UNSORTED, 'not in a bin', unsorted)}
      </div>
      <h3>Meta-bins</h3>
      <p>A meta-bin joins bins, so strip options can mix their fabrics.</p>
      <ul aria-label="Meta-bins">
        {Object.entries(set.meta_bins).map(([m, bs]) => (
          <li key={m}>
            <strong>{m}</strong>: {bs.join(', ')}
          </li>
        ))}
      </ul>
      <div className="bin-controls">
        <label>
          Meta-bin name <input value={metaName} onChange={(e) => setMetaName(e.target.value)} />
        </label>
        {Object.keys(set.bins).map((b) => (
          <label key={b}>
            <input
              type="checkbox"
              checked={metaPick.includes(b)}
              onChange={(e) => setMetaPick(e.target.checked ? [...metaPick, b] : metaPick.filter((x) => x !== b))}
            />{' '}
            {b}
          </label>
        ))}
        <button
          type="button"
          disabled={!metaName.trim() || metaPick.length < 2}
          onClick={() => {
            void save(set.bins, { ...set.meta_bins, [metaName.trim()]: metaPick })
            setMetaName('')
            setMetaPick([])
          }}
        >
          Add meta-bin
        </button>
      </div>
    </section>
  )
}
