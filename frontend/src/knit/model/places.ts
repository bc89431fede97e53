/**
 * Places on the surface where a rule can be put without a pointer (a list a keyboard reaches): the shape's own
 * suggestions first, then the surface's extreme points along each axis — the top of a hat, the ends of a tube —
 * away from its openings (a rule on an edge has no field around it). Plain functions, tested on their own.
 */

export interface Place {
  key: string
  /** in a knitter's words: "the top", "where this shape suggests" */
  name: string
  at: number[]
}

/** The vertices on an opening: those of an edge only one triangle has. */
export function openingVertices(triangles: number[][]): Set<number> {
  const uses = new Map<string, number>()
  for (const t of triangles)
    for (let k = 0; k < 3; k++) {
      const a = t[k], b = t[(k + 1) % 3]
      const key = a < b ? `${a},${b}` : `${b},${a}`
      uses.set(key, (uses.get(key) ?? 0) + 1)
    }
  const out = new Set<number>()
  for (const [key, n] of uses) if (n === 1) for (const v of key.split(',')) out.add(Number(v))
  return out
}

// our axes: z up, the front view looks from −y (knit-view's VIEWS)
const EXTREMES: { name: string; axis: number; sign: 1 | -1 }[] = [
  { name: 'the top', axis: 2, sign: 1 },
  { name: 'the bottom', axis: 2, sign: -1 },
  { name: 'the left end', axis: 0, sign: -1 },
  { name: 'the right end', axis: 0, sign: 1 },
  { name: 'the front', axis: 1, sign: -1 },
  { name: 'the back', axis: 1, sign: 1 },
]

/**
 * The places offered for a rule: ``suggested`` (where the shape's own composition puts this rule), then the
 * extreme vertex along ±z, ±x, ±y that is not on an opening; a place closer than ``apartCm`` to one already
 * offered is left out (the same point seen from two sides).
 */
export function rulePlaces(vertices: number[][], triangles: number[][], suggested: number[][], apartCm: number): Place[] {
  const out: Place[] = suggested.map((at, i) => ({ key: `suggested-${i}`, name: 'where this shape suggests', at }))
  const edge = openingVertices(triangles)
  for (const e of EXTREMES) {
    let best = -1
    vertices.forEach((v, i) => {
      if (edge.has(i)) return
      if (best < 0 || e.sign * (v[e.axis] - vertices[best][e.axis]) > 0) best = i
    })
    if (best < 0) continue
    const at = vertices[best].map((v) => Math.round(v * 1000) / 1000)
    if (out.some((p) => Math.hypot(...p.at.map((v, k) => v - at[k])) < apartCm)) continue
    out.push({ key: e.name, name: e.name, at })
  }
  return out
}
