import { useQuery, useQueryClient } from '@tanstack/react-query'
import { useCallback, useEffect, useRef, useState } from 'react'
import { ApiError, toApiError } from '@/common/api-client'
import { queryKeys } from '@/common/query-keys'
import { useJob } from '@/common/use-job'
import {
  type Comparison,
  type Design,
  createComparison,
  editComparison,
  getComparison,
  getDesign,
  listComparisons,
  runComparison,
  uploadDesign,
} from '../api/lca'
import { SAMPLE_BOARDS, sampleFile } from '../model/samples'

const CURRENT = 'ecofab.lca.comparison'
/** A stored result from before the counts and part rows were added has neither: it is shown only once run again. */
export const current = (r: Comparison['result']) => !!r && !!r.counts && !!r.parts && !!r.rule_targets
/** Where a comparison lives in the query cache (server state: the rules panel, a run and a restore share it). */
const comparisonKey = (id: string | null) => queryKeys.resource('lca', 'comparison', id)
/** Where a design lives in the query cache: an upload's or an edit's answer goes straight in. */
const designKey = (id: string | null) => queryKeys.resource('lca', 'design', id)

/** A design shown in a slot: server state, read once and then replaced only by what the server answers. */
function useDesign(id: string | null): Design | null {
  const query = useQuery({
    queryKey: designKey(id),
    queryFn: () => getDesign(id!),
    enabled: id !== null,
    staleTime: Infinity,
  })
  return id === null ? null : (query.data ?? null)
}

/**
 * The two designs and their comparison, all server state: the comparison remembered in this browser (else the
 * newest) reopened on load, a new design starting a new comparison (an edit of a compared one making it stale),
 * the claim and size tolerance as chosen, and Compare / Update running the comparison as a job.
 */
export function useComparison() {
  const [aId, setAId] = useState<string | null>(null)
  const [bId, setBId] = useState<string | null>(null)
  const a = useDesign(aId)
  const b = useDesign(bId)
  const queryClient = useQueryClient()
  const [comparisonId, setComparisonId] = useState<string | null>(null)
  const comparisonQuery = useQuery({
    queryKey: comparisonKey(comparisonId),
    queryFn: () => getComparison(comparisonId!),
    enabled: comparisonId !== null,
  })
  const comparison = comparisonId === null ? null : (comparisonQuery.data ?? null)
  /** Show this comparison (a mutation's answer goes straight into the cache), or none. */
  const setComparison = useCallback(
    (c: Comparison | null) => {
      if (c) queryClient.setQueryData(comparisonKey(c.id), c)
      setComparisonId(c ? c.id : null)
    },
    [queryClient],
  )
  const [claim, setClaimState] = useState<'A>B' | 'B>A' | 'both'>('both')
  // the size tolerance as typed; empty: the comparison's own (the server's default for a new one)
  const [tolerance, setTolerance] = useState('')
  const shownTolerance = comparison ? String(comparison.tolerance) : ''
  useEffect(() => setTolerance(shownTolerance), [shownTolerance])
  const [error, setError] = useState<ApiError | null>(null)
  const job = useJob()
  // once the user uploads, a slower restore of the last session must not overwrite their designs
  const touched = useRef(false)
  const [uploading, setUploading] = useState(0)
  const started = () => {
    touched.current = true
    setUploading((n) => n + 1)
  }
  const done = () => setUploading((n) => n - 1)

  // reload, or another browser: reopen the remembered comparison, else the newest one
  useEffect(() => {
    listComparisons()
      .then(async (all) => {
        const id = localStorage.getItem(CURRENT)
        const pick = all.find((c) => c.id === id) ?? all[0]
        if (!pick) return
        const [c, da, db] = await Promise.all([getComparison(pick.id), getDesign(pick.design_a), getDesign(pick.design_b)])
        if (touched.current) return
        setComparison(c)
        setClaimState(c.claim)
        queryClient.setQueryData(designKey(da.id), da)
        queryClient.setQueryData(designKey(db.id), db)
        setAId(da.id)
        setBId(db.id)
      })
      .catch((e: unknown) => setError(toApiError(e)))
  }, [setComparison, queryClient])

  // when a run ends, its result is on the server: the cached comparison is out of date
  const jobStatus = job.job?.status
  useEffect(() => {
    if (comparisonId && jobStatus && ['succeeded', 'failed'].includes(jobStatus)) {
      void queryClient.invalidateQueries({ queryKey: comparisonKey(comparisonId) })
    }
  }, [jobStatus, comparisonId, queryClient])

  const designChanged = (side: 'a' | 'b', d: Design) => {
    touched.current = true
    queryClient.setQueryData(designKey(d.id), d)
    if (side === 'a') setAId(d.id)
    else setBId(d.id)
    // a new design (not an edit of the one compared) needs a new comparison; functional updates, because an
    // upload's callback may be older than the comparison now shown
    const key = side === 'a' ? 'design_a' : 'design_b'
    setComparisonId((id) => {
      const shown = id === null ? undefined : queryClient.getQueryData<Comparison>(comparisonKey(id))
      return shown && shown[key] === d.id ? id : null
    })
    // an edit of a compared design makes the comparison stale on the server: read it again
    if (comparison && comparison[key] === d.id) void queryClient.invalidateQueries({ queryKey: comparisonKey(comparison.id) })
  }

  const compare = async () => {
    if (!a || !b) return
    setError(null)
    const typed = tolerance.trim()
    const tol = typed === '' ? undefined : Number(typed)
    if (tol !== undefined && !Number.isFinite(tol)) {
      setError(
        new ApiError({ title: 'Size tolerance', status: 0, code: 'client', detail: `“${typed}” is not a number (0.1 is 10 %)` }),
      )
      return
    }
    try {
      if (!comparison) {
        const c = await createComparison(a.id, b.id, claim, tol)
        localStorage.setItem(CURRENT, c.id)
        setComparison(c)
        if (c.job) job.track(c.job)
      } else {
        const changes = {
          ...(comparison.claim !== claim ? { claim } : {}),
          ...(tol !== undefined && tol !== comparison.tolerance ? { tolerance: tol } : {}),
        }
        if (Object.keys(changes).length)
          setComparison(await editComparison(comparison.id, { ...changes, version: comparison.version }))
        job.track(await runComparison(comparison.id))
      }
    } catch (e) {
      setError(toApiError(e))
    }
  }

  // "Try it": the two sample boards uploaded as designs A and B, then compared once both are shown
  const [compareSamples, setCompareSamples] = useState(false)
  const trySamples = async () => {
    setError(null)
    started()
    try {
      const files = await Promise.all(SAMPLE_BOARDS.map(sampleFile))
      const [da, db] = await Promise.all(files.map((f) => uploadDesign(f, () => {})))
      designChanged('a', da)
      designChanged('b', db)
      setCompareSamples(true)
    } catch (e) {
      setError(toApiError(e))
    } finally {
      done()
    }
  }
  const samplesReady = compareSamples && !!a && !!b && !comparison && uploading === 0
  useEffect(() => {
    if (!samplesReady) return
    setCompareSamples(false)
    void compare()
    // once, when the samples are both in place (compare reads them from this render)
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [samplesReady])

  const running = !!job.job && !['succeeded', 'failed', 'cancelled'].includes(job.job.status)
  return {
    a, b, comparison, setComparison, claim, setClaim: setClaimState, tolerance, setTolerance, error, setError, job,
    running, uploading: uploading > 0, started, done, designChanged, compare, trySamples,
  }
}
