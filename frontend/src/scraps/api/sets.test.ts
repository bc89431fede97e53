import { describe, expect, it } from 'vitest'
import { inches, len, moveScrap, renameBin, rgbCss } from './sets'

describe('inches', () => {
  it('rounds to the eighth a sewist measures, reduced', () => {
    expect(inches(3.375)).toBe('3 3/8"')
    expect(inches(0.25)).toBe('1/4"')
    expect(inches(12)).toBe('12"')
    expect(inches(2.49)).toBe('2 1/2"')
  })
  it('writes colours for CSS', () => {
    expect(rgbCss([1, 0.5, 0])).toBe('rgb(255, 128, 0)')
  })
})


describe('bin edits', () => {
  it('moves a scrap out of its bin into another, or out of all', () => {
    const bins = { reds: ['a', 'b'], blues: ['c'] }
    expect(moveScrap(bins, 'b', 'blues')).toEqual({ reds: ['a'], blues: ['c', 'b'] })
    expect(moveScrap(bins, 'a', null)).toEqual({ reds: ['b'], blues: ['c'] })
  })
  it('renames a bin and the meta-bins that name it', () => {
    const [b, m] = renameBin({ r: ['a'], s: ['b'] }, { warm: ['r', 's'] }, 'r', 'reds')
    expect(Object.keys(b)).toEqual(['reds', 's'])
    expect(m).toEqual({ warm: ['reds', 's'] })
  })
})

describe('len', () => {
  it('writes inches to the 1/8 and centimetres to the half centimetre a metric ruler marks', () => {
    // 2.54 cm to the inch: 1 in = 2.54 cm reads 2.5 cm, 3.5 in = 8.89 cm reads 9 cm, 10 in = 25.4 cm reads 25.5 cm
    expect(len(1, 'cm')).toBe('2.5 cm')
    expect(len(3.5, 'cm')).toBe('9 cm')
    expect(len(10, 'cm')).toBe('25.5 cm')
    expect(len(3.5, 'in')).toBe('3 1/2"')
  })
})
