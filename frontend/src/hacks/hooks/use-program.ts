import { useEffect, useState } from 'react'
import { isApiError } from '@/common/api-client'
import { type Bindings, type Diagnostic, type ProgramCheck, type UserPart, checkProgram } from '../api/hacks'
import { type History, historyOf, pushHistory, setFrame } from '../model/program'

const DRAFT_KEY = 'ecofab.hacks.draft'

/** The answer of the pre-check for a program text: the check, or the problem that says where it is not FabHaL. */
export interface Checked {
  text: string
  check: ProgramCheck | null
  problem: Diagnostic | null
}

export async function checkText(text: string, parts: UserPart[], signal?: AbortSignal, bindings: Bindings = {}): Promise<Checked> {
  try {
    return { text, check: await checkProgram(text, parts, signal, bindings), problem: null }
  } catch (e) {
    if (isApiError(e) && e.status === 422) {
      const p = e.problem
      const at = (v: unknown) => (typeof v === 'number' ? v : null)
      return {
        text,
        check: null,
        problem: { message: (p.detail ?? p.title).replace(/^line \d+(, column \d+)?: /, ''), line: at(p.line), col: at(p.column), severity: 'error' },
      }
    }
    throw e
  }
}

/**
 * The FabHaL program: its text with undo and redo (the draft kept in this browser), every version pre-checked by
 * the server a moment after it is typed (with the user's parts and a search variant's bindings), and edits made
 * by clicks checked before they are kept, so a refused connection says why and changes nothing.
 */
export function useProgram(userParts: UserPart[]) {
  const [history, setHistory] = useState<History>(() => historyOf(localStorage.getItem(DRAFT_KEY) ?? ''))
  const text = history.present
  const [checked, setChecked] = useState<Checked | null>(null)
  const [checkError, setCheckError] = useState<unknown>(null)
  const [refusal, setRefusal] = useState<string | null>(null)
  // a Start / Target change the page could not write into the program, said beside the fields
  const [frameProblem, setFrameProblem] = useState<string | null>(null)
  // a search variant shown in the scene: the family's free names bound to its values (cleared by any edit)
  const [preview, setPreview] = useState<Bindings>({})

  useEffect(() => {
    if (text) localStorage.setItem(DRAFT_KEY, text)
  }, [text])

  // every version of the text is pre-checked (milliseconds); a clean one is solved as a job
  useEffect(() => {
    if (!text.trim()) {
      setChecked(null)
      return
    }
    const ctl = new AbortController()
    const timer = setTimeout(() => {
      checkText(text, userParts, ctl.signal, preview).then(
        (c) => {
          setChecked(c)
          setCheckError(null)
        },
        (e) => !ctl.signal.aborted && setCheckError(e),
      )
    }, 250)
    return () => {
      clearTimeout(timer)
      ctl.abort()
    }
  }, [text, userParts, preview])

  const edit = (next: string) => {
    setRefusal(null)
    setFrameProblem(null)
    setPreview({})
    setHistory((h) => pushHistory(h, next))
  }
  /** A click-built change: checked before it is kept, so a refused connection says why and changes nothing. */
  const tryEdit = async (next: string, what: string) => {
    const c = await checkText(next, userParts)
    const error = c.problem ?? c.check?.diagnostics.find((d) => d.severity === 'error') ?? null
    if (error) {
      setRefusal(`${what} refused: ${error.message}`)
      return false
    }
    setRefusal(null)
    setHistory((h) => pushHistory(h, next))
    return true
  }
  /** A Start / Target change written into the program; what cannot be written is said beside the fields. */
  const moveFrame = (label: string, line: number, pos: number[], rot: number[]) => {
    let next: string
    try {
      next = setFrame(text, line, pos, rot)
    } catch (e) {
      setFrameProblem(`${label} not changed: ${e instanceof Error ? e.message : String(e)}`)
      return
    }
    edit(next)
  }
  /** A saved design's program, as a new history. */
  const open = (program: string) => setHistory(historyOf(program))

  const current = checked?.text === text
  const check = checked?.check ?? null
  const diagnostics: Diagnostic[] = current ? (checked.problem ? [checked.problem] : (checked.check?.diagnostics ?? [])) : []
  return {
    text, history, setHistory, check, ok: current && checked.check?.ok === true, diagnostics, checkError, refusal,
    setRefusal, frameProblem, preview, setPreview, edit, tryEdit, moveFrame, open,
  }
}

export type Program = ReturnType<typeof useProgram>
