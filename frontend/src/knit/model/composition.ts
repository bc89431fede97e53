/**
 * The composition's bookkeeping the page shows while a person places rules: Poincaré–Hopf says the rules' indices
 * must add up to the surface's Euler characteristic χ (a contraction C1–C3 counts +1, an expansion E1–E6 −1), and
 * a symmetry plane mirrors each rule. Plain functions, tested on their own.
 */

import type { Annotations } from '../api/knit'

/** What the running budget says: "χ = 2: add 2 more contractions", or that the rules add up. */
export function budgetMessage(chi: number, placedCodes: string[]): { ok: boolean; text: string } {
  const sum = placedCodes.reduce((s, c) => s + (c.startsWith('C') ? 1 : c.startsWith('E') ? -1 : 0), 0)
  const missing = chi - sum
  if (missing === 0) return { ok: true, text: `χ = ${chi}: the rules add up (${describe(placedCodes)})` }
  const kind = missing > 0 ? 'contraction' : 'expansion'
  const n = Math.abs(missing)
  const other = missing > 0 ? 'expansion' : 'contraction'
  const hasOther = placedCodes.some((c) => c.startsWith(missing > 0 ? 'E' : 'C'))
  return {
    ok: false,
    text: `χ = ${chi}: add ${n} more ${kind}${n > 1 ? 's' : ''}` + (hasOther ? ` (or remove ${n} ${other}${n > 1 ? 's' : ''})` : ''),
  }
}

function describe(codes: string[]): string {
  if (!codes.length) return 'none needed'
  const counts = new Map<string, number>()
  for (const c of codes) counts.set(c, (counts.get(c) ?? 0) + 1)
  return [...counts].map(([c, n]) => (n > 1 ? `${n} × ${c}` : c)).join(', ')
}

/** The mirror image of a point in the plane through ``point`` with normal ``normal`` (cm). */
export function mirrored(p: number[], plane: { point: number[]; normal: number[] }): number[] {
  const len = Math.hypot(...plane.normal) || 1
  const n = plane.normal.map((v) => v / len)
  const d = (p[0] - plane.point[0]) * n[0] + (p[1] - plane.point[1]) * n[1] + (p[2] - plane.point[2]) * n[2]
  return p.map((v, i) => v - 2 * d * n[i])
}

/** A point that is (within ``tol`` cm) on the plane: its mirror image is itself, and is placed once. */
export function onPlane(p: number[], plane: { point: number[]; normal: number[] }, tol = 1e-6): boolean {
  return Math.hypot(...mirrored(p, plane).map((v, i) => v - p[i])) < 2 * tol
}

/** Thin a drawn polyline: a point is kept when it is at least ``step`` cm from the last kept one. */
export function thinned(points: number[][], step: number): number[][] {
  const out: number[][] = []
  for (const p of points) {
    const last = out[out.length - 1]
    if (!last || Math.hypot(p[0] - last[0], p[1] - last[1], p[2] - last[2]) >= step) out.push(p)
  }
  return out
}

/** A shape's suggested composition as the rules to place (its stitch-patch size is the size field's). */
export function suggestedAnnotations(s: Annotations): Annotations {
  return { rules: s.rules ?? [], strokes: s.strokes, seams: s.seams, features: s.features }
}

/** A composition on a shape scaled by ``factor``: every point (to a thousandth of a cm) and every spread with it;
 * an axis is a direction, unchanged. */
export function scaledAnnotations(a: Annotations, factor: number): Annotations {
  const scaled = (p: number[]) => p.map((v) => Math.round(v * factor * 1000) / 1000)
  return {
    ...a,
    rules: a.rules.map((r) => ({ ...r, at: scaled(r.at), spread_cm: r.spread_cm && r.spread_cm * factor })),
    strokes: a.strokes?.map((s) => ({ ...s, points: s.points.map(scaled) })),
    seams: a.seams?.map((s) => ({ ...s, points: s.points.map(scaled) })),
  }
}
