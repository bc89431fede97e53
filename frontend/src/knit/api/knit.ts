import { request, uploadFile } from '@/common/api-client'
import type { components } from '@/common/api-types'
import type { JobView } from '@/common/job-state'

/** Lengths cm; the schemas are backend/ecofab/knit/schemas.py. */
type Schemas = components['schemas']
export type MeshSummary = Schemas['MeshSummary']
export type MeshGeometry = Schemas['MeshGeometry']
export type Vocabulary = Schemas['Vocabulary']
export type RuleEntry = Schemas['KnitRuleEntry']
export type KnitFixtureEntry = Schemas['KnitFixtureEntry']
export type RulesCheck = Schemas['RulesCheck']
/** A stored layout (the grid map, quads and patches); a layout job's result names it (LayoutJobResult). */
export type KnitLayout = Schemas['KnitLayout']
export type LayoutJobResult = Schemas['LayoutJobResult']
export type DesignResult = Schemas['DesignResult']
export type LayoutSide = Schemas['LayoutSide']
export type PatternResult = Schemas['PatternResult']
export type Materials = Schemas['MaterialsView']
export type SizeView = Schemas['SizeView']
export type TemplateResult = Schemas['TemplateResult']
/** A saved design, its rules document and labels as this page writes them (the schema says only "an object"). */
export type KnitDesign = Omit<Schemas['KnitDesign'], 'annotations' | 'labels'> & { annotations: Annotations; labels: Labels }
/** A shape of the list, made a mesh, with the composition it is meant for. */
export type FixtureMesh = Omit<Schemas['FixtureMeshResult'], 'annotations'> & { annotations: Annotations }
export type KnitDesignSummary = Schemas['KnitDesignSummary']

/** A placed composition rule, a stroke or seam drawn on the surface, a symmetry plane (the rules document). */
export interface PlacedRule {
  rule: string
  at: number[]
  spread_cm?: number
  axis?: number[]
}
export interface Stroke {
  points: number[][]
  direction: 'course' | 'wale'
  hard?: boolean
}
export interface SeamLine {
  points: number[][]
  closed: boolean
}
export interface Annotations {
  grid_cm?: number
  rules: PlacedRule[]
  strokes?: Stroke[]
  seams?: SeamLine[]
  features?: { points: number[][]; closed: boolean; seam?: boolean }[]
  symmetry?: { point: number[]; normal: number[] } | null
}

/** The labels of a layout (every one optional): what the labelling check and the pattern take. */
export interface PatchLabel {
  patch: number
  orientation?: 'N' | 'E' | 'S' | 'W'
  shaping?: 'none' | 'incdec' | 'short-rows'
  lean?: 'even' | 'left' | 'right'
  texture?: string
}
export interface Labels {
  patches?: PatchLabel[]
  seams?: { side: number; seam: boolean }[]
  equal_counts?: number[][]
  textures?: Record<string, string[]>
}

export const getVocabulary = () => request<Vocabulary>('/api/knit/vocabulary')
export const createFixtureMesh = (name: string) =>
  request<FixtureMesh>('/api/knit/fixture-meshes', { method: 'POST', body: { name } })
export const uploadMesh = (file: File, scale: number, onProgress: (f: number) => void = () => {}) =>
  uploadFile<MeshSummary>('/api/knit/meshes', file, onProgress, 'file', { scale: String(scale) })
export const getMesh = (id: string) => request<MeshSummary>(`/api/knit/meshes/${id}`)
export const getMeshGeometry = (id: string) => request<MeshGeometry>(`/api/knit/meshes/${id}/surface`)
export const checkRules = (meshId: string, a: Annotations, signal?: AbortSignal) =>
  request<RulesCheck>(`/api/knit/meshes/${meshId}/rules/check`, { method: 'POST', body: a, signal })
export const startLayout = (meshId: string, a: Annotations, gridCm: number) =>
  request<JobView>('/api/knit/layouts', { method: 'POST', body: { ...a, mesh_id: meshId, grid_cm: gridCm } })
export const startTemplate = (meshIds: string[], a: Annotations, gridCm: number) =>
  request<JobView>('/api/knit/templates', { method: 'POST', body: { ...a, mesh_ids: meshIds, grid_cm: gridCm } })
export const getLayout = (id: string) => request<KnitLayout>(`/api/knit/layouts/${id}`)
export const checkDesign = (layoutId: string, labels: Labels, complete: boolean, signal?: AbortSignal) =>
  request<DesignResult>('/api/knit/designs', { method: 'POST', body: { layout_id: layoutId, labels, complete }, signal })
/** ``sizes``: graded sizes, each one's largest circumference in cm (null: the shape's own size only). */
export const startPattern = (layoutId: string, labels: Labels, gauge: string, metresPer100g: number, sizes: number[] | null) =>
  request<JobView>('/api/knit/patterns', {
    method: 'POST',
    body: { layout_id: layoutId, labels, gauge, metres_per_100g: metresPer100g, ...(sizes ? { sizes } : {}) },
  })
export const pdfUrl = (job: string) => `/api/knit/patterns/${job}/instructions.pdf`
export const schematicUrl = (job: string, size?: number) =>
  size === undefined ? `/api/knit/patterns/${job}/schematic.svg` : `/api/knit/patterns/${job}/sizes/${size}/schematic.svg`
export const chartUrl = (job: string, run: number) => `/api/knit/patterns/${job}/charts/${run}.svg`
export const knitoutUrl = (job: string, run: number) => `/api/knit/patterns/${job}/knitout/${run}.k`

type DesignFields = Omit<Schemas['KnitDesignBody'], 'annotations' | 'labels'> & { annotations: Annotations; labels: Labels }
export const listSavedDesigns = () => request<KnitDesignSummary[]>('/api/knit/saved-designs')
export const getSavedDesign = (id: string) => request<KnitDesign>(`/api/knit/saved-designs/${id}`)
export const createSavedDesign = (d: DesignFields) =>
  request<KnitDesign>('/api/knit/saved-designs', { method: 'POST', body: d })
export const saveSavedDesign = (id: string, version: number, d: DesignFields) =>
  request<KnitDesign>(`/api/knit/saved-designs/${id}`, { method: 'PUT', body: { ...d, version } })
