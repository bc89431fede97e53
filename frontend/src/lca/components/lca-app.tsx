import { useState } from 'react'
import { ErrorBanner } from '@/common/error-banner'
import { JobProgress } from '@/common/job-progress'
import { type SettleAction, exportJsonUrl, reportPdfUrl } from '../api/lca'
import { current, useComparison } from '../hooks/use-comparison'
import { type SettleRequest, settleRequest } from '../model/settle'
import { ComparisonResult } from './comparison-result'
import { DesignSlot } from './design-slot'
import { FootprintChart } from './footprint-chart'
import { RulesPanel } from './rules-panel'

/** DeltaLCA: two designs, their comparison as a job, the rules, the footprint estimate and the exports. */
export function LcaApp() {
  const { a, b, comparison, setComparison, claim, setClaim, tolerance, setTolerance, error, setError, job, running, uploading,
    started, done, designChanged, compare, trySamples } = useComparison()
  // the last "settle this" pressed: the editor it names opens (n: a press of the same button opens it again)
  const [settle, setSettle] = useState<SettleRequest | null>(null)
  const onSettle = (action: SettleAction) => setSettle((s) => settleRequest(action, (s?.n ?? 0) + 1))

  return (
    <>
      <ErrorBanner error={error} onDismiss={() => setError(null)} />
      {!a && !b && (
        <section className="card try-samples" aria-labelledby="try-title">
          <h2 id="try-title">No board files of your own yet?</h2>
          <p>
            Two open-hardware boards ship with ecofab: an Arduino IoT temperature sensor (A) and a SparkFun Pro Micro (B).
          </p>
          <button type="button" onClick={() => void trySamples()} disabled={uploading}>
            Try it with two sample boards
          </button>
        </section>
      )}
      <div className="design-pair">
        <DesignSlot
          label="A"
          design={a}
          onStart={started}
          onDone={done}
          onChange={(d) => designChanged('a', d)}
          settle={settle?.side === 'a' && settle.open !== 'rule' ? settle : null}
        />
        <DesignSlot
          label="B"
          design={b}
          onStart={started}
          onDone={done}
          onChange={(d) => designChanged('b', d)}
          settle={settle?.side === 'b' && settle.open !== 'rule' ? settle : null}
        />
      </div>
      {a && b && (
        <section className="card" aria-labelledby="comparison-title">
          <h2 id="comparison-title">Comparison</h2>
          <div className="toolbar">
            <label>
              Claim to test{' '}
              <select aria-label="Claim to test" value={claim} onChange={(e) => setClaim(e.target.value as typeof claim)}>
                <option value="both">decide for me (both directions)</option>
                <option value="A>B">A has the larger footprint</option>
                <option value="B>A">B has the larger footprint</option>
              </select>
            </label>
            <label>
              Size tolerance{' '}
              <input
                aria-label="Size tolerance"
                className="tolerance"
                inputMode="decimal"
                // a new comparison takes the server's default: the page shows it once the server has answered
                placeholder="default"
                value={tolerance}
                onChange={(e) => setTolerance(e.target.value)}
              />
              <span className="muted"> (0.1 = parts within 10 % count as the same size)</span>
            </label>
            {/* a design still uploading would replace the one compared: wait for it */}
            <button type="button" onClick={() => void compare()} disabled={running || uploading}>
              {comparison ? 'Update' : 'Compare'}
            </button>
            {comparison?.stale && comparison.result && (
              <span className="notice" role="status">
                The designs, rules or factors changed: press Update.
              </span>
            )}
            {comparison && (
              <>
                <a className="button-link" href={exportJsonUrl(comparison.id)} download>
                  Export JSON
                </a>
                <a className="button-link" href={reportPdfUrl(comparison.id)} download>
                  PDF report
                </a>
              </>
            )}
          </div>
          <JobProgress job={job.job} />
          <ErrorBanner error={job.error} onDismiss={job.clearError} />
          {comparison?.result && current(comparison.result) && (
            <ComparisonResult result={comparison.result} designA={a} designB={b} onSettle={onSettle} />
          )}
          {comparison?.result && !current(comparison.result) && (
            <p className="notice" role="status">
              This comparison was run by an earlier version of DeltaLCA (no counts or part rows): press Update.
            </p>
          )}
        </section>
      )}
      {a && b && comparison && (
        <RulesPanel
          comparison={comparison}
          designA={a}
          designB={b}
          onChange={setComparison}
          settle={settle?.open === 'rule' ? settle : null}
        />
      )}
      {a && b && <FootprintChart designA={a} designB={b} />}
    </>
  )
}
