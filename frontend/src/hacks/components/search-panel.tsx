import { useState } from 'react'
import { ErrorBanner } from '@/common/error-banner'
import { JobProgress } from '@/common/job-progress'
import type { useJob } from '@/common/use-job'
import type { GalleryEntry, SearchResult } from '../api/hacks'

/** Program search over a family's free parameters: values per name, every combination solved as one job, the
 * variants ranked by how close they come to the target. */
export function SearchPanel({
  entry,
  search,
  owned,
  onSearch,
  previewing,
  onPreview,
}: {
  entry: GalleryEntry
  owned: Record<string, number>
  previewing: Record<string, string | number>
  onPreview: (bindings: Record<string, string | number>) => void
  search: ReturnType<typeof useJob<SearchResult>>
  onSearch: (parameters: Record<string, (string | number)[]>) => void
}) {
  const [values, setValues] = useState<Record<string, string>>(() =>
    Object.fromEntries(Object.entries(entry.parameters).map(([k, v]) => [k, v.join(', ')])),
  )
  const parsed = Object.fromEntries(
    Object.entries(values).map(([k, v]) => [
      k,
      v.split(',').map((s) => s.trim()).filter(Boolean).map((s) => (Number.isFinite(Number(s)) ? Number(s) : s)),
    ]),
  )
  const result = search.job?.status === 'succeeded' ? search.result : undefined
  return (
    <div className="search-panel" role="group" aria-label="Program search">
      <h3>Program search</h3>
      <p className="muted">{entry.description}</p>
      {Object.keys(values).map((k) => (
        <label key={k} className="field">
          {k}
          <input value={values[k]} aria-label={`values of ${k}`} onChange={(e) => setValues({ ...values, [k]: e.target.value })} />
        </label>
      ))}
      {Object.keys(owned).length > 0 && (
        <p className="muted">
          Using no more than you own: {Object.entries(owned).map(([k, n]) => `${n} × ${k}`).join(', ')}
        </p>
      )}
      <button type="button" onClick={() => onSearch(parsed)} disabled={Object.values(parsed).some((v) => !v.length)}>
        Search every combination
      </button>
      <ErrorBanner error={search.error} />
      {search.job && search.job.status !== 'succeeded' && <JobProgress job={search.job} onCancel={search.cancel} />}
      {result && (
        <ol className="variants" aria-label="Ranked variants">
          {result.variants.map((v, i) => (
            <li key={i} className={v.success ? 'ok' : 'bad'}>
              {label(v.parameters)} — {v.message}
              {v.target_error_mm !== undefined && ` (target ${v.target_error_mm.toFixed(1)} mm)`}{' '}
              {v.seconds !== undefined && (
                <button type="button" className="link" aria-label={`Preview ${label(v.parameters)}`}
                  aria-pressed={JSON.stringify(previewing) === JSON.stringify(v.parameters)}
                  onClick={() => onPreview(v.parameters as Record<string, string | number>)}>
                  Preview
                </button>
              )}
            </li>
          ))}
        </ol>
      )}
    </div>
  )
}

const label = (parameters: Record<string, unknown>) =>
  Object.entries(parameters).map(([k, x]) => `${k} = ${String(x)}`).join(', ')
