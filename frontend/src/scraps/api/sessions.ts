import { request } from '@/common/api-client'
import type { JobView } from '@/common/job-state'
import type { components } from '@/common/api-types'

/** Sizes are inches throughout; areas in². */

export type Strategy = 'log-cabin' | 'courthouse-steps' | 'rail-fence'

// The resources as the API defines them (backend/ecofab/scraps/schemas.py → OpenAPI → api-types.ts)
type Schemas = components['schemas']
export type Piece = Schemas['Piece']
export type PlacedPiece = Schemas['PlacedView']
export type InventoryScrap = Schemas['Scrap']
export type Metrics = Schemas['MetricsView']
export type Target = Schemas['TargetView']
export type Session = Schemas['Session']
export type SessionSummary = Schemas['SessionSummary']
export type StripOption = Schemas['OptionView']
export type OptionsResult = Schemas['OptionsResult']

export type DesignLimits = Schemas['LimitsView']
export const getLimits = () => request<DesignLimits>('/api/scraps/limits')

export interface OptionFilters {
  thickness_min_in: number | null
  thickness_max_in: number | null
  fabric_count_min: number | null
  fabric_count_max: number | null
  bins: string[]
  required_scrap_ids: string[]
  rank_by: 'waste' | 'colour' | 'tone' | 'brightness'
  descending: boolean
}

export const defaultFilters: OptionFilters = {
  thickness_min_in: null,
  thickness_max_in: null,
  fabric_count_min: null,
  fabric_count_max: null,
  bins: [],
  required_scrap_ids: [],
  rank_by: 'waste',
  descending: false,
}

const base = (id: string) => `/api/scraps/sessions/${id}`

export const listSessions = (setId: string) =>
  request<SessionSummary[]>(`/api/scraps/sessions?set_id=${encodeURIComponent(setId)}`)
export interface Allowances {
  seam_allowance_in: number
  threshold_in: number
}
export const createSession = (
  setId: string,
  strategy: Strategy,
  startLengthIn: number,
  allowances: Allowances,
  units: 'in' | 'cm' = 'in',
) =>
  request<Session>('/api/scraps/sessions', {
    method: 'POST',
    body: { set_id: setId, strategy, start_length_in: startLengthIn, ...allowances, units },
  })
/** The automatic Rail Fence from several start lengths on a set, as a job (202): which complete the block. */
export const requestRailFenceLengths = (setId: string, allowances: Allowances) =>
  request<JobView>(`/api/scraps/sets/${setId}/rail-fence-lengths`, { method: 'POST', body: allowances })
export type RailFenceLengths = Schemas['RailFenceLengthsResult']
export type AutoRunResult = Schemas['AutoRunResult']
/** Re-bin an open design: the set's bins as they are now, or bins of its own. */
export const putSessionBins = (
  s: Session,
  body: { from_set: true } | { bins: Record<string, string[]>; meta_bins?: Record<string, string[]> },
) => request<Session>(`${base(s.id)}/bins`, { method: 'PUT', body })

/** A set's bins and meta-bins flattened to scrap ids, as a design keeps them (``ScrapSet.session_bins``). */
export function flatBins(bins: Record<string, string[]>, metaBins: Record<string, string[]>): Record<string, string[]> {
  const flat: Record<string, string[]> = { ...bins }
  for (const [name, members] of Object.entries(metaBins)) flat[name] = members.flatMap((b) => bins[b] ?? [])
  return flat
}

export function sameBins(a: Record<string, string[]>, b: Record<string, string[]>): boolean {
  const key = (x: Record<string, string[]>) =>
    JSON.stringify(Object.keys(x).sort().map((k) => [k, [...x[k]].sort()]))
  return key(a) === key(b)
}

/** The trim allowance of the strips still to come (the fix a side with no option offers). */
export const putTrimAllowance = (s: Session, thresholdIn: number) =>
  request<Session>(`${base(s.id)}/trim-allowance`, { method: 'PUT', body: { threshold_in: thresholdIn } })
export const getSession = (id: string) => request<Session>(base(id))

// every change names the version it was made for: a retried request that had already been applied
// gets a 409 instead of being applied twice
export const placeOption = (s: Session, option: StripOption, order: string[]) =>
  request<Session>(`${base(s.id)}/place`, { method: 'POST', body: { option, order, version: s.version } })
