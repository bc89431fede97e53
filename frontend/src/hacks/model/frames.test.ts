import { Vector3 } from 'three'
import { describe, expect, it } from 'vitest'
import { between, frameRows, primitiveWorld, sceneMatrix, timesInverse } from './frames'

const I = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
const at = (x: number, y: number, z: number) => [[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]

describe('solver frames in the scene', () => {
  it('turns millimetres with z up into metres with y up', () => {
    // 400 mm up in the solver is 0.4 m up (y) in glTF; 100 mm along solver y is 0.1 m towards -z
    const p = new Vector3().setFromMatrixPosition(sceneMatrix(at(0, 100, 400)))
    expect(p.x).toBeCloseTo(0)
    expect(p.y).toBeCloseTo(0.4)
    expect(p.z).toBeCloseTo(-0.1)
  })
  it('puts a primitive at its part frame times its base frame', () => {
    const p = primitiveWorld(at(10, 0, 0), at(0, 0, 5))
    expect(p.x).toBeCloseTo(0.01)
    expect(p.y).toBeCloseTo(0.005)
  })
  it('interpolates a pose half way, rotation included', () => {
    const a = sceneMatrix(I)
    // a quarter turn about solver z, 200 mm along x
    const b = sceneMatrix([[0, -1, 0, 200], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    const half = between(a, b, 0.5)
    const p = new Vector3().setFromMatrixPosition(half)
    expect(p.x).toBeCloseTo(0.1)
    // the solver's x axis turned by 45° about z: (cos 45°, sin 45°, 0) → glTF (c, 0, -s)
    const x = new Vector3(1000, 0, 0).applyMatrix4(half).sub(p)
    expect(x.x).toBeCloseTo(Math.SQRT1_2)
    expect(x.z).toBeCloseTo(-Math.SQRT1_2)
  })
  it('builds a FabHaL frame as Rz·Ry·Rx, and undoes a rigid frame', () => {
    // a quarter turn about z takes x to y; a quarter turn about x takes y to z
    const z90 = frameRows([1, 2, 3], [0, 0, 90])
    expect(z90[1][0]).toBeCloseTo(1)
    expect(z90[0][3]).toBe(1)
    const x90 = frameRows([0, 0, 0], [90, 0, 0])
    expect(x90[2][1]).toBeCloseTo(1)
    // roll first, then yaw: x90 then z90 about the fixed axes takes y to z (roll) and z stays z (yaw)
    const both = frameRows([0, 0, 0], [90, 0, 90])
    expect(both[2][1]).toBeCloseTo(1)
    // (a · b⁻¹) · b = a
    const a = frameRows([5, -7, 40], [30, -20, 65]), b = frameRows([10, 0, -3], [-45, 10, 5])
    const back = timesInverse(a, b).map((row) => [0, 1, 2, 3].map((j) => row.reduce((s, v, k) => s + v * b[k][j], 0)))
    back.flat().forEach((v, i) => expect(v).toBeCloseTo(a.flat()[i]))
  })
})
