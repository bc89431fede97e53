import { useMemo } from 'react'
import type { Vector3 } from 'three'
import type { Part, ProgramCheck, SolveResult } from '../api/hacks'
import { frameRows, primitiveWorld, timesInverse } from '../model/frames'
import { primRef } from '../model/program'
import { fixesOf } from '../model/verdict'
import type { FixMark, Handle } from '../components/workspace'

const IDENTITY = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]

/** What the person is doing with a click in the scene. */
export type Pending =
  | { kind: 'attach'; part: Part; prim: string; primType: string } // a library part waits for where it goes
  | { kind: 'join'; from: Handle } // a primitive in the scene waits for the one it connects to
  | null

/**
 * What the workspace draws over the answer: a handle for every primitive (lit where the pending click can
 * connect it), the target part where it is wanted (a ghost) and the connections the answer says to fix.
 */
export function useScene(result: SolveResult | null, check: ProgramCheck | null, byClass: Map<string, Part>,
  pending: Pending, connects: (a: string, b: string) => boolean) {
  const handles: Handle[] = useMemo(() => {
    if (!result || !check) return []
    const out: Handle[] = []
    for (const p of check.parts) {
      const pose = result.parts[p.id]
      if (!pose) continue
      const prims = p.primitive ? [{ name: p.id, type: p.primitive, base: IDENTITY }] : (byClass.get(p.type ?? '')?.primitives ?? [])
      for (const prim of prims) {
        const world: Vector3 = primitiveWorld(pose.matrix, prim.base)
        const ref = primRef(check, p.id, prim.name)
        let clickable = true
        if (pending?.kind === 'attach') clickable = connects(pending.primType, prim.type)
        if (pending?.kind === 'join') clickable = p.id !== pending.from.partId && connects(pending.from.type, prim.type)
        out.push({
          key: `${p.id}.${prim.name}`,
          partId: p.id,
          prim: prim.name,
          type: prim.type,
          label: `${ref.ref}.${ref.prim} · ${prim.type}`,
          world,
          clickable,
          selected: pending?.kind === 'join' && pending.from.key === `${p.id}.${prim.name}`,
        })
      }
    }
    return out
  }, [result, check, byClass, pending, connects])

  // the target part where it is wanted: the frame that puts its target primitive at the end frame, position and
  // turn (the solver matches the turn only up to the primitive's symmetry, so this is one of the wanted poses)
  const ghost = useMemo(() => {
    if (!result || !check?.end?.frame) return null
    const [head, primName] = check.end.ref.split('.')
    const env = check.environments.find((e) => e.id === head)
    const partId = env ? Object.values(env.members)[0] : head
    const pose = result.parts[partId]
    const cls = check.parts.find((p) => p.id === partId)?.type
    // the end is a primitive of a part, or the part itself (its own frame: no base)
    const base = primName ? byClass.get(cls ?? '')?.primitives.find((p) => p.name === primName)?.base : IDENTITY
    if (!pose || !base) return null
    const at = primitiveMm(pose.designed_matrix, base)
    const { pos, rot } = check.end.frame
    if (Math.hypot(...pos.map((v, i) => v - at[i])) < 1) return null // it is there already: no ghost over the part
    return { partId, rows: timesInverse(frameRows(pos, rot), base) }
  }, [result, check, byClass])

  // the connections the answer says to fix, numbered as in the list and marked where their primitives are at rest
  const fixMarks = useMemo<FixMark[]>(() => {
    if (!result || !check) return []
    return fixesOf(result).flatMap((f, i) => {
      const a = primitiveAtRest(check, result, byClass, f.a), b = primitiveAtRest(check, result, byClass, f.b)
      const at = a && b ? a.clone().add(b).multiplyScalar(0.5) : (a ?? b)
      return at ? [{ key: `${i} ${f.a} ${f.b}`, n: i + 1, label: `${f.a} ↔ ${f.b}`, world: at }] : []
    })
  }, [result, check, byClass])

  const target = check?.end?.frame ? targetWorld(check.end.frame.pos) : null
  return { handles, ghost, fixMarks, target }
}

/** A primitive's position (mm, solver frame): the part's frame times the primitive's base frame. */
function primitiveMm(part: number[][], base: number[][]): number[] {
  return [0, 1, 2].map((i) => part[i][0] * base[0][3] + part[i][1] * base[1][3] + part[i][2] * base[2][3] + part[i][3])
}

/** Where the target primitive should end, in the scene (the marker drawn where the design is wanted to reach). */
function targetWorld(pos: number[]): Vector3 {
  return primitiveWorld([[1, 0, 0, pos[0]], [0, 1, 0, pos[1]], [0, 0, 1, pos[2]], [0, 0, 0, 1]], IDENTITY)
}

/** Where a primitive the program names ("PART_hanger.hook1", "ENV_start.rod") is at rest, in the scene; null when
 * the answer does not place it. An environment's member is named by its member name (a lone primitive) or by a
 * primitive of its part. */
function primitiveAtRest(check: ProgramCheck, result: SolveResult, byClass: Map<string, Part>, ref: string): Vector3 | null {
  const [head, prim = ''] = ref.split('.')
  const env = check.environments.find((e) => e.id === head)
  const typeOf = (id: string) => check.parts.find((p) => p.id === id)
  let partId = head, primName = prim
  if (env) {
    if (env.members[prim]) {
      partId = env.members[prim]
      primName = ''
    } else {
      const ids = Object.values(env.members)
      partId = ids.find((id) => byClass.get(typeOf(id)?.type ?? '')?.primitives.some((p) => p.name === prim)) ?? ids[0]
    }
  }
  const pose = result.parts[partId]
  const part = typeOf(partId)
  if (!pose || !part) return null
  const base = !primName || part.primitive ? IDENTITY : byClass.get(part.type ?? '')?.primitives.find((p) => p.name === primName)?.base
  return base ? primitiveWorld(pose.matrix, base) : null
}
