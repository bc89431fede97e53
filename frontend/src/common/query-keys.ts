/**
 * Every query key of every tool, from one factory: a mutation invalidates exactly what it changed, and two parts
 * of a page that read the same resource share one cache entry (bulletproof-react's ``queryOptions`` owners).
 */
export type ToolKey = 'knit' | 'hacks' | 'lca' | 'scraps'

export const queryKeys = {
  /** everything of one tool */
  tool: (tool: ToolKey) => [tool] as const,
  /** the signed-in person's saved designs of a tool (the "My designs…" list) */
  designs: (tool: ToolKey) => [tool, 'designs'] as const,
  /** one saved design */
  design: (tool: ToolKey, id: string) => [tool, 'designs', id] as const,
  /** a tool's fixed reference data (vocabulary, parts, gallery, …): fetched once per page */
  reference: (tool: ToolKey, what: string) => [tool, what] as const,
  /** a stored resource of a tool by its id (a layout, a mesh, …) */
  resource: (tool: ToolKey, what: string, id: string | null) => [tool, what, id] as const,
  /** the server's OpenAPI document: the bounds and defaults its schemas publish */
  openapi: () => ['openapi'] as const,
}
