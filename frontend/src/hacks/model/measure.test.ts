import { Matrix4, Vector3 } from 'three'
import { describe, expect, it } from 'vitest'
import { asFrame, measure, neighbourhood, principal } from './measure'

// a cylinder of radius 6 mm along the direction (1, 1, 0)/√2, 200 mm long: vertices on 40 rings of 16
function cylinder(radius: number, length: number): number[] {
  const axis = new Vector3(1, 1, 0).normalize(), u = new Vector3(0, 0, 1), w = axis.clone().cross(u)
  const out: number[] = []
  for (let i = 0; i < 40; i++) {
    for (let j = 0; j < 16; j++) {
      const a = (2 * Math.PI * j) / 16
      const v = axis.clone().multiplyScalar(-length / 2 + (length * i) / 39)
        .add(u.clone().multiplyScalar(radius * Math.cos(a))).add(w.clone().multiplyScalar(radius * Math.sin(a)))
      out.push(v.x, v.y, v.z)
    }
  }
  return out
}

describe('measuring a primitive on a mesh', () => {
  it('finds a rod’s axis and radius where it is clicked', () => {
    const verts = cylinder(6, 200)
    const click = new Vector3(0, 0, 6) // on the surface, half way
    const near = neighbourhood(verts, click, 30)
    const m = measure('Rod', near, click, new Vector3(0, 0, 1))
    expect(Math.abs(m.z.dot(new Vector3(1, 1, 0).normalize()))).toBeCloseTo(1, 3)
    expect(m.shape.radius).toBeGreaterThan(5.4)
    expect(m.shape.radius).toBeLessThan(6.6)
    expect(m.origin.length()).toBeLessThan(2) // on the axis, near the click
    // given the whole mesh, the rod is as long as the cylinder
    const whole = measure('Rod', near, click, new Vector3(0, 0, 1), verts)
    expect(whole.shape.length).toBeGreaterThan(195)
    expect(whole.shape.length).toBeLessThan(205)
    expect(whole.origin.length()).toBeLessThan(2) // the middle of the cylinder
  })
  it('orders the principal directions by spread', () => {
    const pts = [-2, -1, 0, 1, 2].flatMap((x) => [-1, 1].map((y) => new Vector3(10 * x, y, 0)))
    const { axes, spread } = principal(pts)
    expect(Math.abs(axes[0].x)).toBeCloseTo(1, 5)
    expect(spread[0]).toBeGreaterThan(spread[1])
    expect(spread[2]).toBeCloseTo(0, 6)
  })
  it('writes the frame in FabHaL’s Euler convention, Rz·Ry·Rx', () => {
    const m = measure('Rod', neighbourhood(cylinder(6, 200), new Vector3(0, 0, 6), 30), new Vector3(0, 0, 6),
      new Vector3(0, 0, 1))
    const { rot } = asFrame(m)
    const [a, b, c] = rot.map((d) => (d * Math.PI) / 180)
    const R = new Matrix4().makeRotationZ(c).multiply(new Matrix4().makeRotationY(b)).multiply(new Matrix4().makeRotationX(a))
    const z = new Vector3(0, 0, 1).applyMatrix4(R)
    expect(z.dot(m.z)).toBeCloseTo(1, 3)
  })
})