export const undo = (s: Session) => request<Session>(`${base(s.id)}/undo`, { method: 'POST', body: { version: s.version } })
export const redo = (s: Session) => request<Session>(`${base(s.id)}/redo`, { method: 'POST', body: { version: s.version } })
export const putTarget = (s: Session, target: Target) =>
  request<Session>(`${base(s.id)}/target`, { method: 'PUT', body: { ...target, version: s.version } })
export const clearTarget = (s: Session) => request<Session>(`${base(s.id)}/target`, { method: 'DELETE' })

export interface Revision {
  order?: string[]
  turn?: string
  swap?: { out: string; in: string }
}
export const reviseOption = (s: Session, option: StripOption, change: Revision) =>
  request<StripOption>(`${base(s.id)}/revise`, {
    method: 'POST',
    body: { option, ...change, version: s.version },
    retries: 2, // a pure computation: safe to repeat
  })
export const listSwaps = (s: Session, option: StripOption, scrapId: string, bins: string[]) =>
  request<{ scrap_id: string; candidates: { scrap: InventoryScrap; option: StripOption }[] }>(`${base(s.id)}/swaps`, {
    method: 'POST',
    body: { option, scrap_id: scrapId, bins, version: s.version },
    retries: 2,
  })

/** The sewing instructions as data (generated from the InstructionsView schema, as every response type). */
export type Instructions = Schemas['InstructionsView']
export const getInstructions = (id: string, units: 'in' | 'cm') =>
  request<Instructions>(`${base(id)}/instructions?units=${units}`)
export const instructionsPdfUrl = (id: string, units: 'in' | 'cm') => `${base(id)}/instructions.pdf?units=${units}`
export const stepPngUrl = (id: string, step: number, version: number) => `${base(id)}/render.png?step=${step}&v=${version}`

/** Start the strip-options job for the session's next side (202 with the job). */
export const requestOptions = (sessionId: string, f: OptionFilters) =>
  request<JobView>(`${base(sessionId)}/options`, { method: 'POST', body: optionParams(f) })
/** Start the automatic run (least waste at every step) from the session's current state (202 with the job). */
export const requestAuto = (sessionId: string) => request<JobView>(`${base(sessionId)}/auto`, { method: 'POST', body: {} })

/** The body of an options request from the filter controls (empty values left out). */
export function optionParams(f: OptionFilters): Record<string, unknown> {
  // 30 options within a 0.8 s search budget: the list is complete within a second of asking
  const params: Record<string, unknown> = {
    rank_by: f.rank_by,
    descending: f.descending,
    max_options: 30,
    time_budget_s: 0.8,
  }
  for (const key of ['thickness_min_in', 'thickness_max_in', 'fabric_count_min', 'fabric_count_max'] as const) {
    if (f[key] !== null && !Number.isNaN(f[key])) params[key] = f[key]
  }
  if (f.bins.length) params.bins = f.bins
  if (f.required_scrap_ids.length) params.required_scrap_ids = f.required_scrap_ids
  return params
}

/** The scrap an inventory piece was cut from: leftovers are "<original id>~<step>.<k>". */
export const rootScrapId = (id: string) => id.split('~', 1)[0]

/** Move the item at ``from`` to index ``to`` (drag-and-drop reorder). */
export function moveItem<T>(items: readonly T[], from: number, to: number): T[] {
  const out = [...items]
  const [it] = out.splice(from, 1)
  out.splice(Math.max(0, Math.min(out.length, to)), 0, it)
  return out
}

/** Ruler ticks every inch from ``from`` to ``to`` inches (0 is the patchwork's corner; the drawing may
 * start before it when a target overlay is larger), labelled every 1, 2 or 5 in by zoom. */
export function rulerTicks(to: number, pxPerIn: number, from = 0): { at: number; label: string | null }[] {
  const labelEvery = pxPerIn >= 30 ? 1 : pxPerIn >= 12 ? 2 : 5
  const ticks = []
  for (let i = Math.ceil(from - 1e-9); i <= Math.floor(to + 1e-9); i++)
    ticks.push({ at: i, label: i % labelEvery === 0 ? `${i}` : null })
  return ticks
}

export const TARGET_PRESETS: Target[] = [
  { label: 'Pot holder', width_in: 8, height_in: 8 },
  { label: 'Cushion front', width_in: 16, height_in: 16 },
  { label: 'Tote bag panel', width_in: 14, height_in: 16 },
  { label: 'Placemat', width_in: 18, height_in: 12 },
  { label: 'Quilt block', width_in: 12.5, height_in: 12.5 },
]
