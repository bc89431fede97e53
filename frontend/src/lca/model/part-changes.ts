/** The attributes of a part the page edits, with their labels (the API's PartEdit fields). */
export const EDITABLE = [
  ['die_area_mm2', 'die area (mm²)'],
  ['node_nm', 'process node (nm)'],
  ['core', 'core'],
  ['mass_g', 'mass (g)'],
  ['carbon_kg', 'known footprint (kg CO2e)'],
] as const

export type PartChanges = Record<string, number | string | null>

/**
 * What the user changed, and only that: a value left as it was (inferred or given) is not sent, so an inferred
 * value the user did not touch stays inferred. An emptied field clears the value. Throws on a non-number.
 */
export function changedFields(initial: Record<string, string>, draft: Record<string, string>): PartChanges {
  const out: PartChanges = {}
  for (const [key, name] of EDITABLE) {
    const before = (initial[key] ?? '').trim()
    const now = (draft[key] ?? '').trim()
    if (now === before) continue
    if (now === '') out[key] = null
    else if (key === 'core') out[key] = now
    else {
      const v = Number(now)
      if (!Number.isFinite(v)) throw new Error(`${name}: “${now}” is not a number`)
      out[key] = v
    }
  }
  return out
}
