export type ToolId = 'lca' | 'knit' | 'hacks' | 'scraps'

export interface ToolInfo {
  id: ToolId
  name: string
  tagline: string
  description: string
}

export const TOOLS: readonly ToolInfo[] = [
  {
    id: 'lca',
    name: 'DeltaLCA',
    tagline: 'Which circuit board has the larger carbon footprint?',
    description: 'Upload two PCB designs (EAGLE, KiCad or a BOM) and learn which one has the larger footprint, with the evidence.',
  },
  {
    id: 'knit',
    name: 'Knit templates',
    tagline: 'From a 3D shape to a knittable pattern.',
    description: 'Load a mesh, place knitting composition rules and get the stitch-patch layout, then label it and download a hand pattern (PDF) and knitout programs checked on a virtual knitting machine.',
  },
  {
    id: 'hacks',
    name: 'FabHacks',
    tagline: 'Fixtures from hooks, rods, rings and clips you already own.',
    description: 'Connect everyday objects into a working fixture; the solver checks that it closes and hangs right.',
  },
  {
    id: 'scraps',
    name: 'ScrapPack',
    tagline: 'Patchwork from fabric scraps, with the least waste.',
    description: 'Photograph your scraps, design a quilt block strip by strip, and download sewing instructions.',
  },
]

export function toolById(id: string): ToolInfo | undefined {
  return TOOLS.find((t) => t.id === id)
}
