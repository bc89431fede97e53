import { request, uploadFile } from '@/common/api-client'
import type { components } from '@/common/api-types'
import type { JobView } from '@/common/job-state'

/** Lengths mm, angles degrees, masses g; frames are 4×4 row-major, z up (backend/ecofab/hacks/schemas.py). */
type Schemas = components['schemas']
export type Part = Schemas['Part']
export type Primitive = Schemas['Primitive']
export type GalleryEntry = Schemas['GalleryEntry']
export type ProgramCheck = Schemas['ProgramCheck']
export type Diagnostic = Schemas['Diagnostic']
export type SolveResult = Schemas['SolveResult']
export type SearchResult = Schemas['SearchResult']
export type PartPose = Schemas['PartPose']

export const listParts = () => request<Part[]>('/api/hacks/parts')
export const listGallery = () => request<GalleryEntry[]>('/api/hacks/gallery')
export const getConnectivity = () => request<Schemas['Connectivity']>('/api/hacks/connectivity')
export type HackDesign = Schemas['HackDesign']
export type HackDesignSummary = Schemas['HackDesignSummary']
/** A user's own part as written in a JSON file (the library's shape: name, mass_mm3, com, prims…). */
export type UserPart = Schemas['UserPart']

/** A family's free names bound to one variant's values (a search result previewed). */
export type Bindings = Record<string, string | number>

export const checkProgram = (program: string, parts: UserPart[] = [], signal?: AbortSignal, bindings: Bindings = {}) =>
  request<ProgramCheck>('/api/hacks/programs', { method: 'POST', body: { program, parts, bindings }, signal })
export const startSolve = (program: string, parts: UserPart[] = [], bindings: Bindings = {}) =>
  request<JobView>('/api/hacks/solves', { method: 'POST', body: { program, parts, bindings } })
export const startSearch = (program: string, parameters: Record<string, (string | number)[]>,
  owned: Record<string, number>) =>
  request<JobView>('/api/hacks/searches', { method: 'POST', body: { program, parameters, owned } })
export type ObjectMesh = Schemas['ObjectMesh']
/** A mesh file of one's own object simplified to the display mesh its part carries (``mesh``); nothing stored. */
export const simplifyObjectMesh = (file: File, unit: string, onProgress: (f: number) => void = () => {}) =>
  uploadFile<ObjectMesh>('/api/hacks/object-meshes', file, onProgress, 'file', { unit })
export const checkUserParts = (parts: UserPart[]) =>
  request<Part[]>('/api/hacks/user-parts', { method: 'POST', body: { parts } })
export const listDesigns = () => request<HackDesignSummary[]>('/api/hacks/designs')
export const getDesign = (id: string) => request<HackDesign>(`/api/hacks/designs/${id}`)
export const createDesign = (d: { name: string; program: string; owned: Record<string, number>; parts: UserPart[] }) =>
  request<HackDesign>('/api/hacks/designs', { method: 'POST', body: d })
export const saveDesign = (id: string, d: { version: number; name: string; program: string;
  owned: Record<string, number>; parts: UserPart[] }) =>
  request<HackDesign>(`/api/hacks/designs/${id}`, { method: 'PUT', body: d })
export const sceneUrl = (jobId: string) => `/api/hacks/solves/${jobId}/scene.glb`
export const partMeshUrl = (name: string) => `/api/hacks/parts/${encodeURIComponent(name)}/mesh.glb`
/** The build sheet of a solved answer: parts list, numbered assembly steps with pictures, positions to set, what to
 * fix (PDF, drawn server-side from the same meshes). */
export const sheetUrl = (jobId: string) => `/api/hacks/solves/${jobId}/sheet.pdf`
