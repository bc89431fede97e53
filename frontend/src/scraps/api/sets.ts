import { api, request, uploadFile } from '@/common/api-client'
import type { components } from '@/common/api-types'

// The resources as the API defines them (backend/ecofab/scraps/schemas.py → OpenAPI → api-types.ts)
type Schemas = components['schemas']
export type ScrapSource = Schemas['PhotoSource']
export type Scrap = Schemas['SetScrap']
export type ScrapSet = Schemas['Set']
export type SetSummary = Schemas['SetSummary']
/** A photo upload's answer: an add result that has its photo. */
export type PhotoResult = Schemas['AddResult'] & { photo: Schemas['PhotoView'] }

export const listSets = () => api.get<SetSummary[]>('/api/scraps/sets')
export const getSet = (id: string) => api.get<ScrapSet>(`/api/scraps/sets/${id}`)
export const createSet = (name: string) => api.post<ScrapSet>('/api/scraps/sets', { name })
export const deleteScrap = (setId: string, scrapId: string) =>
  api.del<ScrapSet>(`/api/scraps/sets/${setId}/scraps/${scrapId}`)

export const uploadPhoto = (setId: string, file: File, onProgress: (f: number) => void) =>
  uploadFile<PhotoResult>(`/api/scraps/sets/${setId}/photos`, file, onProgress)
export const uploadCsv = (setId: string, file: File, onProgress: (f: number) => void) =>
  uploadFile<{ set: ScrapSet; added: string[] }>(`/api/scraps/sets/${setId}/csv`, file, onProgress)
export const uploadImage = (setId: string, file: File, ppi: number, onProgress: (f: number) => void) =>
  uploadFile<{ set: ScrapSet; added: string[] }>(`/api/scraps/sets/${setId}/images`, file, onProgress, 'file', {
    pixels_per_inch: String(ppi),
  })

export const scrapImageUrl = (setId: string, scrapId: string) => `/api/scraps/sets/${setId}/scraps/${scrapId}/image`

export type Photo = Schemas['PhotoView']
export type Point = [number, number]
export const photoUrl = (setId: string, photoId: string) => `/api/scraps/sets/${setId}/photos/${photoId}`
/** Correct a photo's scale (null: back to the one its target gave); every scrap of it is measured again. */
export const setPhotoScale = (set: ScrapSet, photoId: string, ppi: number | null) =>
  request<ScrapSet>(`/api/scraps/sets/${set.id}/photos/${photoId}/calibration`, {
    method: 'PUT',
    body: { pixels_per_inch: ppi, version: set.version },
  })
/** A scrap the extraction missed, by its outline (corners in photo pixels). */
export const addOutline = (setId: string, photoId: string, polygon: Point[], name?: string) =>
  api.post<{ set: ScrapSet; added: string[] }>(`/api/scraps/sets/${setId}/photos/${photoId}/scraps`, {
    polygon,
    ...(name ? { name } : {}),
  })

/** How the page writes lengths: inches or centimetres (the API's lengths are inches; the server's default unit is
 * ``limits.default_units``). The choice is kept in this browser. */
export type Units = 'in' | 'cm'
const UNITS_KEY = 'scraps-units'
let shown: Units = (() => {
  try {
    return localStorage.getItem(UNITS_KEY) === 'cm' ? 'cm' : 'in'
  } catch {
    return 'in'
  }
})()
export const displayUnits = (): Units => shown
export function setDisplayUnits(u: Units) {
  shown = u
  try {
    localStorage.setItem(UNITS_KEY, u)
  } catch {
    // private mode: the choice lasts for this page only
  }
}
/** A length given in inches, as the chosen unit's ruler reads it: 3 3/8", or 8.5 cm (to the half centimetre). */
export function len(value: number, units: Units = shown): string {
  if (units === 'in') return inches(value)
  return `${Math.round(value * 2.54 * 2) / 2} cm`
}

/** Inches as a sewist reads them, to the nearest 1/8: 3 3/8". */
export function inches(value: number): string {
  const eighths = Math.round(value * 8)
  const whole = Math.floor(eighths / 8)
  let num = eighths % 8
  let den = 8
  while (num && num % 2 === 0) {
    num /= 2
    den /= 2
  }
  if (!num) return `${whole}"`
  return whole ? `${whole} ${num}/${den}"` : `${num}/${den}"`
}

export const rgbCss = ([r, g, b]: readonly number[]) =>
  `rgb(${Math.round(r * 255)}, ${Math.round(g * 255)}, ${Math.round(b * 255)})`

export interface AutoBinRequest {
  criterion: 'tone' | 'brightness' | 'colour'
  colour_mode: 'dominant' | 'average'
  n_bins: number | null
}

export const autoBin = (setId: string, body: AutoBinRequest) =>
  api.post<ScrapSet>(`/api/scraps/sets/${setId}/bins/auto`, body)

// an edit names the version it was made for: a set (or scrap) changed since, in another tab, is a 409 rather than
// silently overwritten
export const putBins = (set: ScrapSet, bins: Record<string, string[]>, metaBins: Record<string, string[]>) =>
  request<ScrapSet>(`/api/scraps/sets/${set.id}/bins`, {
    method: 'PUT',
    body: { bins, meta_bins: metaBins, version: set.version },
  })

/** Move one scrap into ``target`` (or out of every bin when ``target`` is null). */
export function moveScrap(bins: Record<string, string[]>, scrapId: string, target: string | null) {
  const out: Record<string, string[]> = {}
  for (const [name, ids] of Object.entries(bins)) out[name] = ids.filter((id) => id !== scrapId)
  if (target !== null) out[target] = [...(out[target] ?? []), scrapId]
  return out
}

/** Rename a bin, keeping its place, and follow the rename in the meta-bins. */
export function renameBin(
  bins: Record<string, string[]>,
  metaBins: Record<string, string[]>,
  from: string,
  to: string,
): [Record<string, string[]>, Record<string, string[]>] {
  const nb = Object.fromEntries(Object.entries(bins).map(([k, v]) => [k === from ? to : k, v]))
  const nm = Object.fromEntries(Object.entries(metaBins).map(([k, v]) => [k, v.map((b) => (b === from ? to : b))]))
  return [nb, nm]
}

/** Edit one scrap of ``set``, for the scrap's version in it (edits of other scraps meanwhile do not conflict). */
export const editScrap = (
  set: ScrapSet,
  scrapId: string,
  changes: { name?: string; directional?: boolean; polygon?: [number, number][] },
) =>
  request<ScrapSet>(`/api/scraps/sets/${set.id}/scraps/${scrapId}`, {
    method: 'PATCH',
    body: { ...changes, version: set.scraps.find((s) => s.id === scrapId)?.version },
  })
