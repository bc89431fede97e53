import { describe, expect, it } from 'vitest'
import type { SolveResult } from '../api/hacks'
import { buildable, fixesOf, progressWords, symmetryNote, unfixedError, verdictWords } from './verdict'

describe('the verdict in words', () => {
  it('names every verdict of the solver as the issue words it', () => {
    expect(verdictWords('reached')).toBe('Reached')
    expect(verdictWords('held_if_fixed')).toBe('Held only if fixed')
    expect(verdictWords('open')).toBe('Cannot close')
    expect(verdictWords('falls')).toBe('Falls apart')
    expect(verdictWords('short')).toBe('Short of the target')
    expect(verdictWords('stands')).toBe('Stands (no target)')
    expect(verdictWords('some_new_one')).toBe('some new one')
  })

  it('offers a build sheet only for what holds', () => {
    expect(['reached', 'held_if_fixed', 'stands', 'short', 'open', 'falls'].filter(buildable)).toEqual(
      ['reached', 'held_if_fixed', 'stands'])
  })

  it('reads the connections to fix when the answer has them, and none before the solver names any', () => {
    const before: Partial<SolveResult> = { verdict: 'reached' }
    expect(fixesOf(before)).toEqual([])
    const held: Partial<SolveResult> = { verdict: 'held_if_fixed', fix: [{ a: 'PART_hanger.hook1', b: 'ENV_start.rod', line: 7 }] }
    expect(fixesOf(held)).toEqual([{ a: 'PART_hanger.hook1', b: 'ENV_start.rod', line: 7 }])
  })
})

describe('what the answer says beside the verdict', () => {
  it('reads the error left free and the symmetry note when the answer has them, and nothing otherwise', () => {
    const bare: Partial<SolveResult> = { verdict: 'reached' }
    expect(unfixedError(bare)).toBeNull()
    expect(symmetryNote(bare)).toBeNull()
    const held: Partial<SolveResult> = { verdict: 'held_if_fixed', unfixed_error_mm: 0.3, unfixed_error_deg: 35.2, symmetry: ' a ring… ' }
    expect(unfixedError(held)).toEqual({ mm: 0.3, deg: 35.2 })
    expect(symmetryNote(held)).toBe('a ring…')
  })
})

describe('progress in a maker\'s words', () => {
  it('says which start it tries, without the figures the solver measures', () => {
    expect(progressWords('start 8 of 25 screened: target 319.50 mm / 114.51° off')).toBe('Trying start 8 of 25')
    expect(progressWords('start 3 of 25: loops within 1.0e-03 mm, target 0.20 mm / 1.10° off'))
      .toBe('Trying start 3 of 25')
  })

  it('keeps a plain message and drops the measured tail of any other', () => {
    expect(progressWords('relaxing under gravity')).toBe('Relaxing under gravity')
    expect(progressWords('checking stability: pushed 2.00 mm, back within 0.01 mm')).toBe('Checking stability')
    expect(progressWords('12.5 mm off')).toBe('Solving…')
    expect(progressWords('')).toBe('Solving…')
    expect(progressWords(null)).toBe('Solving…')
  })
})
