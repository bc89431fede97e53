import { useState } from 'react'
import { ErrorBanner } from './error-banner'
import { api } from './api-client'
import { JobProgress } from './job-progress'
import type { JobView } from './job-state'
import { useJob } from './use-job'

interface DemoResult {
  limit: number
  primes: number
  seconds: number
}

/** Developer mode only: runs the platform's demo job (prime counting) through the real queue, to show jobs work
 * end to end. */
export function DemoJobPanel({ tool }: { tool: string }) {
  const { job, result, error, clearError, start, cancel, submitting } = useJob<DemoResult>()
  const [limit, setLimit] = useState(300000)
  const running = submitting || (job !== null && (job.status === 'queued' || job.status === 'running'))
  const demo = result
  return (
    <section className="card" aria-labelledby={`${tool}-demo-title`}>
      <h2 id={`${tool}-demo-title`}>Background job check</h2>
      <p>Runs a demonstration job on the queue this tool's solves use: it counts prime numbers, reporting its progress.</p>
      <form
        noValidate
        onSubmit={(e) => {
          e.preventDefault()
          void start(() =>
            api.post<JobView>(`/api/${tool}/jobs`, { kind: 'demo', params: { limit, steps: 20, step_delay_s: 0.05 } }),
          )
        }}
      >
        <label>
          Count primes below{' '}
          <input type="number" min={2} max={50000000} value={limit} onChange={(e) => setLimit(Number(e.target.value))} />
        </label>{' '}
        <button type="submit" disabled={running}>
          Run demo job
        </button>
      </form>
      <ErrorBanner error={error} onDismiss={clearError} />
      <JobProgress job={job} onCancel={cancel} />
      {demo && (
        <p className="result" aria-live="polite">
          There are {demo.primes.toLocaleString('en')} primes below {demo.limit.toLocaleString('en')} (found in {demo.seconds}{' '}
          s).
        </p>
      )}
    </section>
  )
}
