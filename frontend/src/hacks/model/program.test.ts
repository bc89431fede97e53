import { describe, expect, it } from 'vitest'
import type { ProgramCheck } from '../api/hacks'
import {
  addConnectedPart,
  addConnection,
  assemblyName,
  freshPartName,
  historyOf,
  primRef,
  pushHistory,
  redo,
  removePart,
  setConnectionOptions,
  setFrame,
  undo,
} from './program'

// the start of the gallery's demo (rod → hanger), written by hand
const DEMO = `ASSEMBLY_demo = Assembly()
rod = Rod({"length": 500, "radius": 10})
ENV_start = Environment({"rod": rod})
ASSEMBLY_demo.start_with(ENV_start.rod, Frame([0, 0, 400], [90, 0, 90]))
PART_hanger = Hanger()
ASSEMBLY_demo.connect(PART_hanger.hook1, ENV_start.rod)
`

describe('building a program by clicking', () => {
  it('adds a part connected to one already there, with a fresh name', () => {
    expect(assemblyName(DEMO)).toBe('ASSEMBLY_demo')
    const { text, id } = addConnectedPart(DEMO, 'DoubleHook', 'hook1', { ref: 'PART_hanger', prim: 'rod' })
    expect(id).toBe('PART_doublehook')
    expect(text).toBe(DEMO + 'PART_doublehook = DoubleHook()\nASSEMBLY_demo.connect(PART_doublehook.hook1, PART_hanger.rod)\n')
    expect(freshPartName(text, 'DoubleHook')).toBe('PART_doublehook2')
  })
  it('keeps the target last', () => {
    const withEnd = DEMO + 'ASSEMBLY_demo.end_with(PART_hanger.hook2, Frame([0, 0, 100], [0, 0, 0]))\n'
    const next = addConnection(withEnd, { ref: 'PART_hanger', prim: 'hook2' }, { ref: 'ENV_start', prim: 'rod' })
    const lines = next.trim().split('\n')
    expect(lines[lines.length - 1]).toMatch(/end_with/)
    expect(lines[lines.length - 2]).toBe('ASSEMBLY_demo.connect(PART_hanger.hook2, ENV_start.rod)')
  })
  it('deletes a part with every connection naming it', () => {
    const { text } = addConnectedPart(DEMO, 'DoubleHook', 'hook1', { ref: 'PART_hanger', prim: 'rod' })
    expect(removePart(text, 'PART_doublehook')).toBe(DEMO)
    expect(removePart(DEMO, 'PART_hanger')).not.toMatch(/hanger/)
  })
  it('names environment members through their environment', () => {
    const check: Pick<ProgramCheck, 'environments' | 'parts'> = {
      parts: [{ id: 'rod', primitive: 'Rod' }, { id: 'PART_hanger', type: 'Hanger' }, { id: 'ring', type: 'CurtainRing' }],
      environments: [{ id: 'ENV_start', members: { rod: 'rod' } }, { id: 'ENV_end', members: { ring: 'ring' } }],
    }
    expect(primRef(check, 'rod', 'rod')).toEqual({ ref: 'ENV_start', prim: 'rod' })
    expect(primRef(check, 'ring', 'hook')).toEqual({ ref: 'ENV_end', prim: 'hook' })
    expect(primRef(check, 'PART_hanger', 'hook2')).toEqual({ ref: 'PART_hanger', prim: 'hook2' })
  })
})

describe('connection options', () => {
  it('writes flip and fixed on the connection line and takes them off again', () => {
    const flipped = setConnectionOptions(DEMO, 6, { flip: true, fixed: true })
    expect(flipped.split('\n')[5]).toBe('ASSEMBLY_demo.connect(PART_hanger.hook1, ENV_start.rod, alignment="flip", is_fixed=True)')
    expect(setConnectionOptions(flipped, 6, { flip: false, fixed: false })).toBe(DEMO)
    expect(() => setConnectionOptions(DEMO, 5, { flip: true, fixed: false })).toThrow(/not a connect/)
  })
})

