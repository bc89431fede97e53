/**
 * Measuring a primitive on the mesh of a person's own object, where they clicked (the seed's tagging plugin,
 * Fig. 4.18): the mesh vertices near the click, their principal directions, and from those a rod's axis and
 * radius, a hook's or ring's arc, a surface's extent. Millimetres. Every size is a starting value the person edits.
 */

import { Matrix4, Vector3, Euler } from 'three'

export type Kind = 'Rod' | 'Tube' | 'Hook' | 'Ring' | 'Edge' | 'Surface' | 'Clip' | 'Hemisphere'
export const KINDS: Kind[] = ['Rod', 'Hook', 'Ring', 'Tube', 'Edge', 'Surface', 'Clip', 'Hemisphere']

export interface Measured {
  kind: Kind
  /** the primitive's base frame in the object's frame: origin (mm) and axes */
  origin: Vector3
  x: Vector3
  y: Vector3
  z: Vector3
  shape: Record<string, number>
}

/** The vertices within ``radius`` of ``p`` (grown until there are enough to measure). */
export function neighbourhood(vertices: Float32Array | number[], p: Vector3, radius: number, atLeast = 12): Vector3[] {
  for (let r = radius, tries = 0; tries < 6; r *= 1.6, tries++) {
    const out: Vector3[] = []
    for (let i = 0; i < vertices.length; i += 3) {
      const v = new Vector3(vertices[i], vertices[i + 1], vertices[i + 2])
      if (v.distanceTo(p) <= r) out.push(v)
    }
    if (out.length >= atLeast || tries === 5) return out
  }
  return []
}

/** Centroid and principal directions (largest spread first) of points: Jacobi on the 3×3 covariance. */
export function principal(points: Vector3[]): { centroid: Vector3; axes: Vector3[]; spread: number[] } {
  const c = new Vector3()
  for (const p of points) c.add(p)
  c.divideScalar(Math.max(points.length, 1))
  const a = [[0, 0, 0], [0, 0, 0], [0, 0, 0]]
  for (const p of points) {
    const d = [p.x - c.x, p.y - c.y, p.z - c.z]
    for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) a[i][j] += d[i] * d[j]
  }
  const v = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
  for (let sweep = 0; sweep < 50; sweep++) {
    let off = 0
    for (let p = 0; p < 3; p++) for (let q = p + 1; q < 3; q++) off += a[p][q] ** 2
    if (off < 1e-18) break
    for (let p = 0; p < 3; p++) {
      for (let q = p + 1; q < 3; q++) {
        if (Math.abs(a[p][q]) < 1e-30) continue
        const theta = (a[q][q] - a[p][p]) / (2 * a[p][q])
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1))
        const cos = 1 / Math.sqrt(t * t + 1), sin = t * cos
        for (let k = 0; k < 3; k++) {
          const akp = a[k][p], akq = a[k][q]
          a[k][p] = cos * akp - sin * akq
          a[k][q] = sin * akp + cos * akq
        }
        for (let k = 0; k < 3; k++) {
          const apk = a[p][k], aqk = a[q][k]
          a[p][k] = cos * apk - sin * aqk
          a[q][k] = sin * apk + cos * aqk
        }
        for (let k = 0; k < 3; k++) {
          const vkp = v[k][p], vkq = v[k][q]
          v[k][p] = cos * vkp - sin * vkq
          v[k][q] = sin * vkp + cos * vkq
        }
      }
    }
  }
  const order = [0, 1, 2].sort((i, j) => a[j][j] - a[i][i])
  return {
    centroid: c,
    axes: order.map((i) => new Vector3(v[0][i], v[1][i], v[2][i]).normalize()),
    spread: order.map((i) => Math.sqrt(Math.max(a[i][i], 0) / Math.max(points.length, 1))),
  }
}

const round = (v: number, step = 0.1) => Number((Math.round(v / step) * step).toFixed(2))

/** A right-handed frame whose ``z`` is the given axis (x and y completed from a hint). */
function frameAround(z: Vector3, hint: Vector3): { x: Vector3; y: Vector3; z: Vector3 } {
  const zz = z.clone().normalize()
  let x = hint.clone().sub(zz.clone().multiplyScalar(hint.dot(zz)))
  if (x.length() < 1e-6) x = Math.abs(zz.x) < 0.9 ? new Vector3(1, 0, 0) : new Vector3(0, 1, 0)
  x.sub(zz.clone().multiplyScalar(x.dot(zz))).normalize()
  return { x, y: zz.clone().cross(x).normalize(), z: zz }
}

