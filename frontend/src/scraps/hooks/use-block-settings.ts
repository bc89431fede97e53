import { useEffect, useRef, useState } from 'react'
import { useJob } from '@/common/use-job'
import { type ScrapSet, displayUnits } from '../api/sets'
import { type DesignLimits, type RailFenceLengths, type Strategy, requestRailFenceLengths } from '../api/sessions'

/**
 * What a new design starts with: the block, its allowances (the server's defaults, 1/4 in seams or 0.75 cm in
 * centimetres, 1 in a strip may run over) and, for Rail Fence, the start length, surveyed on the set as a job
 * (a fixed 8 in left some sets' blocks unfinished) so the form starts from the best.
 */
export function useBlockSettings(set: ScrapSet, limits: DesignLimits) {
  const [strategy, setStrategy] = useState<Strategy>('log-cabin')
  const [startLength, setStartLength] = useState(limits.default_start_length_in)
  const units = displayUnits()
  // a seam allowance in the page's unit system: 1/4 in, or 0.75 cm (the server's metric default)
  const seamDefault = units === 'cm' ? limits.metric_seam_allowance_in : limits.default_seam_allowance_in
  const [allowances, setAllowances] = useState({ seam_allowance_in: seamDefault, threshold_in: limits.default_threshold_in })
  useEffect(() => {
    // the unit switched: a seam allowance still at the other system's default takes this one's
    setAllowances((a) =>
      a.seam_allowance_in === limits.default_seam_allowance_in || a.seam_allowance_in === limits.metric_seam_allowance_in
        ? { ...a, seam_allowance_in: seamDefault }
        : a,
    )
  }, [seamDefault, limits.default_seam_allowance_in, limits.metric_seam_allowance_in])

  const lengths = useJob<RailFenceLengths>()
  const surveyed = useRef<string | null>(null)
  const surveyKey = `${set.id}|${set.version}|${allowances.seam_allowance_in}|${allowances.threshold_in}`
  useEffect(() => {
    if (strategy !== 'rail-fence' || surveyed.current === surveyKey || !set.scraps.length) return
    surveyed.current = surveyKey
    void lengths.start(() => requestRailFenceLengths(set.id, allowances))
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [strategy, surveyKey])
  const best = lengths.job?.status === 'succeeded' ? lengths.result?.best_in : undefined
  useEffect(() => {
    if (best !== undefined) setStartLength(best)
  }, [best])

  return { strategy, setStrategy, startLength, setStartLength, allowances, setAllowances, units, lengths }
}
