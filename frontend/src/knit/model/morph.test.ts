import { describe, expect, it } from 'vitest'
import { morphAt, sameTriangles } from './morph'

describe('morphing between the sizes of a template', () => {
  const small = [[0, 0, 0], [1, 0, 0]]
  const mid = [[0, 0, 0], [2, 0, 0]]
  const large = [[0, 0, 1], [4, 0, 0]]
  it('shows each size at whole values and the way between at fractions', () => {
    expect(morphAt([small, mid, large], 0)).toEqual(small)
    expect(morphAt([small, mid, large], 1)).toEqual(mid)
    expect(morphAt([small, mid, large], 2)).toEqual(large)
    expect(morphAt([small, mid, large], 0.5)).toEqual([[0, 0, 0], [1.5, 0, 0]])
    expect(morphAt([small, mid, large], 1.25)).toEqual([[0, 0, 0.25], [2.5, 0, 0]])
  })
  it('keeps to the ends and accepts a single size', () => {
    expect(morphAt([small, mid], 7)).toEqual(mid)
    expect(morphAt([small, mid], -1)).toEqual(small)
    expect(morphAt([small], 0.6)).toEqual(small)
  })
  it('refuses sizes that are not the same vertices, and compares triangles', () => {
    expect(() => morphAt([small, [[0, 0, 0]]], 0.5)).toThrow()
    expect(sameTriangles([[0, 1, 2]], [[0, 1, 2]])).toBe(true)
    expect(sameTriangles([[0, 1, 2]], [[0, 2, 1]])).toBe(false)
  })
})
