import { toApiError } from '@/common/api-client'
import { useCallback, useEffect, useRef, useState } from 'react'
import type { ApiError } from '@/common/api-client'
import type { FailedAction } from '@/common/retry-banner'
import { type Session, getSession } from '../api/sessions'

/** Network failures and server errors are worth a retry; a 4xx answer would fail again the same way. */
export const isRetryable = (e: ApiError) => e.status === 0 || e.status >= 500

/**
 * The design session as the server has it, changed only through ``act``: actions run one after another,
 * each on the newest session (so rapid clicks queue up instead of racing), a failed request is offered
 * for retry, and a 409 (changed elsewhere, or already applied) reloads the session.
 */
export function useSession(sessionId: string | null) {
  const [session, setSession] = useState<Session | null>(null)
  const [busy, setBusy] = useState(0)
  const [failed, setFailed] = useState<FailedAction | null>(null)
  const [error, setError] = useState<ApiError | null>(null)
  const [notice, setNotice] = useState<string | null>(null)
  const current = useRef<Session | null>(null)
  const chain = useRef<Promise<unknown>>(Promise.resolve())

  const adopt = useCallback((s: Session) => {
    // answers can only move forward: an older version never replaces a newer one
    if (current.current && current.current.id === s.id && s.version < current.current.version) return
    current.current = s
    setSession(s)
  }, [])

  const reload = useCallback(async () => {
    if (!sessionId) return
    try {
      const s = await getSession(sessionId)
      current.current = s
      setSession(s)
    } catch (e) {
      setError(toApiError(e))
    }
  }, [sessionId])

  useEffect(() => {
    current.current = null
    setSession(null)
    void reload()
  }, [reload])

  const act = useCallback(
    (label: string, run: (s: Session) => Promise<Session>): Promise<Session | null> => {
      setBusy((n) => n + 1)
      const attempt = async (): Promise<Session | null> => {
        const s = current.current
        if (!s) return null
        try {
          const next = await run(s)
          adopt(next)
          setFailed(null)
          return next
        } catch (err) {
          const e = toApiError(err)
          if (isRetryable(e)) {
            setFailed({
              label,
              error: e,
              retry: () => {
                setFailed(null)
                void act(label, run)
              },
            })
          } else if (e.status === 409) {
            setNotice(`${e.problem.detail ?? e.message} The design was reloaded.`)
            await reload()
          } else {
            setError(e)
          }
          return null
        } finally {
          setBusy((n) => n - 1)
        }
      }
      const p = chain.current.then(attempt, attempt)
      chain.current = p
      return p
    },
    [adopt, reload],
  )

  return {
    session,
    busy: busy > 0,
    act,
    adopt,
    reload,
    failed,
    dismissFailed: () => setFailed(null),
    error,
    setError,
    notice,
    clearNotice: () => setNotice(null),
  }
}
