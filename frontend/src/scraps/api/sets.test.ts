import { describe, expect, it } from 'vitest'
import { inches, rgbCss } from './sets'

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
