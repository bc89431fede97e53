import { useMemo, useState } from 'react'
import { errorText } from '@/common/api-client'
import { type KnitLayout, type MeshGeometry, type MeshSummary, type TemplateResult, getMeshGeometry, uploadMesh } from '../api/knit'
import { morphAt, objText, sameTriangles } from '../model/morph'
import type { DrawnLayout } from '../components/knit-view'
import type { Shape } from './use-shape'

export interface SizeOf {
  mesh: MeshSummary
  geometry: MeshGeometry
  sizeCm: number
}

/** Sizes of one template (the same triangles at other scales): previewed with a slider, meshed as one layout. */
export function useSizes(shape: Shape) {
  const [sizes, setSizes] = useState<SizeOf[]>([])
  const [morph, setMorph] = useState(0)
  const [sizeInput, setSizeInput] = useState('')
  const { mesh, geometry, longest, setProblem } = shape

  const addSize = async () => {
    const want = Number(sizeInput)
    if (!mesh || !geometry || longest === null || !(want > 0)) return setProblem('give the size in cm (a number above 0)')
    const base = sizes[0] ?? { mesh, geometry, sizeCm: Math.round(longest * 10) / 10 }
    try {
      const file = new File([objText(base.geometry)], `${base.mesh.name.replace(/\.\w+$/, '')}-${want}cm.obj`)
      const m = await uploadMesh(file, want / base.sizeCm)
      const g = await getMeshGeometry(m.id)
      if (!sameTriangles(g.triangles, base.geometry.triangles))
        return setProblem('that size did not keep the same triangles, so it cannot be a size of this template')
      const next = [base, ...sizes.slice(1), { mesh: m, geometry: g, sizeCm: want }].sort((a, b) => a.sizeCm - b.sizeCm)
      setSizes(next)
      setMorph(next.findIndex((v) => v.mesh.id === m.id))
      setSizeInput('')
      setProblem(null)
    } catch (e) {
      setProblem(errorText(e))
    }
  }
  const forget = () => {
    setSizes([])
    setMorph(0)
  }

  const shownGeometry = useMemo<MeshGeometry | null>(() => {
    if (sizes.length < 2 || !geometry) return geometry
    return { ...geometry, vertices: morphAt(sizes.map((v) => v.geometry.vertices), morph) }
  }, [sizes, morph, geometry])

  return { sizes, morph, setMorph, sizeInput, setSizeInput, addSize, forget, shownGeometry, several: sizes.length > 1 }
}

/** The layout the view draws: the template's one layout with each size's quad positions morphed like the
 * surface (``meshIds``: the order the meshes were sent in), else the stored layout. */
export function useShownLayout(template: TemplateResult | null, meshIds: string[], sizes: SizeOf[], morph: number,
  layout: KnitLayout | null): DrawnLayout | null {
  return useMemo(() => {
    if (!template || sizes.length < 2) return layout
    // positions come in the order the meshes were sent; the slider goes by size
    const bySize = sizes.map((v) => template.positions_cm[meshIds.indexOf(v.mesh.id)]).filter(Boolean)
    if (bySize.length !== sizes.length) return layout
    return {
      quad_mesh: { vertices: morphAt(bySize, morph), quads: template.quads },
      coarse_mesh: { patches: [{ id: 0, quads: template.quads.map((_, i) => i) }] },
    }
  }, [template, meshIds, sizes, morph, layout])
}
