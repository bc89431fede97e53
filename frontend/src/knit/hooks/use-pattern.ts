import { useMemo, useState } from 'react'
import { useJob } from '@/common/use-job'
import { type KnitDesign, type Labels, type PatternResult, startPattern } from '../api/knit'
import { boundsFrom, defaultFrom, listBoundsFrom, numberListProblem, numberProblem } from '../model/limits'

/**
 * The labels of a layout (which patch is which, set in the view or its list) and the pattern made from them as a
 * job, with the gauge, the yarn and the graded sizes as typed; the gauge and yarn start at the server's defaults
 * (its OpenAPI document) until the person types or a saved design brings theirs.
 */
export function usePattern(openapi: unknown) {
  const [labels, setLabels] = useState<Labels>({})
  const [gaugeTyped, setGauge] = useState<string | null>(null)
  const [metresTyped, setMetresText] = useState<string | null>(null)
  const [gradedText, setGradedText] = useState('')
  const [namedPatches, setNamedPatches] = useState<number[]>([])
  const [selectedPatch, setSelectedPatch] = useState<number | null>(null)
  const patternJob = useJob<PatternResult>()

  const gauge = gaugeTyped ?? defaultFrom(openapi, 'PatternParams', 'gauge')
  const metresText = metresTyped ?? defaultFrom(openapi, 'PatternParams', 'metres_per_100g')
  const metresBounds = useMemo(() => boundsFrom(openapi, 'PatternParams', 'metres_per_100g'), [openapi])
  const metresProblem = numberProblem(metresText, metresBounds, 'The yarn’s metres per 100 g', 'm')
  const metres = metresProblem ? null : Number(metresText)
  const gradedBounds = useMemo(() => listBoundsFrom(openapi, 'PatternParams', 'sizes'), [openapi])
  const graded = numberListProblem(gradedText, gradedBounds, 'The sizes', 'cm')

  const generate = (layoutId: string | null) => {
    if (!layoutId || metres === null || graded.problem) return
    void patternJob.start(() => startPattern(layoutId, labels, gauge, metres, graded.values))
  }
  /** What was made from a layout is stale once it is meshed again. */
  const reset = () => {
    setLabels({})
    setNamedPatches([])
    setSelectedPatch(null)
    patternJob.reset()
  }
  const restore = (d: KnitDesign) => {
    setLabels(d.labels)
    setGauge(d.gauge)
    setMetresText(String(d.metres_per_100g))
    patternJob.reset()
  }

  return {
    labels, setLabels, gauge, setGauge, metresText, setMetresText, metresBounds, metresProblem, metres, gradedText,
    setGradedText, graded, namedPatches, setNamedPatches, selectedPatch, setSelectedPatch, patternJob, generate,
    reset, restore,
  }
}
