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

/** The bounds of a list field: of each item (``items.minimum``/``maximum``) and of its length. */
export interface ListBounds extends Bounds {
  minItems?: number
  maxItems?: number
}

/** A list field's bounds in an OpenAPI document (its items' and its length's). */
export function listBoundsFrom(doc: unknown, schema: string, field: string): ListBounds {
  const prop = (doc as { components?: { schemas?: Record<string, { properties?: Record<string, unknown> }> } })
    ?.components?.schemas?.[schema]?.properties?.[field] as
    { items?: { minimum?: unknown; maximum?: unknown }; minItems?: unknown; maxItems?: unknown } | undefined
  const out: ListBounds = {}
  if (typeof prop?.items?.minimum === 'number') out.min = prop.items.minimum
  if (typeof prop?.items?.maximum === 'number') out.max = prop.items.maximum
  if (typeof prop?.minItems === 'number') out.minItems = prop.minItems
  if (typeof prop?.maxItems === 'number') out.maxItems = prop.maxItems
  return out
}

/**
 * A list of numbers as typed ("50, 54, 58": commas or spaces between), checked as ``numberProblem`` checks each
 * and against the list's length; an empty field is no list (``values`` null) and is no problem.
 */
export function numberListProblem(raw: string, bounds: ListBounds, label: string, unit: string):
  { values: number[] | null; problem: string | null } {
  const parts = raw.split(/[\s,;]+/).filter(Boolean)
  if (parts.length === 0) return { values: null, problem: null }
  for (const part of parts) {
    const p = numberProblem(part, bounds, `Each of ${label.toLowerCase()}`, unit)
    if (p) return { values: null, problem: p }
  }
  const n = parts.length
  if ((bounds.minItems !== undefined && n < bounds.minItems) || (bounds.maxItems !== undefined && n > bounds.maxItems)) {
    const range = bounds.minItems !== undefined && bounds.maxItems !== undefined ? `from ${bounds.minItems} to ${bounds.maxItems}`
      : bounds.minItems !== undefined ? `at least ${bounds.minItems}` : `at most ${bounds.maxItems}`
    return { values: null, problem: `${label} must be ${range} numbers (or none, for one size); ${n} given.` }
  }
  return { values: parts.map(Number), problem: null }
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

/** ``default`` of ``schema.field`` in an OpenAPI document, as the text a field shows ('' when the document does
 * not say): the page starts from the server's defaults, never a copy of them. */
export function defaultFrom(doc: unknown, schema: string, field: string): string {
  const prop = (doc as { components?: { schemas?: Record<string, { properties?: Record<string, unknown> }> } })
    ?.components?.schemas?.[schema]?.properties?.[field] as { default?: unknown } | undefined
  return typeof prop?.default === 'string' || typeof prop?.default === 'number' ? String(prop.default) : ''
}
