import { describe, expect, it } from 'vitest'
import { budgetMessage, mirrored, onPlane, thinned } from './composition'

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
