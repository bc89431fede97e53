import { describe, expect, it } from 'vitest'
import { budgetMessage, mirrored, onPlane, scaledAnnotations, suggestedAnnotations, thinned } from './composition'

describe('the running budget', () => {
  it('asks for what is missing on a hat (χ 1, a disc) and a capsule (χ 2)', () => {
    expect(budgetMessage(1, [])).toEqual({ ok: false, text: 'χ = 1: add 1 more contraction' })
    expect(budgetMessage(2, ['C3'])).toEqual({ ok: false, text: 'χ = 2: add 1 more contraction' })
    expect(budgetMessage(2, []).text).toBe('χ = 2: add 2 more contractions')
    expect(budgetMessage(1, ['C3']).ok).toBe(true)
  })
  it('counts expansions against contractions (pants: χ −1)', () => {
    expect(budgetMessage(-1, ['E1']).ok).toBe(true)
    expect(budgetMessage(-1, ['C1'])).toEqual({ ok: false, text: 'χ = -1: add 2 more expansions (or remove 2 contractions)' })
    // a tube (χ 0) needs nothing, or a contraction for every expansion
    expect(budgetMessage(0, []).ok).toBe(true)
    expect(budgetMessage(0, ['E1', 'C1', 'C2', 'E6']).ok).toBe(true)
  })
})

describe('mirroring in a symmetry plane', () => {
  const plane = { point: [1, 0, 0], normal: [2, 0, 0] } // x = 1, a normal of any length
  it('reflects across the plane and twice is the identity', () => {
    expect(mirrored([3, 4, 5], plane)).toEqual([-1, 4, 5])
    expect(mirrored(mirrored([0.3, -2, 7], plane), plane).map((v) => +v.toFixed(9))).toEqual([0.3, -2, 7])
  })
  it('keeps a point on the plane where it is', () => {
    expect(onPlane([1, 9, -3], plane)).toBe(true)
    expect(onPlane([1.5, 9, -3], plane)).toBe(false)
  })
})

describe('thinning a drawn stroke', () => {
  it('keeps the first point and then one every step', () => {
    const pts = [0, 0.2, 0.4, 0.6, 1.0, 1.1, 2.05].map((x) => [x, 0, 0])
    expect(thinned(pts, 0.5).map((p) => p[0])).toEqual([0, 0.6, 1.1, 2.05])
  })
})

describe('a composition scaled with its shape', () => {
  it('moves every point and spread by the factor and leaves axes alone', () => {
    const a = {
      grid_cm: 2,
      rules: [{ rule: 'C1', at: [1, 2, 3], spread_cm: 4, axis: [0, 0, 1] }],
      strokes: [{ points: [[0, 0, 1], [0, 0, 2]], direction: 'course' as const }],
      seams: [{ points: [[1, 1, 1]], closed: false }],
    }
    const b = scaledAnnotations(a, 1.5)
    expect(b.rules).toEqual([{ rule: 'C1', at: [1.5, 3, 4.5], spread_cm: 6, axis: [0, 0, 1] }])
    expect(b.strokes![0].points).toEqual([[0, 0, 1.5], [0, 0, 3]])
    expect(b.seams![0].points).toEqual([[1.5, 1.5, 1.5]])
    expect(b.grid_cm).toBe(2) // the stitch-patch size is the person's, not the shape's
  })
  it('rounds to a thousandth of a cm', () => {
    expect(scaledAnnotations({ rules: [{ rule: 'E2', at: [1, 0, 0] }] }, 1 / 3).rules[0].at).toEqual([0.333, 0, 0])
  })
})

describe('a shape’s suggested composition', () => {
  it('keeps the rules and lines, not the size or symmetry', () => {
    const s = { grid_cm: 3, rules: [{ rule: 'C1', at: [0, 0, 0] }], symmetry: { point: [0, 0, 0], normal: [1, 0, 0] } }
    expect(suggestedAnnotations(s)).toEqual({ rules: s.rules, strokes: undefined, seams: undefined, features: undefined })
  })
})
