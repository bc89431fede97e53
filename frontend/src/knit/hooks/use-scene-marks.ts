import { useMemo } from 'react'
import type { KnitLayout } from '../api/knit'
import { mirrored, onPlane } from '../model/composition'
import type { Marker, Polyline } from '../components/knit-view'
import type { Composition } from './use-composition'

/** What the view draws over the surface: each rule (and its mirror image, its axis handle), the strokes, seams
 * and feature lines; with a layout, its corners, fold-overs and spiralling rows. */
export function useSceneMarks(c: Composition, layout: KnitLayout | null, longest: number | null) {
  const { annotations, symmetry, drawGrid } = c
  const axisReach = Math.max(drawGrid * 1.5, longest !== null ? longest / 12 : 1)
  const markers: Marker[] = useMemo(() => {
    const out: Marker[] = []
    annotations.rules.forEach((r, i) => {
      out.push({ key: `rule-${i}`, at: r.at, label: `${r.rule}: rule ${i + 1}`, colour: r.rule.startsWith('C') ? '#2b8a3e' : '#d9480f', movable: !layout })
      if (r.axis && !layout)
        out.push({ key: `axis-${i}`, at: r.at.map((v, k) => v + axisReach * r.axis![k]), label: `↗: axis of rule ${i + 1}`,
          colour: '#5c7cfa', movable: true })
      if (symmetry && !onPlane(r.at, symmetry, 0.5))
        out.push({ key: `mirror-${i}`, at: mirrored(r.at, symmetry), label: `${r.rule}′: mirror of rule ${i + 1}`, colour: '#868e96' })
    })
    if (layout)
      layout.quad_mesh.irregular.forEach((v) =>
        out.push({ key: `irr-${v.vertex}`, at: v.position_cm, label: `valence ${v.valence}: a corner of the layout`, colour: '#1d2a22', small: true }))
    layout?.fold_overs_cm.forEach((p, i) =>
      out.push({ key: `fold-${i}`, at: p, label: `!: the map folds over here (${i + 1})`, colour: '#e03131', small: true }))
    return out
  }, [annotations.rules, symmetry, layout, axisReach])
  const lines: Polyline[] = useMemo(() => {
    const out: Polyline[] = []
    annotations.strokes?.forEach((s, i) => out.push({ key: `stroke-${i}`, points: s.points, colour: s.direction === 'course' ? '#1971c2' : '#9c36b5' }))
    annotations.seams?.forEach((s, i) => out.push({ key: `seam-${i}`, points: s.points, colour: '#212529', width: 3 }))
    annotations.features?.forEach((s, i) => out.push({ key: `feature-${i}`, points: s.points, colour: '#f08c00', width: 2 }))
    layout?.helices.forEach((h, i) => out.push({ key: `helix-${i}`, points: h.polyline_cm, colour: '#e03131', width: 3 }))
    return out
  }, [annotations.strokes, annotations.seams, annotations.features, layout])
  return { markers, lines }
}
