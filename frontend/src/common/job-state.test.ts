import { describe, expect, it } from 'vitest'
import { type JobView, initialJobState, isFinished, jobReducer, percentDone } from './job-state'

const job = (over: Partial<JobView> = {}): JobView => ({
  id: 'j1',
  tool: 'lca',
  kind: 'demo',
  status: 'running',
  progress: 0.5,
  message: '',
  error: null,
  version: 3,
  attempts: 1,
  max_attempts: 2,
  cancel_requested: false,
  has_result: false,
  owner: 'local',
  params: {},
  time_limit_s: 120,
  worker_id: 'w1',
  created_at: '2026-12-17T10:00:00+00:00',
  started_at: '2026-12-17T10:00:01+00:00',
  finished_at: null,
  heartbeat_at: null,
  ...over,
})

describe('jobReducer', () => {
  it('ignores an update older than what it already shows', () => {
    const s1 = jobReducer(initialJobState, { type: 'update', job: job({ version: 5, progress: 0.8 }) })
    const s2 = jobReducer(s1, { type: 'update', job: job({ version: 4, progress: 0.6 }) })
    expect(s2.job?.progress).toBe(0.8)
  })

  it('takes a newer update, and a new job of any version', () => {
    const s1 = jobReducer(initialJobState, { type: 'update', job: job({ version: 5 }) })
    expect(jobReducer(s1, { type: 'update', job: job({ version: 6, progress: 0.9 }) }).job?.progress).toBe(0.9)
    expect(jobReducer(s1, { type: 'update', job: job({ id: 'j2', version: 1 }) }).job?.id).toBe('j2')
  })

  it('clears the previous job and result on a new submission', () => {
    const s1 = jobReducer({ ...initialJobState, job: job(), result: { a: 1 } }, { type: 'submit' })
    expect(s1).toEqual({ job: null, result: undefined, submitting: true })
  })
})

describe('percentDone', () => {
  it('shows 100 only for a succeeded job', () => {
    expect(percentDone(job({ progress: 1, status: 'running' }))).toBe(99)
    expect(percentDone(job({ progress: 1, status: 'succeeded' }))).toBe(100)
    expect(percentDone(job({ progress: 0.456 }))).toBe(45)
    expect(percentDone(null)).toBe(0)
  })

  it('knows which states are final', () => {
    expect(isFinished(job({ status: 'cancelled' }))).toBe(true)
    expect(isFinished(job({ status: 'queued' }))).toBe(false)
  })
})
