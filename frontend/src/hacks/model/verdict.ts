/**
 * The solver's answer in a maker's words: the verdict as a heading, the job's progress without the solver's
 * internals, and the connections to glue, tape or clip when the fixture holds only if they are fixed.
 */

import type { SolveResult } from '../api/hacks'

/** The heading for each verdict (backend/ecofab/hacks/solve.py). "held_if_fixed" arrives with the solver that
 * judges the rest pose (issue 32); an unknown verdict is shown as the solver names it. */
const WORDS: Record<string, string> = {
  reached: 'Reached',
  held_if_fixed: 'Held only if fixed',
  short: 'Short of the target',
  open: 'Cannot close',
  falls: 'Falls apart',
  stands: 'Stands (no target)',
}

export function verdictWords(verdict: string): string {
  return WORDS[verdict] ?? verdict.replace(/_/g, ' ')
}

/** Whether the answer is something to build: a build sheet is offered for these. */
export function buildable(verdict: string): boolean {
  return verdict === 'reached' || verdict === 'held_if_fixed' || verdict === 'stands'
}

/** A connection to fix (glue, tape, clip) for the fixture to hold: its two primitives as the program names them
 * and the line of its connect(…). */
export interface FixConnection {
  a: string
  b: string
  line: number | null
}

/** The connections the answer says to fix; none when the solver does not name any (or predates ``fix``). */
export function fixesOf(result: Partial<Pick<SolveResult, 'fix'>>): FixConnection[] {
  const fix: unknown = result.fix
  return Array.isArray(fix) ? (fix as FixConnection[]).filter((f) => f && typeof f.a === 'string' && typeof f.b === 'string') : []
}

/** The rest error left free (every connection as the program has it), beside the fixed one, for an answer that holds
 * only if fixed; null when the answer does not carry it. */
export function unfixedError(result: Partial<Pick<SolveResult, 'unfixed_error_mm' | 'unfixed_error_deg'>>): { mm: number; deg: number } | null {
  const { unfixed_error_mm: mm, unfixed_error_deg: deg } = result
  return typeof mm === 'number' && typeof deg === 'number'
    ? { mm, deg }
    : null
}

/** How the turn was measured (up to the end part's symmetry: "a ring's turn about its axis is not counted"), when
 * the answer says. */
export function symmetryNote(result: Partial<Pick<SolveResult, 'symmetry'>>): string | null {
  const note: unknown = result.symmetry
  return typeof note === 'string' && note.trim() ? note.trim() : null
}

const START = /\bstart\s+(\d+)\s+of\s+(\d+)/i
// a measured figure the solver reports for itself: "319.50 mm", "114.51°", "1.0e-03 mm"
const FIGURE = /\d(?:\.\d+)?(?:e[-+]?\d+)?\s*(?:mm|°|deg)/i

/** A solve job's progress message as a person reads it: "Trying start 8 of 25" for the solver's "start 8 of 25
 * screened: target 319.50 mm / 114.51° off"; any other message without the figures the solver measures on its way
 * (the part before them, or "Solving…"). */
export function progressWords(message: string | null | undefined): string {
  if (!message?.trim()) return 'Solving…'
  const start = START.exec(message)
  if (start) return `Trying start ${start[1]} of ${start[2]}`
  if (!FIGURE.test(message)) return capitalised(message.trim())
  const head = message.split(/[:;(]/)[0].trim()
  return head && !FIGURE.test(head) && !/\d/.test(head) ? capitalised(head) : 'Solving…'
}

const capitalised = (s: string) => s.charAt(0).toUpperCase() + s.slice(1)
