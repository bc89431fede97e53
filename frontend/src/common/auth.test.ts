import { describe, expect, it } from 'vitest'
import { csrfToken } from './api-client'

describe('csrfToken', () => {
  it('reads the session CSRF cookie among others', () => {
    expect(csrfToken('a=1; ecofab_csrf=abc%2Fdef; b=2')).toBe('abc/def')
    expect(csrfToken('ecofab_csrf=xyz')).toBe('xyz')
  })

  it('is null without one, and does not take a cookie whose name only ends the same', () => {
    expect(csrfToken('')).toBeNull()
    expect(csrfToken('not_ecofab_csrf=1')).toBeNull()
  })
})
