import { BOARD_FIELDS, type Component, type SettleAction } from '../api/lca'
import { EDITABLE } from './part-changes'

/**
 * What a "settle this" press asks the page to open: the part editor with the fields to give, the board edit (a
 * board of unknown size: its fields are the design edit's), or the rule editor with the part ticked on its side.
 * `n` grows with every press, so pressing the same button again opens the editor again.
 */
export type SettleRequest = {
  open: 'values' | 'board' | 'rule'
  side: 'a' | 'b'
  part: string
  fields: string[]
  against: 'a' | 'b'
  n: number
}

const isBoardField = (f: string) => (BOARD_FIELDS as readonly string[]).includes(f)

export function settleRequest(action: SettleAction, n: number): SettleRequest {
  const board = action.action === 'values' && action.fields.length > 0 && action.fields.every(isBoardField)
  return {
    open: action.action === 'rule' ? 'rule' : board ? 'board' : 'values',
    side: action.side,
    part: action.part,
    fields: action.fields,
    against: action.against ?? (action.side === 'a' ? 'b' : 'a'),
    n,
  }
}

/** The button's words: what the press will open, said for the part it settles. */
export function settleLabel(action: SettleAction): string {
  const who = `${action.side.toUpperCase()}'s ${action.part}`
  const r = settleRequest(action, 0)
  if (r.open === 'rule') return `Settle ${who} with a rule against ${r.against.toUpperCase()}'s parts`
  if (r.open === 'board') return `Settle ${who}: give the board's size`
  const names = action.fields.map((f) => EDITABLE.find(([k]) => k === f)?.[1] ?? f.replace(/_/g, ' '))
  return `Settle ${who}: give its ${names.join(' or ')}`
}

/** The component the part editor edits for an inventory part: itself, or the module a module's part belongs to. */
export function componentFor(components: Component[], part: string): Component | undefined {
  return components.find((c) => c.ref === part) ?? components.find((c) => part.startsWith(`${c.ref}.`))
}
