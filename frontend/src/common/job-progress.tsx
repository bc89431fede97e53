import { type JobView, isFinished, percentDone } from './job-state'

const LABEL: Record<JobView['status'], string> = {
  queued: 'Waiting for a worker',
  running: 'Running',
  succeeded: 'Done',
  failed: 'Failed',
  cancelled: 'Cancelled',
}

/** A progress bar with the job's own message, its end state, and a cancel button while it runs. */
export function JobProgress({ job, onCancel }: { job: JobView | null; onCancel?: () => void }) {
  if (!job) return null
  const pct = percentDone(job)
  return (
    <section className={`job-progress job-${job.status}`} aria-label="Job progress">
      <div className="job-progress-head">
        <span className="job-status">{LABEL[job.status]}</span>
        <span className="job-percent">{pct}%</span>
      </div>
      <div
        className="bar"
        role="progressbar"
        aria-label="Job progress"
        aria-valuemin={0}
        aria-valuemax={100}
        aria-valuenow={pct}
      >
        <div className="bar-fill" style={{ width: `${pct}%` }} />
      </div>
      <p className="job-message">{job.error ? job.error.message : job.message}</p>
      {!isFinished(job) && onCancel && (
        <button type="button" onClick={onCancel} disabled={job.cancel_requested}>
          {job.cancel_requested ? 'Cancelling…' : 'Cancel'}
        </button>
      )}
    </section>
  )
}
