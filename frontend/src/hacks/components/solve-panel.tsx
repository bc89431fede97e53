import { ErrorBanner } from '@/common/error-banner'
import { isFinished, percentDone } from '@/common/job-state'
import type { useJob } from '@/common/use-job'
import { sheetUrl, type SolveResult } from '../api/hacks'
import { buildable, fixesOf, progressWords, symmetryNote, unfixedError, verdictWords } from '../model/verdict'

type Solve = ReturnType<typeof useJob<SolveResult>>

/**
 * The answer above the scene, short enough to leave the scene in view: while solving, how far it is in words
 * ("Trying start 8 of 25"); then the verdict as a heading, the rest error (the pose gravity leaves, which the scene
 * shows), how many connections to fix, and the build sheet. ``current`` is false while the answer shown is for an
 * earlier version of the program (dimmed, and said). The solver's own sentence and the lists are under the scene
 * (``SolveDetails``).
 */
export function SolvePanel({ solve, result, current }: { solve: Solve; result: SolveResult | null; current: boolean }) {
  const job = solve.job
  const fixes = result ? fixesOf(result) : []
  const free = result?.verdict === 'held_if_fixed' ? unfixedError(result) : null
  return (
    <div className="hacks-solve" role="group" aria-label="Solve">
      <ErrorBanner error={solve.error} />
      {job && !isFinished(job) && (
        <div className="solve-progress" role="status" aria-label="Solving">
          <div className="bar" role="progressbar" aria-label="Solve progress" aria-valuemin={0} aria-valuemax={100}
            aria-valuenow={percentDone(job)}>
            <div className="bar-fill" style={{ width: `${percentDone(job)}%` }} />
          </div>
          <span>{job.status === 'queued' ? 'Waiting for a free worker…' : progressWords(job.message)}</span>
          <button type="button" className="link" onClick={solve.cancel} disabled={job.cancel_requested}>
            {job.cancel_requested ? 'Stopping…' : 'Stop'}
          </button>
        </div>
      )}
      {job?.status === 'failed' && (
        <p className="refusal" role="alert">
          {job.error?.message ?? 'the solve failed'}
        </p>
      )}
      {result && job && (
        <div className={`hacks-verdict verdict-${result.verdict}${current ? '' : ' stale'}`} data-testid="verdict"
          data-verdict={result.verdict} data-job={job.id} data-current={current ? 'true' : 'false'}>
          <h2 className="verdict-head">
            {verdictWords(result.verdict)}
            {!current && <span className="muted"> (before your change; solving the new version…)</span>}
          </h2>
          <p className="verdict-errors">
            {result.verdict === 'stands' || result.verdict === 'open' ? (
              result.message
            ) : (
              <>
                At rest {free ? 'with them fixed ' : ''}{result.target_error_mm.toFixed(1)} mm /{' '}
                {result.target_error_deg.toFixed(1)}° from the target
                {free && `, left free ${free.mm.toFixed(1)} mm / ${free.deg.toFixed(1)}°`} (tolerance{' '}
                {result.tolerance_mm} mm / {result.tolerance_deg}°)
              </>
            )}
            {fixes.length > 0 && (
              <> · fix {fixes.length === 1 ? 'the connection' : `the ${fixes.length} connections`} numbered in the scene</>
            )}
            {current && buildable(result.verdict) && (
              <>
                {' · '}
                <a href={sheetUrl(job.id)} download>
                  Download build sheet (PDF)
                </a>
              </>
            )}
          </p>
        </div>
      )}
    </div>
  )
}

/** Under the scene: the solver's sentence, the connections to glue / tape / clip (each with its line in the
 * program), what falls off, and the designed pose's error beside the rest error. */
export function SolveDetails({ result, onShowLine }: { result: SolveResult; onShowLine: (line: number) => void }) {
  const fixes = fixesOf(result)
  return (
    <div className="verdict-details" role="group" aria-label="Answer in detail">
      <p>{result.message}</p>
      {fixes.length > 0 && (
        <>
          <strong>Glue, tape or clip {fixes.length === 1 ? 'this connection' : `these ${fixes.length} connections`}:</strong>
          <ol aria-label="Connections to fix">
            {fixes.map((f, i) => (
              <li key={i}>
                <code>{f.a}</code> ↔ <code>{f.b}</code>
                {f.line != null && (
                  <>
                    {' '}
                    <button type="button" className="link" onClick={() => onShowLine(f.line!)}>
                      line {f.line}
                    </button>
                  </>
                )}
              </li>
            ))}
          </ol>
        </>
      )}
      {result.falls.length > 0 && (
        <ul className="falls" aria-label="What falls off">
          {result.falls.map((f, i) => (
            <li key={i}>{f.message}</li>
          ))}
        </ul>
      )}
      {symmetryNote(result) && <p className="muted">The turn is {symmetryNote(result)!.replace(/^orientation /, '')}.</p>}
      {result.verdict !== 'stands' && (
        <p className="muted">
          As designed (grey in the scene) {result.designed_error_mm.toFixed(1)} mm /{' '}
          {result.designed_error_deg.toFixed(1)}° from the target; at rest {result.target_error_mm.toFixed(1)} mm /{' '}
          {result.target_error_deg.toFixed(1)}°.
        </p>
      )}
    </div>
  )
}
