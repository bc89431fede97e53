/**
 * The FabHaL program is the design: the scene, the connection tree and the text all come from it. Building by
 * clicking edits the text through these pure functions (tested in program.test.ts), so what a click made is
 * always a program a person can read, save and run with `ecofab hacks solve`.
 */

import type { ProgramCheck } from '../api/hacks'

/** A primitive a connection names: ``ref`` is what the program writes before the dot (a part or environment). */
export interface PrimRef {
  ref: string
  prim: string
}

const ASSEMBLY = /^\s*([A-Za-z_]\w*)\s*=\s*Assembly\(\s*\)\s*$/m

/** The assembly variable of a program ("ASSEMBLY_demo"), or null when it has none yet. */
export function assemblyName(text: string): string | null {
  return ASSEMBLY.exec(text)?.[1] ?? null
}

/** Lines are inserted before the program's `end_with` (a target is the last thing a program says). */
function insertLines(text: string, lines: string[]): string {
  const all = text.replace(/\s+$/, '').split('\n')
  const end = all.findIndex((l) => /\.end_with\(/.test(l))
  const at = end < 0 ? all.length : end
  return [...all.slice(0, at), ...lines, ...all.slice(at)].join('\n') + '\n'
}

/** A name for a new part of class ``cls`` that the program does not use yet: PART_doublehook, PART_doublehook2… */
export function freshPartName(text: string, cls: string): string {
  const base = `PART_${cls.toLowerCase().replace(/[^a-z0-9_]/g, '')}`
  const used = new Set(Array.from(text.matchAll(/^\s*([A-Za-z_]\w*)\s*=/gm), (m) => m[1]))
  if (!used.has(base)) return base
  for (let i = 2; ; i++) if (!used.has(`${base}${i}`)) return `${base}${i}`
}

/** Add a library part and connect one of its primitives to a primitive already in the design. */
export function addConnectedPart(text: string, cls: string, prim: string, to: PrimRef): { text: string; id: string } {
  const assembly = assemblyName(text)
  if (!assembly) throw new Error('the program has no Assembly() yet: start from a gallery program or an environment')
  const id = freshPartName(text, cls)
  return { id, text: insertLines(text, [`${id} = ${cls}()`, `${assembly}.connect(${id}.${prim}, ${to.ref}.${to.prim})`]) }
}

/** Connect two primitives of parts already in the design (a loop, when they are already joined otherwise). */
export function addConnection(text: string, a: PrimRef, b: PrimRef): string {
  const assembly = assemblyName(text)
  if (!assembly) throw new Error('the program has no Assembly() yet')
  return insertLines(text, [`${assembly}.connect(${a.ref}.${a.prim}, ${b.ref}.${b.prim})`])
}

const CONNECT = /^(\s*)([A-Za-z_]\w*)\.connect\(\s*([^,()]+?)\s*,\s*([^,()]+?)\s*(?:,[^)]*)?\)\s*$/

/** Set a connection's options on its line (1-based): ``flip`` turns the second primitive over
 * (alignment="flip"), ``fixed`` makes it a fixed joint (is_fixed=True). Other lines are left as they are. */
export function setConnectionOptions(text: string, line: number, opts: { flip: boolean; fixed: boolean }): string {
  const all = text.split('\n')
  const m = CONNECT.exec(all[line - 1] ?? '')
  if (!m) throw new Error(`line ${line} is not a connect(…) of two primitives`)
  const [, indent, assembly, a, b] = m
  all[line - 1] = `${indent}${assembly}.connect(${a}, ${b}${opts.flip ? ', alignment="flip"' : ''}${opts.fixed ? ', is_fixed=True' : ''})`
  return all.join('\n')
}

const FRAME = /Frame\(\s*\[[^\]]*\]\s*,\s*\[[^\]]*\]\s*\)/

const num = (v: number) => String(Math.round(v * 1000) / 1000)

/** Set the frame of a start_with / end_with line (1-based): position in mm, XYZ Euler angles in degrees. The frame
 * may be written on the line (`end_with(ENV_end.hook, Frame([…], […]))`) or named on a line of its own and used by
 * name (`end_frame = Frame(…)` … `end_with(ENV_end.hook, end_frame)`, as half the gallery does): then its definition
 * is rewritten, unless another line uses the same name too, when this line gets a Frame(…) of its own so that
 * moving the target does not move the start. Anything else is an Error saying why in the person's words. */
