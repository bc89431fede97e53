import { request, uploadFile } from '@/common/api-client'
import type { components } from '@/common/api-types'
import type { JobView } from '@/common/job-state'

/** Lengths mm, areas mm², carbon footprints kg CO2e as [low, central, high]. */
export type Interval = [number, number, number]

// The resources as the API defines them (backend/ecofab/lca/schemas.py → OpenAPI → api-types.ts, make api-types)
type Schemas = components['schemas']
export type Component = Schemas['Component']
export type LciPart = Schemas['LciPart']
export type Footprint = Schemas['Footprint']
export type Design = Schemas['Design']
export type RuleEntry = Schemas['RuleEntry']
/** A rule as the page sends it (the server fills in the id, the comparator and the note if left out). */
export type Rule = Schemas['Rule']
export type ChosenEdge = Schemas['ChosenEdge']
export type Direction = Schemas['Direction']
export type Explanation = Schemas['Explanation']
export type Result = Schemas['Result']
export type Comparison = Schemas['Comparison']
export type ComparisonSummary = Schemas['ComparisonSummary']
/** What "settle this" opens: the part editor (or the board edit) with these fields, or the rule editor. */
export type SettleAction = Schemas['SettleAction']
export type PartRow = Schemas['PartRow']
export type RuleTarget = Schemas['RuleTarget']
export type NormalisedRule = Schemas['NormalisedRule']
export type WhereToCut = Schemas['WhereToCut']
export type SideCounts = Schemas['SideCounts']
/** The design edit's fields (PATCH designs/<id>): a BOM's board size, any design's copper layers. */
export const BOARD_FIELDS = ['board_width_mm', 'board_height_mm', 'layers'] as const
export type BoardChanges = { board_width_mm?: number; board_height_mm?: number; layers?: number }

export const uploadDesign = (file: File, onProgress: (f: number) => void, board?: Record<string, string>) =>
  uploadFile<Design>('/api/lca/designs', file, onProgress, 'file', board ?? {})
export const getDesign = (id: string) => request<Design>(`/api/lca/designs/${id}`)
export const editPart = (id: string, ref: string, changes: Record<string, number | string | null>) =>
  request<Design>(`/api/lca/designs/${id}/parts/${encodeURIComponent(ref)}`, { method: 'PATCH', body: changes })
/** Set a BOM's board size and/or a design's layers; the version guards against an edit made in another tab. */
export const editDesign = (id: string, changes: BoardChanges & { version: number }) =>
  request<Design>(`/api/lca/designs/${id}`, { method: 'PATCH', body: changes })
export const listComparisons = () => request<ComparisonSummary[]>('/api/lca/comparisons')
/** A new comparison; with no tolerance given the server's default applies (the page keeps no copy of it). */
export const createComparison = (a: string, b: string, claim: string, tolerance?: number) =>
  request<Comparison>('/api/lca/comparisons', {
    method: 'POST',
    body: { design_a: a, design_b: b, claim, ...(tolerance === undefined ? {} : { tolerance }) },
  })
export const getComparison = (id: string) => request<Comparison>(`/api/lca/comparisons/${id}`)
/** Change the claim and/or the tolerance of the comparison at the version the page shows (409 if it changed). */
export const editComparison = (id: string, changes: { claim?: string; tolerance?: number; version: number }) =>
  request<Comparison>(`/api/lca/comparisons/${id}`, { method: 'PATCH', body: changes })
export const runComparison = (id: string) => request<JobView>(`/api/lca/comparisons/${id}/run`, { method: 'POST' })
export const addRule = (id: string, rule: Rule) =>
  request<Comparison>(`/api/lca/comparisons/${id}/rules`, { method: 'POST', body: rule })
export const updateRule = (id: string, ruleId: string, rule: Rule) =>
  request<Comparison>(`/api/lca/comparisons/${id}/rules/${ruleId}`, { method: 'PUT', body: rule })
export const deleteRule = (id: string, ruleId: string) =>
  request<Comparison>(`/api/lca/comparisons/${id}/rules/${ruleId}`, { method: 'DELETE' })
export const exportJsonUrl = (id: string) => `/api/lca/comparisons/${id}/export.json`
export const reportPdfUrl = (id: string) => `/api/lca/comparisons/${id}/report.pdf`

export const kg = (v: number) => (v >= 1 ? `${v.toFixed(2)} kg` : `${(v * 1000).toFixed(v < 0.01 ? 2 : 1)} g`)
/** A footprint interval as "central (low–high)". */
export const kgRange = (cf: readonly number[] | null | undefined) =>
  cf ? `${kg(cf[1])} (${kg(cf[0])}–${kg(cf[2])})` : 'unknown'

/** The direction the verdict rests on (or the one asked), whose matching the page shows. */
export const shownDirection = (result: Result) =>
  result.verdict === 'B>A' ? result.b_over_a : (result.a_over_b ?? result.b_over_a)

/** How each part of one side was matched in a direction ("why it is covered"), or undefined. */
export function matchReasons(result: Result, side: 'a' | 'b'): Map<string, string> {
  const out = new Map<string, string>()
  for (const c of result.cancelled) {
    const mine = side === 'a' ? c.a : c.b
    const other = side === 'a' ? c.b : c.a
    out.set(mine, `cancelled with ${other}: ${c.heuristic} (${c.reason})`)
  }
  const dir = shownDirection(result)
  if (!dir) return out
  const bigger = dir.x === 'A' ? 'a' : 'b'
  for (const e of dir.chosen_edges) {
    const mine = side === bigger ? e.x : e.y
    const other = side === bigger ? e.y : e.x
    for (const p of mine) out.set(p, `${e.label} with ${other.join(' + ')}: ${e.reason}`)
  }
  const cfMine = side === bigger ? dir.cf_x : dir.cf_y
  for (const p of cfMine) out.set(p, 'in the carbon-footprint sum')
  return out
}

/** A line of the rule builder: one part, or same-name parts picked by quantity; a pool is one part of many pieces. */
export type RuleGroup = { name: string; ids: string[]; cls: string; pooled: boolean; pieces: number }

/**
 * Group parts by name for the rule builder: same-name parts are picked by quantity. Takes the result's rule
 * targets (what cancellation left, pools included) or, before a result, the design's LCI parts.
 */
export function groupByName(
  parts: { id?: string; part?: string; name: string; kind: string; cls: string; pooled?: boolean; quantity?: number }[],
): RuleGroup[] {
  const groups = new Map<string, RuleGroup>()
  for (const p of parts) {
    const id = p.part ?? p.id ?? ''
    // a part number groups identical parts; "-" or "10k" would lump unrelated parts, so those stay single
    const meaningful = p.kind === 'component' && /[A-Za-z]/.test(p.name) && /[A-Za-z0-9]{4,}/.test(p.name)
    const key = meaningful ? p.name : id
    const g = groups.get(key) ?? { name: key, ids: [], cls: p.cls, pooled: p.pooled ?? p.kind === 'nonics', pieces: 0 }
    g.ids.push(id)
    g.pieces += p.quantity ?? 1
    groups.set(key, g)
  }
  return [...groups.values()]
}

/** The group (its builder line) a part id belongs to. */
export const groupOf = (groups: RuleGroup[], part: string) => groups.find((g) => g.ids.includes(part))
