import { useState } from 'react'
import { ErrorBanner } from './error-banner'
import { JobProgress } from './job-progress'
import { useJob } from './use-job'

interface DemoResult {
  limit: number
  primes: number
  seconds: number
}

/** Runs the platform's demo job (prime counting) through the real queue, to show jobs work end to end. */
export function DemoJobPanel({ tool }: { tool: string }) {
  const { job, result, error, clearError, submit, cancel, submitting } = useJob(tool)
  const [limit, setLimit] = useState(300000)
  const running = submitting || (job !== null && (job.status === 'queued' || job.status === 'running'))
  const demo = result as DemoResult | undefined
  return (
    <section className="card" aria-labelledby={`${tool}-demo-title`}>
      <h2 id={`${tool}-demo-title`}>Background job check</h2>
      <p>
        Until this tool's solver lands, this runs a demonstration job on the same queue its solves will use: it counts
        prime numbers, reporting its progress.
      </p>
      <form
        noValidate
        onSubmit={(e) => {
          e.preventDefault()
          void submit('demo', { limit, steps: 20, step_delay_s: 0.05 })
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
