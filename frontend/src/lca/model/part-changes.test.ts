import { describe, expect, it } from 'vitest'
import { changedFields } from './part-changes'

describe('changedFields', () => {
  const initial = { die_area_mm2: '20.8445', node_nm: '180', core: 'AVR8', mass_g: '', carbon_kg: '' }

  it('sends only the field the user changed, so untouched inferred values stay inferred', () => {
    expect(changedFields(initial, { ...initial, node_nm: '130' })).toEqual({ node_nm: 130 })
  })

  it('sends nothing when nothing changed (spaces around a value are not a change)', () => {
    expect(changedFields(initial, { ...initial, die_area_mm2: ' 20.8445 ' })).toEqual({})
  })

  it('clears an emptied field and keeps text fields as text', () => {
    expect(changedFields(initial, { ...initial, die_area_mm2: '', core: 'AVR8 megaAVR' })).toEqual({
      die_area_mm2: null,
      core: 'AVR8 megaAVR',
    })
  })

  it('refuses a value that is not a number, naming the field', () => {
    expect(() => changedFields(initial, { ...initial, mass_g: '2,5' })).toThrow('mass (g): “2,5” is not a number')
  })
})
