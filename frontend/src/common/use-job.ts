import { useCallback, useEffect, useReducer, useRef, useState } from 'react'
import { ApiError, api, toApiError } from './api-client'
import { type JobView, TERMINAL, initialJobState, jobReducer } from './job-state'

/**
 * Start a job through a tool's own resource route (``start(() => post…)``, which answers 202 with the job) or
 * follow one a request already started (``track``): Server-Sent Events while it works, long-polling when the
 * stream breaks (a proxy that buffers, a network blip), and the result once it has succeeded.
 */
export function useJob<TResult = unknown>() {
  const [state, dispatch] = useReducer(jobReducer, initialJobState)
  const [error, setError] = useState<ApiError | null>(null)
  const stop = useRef<() => void>(() => {})

  useEffect(() => () => stop.current(), [])

  const follow = useCallback((first: JobView) => {
    let closed = false
    let source: EventSource | null = null
    const finish = async (job: JobView) => {
      if (job.status === 'succeeded') {
        try {
          const body = await api.get<{ result: TResult }>(`/api/jobs/${job.id}/result`)
          dispatch({ type: 'result', result: body.result })
        } catch (e) {
          setError(toApiError(e))
        }
      }
    }
    const poll = async (version: number) => {
      while (!closed) {
        try {
          const job = await api.get<JobView>(`/api/jobs/${first.id}?wait=10&after_version=${version}`)
          dispatch({ type: 'update', job })
          version = job.version
          if (TERMINAL.has(job.status)) return finish(job)
        } catch (e) {
          setError(toApiError(e))
          await new Promise((r) => setTimeout(r, 2000))
        }
      }
    }
    let lastVersion = first.version
    if (typeof EventSource !== 'undefined') {
      source = new EventSource(`/api/jobs/${first.id}/events`)
      let current: JobView = first
      const onEvent = (ev: MessageEvent<string>) => {
        // the first event of a stream (and the end event) is the whole job; the others only what changed
        const job = { ...current, ...(JSON.parse(ev.data) as Partial<JobView>) } as JobView
        current = job
        lastVersion = job.version
        dispatch({ type: 'update', job })
        if (TERMINAL.has(job.status)) {
          source?.close()
          void finish(job)
        }
      }
      source.addEventListener('progress', onEvent as EventListener)
      source.addEventListener('end', onEvent as EventListener)
      source.onerror = () => {
        // the stream also ends normally after STREAM_MAX_S; either way, carry on by polling
        if (source && source.readyState !== EventSource.OPEN) {
          source.close()
          if (!closed) void poll(lastVersion)
        }
      }
    } else {
      void poll(lastVersion)
    }
    stop.current = () => {
      closed = true
      source?.close()
    }
  }, [])

  const start = useCallback(
    async (post: () => Promise<JobView>) => {
      stop.current()
      setError(null)
      dispatch({ type: 'submit' })
      try {
        const job = await post()
        dispatch({ type: 'update', job })
        follow(job)
      } catch (e) {
        dispatch({ type: 'reset' })
        setError(toApiError(e))
      }
    },
    [follow],
  )

  const cancel = useCallback(async () => {
    if (!state.job) return
    try {
      const job = await api.del<JobView>(`/api/jobs/${state.job.id}`)
      dispatch({ type: 'update', job })
    } catch (e) {
      setError(toApiError(e))
    }
  }, [state.job])

  /** Follow a job someone else started (an endpoint that answers with the job it queued). */
  const track = useCallback(
    (job: JobView) => {
      stop.current()
      setError(null)
      dispatch({ type: 'submit' })
      dispatch({ type: 'update', job })
      follow(job)
    },
    [follow],
  )

  /** Forget the job (a new input makes its result stale): the stream is closed and nothing is shown. */
  const reset = useCallback(() => {
    stop.current()
    setError(null)
    dispatch({ type: 'reset' })
  }, [])

  return { ...state, result: state.result as TResult | undefined, error, clearError: () => setError(null), start, cancel,
    track, reset }
}
