/**
 * Frames from the solver (4×4 row-major, millimetres, z up) in three.js's glTF world (metres, y up), and the
 * in-between poses of the relax animation.
 */

import { Matrix4, Quaternion, Vector3 } from 'three'

/** glTF ← solver: scale mm → m, then turn z up into y up (the same as the backend's scene export). */
export const TO_GLTF = new Matrix4().makeScale(1e-3, 1e-3, 1e-3).multiply(new Matrix4().makeRotationX(-Math.PI / 2))

/** A solver frame as a three.js matrix in the scene (glTF) world. */
export function sceneMatrix(rows: number[][]): Matrix4 {
  const m = new Matrix4().set(...(rows.flat() as [number, number, number, number, number, number, number, number,
    number, number, number, number, number, number, number, number]))
  return TO_GLTF.clone().multiply(m)
}

/** The pose ``t`` of the way from ``a`` to ``b`` (0 → a, 1 → b): positions straight, rotations by slerp. */
export function between(a: Matrix4, b: Matrix4, t: number): Matrix4 {
  const pa = new Vector3(), qa = new Quaternion(), sa = new Vector3()
  const pb = new Vector3(), qb = new Quaternion(), sb = new Vector3()
  a.decompose(pa, qa, sa)
  b.decompose(pb, qb, sb)
  return new Matrix4().compose(pa.lerp(pb, t), qa.slerp(qb, t), sa.lerp(sb, t))
}

/** Where a primitive of a part is in the scene: the part's solver frame times the primitive's base frame. */
export function primitiveWorld(partRows: number[][], baseRows: number[][]): Vector3 {
  const world = sceneMatrix(partRows).multiply(new Matrix4().set(...(baseRows.flat() as [number, number, number,
    number, number, number, number, number, number, number, number, number, number, number, number, number])))
  return new Vector3().setFromMatrixPosition(world)
}

/** The 4×4 rows of a FabHaL ``Frame(pos, rot)``: position (mm) and XYZ Euler angles (degrees),
 * R = Rz(c)·Ry(b)·Rx(a) — the backend's ``transforms.frame``. */
export function frameRows(pos: number[], rot: number[]): number[][] {
  const [a, b, c] = rot.map((d) => (d * Math.PI) / 180)
  const [ca, sa, cb, sb, cc, sc] = [Math.cos(a), Math.sin(a), Math.cos(b), Math.sin(b), Math.cos(c), Math.sin(c)]
  return [
    [cc * cb, cc * sb * sa - sc * ca, cc * sb * ca + sc * sa, pos[0]],
    [sc * cb, sc * sb * sa + cc * ca, sc * sb * ca - cc * sa, pos[1]],
    [-sb, cb * sa, cb * ca, pos[2]],
    [0, 0, 0, 1],
  ]
}

/** ``a · b⁻¹`` for rigid 4×4 rows (b's inverse is its turn transposed and its shift turned back). */
export function timesInverse(a: number[][], b: number[][]): number[][] {
  const inv = [0, 1, 2].map((i) => [b[0][i], b[1][i], b[2][i], -(b[0][i] * b[0][3] + b[1][i] * b[1][3] + b[2][i] * b[2][3])])
  inv.push([0, 0, 0, 1])
  return a.map((row) => [0, 1, 2, 3].map((j) => row.reduce((s, v, k) => s + v * inv[k][j], 0)))
}
