import { useIsMutating, useMutation, useQuery, useQueryClient } from '@tanstack/react-query'
import { useCallback, useEffect, useState } from 'react'
import { toApiError } from '@/common/api-client'
import type { ApiError } from '@/common/api-client'
import type { FailedAction } from '@/common/retry-banner'
import { type Session, getSession } from '../api/sessions'

/** Network failures and server errors are worth a retry; a 4xx answer would fail again the same way. */
export const isRetryable = (e: ApiError) => e.status === 0 || e.status >= 500

/** Where a design session lives in the query cache (the workbench, the instructions and the lists share it). */
export const sessionKey = (id: string | null) => ['scraps', 'session', id] as const
/** The design actions of one session: one mutation scope, so they run one after another. */
const actionsKey = (id: string | null) => ['scraps', 'session-actions', id] as const

type Action = { label: string; run: (s: Session) => Promise<Session> }

/**
 * The design session as the server has it (a query), changed only through ``act`` (mutations in one scope):
 * actions run one after another, each on the newest session (so rapid clicks queue up instead of racing), a
 * failed request is offered for retry, and a 409 (changed elsewhere, or already applied) reloads the session
 * before the next action runs.
 */
export function useSession(sessionId: string | null) {
  const queryClient = useQueryClient()
  const key = sessionKey(sessionId)
  const [failed, setFailed] = useState<FailedAction | null>(null)
  const [error, setError] = useState<ApiError | null>(null)
  const [notice, setNotice] = useState<string | null>(null)

  /** Answers only move forward: an older version (a slow read) never replaces a newer one. */
  const newest = useCallback(
    (s: Session): Session => {
      const cached = queryClient.getQueryData<Session>(sessionKey(s.id))
      return cached && cached.version > s.version ? cached : s
    },
    [queryClient],
  )
  const query = useQuery({
    queryKey: key,
    queryFn: async () => newest(await getSession(sessionId!)),
    enabled: sessionId !== null,
    // the session changes only through this hook's actions (whose answers land in the cache) or elsewhere,
    // which a 409 reveals: no background refetching under the user's hands
    staleTime: Infinity,
  })
  useEffect(() => {
    if (query.error) setError(toApiError(query.error))
  }, [query.error])

  const adopt = useCallback(
    (s: Session) => queryClient.setQueryData<Session>(sessionKey(s.id), newest(s)),
    [queryClient, newest],
  )
  const reload = useCallback(
    () => queryClient.invalidateQueries({ queryKey: sessionKey(sessionId) }),
    [queryClient, sessionId],
  )

  const { mutateAsync } = useMutation({
    mutationKey: actionsKey(sessionId),
    scope: { id: `scraps-session-${sessionId}` },
    mutationFn: async ({ run }: Action): Promise<Session | null> => {
      const s = queryClient.getQueryData<Session>(sessionKey(sessionId))
      if (!s) return null
      try {
        return await run(s)
      } catch (err) {
        // reloaded inside the mutation, so the next queued action already starts from the fresh session
        if (toApiError(err).status === 409) await reload()
        throw err
      }
    },
    onSuccess: (next) => {
      if (next) adopt(next)
      setFailed(null)
    },
  })

  const act = useCallback(
    (label: string, run: (s: Session) => Promise<Session>): Promise<Session | null> =>
      mutateAsync({ label, run }).catch((err: unknown) => {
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
        } else {
          setError(e)
        }
        return null
      }),
    [mutateAsync],
  )

  const busy = useIsMutating({ mutationKey: actionsKey(sessionId) }) > 0
  return {
    session: query.data ?? null,
    busy,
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
