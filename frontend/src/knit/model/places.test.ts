import { describe, expect, it } from 'vitest'
import { openingVertices, rulePlaces } from './places'

// a square pyramid without its base: apex (0, 0, 1) over the square's corners at z = 0 — the corners are the
// opening's, the apex is the only vertex inside
const V = [[0, 0, 1], [-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]
const F = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]]

describe('openingVertices', () => {
  it('finds the rim of an open pyramid and not its apex', () => {
    expect([...openingVertices(F)].sort()).toEqual([1, 2, 3, 4])
  })
  it('finds none on a closed surface (a tetrahedron)', () => {
    expect(openingVertices([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]).size).toBe(0)
  })
})

describe('rulePlaces', () => {
  it('offers the shape’s suggestion first and never a vertex on the opening', () => {
    const places = rulePlaces(V, F, [[0, 0, 1]], 0.5)
    expect(places[0]).toEqual({ key: 'suggested-0', name: 'where this shape suggests', at: [0, 0, 1] })
    // the apex is every extreme that is not on the rim, and it is the suggestion already: offered once
    expect(places).toHaveLength(1)
  })
  it('names the extremes of a closed shape, each once', () => {
    // an octahedron: one vertex at each end of each axis
    const O = [[0, 0, 2], [0, 0, -2], [-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0]]
    const T = [[0, 3, 5], [0, 5, 2], [0, 2, 4], [0, 4, 3], [1, 5, 3], [1, 2, 5], [1, 4, 2], [1, 3, 4]]
    const places = rulePlaces(O, T, [], 0.5)
    expect(places.map((p) => [p.name, p.at])).toEqual([
      ['the top', [0, 0, 2]], ['the bottom', [0, 0, -2]], ['the left end', [-1, 0, 0]],
      ['the right end', [1, 0, 0]], ['the front', [0, -1, 0]], ['the back', [0, 1, 0]],
    ])
  })
})
