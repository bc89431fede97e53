import { request, uploadFile } from '@/common/api-client'
import type { JobView } from '@/common/job-state'

/** Lengths mm, areas mm², carbon footprints kg CO2e as [low, central, high]. */
export type Interval = [number, number, number]

export interface Component {
  ref: string
  value: string
  package: string
  package_norm: string
  pad_count: number
  body_mm: [number, number] | null
  mpn: string
  manufacturer: string
  layer: string
  x_mm: number | null
  y_mm: number | null
  rotation_deg: number
  cls: string
  excluded: string
  attrs: Record<string, number | string>
  inferred: string[]
  sources: Record<string, string>
}

export interface LciPart {
  id: string
  kind: 'board' | 'nonics' | 'component'
  name: string
  cls: string
  attrs: Record<string, number | string>
  inferred: string[]
  cf_kg: Interval | null
  derivation: string
  package_norm: string
  passives: Record<string, number>
  missing: string[]
}

export interface Footprint {
  total_kg: Interval
  by_category_kg: Record<'board' | 'ics' | 'passives' | 'other', Interval>
  partial: string[]
  factors_version: string
}

export interface Design {
  id: string
  version: number
  name: string
  source_format: string
  board: { width_mm: number; height_mm: number; area_mm2: number; copper_layers: number; thickness_mm: number | null; outline: [number, number][][]; notes: string[] }
  components: Component[]
  warnings: string[]
  counts_by_class: Record<string, number>
  lci: LciPart[]
  footprint: Footprint
}

export interface RuleEntry {
  part?: string
  name?: string
  quantity?: number
}

export interface Rule {
  id?: string
  a: RuleEntry[]
  b: RuleEntry[]
  op: '>=' | '<=' | '='
  note?: string
}

export interface ChosenEdge {
  label: string
  x: string[]
  y: string[]
  reason: string
}

export interface Direction {
  x: 'A' | 'B'
  covered: string[]
  unmatched_y: string[]
  unmatched_x: string[]
  chosen_edges: ChosenEdge[]
  cf_x: string[]
  cf_y: string[]
  proven: boolean
}

export interface Explanation {
  part: string
  name: string
  cls: string
  why: string[]
  what_would_settle_it: string[]
}

export interface Result {
  verdict: 'A>B' | 'B>A' | 'equal' | 'undecided'
  sentence: string
  claim: string
  a_over_b: Direction | null
  b_over_a: Direction | null
  cancelled: { a: string; b: string; heuristic: string; reason: string }[]
  edges: { a: string; b: string; direction: string; heuristic: string; reason: string }[]
  conflicts: { a: string; b: string }[]
  explanations: { a_over_b: Explanation[]; b_over_a: Explanation[] }
  coverage_b: number
  coverage_a: number
  unmatched_a: string[]
  unmatched_b: string[]
  seconds: number
  solver: string
  rules: { id: string; op: string; a: string[]; b: string[]; note: string }[]
}

export interface Comparison {
  id: string
  version: number
  design_a: string
  design_b: string
  claim: 'A>B' | 'B>A' | 'both'
  rules: (Rule & { id: string })[]
  result: Result | null
  stale: boolean
  job?: JobView
}

export interface ComparisonSummary {
  id: string
  design_a: string
  design_b: string
  claim: string
  verdict: string | null
  stale: boolean
  updated_at: string
}

export const uploadDesign = (file: File, onProgress: (f: number) => void, board?: Record<string, string>) =>
  uploadFile<Design>('/api/lca/designs', file, onProgress, 'file', board ?? {})
export const getDesign = (id: string) => request<Design>(`/api/lca/designs/${id}`)
export const editPart = (id: string, ref: string, changes: Record<string, number | string | null>) =>
  request<Design>(`/api/lca/designs/${id}/parts/${encodeURIComponent(ref)}`, { method: 'PATCH', body: changes })
export const listComparisons = () => request<ComparisonSummary[]>('/api/lca/comparisons')
export const createComparison = (a: string, b: string, claim: string) =>
  request<Comparison>('/api/lca/comparisons', { method: 'POST', body: { design_a: a, design_b: b, claim } })
export const getComparison = (id: string) => request<Comparison>(`/api/lca/comparisons/${id}`)
export const setClaim = (id: string, claim: string) =>
  request<Comparison>(`/api/lca/comparisons/${id}`, { method: 'PATCH', body: { claim } })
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

/** How each part of one side was matched in a direction ("why it is covered"), or undefined. */
export function matchReasons(result: Result, side: 'a' | 'b'): Map<string, string> {
  const out = new Map<string, string>()
  for (const c of result.cancelled) {
    const mine = side === 'a' ? c.a : c.b
    const other = side === 'a' ? c.b : c.a
    out.set(mine, `cancelled with ${other}: ${c.heuristic} (${c.reason})`)
  }
  const dir = result.verdict === 'B>A' ? result.b_over_a : (result.a_over_b ?? result.b_over_a)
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

/** Group parts by name for the rule builder: same-name parts are picked by quantity. */
export function groupByName(parts: LciPart[]): { name: string; ids: string[]; cls: string }[] {
  const groups = new Map<string, { name: string; ids: string[]; cls: string }>()
  for (const p of parts) {
    // a part number groups identical parts; "-" or "10k" would lump unrelated parts, so those stay single
    const meaningful = p.kind === 'component' && /[A-Za-z]/.test(p.name) && /[A-Za-z0-9]{4,}/.test(p.name)
    const key = meaningful ? p.name : p.id
    const g = groups.get(key) ?? { name: key, ids: [], cls: p.cls }
    g.ids.push(p.id)
    groups.set(key, g)
  }
  return [...groups.values()]
}
