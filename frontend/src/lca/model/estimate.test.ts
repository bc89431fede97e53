import { describe, expect, it } from 'vitest'
import { estimateSentence } from './estimate'

const explanation = (part: string) => ({ part, name: part, cls: 'ic', why: [], what_would_settle_it: [] })

describe('estimateSentence', () => {
  it('links an undecided verdict to the estimates and names the parts that would settle it', () => {
    const result = {
      verdict: 'undecided',
      explanations: { a_over_b: [explanation('J8'), explanation('Q1')], b_over_a: [] },
    } as never
    const s = estimateSentence(result, [1.1, 2.69, 4.5], [0.6, 1.24, 2.0])
    expect(s).toContain('suggest A has the larger footprint (A 2.69 kg CO2e, B 1.24 kg CO2e')
    expect(s).toContain('That is not a proof')
    expect(s).toContain("B's J8, B's Q1 are not matched yet")
    expect(s).not.toContain('do not overlap')
  })

  it('says when the ranges do not even overlap, and counts the rest', () => {
    const many = ['U1', 'U2', 'U3', 'U4', 'U5', 'U6'].map(explanation)
    const result = { verdict: 'undecided', explanations: { a_over_b: [], b_over_a: many } } as never
    const s = estimateSentence(result, [0.1, 0.2, 0.3], [1.0, 2.0, 3.0])
    expect(s).toContain('suggest B has the larger footprint')
    expect(s).toContain('which do not overlap')
    expect(s).toContain("A's U1, A's U2, A's U3, A's U4 and 2 more are not matched yet")
  })

  it('adds nothing to a proof', () => {
    const result = { verdict: 'A>B', explanations: { a_over_b: [], b_over_a: [] } } as never
    expect(estimateSentence(result, [1, 2, 3], [0.1, 0.2, 0.3])).toBe('')
  })
})
