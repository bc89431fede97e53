/**
 * Sizes of one template share their triangles (and, once meshed together, their quads) vertex for vertex, so a
 * preview between two sizes is each vertex moved part of the way: the slider's value s in [0, n − 1] is size
 * ⌊s⌋ moved (s − ⌊s⌋) of the way towards the next.
 */
export function morphAt(sizes: number[][][], s: number): number[][] {
  if (!sizes.length) return []
  const top = sizes.length - 1
  const x = Math.min(Math.max(s, 0), top)
  const i = Math.min(Math.floor(x), Math.max(top - 1, 0))
  const t = top === 0 ? 0 : x - i
  const a = sizes[i], b = sizes[Math.min(i + 1, top)]
  if (a.length !== b.length) throw new Error('the sizes of a template have the same vertices')
  return a.map((p, k) => p.map((v, j) => v + t * (b[k][j] - v)))
}

/** Whether two meshes have the same triangles (vertex indices), so they can be sizes of one template. */
export function sameTriangles(a: number[][], b: number[][]): boolean {
  return a.length === b.length && a.every((t, i) => t[0] === b[i][0] && t[1] === b[i][1] && t[2] === b[i][2])
}
