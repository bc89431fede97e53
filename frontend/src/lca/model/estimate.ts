import type { Result } from '../api/lca'

type Interval = readonly number[]

const kg = (v: number) => `${v.toFixed(2)} kg CO2e`

/**
 * What the absolute estimates suggest, said beside a verdict that is not a proof: which design they put higher,
 * why that does not settle it, and which parts would. Empty when the verdict is a proof (it needs no caveat).
 * The estimates rest on inferred die sizes and wide factor ranges; the proof matches every part of one design.
 */
export function estimateSentence(
  result: Pick<Result, 'verdict' | 'explanations'>,
  totalA: Interval,
  totalB: Interval,
): string {
  if (result.verdict !== 'undecided') return ''
  const [loA, midA, hiA] = totalA
  const [loB, midB, hiB] = totalB
  if (midA === midB) return `The estimates are equal (${kg(midA)}), which proves nothing either way.`
  const aHigher = midA > midB
  const [hi, lo] = aHigher ? ['A', 'B'] : ['B', 'A']
  const apart = aHigher ? loA > hiB : loB > hiA
  const open = (aHigher ? result.explanations.a_over_b : result.explanations.b_over_a) ?? []
  const names = open.slice(0, 4).map((e) => `${lo}'s ${e.part}`)
  const more = open.length > names.length ? ` and ${open.length - names.length} more` : ''
  return (
    `The estimates suggest ${hi} has the larger footprint (A ${kg(midA)}, B ${kg(midB)}; ranges ` +
    `${loA.toFixed(2)}–${hiA.toFixed(2)} and ${loB.toFixed(2)}–${hiB.toFixed(2)}${apart ? ', which do not overlap' : ''}). ` +
    `That is not a proof: the estimates rest on inferred die sizes and wide factor ranges, while a proof matches ` +
    `every part of ${lo} with a part of ${hi} at least as large. ` +
    (names.length
      ? `${names.join(', ')}${more} ${open.length === 1 ? 'is' : 'are'} not matched yet: give ${open.length === 1 ? 'its' : 'their'} missing values or a rule below to settle it.`
      : `Compare ${hi} > ${lo} to see which parts are not matched.`)
  )
}