export function setFrame(text: string, line: number, pos: number[], rot: number[]): string {
  const all = text.split('\n')
  const at = all[line - 1] ?? ''
  const written = `Frame([${pos.map(num).join(', ')}], [${rot.map(num).join(', ')}])`
  if (!/\.(start_with|end_with)\(/.test(at)) throw new Error(`line ${line} places no frame (it is not a start_with or end_with)`)
  if (FRAME.test(at)) {
    all[line - 1] = at.replace(FRAME, written)
    return all.join('\n')
  }
  const named = PLACED_BY_NAME.exec(at)
  if (!named) throw new Error(`line ${line} places its frame in a way this page cannot rewrite: write Frame([x, y, z], [roll, pitch, yaw]) there`)
  const name = named[2]
  const uses = all.filter((l, i) => i !== line - 1 && new RegExp(`\\b${name}\\b`).test(code(l)) && !assigns(l, name))
  if (uses.length) {
    all[line - 1] = at.replace(PLACED_BY_NAME, (_m, head: string, _n: string, tail: string) => `${head}${written}${tail}`)
    return all.join('\n')
  }
  // the definition this line sees: the last assignment of the name above it
  for (let i = line - 2; i >= 0; i--) {
    if (!assigns(all[i], name)) continue
    if (!FRAME.test(all[i]))
      throw new Error(`${name} (line ${i + 1}) is not written as Frame([x, y, z], [roll, pitch, yaw]): change it in the program`)
    all[i] = all[i].replace(FRAME, written)
    return all.join('\n')
  }
  throw new Error(`line ${line} uses the frame ${name}, which no line above it defines`)
}

/** `….start_with(<where>, <name>` or `….end_with(<where>, <name>`, then `,` or `)`: a frame used by its name. */
const PLACED_BY_NAME = /(\.(?:start_with|end_with)\(\s*[^,()]+?\s*,\s*)([A-Za-z_]\w*)(\s*[,)])/

/** A line without its comment (a comment may name the frame: the toothbrush holder's does). */
const code = (l: string) => l.replace(/#.*$/, '')

const assigns = (l: string, name: string) => new RegExp(`^\\s*${name}\\s*=(?!=)`).test(l)

/** Remove one line (1-based), e.g. a connection chosen in the tree. */
export function removeLine(text: string, line: number): string {
  const all = text.split('\n')
  return [...all.slice(0, line - 1), ...all.slice(line)].join('\n')
}

/** Remove a part: its declaration and every connection that names it (what "delete" on a selected part does). */
export function removePart(text: string, id: string): string {
  const names = new RegExp(`(^\\s*${id}\\s*=)|\\b${id}\\.`)
  return text
    .split('\n')
    .filter((l) => !names.test(l))
    .join('\n')
}

/** The program text of the primitive a scene node's primitive is written as: environment members are written
 * through their environment (ENV_end.hook), parts through their own name (PART_hanger.hook1). */
export function refOf(check: ProgramCheck, partId: string): string {
  for (const env of check.environments) {
    if (Object.values(env.members).includes(partId)) return env.id
  }
  return partId
}

/** A primitive as the program names it, for a part id and one of its primitives (a lone primitive in an
 * environment is named by its member name: ENV_start.rod). */
export function primRef(check: Pick<ProgramCheck, 'environments' | 'parts'>, partId: string, prim: string): PrimRef {
  for (const env of check.environments) {
    for (const [member, id] of Object.entries(env.members)) {
      if (id !== partId) continue
      const lone = check.parts.find((p) => p.id === partId && p.primitive)
      return { ref: env.id, prim: lone ? member : prim }
    }
  }
  return { ref: partId, prim }
}

/** Undo/redo over program versions: a stack, never more than ``limit`` back. */
export interface History {
  past: string[]
  present: string
  future: string[]
}

export const historyOf = (present: string): History => ({ past: [], present, future: [] })

export function pushHistory(h: History, next: string, limit = 100): History {
  if (next === h.present) return h
  return { past: [...h.past, h.present].slice(-limit), present: next, future: [] }
}

export function undo(h: History): History {
  if (!h.past.length) return h
  return { past: h.past.slice(0, -1), present: h.past[h.past.length - 1], future: [h.present, ...h.future] }
}

export function redo(h: History): History {
  if (!h.future.length) return h
  return { past: [...h.past, h.present], present: h.future[0], future: h.future.slice(1) }
}
