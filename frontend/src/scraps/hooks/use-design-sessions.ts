import { useEffect, useState } from 'react'
import { type ApiError, toApiError } from '@/common/api-client'
import type { ScrapSet } from '../api/sets'
import { type SessionSummary, type Strategy, createSession, listSessions } from '../api/sessions'

const rememberedKey = (setId: string) => `ecofab.scraps.session.${setId}`

/**
 * The designs of a set: the list (its step counts refreshed on demand), the one open (remembered in this browser;
 * another browser opens the set's most recent one), and a new one started with a block and allowances.
 */
export function useDesignSessions(set: ScrapSet) {
  const [sessions, setSessions] = useState<SessionSummary[]>([])
  const [sessionId, setSessionId] = useState<string | null>(null)
  const [startError, setStartError] = useState<ApiError | null>(null)

  useEffect(() => {
    listSessions(set.id)
      .then((all) => {
        setSessions(all)
        const remembered = localStorage.getItem(rememberedKey(set.id))
        const pick = all.find((s) => s.id === remembered) ?? all[0]
        if (pick) setSessionId(pick.id)
      })
      .catch((e: unknown) => setStartError(toApiError(e)))
  }, [set.id])

  const open = (id: string) => {
    localStorage.setItem(rememberedKey(set.id), id)
    setSessionId(id)
  }
  const start = async (...args: Parameters<typeof createSession> extends [string, ...infer R] ? R : never) => {
    setStartError(null)
    try {
      const s = await createSession(set.id, ...args)
      const strategy: Strategy = args[0]
      setSessions((all) => [{ id: s.id, strategy, step: 0, updated_at: '', version: s.version }, ...all])
      open(s.id)
    } catch (e) {
      setStartError(toApiError(e))
    }
  }
  const refresh = () => void listSessions(set.id).then(setSessions).catch(() => {})
  // the "open a design" list names each design's strips: keep the open one's count current as it changes
  const stepped = (id: string, step: number) =>
    setSessions((all) => all.map((x) => (x.id === id && x.step !== step ? { ...x, step } : x)))

  return { sessions, sessionId, open, start, refresh, stepped, startError, setStartError }
}
