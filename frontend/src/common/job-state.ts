/** What the UI knows about one job, as a pure reducer (tested without a browser). */

import type { components } from './api-types'

/** A job as the API answers it: the type generated from the OpenAPI document (api-types.ts, make api-types). */
export type JobView = components['schemas']['Job']
export type JobStatus = JobView['status']

export const TERMINAL: ReadonlySet<JobStatus> = new Set(['succeeded', 'failed', 'cancelled'])

export interface JobState {
  job: JobView | null
  result: unknown
  submitting: boolean
}

export type JobAction =
  | { type: 'submit' }
  | { type: 'update'; job: JobView }
  | { type: 'result'; result: unknown }
  | { type: 'reset' }

export const initialJobState: JobState = { job: null, result: undefined, submitting: false }

export function jobReducer(state: JobState, action: JobAction): JobState {
  switch (action.type) {
    case 'submit':
      return { job: null, result: undefined, submitting: true }
    case 'update': {
      // events and polls can arrive out of order; never step back to an older version of the same job
      const cur = state.job
      if (cur && cur.id === action.job.id && action.job.version < cur.version) return state
      return { ...state, job: action.job, submitting: false }
    }
    case 'result':
      return { ...state, result: action.result }
    case 'reset':
      return initialJobState
  }
}

export function isFinished(job: JobView | null): boolean {
  return job !== null && TERMINAL.has(job.status)
}

/** Percent for a progress bar: whole numbers, 100 only once the job has really succeeded. */
export function percentDone(job: JobView | null): number {
  if (!job) return 0
  if (job.status === 'succeeded') return 100
  return Math.min(99, Math.max(0, Math.floor(job.progress * 100)))
}