/** Measure a primitive of ``kind`` at the clicked point ``p`` with surface normal ``n``. */
export function measure(kind: Kind, near: Vector3[], p: Vector3, n: Vector3, all?: Float32Array | number[]): Measured {
  const { centroid, axes, spread } = principal(near)
  const along = (axis: Vector3) => {
    const t = near.map((v) => v.clone().sub(centroid).dot(axis))
    return Math.max(...t) - Math.min(...t)
  }
  const distToLine = (axis: Vector3, through: Vector3) =>
    near.reduce((s, v) => s + v.clone().sub(through).cross(axis).length(), 0) / Math.max(near.length, 1)
  if (kind === 'Rod' || kind === 'Tube') {
    let axis = axes[0], centre = centroid
    let r = distToLine(axis, centre)
    let length = Math.max(along(axis), 2 * r)
    if (all) {
      // a rod is as long as the mesh stays that thick round its axis, not just the neighbourhood clicked: take
      // every vertex near the line, refit the axis to them (a local axis tilts a little), then measure along it
      const close = (ax: Vector3, c: Vector3, within: number) => {
        const out: Vector3[] = []
        for (let i = 0; i < all.length; i += 3) {
          const v = new Vector3(all[i], all[i + 1], all[i + 2])
          if (v.clone().sub(c).cross(ax).length() <= within) out.push(v)
        }
        return out
      }
      for (let pass = 0; pass < 2; pass++) {
        const onRod = close(axis, centre, 2 * r + 0.5)
        if (onRod.length < 6) break
        const refit = principal(onRod)
        if (Math.abs(refit.axes[0].dot(axis)) < 0.8) break // the neighbourhood was not a rod: keep the local fit
        axis = refit.axes[0].dot(axis) < 0 ? refit.axes[0].negate() : refit.axes[0]
        centre = refit.centroid
        r = onRod.reduce((s, v) => s + v.clone().sub(centre).cross(axis).length(), 0) / onRod.length
      }
      const t = close(axis, centre, 1.5 * r + 0.5).map((v) => v.clone().sub(centre).dot(axis))
      if (t.length) {
        const lo = Math.min(...t), hi = Math.max(...t)
        length = Math.max(length, hi - lo)
        // a rod's frame is at its middle (it runs length/2 either way along z)
        centre = centre.clone().add(axis.clone().multiplyScalar((lo + hi) / 2))
      }
    }
    const f = frameAround(axis, axes[1])
    return { kind, origin: centre, ...f, shape: kind === 'Rod'
      ? { length: round(length), radius: round(r) }
      : { length: round(length), inner_radius: round(Math.max(r - 1, 0.5)), thickness: 1 } }
  }
  if (kind === 'Hook' || kind === 'Ring') {
    // the arc lies in the plane of the two larger spreads; its axis (FabHaL's x for hooks and rings) is the third
    const normal = axes[2]
    const r = near.reduce((s, v) => s + v.clone().sub(centroid).projectOnPlane(normal).length(), 0) / Math.max(near.length, 1)
    const f = frameAround(axes[1], normal) // z in the arc plane, x along the arc's axis
    const thickness = round(Math.max(spread[2] * 2, 1))
    return { kind, origin: centroid, x: f.x, y: f.y, z: f.z, shape: kind === 'Hook'
      ? { arc_radius: round(r), arc_angle: 180, thickness }
      : { arc_radius: round(r), thickness } }
  }
  if (kind === 'Surface' || kind === 'Edge') {
    const f = frameAround(n, axes[0])
    const width = along(f.x), length = along(f.y)
    return { kind, origin: p.clone(), ...f, shape: kind === 'Surface'
      ? { width: round(Math.max(width, 1)), length: round(Math.max(length, 1)) }
      : { width: round(Math.max(width, 1)), length: round(Math.max(length, 1)), height: round(Math.max(spread[2] * 2, 1)) } }
  }
  if (kind === 'Hemisphere') {
    const r = near.reduce((s, v) => s + v.distanceTo(centroid), 0) / Math.max(near.length, 1)
    return { kind, origin: centroid, ...frameAround(n, axes[0]), shape: { radius: round(r) } }
  }
  // a clip: the sizes of a binder clip's jaws to start from, at the click, its opening facing away from the surface
  return { kind, origin: p.clone(), ...frameAround(n, axes[0]),
    shape: { width: 20, height: 10, thickness: 1, dist: 8, open_gap: 6 } }
}

/** The base frame as FabHaL writes it: position (mm) and XYZ Euler angles in degrees, R = Rz(c)·Ry(b)·Rx(a)
 * (backend transforms.euler_xyz), which is three.js's Euler order 'ZYX'. */
export function asFrame(m: Measured): { pos: number[]; rot: number[] } {
  const basis = new Matrix4().makeBasis(m.x, m.y, m.z)
  const e = new Euler().setFromRotationMatrix(basis, 'ZYX')
  const deg = (r: number) => round((r * 180) / Math.PI, 0.01)
  return { pos: [m.origin.x, m.origin.y, m.origin.z].map((v) => round(v, 0.01)), rot: [deg(e.x), deg(e.y), deg(e.z)] }
}