describe('start and target frames', () => {
  it('rewrites the frame of a start_with line and nothing else', () => {
    const moved = setFrame(DEMO, 4, [0, 10.5, 380], [90, 0, 45])
    expect(moved.split('\n')[3]).toBe('ASSEMBLY_demo.start_with(ENV_start.rod, Frame([0, 10.5, 380], [90, 0, 45]))')
    expect(moved.split('\n').filter((l, i) => l !== DEMO.split('\n')[i])).toHaveLength(1)
    expect(() => setFrame(DEMO, 5, [0, 0, 0], [0, 0, 0])).toThrow(/places no frame/)
  })

  // the gallery's mug hanger, shortened: its frames are named on lines of their own, then used by name
  const NAMED = `ASSEMBLY = Assembly()
ENV_start = Environment({"rod": Rod({"length": 500, "radius": 2})})
ENV_end = Environment({"mug": Mug()})
start_frame = Frame([0, 0, 200], [90, 0, 90])
ASSEMBLY.start_with(ENV_start.rod, start_frame)
PART_doublehook1 = DoubleHook()
ASSEMBLY.connect(PART_doublehook1.hook2, ENV_start.rod)
ASSEMBLY.connect(ENV_end.hook, PART_doublehook1.hook1)
# end_with(ENV_end, end_frame) in the seed
end_frame = Frame([0, 0, 50], [-35, 0, -90])
ASSEMBLY.end_with(ENV_end.hook, end_frame, tolerance_mm=1)
`
  const changed = (a: string, b: string) => b.split('\n').map((l, i) => [i + 1, l]).filter(([i]) => l0(a, i as number) !== l0(b, i as number))
  const l0 = (t: string, i: number) => t.split('\n')[i - 1]

  it('rewrites the definition of a frame the line names (the target of half the gallery)', () => {
    const moved = setFrame(NAMED, 11, [0, 0, 550], [-35, 0, -90])
    expect(changed(NAMED, moved)).toEqual([[10, 'end_frame = Frame([0, 0, 550], [-35, 0, -90])']])
    const started = setFrame(NAMED, 5, [10, 0, 200], [90, 0, 90])
    expect(changed(NAMED, started)).toEqual([[4, 'start_frame = Frame([10, 0, 200], [90, 0, 90])']])
  })

  it('gives the line its own frame when another line uses the same name', () => {
    const shared = NAMED.replace('end_with(ENV_end.hook, end_frame', 'end_with(ENV_end.hook, start_frame')
    const moved = setFrame(shared, 11, [0, 0, 550], [0, 0, 0])
    expect(changed(shared, moved)).toEqual([[11, 'ASSEMBLY.end_with(ENV_end.hook, Frame([0, 0, 550], [0, 0, 0]), tolerance_mm=1)']])
  })

  it('says why when the frame cannot be rewritten', () => {
    const computed = NAMED.replace('end_frame = Frame([0, 0, 50], [-35, 0, -90])', 'end_frame = start_frame')
    expect(() => setFrame(computed, 11, [0, 0, 0], [0, 0, 0])).toThrow(/end_frame \(line 10\) is not written as Frame/)
    const undefinedName = NAMED.replace('end_frame = Frame([0, 0, 50], [-35, 0, -90])\n', '')
    expect(() => setFrame(undefinedName, 10, [0, 0, 0], [0, 0, 0])).toThrow(/no line above it defines/)
  })
})

describe('undo and redo', () => {
  it('walks back and forth and drops the redo branch on a new edit', () => {
    let h = historyOf('a')
    h = pushHistory(h, 'b')
    h = pushHistory(h, 'c')
    h = undo(h)
    expect(h.present).toBe('b')
    h = redo(h)
    expect(h.present).toBe('c')
    h = pushHistory(undo(h), 'd')
    expect(h).toEqual({ past: ['a', 'b'], present: 'd', future: [] })
    expect(undo(undo(undo(h))).present).toBe('a')
  })
})
