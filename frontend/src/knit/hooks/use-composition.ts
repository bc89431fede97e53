import { useEffect, useMemo, useState } from 'react'
import { errorText } from '@/common/api-client'
import { type Annotations, type MeshGeometry, type MeshSummary, type PlacedRule, checkRules } from '../api/knit'
import { budgetMessage, onPlane, suggestedAnnotations, thinned } from '../model/composition'
import { boundsFrom, defaultFrom, numberProblem } from '../model/limits'
import { rulePlaces } from '../model/places'
import type { Mode } from '../components/knit-view'

export type DrawKind = 'course' | 'wale' | 'seam' | 'feature'
export type SymmetryAxis = 'off' | 'x' | 'y'

/** The stitch-patch size a new shape starts from while the server publishes none for ``LayoutParams.grid_cm``
 * (it is required there; a shape of the list brings its own). */
const FIRST_GRID_CM = '2'

/**
 * The composition placed on a shape: its rules, strokes, seams and feature lines, the symmetry plane and the
 * stitch-patch size, what a click does (place a rule, draw, turn the view), the running budget and the server's
 * check of it a moment after each change.
 */
export function useComposition(mesh: MeshSummary | null, geometry: MeshGeometry | null, openapi: unknown) {
  const [annotations, setAnnotations] = useState<Annotations>({ rules: [] })
  const [suggested, setSuggested] = useState<Annotations | null>(null)
  const [gridTyped, setGridText] = useState<string | null>(null)
  const [chosenRule, setChosenRule] = useState<string | null>(null)
  const [drawKind, setDrawKind] = useState<DrawKind | null>(null)
  const [symmetryAxis, setSymmetryAxis] = useState<SymmetryAxis>('off')
  const [server, setServer] = useState<{ ok: boolean; problems: string[] } | null>(null)

  const gridDefault = defaultFrom(openapi, 'LayoutParams', 'grid_cm') || FIRST_GRID_CM
  const gridText = gridTyped ?? gridDefault
  // the number as typed, checked at its field against the server's bounds; a request only with a valid one
  const gridBounds = useMemo(() => boundsFrom(openapi, 'LayoutParams', 'grid_cm'), [openapi])
  const gridProblem = numberProblem(gridText, gridBounds, 'The stitch-patch size', 'cm')
  const gridCm = gridProblem ? null : Number(gridText)

  const chi = mesh?.euler_characteristic ?? 0
  const box = mesh?.bounding_box_cm
  // what drawing and the axis handles go by while the size field is being corrected: a twentieth of the shape
  const drawGrid = gridCm ?? (box ? Math.max(...box.size) / 20 : 1)
  const symmetry = useMemo(() => {
    if (symmetryAxis === 'off' || !box) return null
    const centre = box.min.map((v, i) => (v + box.max[i]) / 2)
    return { point: centre, normal: symmetryAxis === 'x' ? [1, 0, 0] : [0, 1, 0] }
  }, [symmetryAxis, box])
  const rulesDoc = useMemo<Annotations>(() => ({ ...annotations, grid_cm: gridCm ?? undefined, symmetry }), [annotations, gridCm, symmetry])

  // every rule with its mirror image (the server mirrors the same way): what the budget counts
  const placedCodes = useMemo(() => {
    const codes = annotations.rules.map((r) => r.rule)
    if (symmetry) for (const r of annotations.rules) if (!onPlane(r.at, symmetry, 0.5)) codes.push(r.rule)
    return codes
  }, [annotations.rules, symmetry])
  const budget = mesh ? budgetMessage(chi, placedCodes) : null

  // the server's check of the composition (placement, closeness), a moment after the last change
  useEffect(() => {
    if (!mesh) return
    const ctl = new AbortController()
    const timer = setTimeout(() => {
      checkRules(mesh.id, rulesDoc, ctl.signal).then(
        (c) => {
          if (ctl.signal.aborted) return
          setServer({ ok: c.ok, problems: c.problems })
        },
        (e) => !ctl.signal.aborted && setServer({ ok: false, problems: [errorText(e)] }),
      )
    }, 150)
    return () => {
      clearTimeout(timer)
      ctl.abort()
    }
  }, [mesh, rulesDoc])

  /** A shape of the list: its suggested composition placed, its stitch-patch size in the field. */
  const suggest = (s: Annotations) => {
    setAnnotations(suggestedAnnotations(s))
    setSuggested(s)
    setGridText(s.grid_cm !== undefined ? String(s.grid_cm) : null)
  }
  /** The suggested rules placed again (after they were removed). */
  const placeSuggested = () => suggested && setAnnotations(suggestedAnnotations(suggested))
  /** The person's own shape: nothing placed yet. */
  const clear = () => {
    setSuggested(null)
    setAnnotations({ rules: [] })
  }
  /** A saved design's composition, as it was saved. */
  const restore = (a: Annotations) => {
    setAnnotations({ rules: a.rules ?? [], strokes: a.strokes, seams: a.seams, features: a.features })
    setGridText(a.grid_cm !== undefined ? String(a.grid_cm) : null)
    setSymmetryAxis(a.symmetry ? (a.symmetry.normal[0] ? 'x' : 'y') : 'off')
    setSuggested(null)
  }

  const place = (at: number[]) => {
    if (!chosenRule) return
    setAnnotations((a) => ({ ...a, rules: [...a.rules, { rule: chosenRule, at } satisfies PlacedRule] }))
  }
  const draw = (points: number[][]) => {
    const step = Math.max(drawGrid / 2, 0.2)
    const pts = thinned(points, step)
    if (pts.length < 2 || !drawKind) return
    setAnnotations((a) =>
      drawKind === 'seam'
        ? { ...a, seams: [...(a.seams ?? []), { points: pts, closed: false }] }
        : drawKind === 'feature' // a row or column boundary runs exactly along it
          ? { ...a, features: [...(a.features ?? []), { points: pts, closed: false }] }
          : { ...a, strokes: [...(a.strokes ?? []), { points: pts, direction: drawKind }] },
    )
  }
  // a rule's marker moves the rule; its axis handle turns the direction its singularities lie along
  const move = (key: string, at: number[]) => {
    const [what, n] = key.split('-')
    const i = Number(n)
    setAnnotations((a) => ({
      ...a,
      rules: a.rules.map((r, j) => {
        if (j !== i) return r
        if (what === 'rule') return { ...r, at }
        const d = at.map((v, k) => v - r.at[k])
        const len = Math.hypot(...d)
        return len > 1e-6 ? { ...r, axis: d.map((v) => Math.round((v / len) * 1000) / 1000) } : r
      }),
    }))
  }
  const chooseRule = (code: string | null) => {
    setDrawKind(null)
    setChosenRule(code)
  }
  const chooseDraw = (kind: DrawKind | null) => {
    setChosenRule(null)
    setDrawKind(kind)
  }
  const mode: Mode = chosenRule ? 'place' : drawKind ? 'draw' : 'orbit'

  const placedSuggestion = suggested !== null && suggested.rules.length > 0 &&
    JSON.stringify(annotations.rules) === JSON.stringify(suggested.rules)
  // where the chosen rule can go, for a keyboard (or a finger that cannot reach the view)
  const places = useMemo(() => {
    if (!chosenRule || !geometry) return []
    const mine = (suggested?.rules ?? []).filter((r) => r.rule === chosenRule).map((r) => r.at)
    return rulePlaces(geometry.vertices, geometry.triangles, mine, drawGrid)
  }, [chosenRule, geometry, suggested, drawGrid])

  return {
    annotations, setAnnotations, suggested, placedSuggestion, places, gridText, setGridText, gridBounds, gridProblem,
    gridCm, drawGrid, symmetryAxis, setSymmetryAxis, symmetry, rulesDoc, budget, server, chosenRule, chooseRule,
    drawKind, chooseDraw, mode, suggest, placeSuggested, clear, restore, place, draw, move,
  }
}

export type Composition = ReturnType<typeof useComposition>
