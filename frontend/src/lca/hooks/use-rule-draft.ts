import { useEffect, useRef, useState } from 'react'
import { errorText } from '@/common/api-client'
import type { SettleRequest } from '../model/settle'
import { type Comparison, type Rule, type RuleEntry, type RuleGroup, addRule, groupOf, updateRule } from '../api/lca'

/** The parts ticked on one side (group name → how many of it) as the rule's entries. */
export function entriesFor(groups: RuleGroup[], picked: Record<string, number>): RuleEntry[] {
  const out: RuleEntry[] = []
  for (const g of groups) {
    const q = picked[g.name] ?? 0
    if (!q) continue
    out.push(g.ids.length === 1 ? { part: g.ids[0] } : { name: g.name, quantity: q })
  }
  return out
}

/**
 * The rule being built: the parts ticked on each side with quantities, the comparator and why; a rule opened to
 * edit; a verdict's "settle this" ticking its part and bringing the builder to the user; and the save, which
 * locks the builder until the server answers with the comparison.
 */
export function useRuleDraft(comparison: Comparison, groupsA: RuleGroup[], groupsB: RuleGroup[],
  onChange: (c: Comparison) => void, settle?: SettleRequest | null) {
  const [pa, setPa] = useState<Record<string, number>>({})
  const [pb, setPb] = useState<Record<string, number>>({})
  const [op, setOp] = useState<Rule['op']>('>=')
  const [note, setNote] = useState('')
  const [editingId, setEditingId] = useState<string | null>(null)
  const [error, setError] = useState<string | null>(null)
  const [settling, setSettling] = useState<{ side: 'A' | 'B'; group: string; part: string; against: 'A' | 'B' } | null>(null)
  // While a rule is being saved the builder is locked: the form is cleared when the answer comes, and ticks made
  // for the next rule in the meantime would be wiped (or sent half-made) otherwise.
  const [saving, setSaving] = useState(false)
  const section = useRef<HTMLElement>(null)
  const sideA = useRef<HTMLFieldSetElement>(null)
  const sideB = useRef<HTMLFieldSetElement>(null)

  // "settle this" with a rule: tick the part on its side, and bring the builder to the user with the other side's
  // parts to choose from (the part asked about is the smaller: A ≥ B when it is B's, A ≤ B when it is A's)
  const settleN = settle?.open === 'rule' ? settle.n : undefined
  useEffect(() => {
    if (!settle || settle.open !== 'rule') return
    const groups = settle.side === 'a' ? groupsA : groupsB
    const g = groupOf(groups, settle.part)
    if (!g) {
      setError(`${settle.side.toUpperCase()}'s ${settle.part} is not among the parts a rule may name.`)
      return
    }
    const tick = (p: Record<string, number>) => ({ ...p, [g.name]: g.ids.length })
    if (settle.side === 'a') setPa(tick)
    else setPb(tick)
    setOp(settle.side === 'b' ? '>=' : '<=')
    setEditingId(null)
    setError(null)
    setSettling({ side: settle.side === 'a' ? 'A' : 'B', group: g.name, part: settle.part, against: settle.against === 'a' ? 'A' : 'B' })
    section.current?.scrollIntoView({ block: 'start' })
    const other = settle.against === 'a' ? sideA.current : sideB.current
    other?.querySelector('input')?.focus({ preventScroll: true })
    // one request per press (settle.n)
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [settleN])

  const submit = async () => {
    setError(null)
    setSaving(true)
    const rule: Rule = { a: entriesFor(groupsA, pa), b: entriesFor(groupsB, pb), op, note }
    try {
      const body = { ...rule, version: comparison.version } as Rule
      onChange(editingId ? await updateRule(comparison.id, editingId, body) : await addRule(comparison.id, body))
      setPa({})
      setPb({})
      setNote('')
      setEditingId(null)
      setSettling(null)
    } catch (e) {
      setError(errorText(e))
    } finally {
      setSaving(false)
    }
  }
  const edit = (r: Rule & { id: string }) => {
    const pick = (entries: RuleEntry[], groups: RuleGroup[]) =>
      Object.fromEntries(entries.map((e) => [e.name ?? groupOf(groups, e.part!)?.name ?? e.part!, e.quantity ?? 1]))
    setPa(pick(r.a, groupsA))
    setPb(pick(r.b, groupsB))
    setOp(r.op)
    setNote(r.note ?? '')
    setEditingId(r.id)
    setSettling(null)
  }
  return {
    pa, setPa, pb, setPb, op, setOp, note, setNote, editingId, error, setError, settling, saving, submit, edit,
    refs: { section, sideA, sideB },
  }
}
