import { useEffect, useRef } from 'react'
import { useJob } from '@/common/use-job'
import { type Bindings, type SearchResult, type SolveResult, type UserPart, startSearch, startSolve } from '../api/hacks'

/**
 * The solve of the program as a job, started by itself for every version that checks clean (once per text and
 * search variant), and the program search of a gallery family; ``current``: whether the answer shown is for the
 * text as it is now (else the scene shows the last version that checked).
 */
export function useSolve(text: string, ok: boolean, userParts: UserPart[], preview: Bindings) {
  const solve = useJob<SolveResult>()
  const search = useJob<SearchResult>()
  const solvedText = useRef<string | null>(null)
  const solveKey = `${text}\u0000${JSON.stringify(preview)}`
  useEffect(() => {
    if (!ok || solvedText.current === solveKey) return
    solvedText.current = solveKey
    void solve.start(() => startSolve(text, userParts, preview))
  }, [ok, text, solve, userParts, preview, solveKey])

  const result = solve.job?.status === 'succeeded' ? (solve.result ?? null) : null
  const runSearch = (parameters: Record<string, (string | number)[]>, owned: Record<string, number>) =>
    void search.start(() => startSearch(text, parameters, owned))
  const current = solvedText.current === solveKey
  return { solve, search, result, current, runSearch, jobId: result ? solve.job!.id : null }
}
