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
  // the job this hook follows while it is not finished: a new start (or a reset) supersedes it, and as its answer
  // can no longer be shown it is cancelled, so that stale solves do not hold the workers the new one waits for
  const live = useRef<string | null>(null)
  // which start() is the latest: a slower earlier post must not take over from a later one when it answers
  const generation = useRef(0)

  useEffect(() => () => stop.current(), [])

  const supersede = useCallback((next?: string) => {
    const old = live.current
    live.current = null
    if (old && old !== next) void api.del(`/api/jobs/${old}`).catch(() => undefined)
  }, [])

  const follow = useCallback((first: JobView) => {
    let closed = false
    let source: EventSource | null = null
    live.current = TERMINAL.has(first.status) ? null : first.id
    const finish = async (job: JobView) => {
      if (live.current === job.id) live.current = null
      if (job.status === 'succeeded') {
        try {
          const body = await api.get<{ result: TResult }>(`/api/jobs/${job.id}/result`)
          // a later start may have superseded this job while its result was fetched: showing it then would
          // put the old job's answer beside the new job (a design's options for the state before an undo)
          if (!closed) dispatch({ type: 'result', result: body.result })
        } catch (e) {
          if (!closed) setError(toApiError(e))
        }
      }
    }
    const poll = async (version: number) => {
      while (!closed) {
        try {
          const job = await api.get<JobView>(`/api/jobs/${first.id}?wait=10&after_version=${version}`)
          if (closed) return
          dispatch({ type: 'update', job })
          version = job.version
          if (TERMINAL.has(job.status)) return finish(job)
        } catch (e) {
          if (closed) return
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
      supersede()
      const mine = ++generation.current
      setError(null)
      dispatch({ type: 'submit' })
      try {
        const job = await post()
        if (mine !== generation.current) {
          // a later start (or a reset) came while this one was posted: its job is stale before it is shown
          if (!TERMINAL.has(job.status)) void api.del(`/api/jobs/${job.id}`).catch(() => undefined)
          return
        }
        dispatch({ type: 'update', job })
        follow(job)
      } catch (e) {
        if (mine !== generation.current) return
        dispatch({ type: 'reset' })
        setError(toApiError(e))
      }
    },
    [follow, supersede],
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
      supersede(job.id)
      generation.current++
      setError(null)
      dispatch({ type: 'submit' })
      dispatch({ type: 'update', job })
      follow(job)
    },
    [follow, supersede],
  )

  /** Forget the job (a new input makes its result stale): the stream is closed, the job cancelled, nothing shown. */
  const reset = useCallback(() => {
    stop.current()
    supersede()
    generation.current++
    setError(null)
    dispatch({ type: 'reset' })
  }, [supersede])

  return { ...state, result: state.result as TResult | undefined, error, clearError: () => setError(null), start, cancel,
    track, reset }
}
