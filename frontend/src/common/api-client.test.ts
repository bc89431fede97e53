import { describe, expect, it } from 'vitest'
import { ApiError, errorText, flattenErrors, isApiError, problemFrom, request, toApiError } from './api-client'

const json = (status: number, body: unknown, type = 'application/problem+json') =>
  new Response(JSON.stringify(body), { status, headers: { 'Content-Type': type } })

const noSleep = async () => {}

describe('problemFrom', () => {
  it('keeps the server problem with its field errors', async () => {
    const p = await problemFrom(
      json(422, { title: 'Invalid request', status: 422, detail: 'bad params', errors: { limit: ['too big'] } }),
    )
    expect(p.status).toBe(422)
    expect(p.detail).toBe('bad params')
    expect(p.errors).toEqual({ limit: ['too big'] })
  })

  it('turns a non-JSON error page into a readable problem', async () => {
    const p = await problemFrom(new Response('<html>Bad Gateway</html>', { status: 502, statusText: 'Bad Gateway' }))
    expect(p.status).toBe(502)
    expect(p.title).toBe('Bad Gateway')
    expect(p.detail).toContain('Bad Gateway')
  })
})

describe('request', () => {
  it('retries a GET after a network error, then succeeds', async () => {
    let calls = 0
    const fetchImpl = (async () => {
      calls += 1
      if (calls === 1) throw new TypeError('Failed to fetch')
      return json(200, { ok: true }, 'application/json')
    }) as typeof fetch
    await expect(request('/api/health', { fetchImpl, sleep: noSleep })).resolves.toEqual({ ok: true })
    expect(calls).toBe(2)
  })

  it('does not retry a POST (it may not be safe to repeat)', async () => {
    let calls = 0
    const fetchImpl = (async () => {
      calls += 1
      return json(503, { title: 'Service unavailable', status: 503, detail: 'queue down' })
    }) as typeof fetch
    const err = await request('/api/lca/jobs', { method: 'POST', body: {}, fetchImpl, sleep: noSleep }).catch((e) => e)
    expect(err).toBeInstanceOf(ApiError)
    expect((err as ApiError).status).toBe(503)
    expect(calls).toBe(1)
  })

  it('gives up after its retries with a network problem a person can act on', async () => {
    const fetchImpl = (async () => {
      throw new TypeError('Failed to fetch')
    }) as typeof fetch
    const err = (await request('/api/health', { fetchImpl, sleep: noSleep, retries: 1 }).catch((e) => e)) as ApiError
    expect(err.problem.code).toBe('network')
    expect(err.problem.detail).toMatch(/server is running/)
  })

  it('sends JSON bodies with a content type', async () => {
    let seen: RequestInit | undefined
    const fetchImpl = (async (_url: string, init?: RequestInit) => {
      seen = init
      return json(202, { id: 'x' }, 'application/json')
    }) as typeof fetch
    await request('/api/lca/jobs', { method: 'POST', body: { kind: 'demo' }, fetchImpl })
    expect(seen?.body).toBe('{"kind":"demo"}')
    expect((seen?.headers as Record<string, string>)['Content-Type']).toBe('application/json')
  })
})

describe('flattenErrors', () => {
  it('turns nested field errors into readable lines', () => {
    expect(flattenErrors({ params: { limit: ['Must be at least 2.'] }, kind: ['Missing data.'] })).toEqual([
      'params.limit: Must be at least 2.',
      'kind: Missing data.',
    ])
    expect(flattenErrors(undefined)).toEqual([])
  })
})

describe('one guard and one text for errors', () => {
  it('keeps the server problem and words anything else plainly', () => {
    const server = new ApiError({ title: 'Invalid request', status: 422, detail: 'give the quad size grid_cm' })
    expect(isApiError(server)).toBe(true)
    expect(toApiError(server)).toBe(server)
    expect(errorText(server)).toBe('give the quad size grid_cm')
    const bug = toApiError(new TypeError('x is undefined'))
    expect(isApiError(new TypeError('x'))).toBe(false)
    expect(bug.status).toBe(0)
    expect(errorText(bug)).toContain('x is undefined')
    expect(errorText(new ApiError({ title: 'Not found', status: 404 }))).toBe('Not found')
  })
})
