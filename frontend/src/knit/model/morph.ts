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

/** Which size the slider shows: one of them, or between two. */
export function morphLabel(sizes: number[], s: number): string {
  const i = Math.floor(s), t = s - i
  if (t < 0.01 || i >= sizes.length - 1) return `${sizes[Math.min(Math.round(s), sizes.length - 1)]} cm`
  return `${(sizes[i] + t * (sizes[i + 1] - sizes[i])).toFixed(1)} cm (between ${sizes[i]} and ${sizes[i + 1]})`
}

/** The surface's triangles as OBJ text (to upload them again at another scale). */
export function objText(g: { vertices: number[][]; triangles: number[][] }): string {
  return g.vertices.map((v) => `v ${v.join(' ')}`).join('\n') + '\n' +
    g.triangles.map((t) => `f ${t[0] + 1} ${t[1] + 1} ${t[2] + 1}`).join('\n') + '\n'
}
