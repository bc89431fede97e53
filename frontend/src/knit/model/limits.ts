/**
 * A number field checked where it is typed, against the bounds the server validates with (read from its OpenAPI
 * document, the one definition the schemas publish), and the server's own field errors shown next to their field.
 */

export interface Bounds {
  min?: number
  max?: number
}

/** ``minimum``/``maximum`` of ``schema.field`` in an OpenAPI document (none when the document does not say). */
export function boundsFrom(doc: unknown, schema: string, field: string): Bounds {
  const prop = (doc as { components?: { schemas?: Record<string, { properties?: Record<string, unknown> }> } })
    ?.components?.schemas?.[schema]?.properties?.[field] as { minimum?: unknown; maximum?: unknown } | undefined
  const out: Bounds = {}
  if (typeof prop?.minimum === 'number') out.min = prop.minimum
  if (typeof prop?.maximum === 'number') out.max = prop.maximum
  return out
}

/**
 * What is wrong with ``raw`` as the field ``label`` (its label's words, e.g. "The stitch-patch size"), in
 * ``unit``; null when it is a number within the bounds. Without bounds a length must still be above 0.
 */
export function numberProblem(raw: string, bounds: Bounds, label: string, unit: string): string | null {
  const text = raw.trim()
  const v = Number(text)
  const range = bounds.min !== undefined && bounds.max !== undefined
    ? `from ${fmt(bounds.min)} to ${fmt(bounds.max)} ${unit}`
    : bounds.min !== undefined ? `of at least ${fmt(bounds.min)} ${unit}`
      : bounds.max !== undefined ? `above 0 and at most ${fmt(bounds.max)} ${unit}` : `above 0 ${unit}`
  if (text === '' || !Number.isFinite(v)) return `${label} must be a number ${range}.`
  const low = bounds.min !== undefined ? v < bounds.min : v <= 0
  if (low || (bounds.max !== undefined && v > bounds.max)) return `${label} must be ${range}; ${text} is not.`
  return null
}

const fmt = (v: number) => v.toLocaleString('en', { maximumFractionDigits: 6 })

/** The server's message for one field of a refused request (problem+json ``errors``), or null. */
export function serverFieldError(problemErrors: unknown, field: string): string | null {
  const e = (problemErrors as Record<string, unknown> | undefined)?.[field]
  if (typeof e === 'string') return e
  if (Array.isArray(e)) return e.filter((x) => typeof x === 'string').join(' ') || null
  return null
}
