import { describe, expect, it } from 'vitest'
import type { Component, SettleAction } from '../api/lca'
import { componentFor, settleLabel, settleRequest } from './settle'

describe('settleRequest', () => {
  it('opens the rule editor for a pool, with the other side as the one to pick from', () => {
    const r = settleRequest({ action: 'rule', side: 'b', part: 'NonICs', fields: [], pooled: true, against: 'a' }, 3)
    expect(r).toEqual({ open: 'rule', side: 'b', part: 'NonICs', fields: [], against: 'a', n: 3 })
    expect(settleLabel({ action: 'rule', side: 'b', part: 'NonICs', fields: [], pooled: true })).toBe(
      "Settle B's NonICs with a rule against A's parts",
    )
  })

  it("opens the board edit when the values asked are the design edit's, the part editor otherwise", () => {
    const board = { action: 'values', side: 'a', part: 'Board', fields: ['board_width_mm', 'board_height_mm'], pooled: false } satisfies SettleAction
    expect(settleRequest(board, 1).open).toBe('board')
    const ic = { action: 'values', side: 'a', part: 'U1', fields: ['die_area_mm2', 'node_nm'], pooled: false } satisfies SettleAction
    expect(settleRequest(ic, 1)).toMatchObject({ open: 'values', fields: ['die_area_mm2', 'node_nm'], against: 'b' })
    expect(settleLabel(ic)).toBe("Settle A's U1: give its die area (mm²) or process node (nm)")
  })
})

describe('componentFor', () => {
  const comps = [{ ref: 'U3' }, { ref: 'U31' }] as Component[]
  it("finds a module's part by its module's reference, not by a longer reference that starts alike", () => {
    expect(componentFor(comps, 'U3.board')?.ref).toBe('U3')
    expect(componentFor(comps, 'U31')?.ref).toBe('U31')
    expect(componentFor(comps, 'NonICs')).toBeUndefined()
  })
})
