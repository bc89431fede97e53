import { describe, expect, it } from 'vitest'
import { defaultFilters, moveItem, optionParams, rootScrapId, rulerTicks } from './sessions'

describe('options request from the filter controls', () => {
  it('sends only the filters the user set', () => {
    expect(optionParams(defaultFilters)).toEqual({
      rank_by: 'waste',
      descending: false,
      max_options: 30,
      time_budget_s: 0.8,
    })
    const p = optionParams({
      ...defaultFilters,
      thickness_min_in: 1.5,
      fabric_count_max: 3,
      bins: ['reds'],
      required_scrap_ids: ['s4'],
      rank_by: 'colour',
      descending: true,
    })
    expect(p).toMatchObject({ thickness_min_in: 1.5, fabric_count_max: 3, bins: ['reds'], required_scrap_ids: ['s4'] })
    expect(p).not.toHaveProperty('thickness_max_in')
  })
})

describe('helpers of the design screen', () => {
  it('moves a piece in the sewing order', () => {
    expect(moveItem(['a', 'b', 'c'], 0, 2)).toEqual(['b', 'c', 'a'])
    expect(moveItem(['a', 'b', 'c'], 2, 0)).toEqual(['c', 'a', 'b'])
    expect(moveItem(['a', 'b'], 1, 9)).toEqual(['a', 'b'])
  })
  it('finds the original scrap of a leftover', () => {
    expect(rootScrapId('s12~3.0')).toBe('s12')
    expect(rootScrapId('s12~3.0~7.1')).toBe('s12')
    expect(rootScrapId('s5')).toBe('s5')
  })
  it('labels ruler ticks more sparsely when zoomed out', () => {
    expect(rulerTicks(3, 40).map((t) => t.label)).toEqual(['0', '1', '2', '3'])
    const far = rulerTicks(12, 10)
    expect(far).toHaveLength(13)
    expect(far.filter((t) => t.label).map((t) => t.label)).toEqual(['0', '5', '10'])
    // a target overlay larger than the patchwork: the ruler starts before the corner, at a negative inch
    expect(rulerTicks(2, 40, -2.5).map((t) => t.at)).toEqual([-2, -1, 0, 1, 2])
  })
})
