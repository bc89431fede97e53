import { describe, expect, it } from 'vitest'
import { boundsFrom, defaultFrom, listBoundsFrom, numberListProblem, numberProblem, serverFieldError } from './limits'

const doc = { components: { schemas: { LayoutParams: { properties: { grid_cm: { type: 'number', minimum: 0.01, maximum: 1000 } } } } } }

describe('boundsFrom', () => {
  it('reads a field’s bounds from an OpenAPI document', () => {
    expect(boundsFrom(doc, 'LayoutParams', 'grid_cm')).toEqual({ min: 0.01, max: 1000 })
  })
  it('gives none for a field or document that has none', () => {
    expect(boundsFrom(doc, 'LayoutParams', 'mesh_id')).toEqual({})
    expect(boundsFrom(undefined, 'LayoutParams', 'grid_cm')).toEqual({})
  })
})

describe('defaultFrom', () => {
  const withDefaults = { components: { schemas: { PatternParams: { properties: {
    gauge: { type: 'string', default: '18x24' }, metres_per_100g: { type: 'number', default: 150 }, layout_id: { type: 'string' } } } } } }
  it('reads a field’s default as the text a field shows', () => {
    expect(defaultFrom(withDefaults, 'PatternParams', 'gauge')).toBe('18x24')
    expect(defaultFrom(withDefaults, 'PatternParams', 'metres_per_100g')).toBe('150')
  })
  it('gives an empty text for a field, schema or document without one', () => {
    expect(defaultFrom(withDefaults, 'PatternParams', 'layout_id')).toBe('')
    expect(defaultFrom(withDefaults, 'LayoutParams', 'grid_cm')).toBe('')
    expect(defaultFrom(undefined, 'PatternParams', 'gauge')).toBe('')
  })
})

describe('numberProblem', () => {
  const b = { min: 0.01, max: 1000 }
  it('refuses 0, −1, 1e9, an empty field and a word, in the label’s words', () => {
    for (const raw of ['0', '-1', '1e9'])
      expect(numberProblem(raw, b, 'The stitch-patch size', 'cm')).toBe(`The stitch-patch size must be from 0.01 to 1,000 cm; ${raw} is not.`)
    expect(numberProblem('', b, 'The stitch-patch size', 'cm')).toBe('The stitch-patch size must be a number from 0.01 to 1,000 cm.')
    expect(numberProblem('two', b, 'The stitch-patch size', 'cm')).toMatch(/must be a number/)
  })
  it('takes the bounds themselves and what lies between', () => {
    for (const raw of ['0.01', '2', '1000']) expect(numberProblem(raw, b, 'x', 'cm')).toBeNull()
  })
  it('without bounds, a length must be above 0', () => {
    expect(numberProblem('0', {}, 'The size', 'cm')).toMatch(/above 0 cm/)
    expect(numberProblem('3', {}, 'The size', 'cm')).toBeNull()
  })
})

describe('serverFieldError', () => {
  it('joins the messages the server gives for a field', () => {
    expect(serverFieldError({ grid_cm: ['Must be greater than or equal to 0.01.'] }, 'grid_cm')).toBe('Must be greater than or equal to 0.01.')
    expect(serverFieldError({ grid_cm: ['x'] }, 'metres_per_100g')).toBeNull()
    expect(serverFieldError(undefined, 'grid_cm')).toBeNull()
  })
})

describe('numberListProblem', () => {
  const doc2 = { components: { schemas: { PatternParams: { properties: { sizes: { type: ['array', 'null'],
    items: { type: 'number', minimum: 5, maximum: 300 }, minItems: 2, maxItems: 5 } } } } } }
  const b = listBoundsFrom(doc2, 'PatternParams', 'sizes')
  it('reads a list’s bounds', () => expect(b).toEqual({ min: 5, max: 300, minItems: 2, maxItems: 5 }))
  it('takes numbers between commas or spaces, and an empty field as no list', () => {
    expect(numberListProblem('50, 54 58', b, 'The sizes', 'cm')).toEqual({ values: [50, 54, 58], problem: null })
    expect(numberListProblem('  ', b, 'The sizes', 'cm')).toEqual({ values: null, problem: null })
  })
  it('refuses an item out of bounds and a list too short or too long', () => {
    expect(numberListProblem('50, 4', b, 'The sizes', 'cm').problem).toBe('Each of the sizes must be from 5 to 300 cm; 4 is not.')
    expect(numberListProblem('50', b, 'The sizes', 'cm').problem).toBe('The sizes must be from 2 to 5 numbers (or none, for one size); 1 given.')
    expect(numberListProblem('1 2 3 4 5 6'.replace(/\d/g, (d) => String(40 + Number(d))), b, 'The sizes', 'cm').problem).toMatch(/6 given/)
  })
})
