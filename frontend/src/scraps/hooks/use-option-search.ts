import { useCallback, useRef, useState } from 'react'
import { request } from '@/common/api-client'
import { useJob } from '@/common/use-job'
import { type OptionFilters, type OptionsResult, type Session, type StripOption, defaultFilters, requestOptions } from '../api/sessions'

/** What options depend on: the patchwork and the inventory, not the target size. */
export const designKey = (s: Session) =>
  `${s.id}|${s.step}|${s.bbox.join(',')}|${s.inventory.map((x) => x.id).join(',')}`

const FINISHED = ['succeeded', 'failed', 'cancelled']

/**
 * The strip options for the next side, searched as a job for one state of the patchwork (its ``designKey``) and
 * the filters: the ones found so far while it runs, all of them once done, none while they are for an older
 * state; the option chosen (to edit and sew on) and the one under the pointer (previewed).
 */
export function useOptionSearch(sessionId: string) {
  const options = useJob<OptionsResult>()
  const [filters, setFilters] = useState<OptionFilters>(defaultFilters)
  const [hovered, setHovered] = useState<StripOption | null>(null)
  const [chosen, setChosen] = useState<StripOption | null>(null)
  const askedFor = useRef<string | null>(null)
  const runningJob = useRef<string | null>(null)
  const running = !!options.job && !FINISHED.includes(options.job.status)
  runningJob.current = running ? options.job!.id : null

  const ask = useCallback(
    (key: string, f: OptionFilters) => {
      // a search for a design state or filters no longer wanted only takes CPU from the new one
      if (runningJob.current) void request(`/api/jobs/${runningJob.current}`, { method: 'DELETE' }).catch(() => {})
      askedFor.current = key
      setChosen(null)
      setHovered(null)
      void options.start(() => requestOptions(sessionId, f))
    },
    // eslint-disable-next-line react-hooks/exhaustive-deps
    [sessionId, options.start],
  )

  /** The options for the patchwork as it is (``key``): none while the last answer is for an older state. */
  const shownFor = (key: string) => {
    const result = options.result
    const partial = (options.job?.partial as { options?: StripOption[] } | null | undefined)?.options
    const stale = result !== undefined && askedFor.current !== key
    return { result, stale, shown: stale ? [] : (result?.options ?? partial ?? []) }
  }

  return { options, filters, setFilters, hovered, setHovered, chosen, setChosen, running, ask, askedFor, shownFor }
}
