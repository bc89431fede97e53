import { useQuery, useQueryClient } from '@tanstack/react-query'
import { useCallback, useEffect, useMemo, useRef, useState } from 'react'
import { errorText, request } from '@/common/api-client'
import { JobProgress } from '@/common/job-progress'
import { useJob } from '@/common/use-job'
import {
  type Annotations,
  type KnitLayout,
  type LayoutJobResult,
  type Labels,
  type MeshGeometry,
  type MeshSummary,
  type PatternResult,
  type PlacedRule,
  type TemplateResult,
  checkRules,
  createFixtureMesh,
  createSavedDesign,
  getLayout,
  getMesh,
  getMeshGeometry,
  getSavedDesign,
  getVocabulary,
  listSavedDesigns,
  saveSavedDesign,
  startLayout,
  startPattern,
  startTemplate,
  uploadMesh,
} from '../api/knit'
import { morphAt, sameTriangles } from '../model/morph'
import { budgetMessage, mirrored, onPlane, thinned } from '../model/composition'
import { boundsFrom, listBoundsFrom, numberListProblem, numberProblem, serverFieldError } from '../model/limits'
import { rulePlaces } from '../model/places'
import { KnitView, type Marker, type Mode, PATCH_COLOURS, type Polyline } from './knit-view'
import { LabellingPanel } from './labelling-panel'
import { PatternPanel } from './pattern-panel'
import { RuleMenu } from './rule-menu'

const UNITS_TO_CM = { cm: 1, mm: 0.1, m: 100, in: 2.54 } as const
type DrawKind = 'course' | 'wale' | 'seam' | 'feature'
const DRAW_LABEL: Record<DrawKind, string> = {
  course: 'a course stroke', wale: 'a wale stroke', seam: 'a seam', feature: 'a feature line',
}

/** The knit-template page: a shape, its composition placed by clicking, a quad layout meshed as a job, labels,
 * and the pattern (stitch charts, hand instructions, knitout checked on a virtual machine, yarn). */
export function KnitApp() {
  const vocabulary = useQuery({ queryKey: ['knit', 'vocabulary'], queryFn: getVocabulary, staleTime: Infinity })
  const designs = useQuery({ queryKey: ['knit', 'designs'], queryFn: listSavedDesigns })
  // the bounds the server validates the numbers with, from its OpenAPI document (the schemas' one definition)
  const openapi = useQuery({ queryKey: ['openapi'], queryFn: () => request<unknown>('/api/openapi.json'), staleTime: Infinity })
  const queryClient = useQueryClient()
  const [mesh, setMesh] = useState<MeshSummary | null>(null)
  const [geometry, setGeometry] = useState<MeshGeometry | null>(null)
  const [source, setSource] = useState<{ file: File; scale: number } | null>(null)
  const [annotations, setAnnotations] = useState<Annotations>({ rules: [] })
  const [suggested, setSuggested] = useState<Annotations | null>(null)
  const [gridText, setGridText] = useState('2')
  const [chosenRule, setChosenRule] = useState<string | null>(null)
  const [drawKind, setDrawKind] = useState<DrawKind | null>(null)
  const [symmetryAxis, setSymmetryAxis] = useState<'off' | 'x' | 'y'>('off')
  const [server, setServer] = useState<{ ok: boolean; problems: string[] } | null>(null)
  const [problem, setProblem] = useState<string | null>(null)
  const [labels, setLabels] = useState<Labels>({})
  const [gauge, setGauge] = useState('22x30')
  const [metresText, setMetresText] = useState('200')
  const [gradedText, setGradedText] = useState('')
  const [namedPatches, setNamedPatches] = useState<number[]>([])
  const [selectedPatch, setSelectedPatch] = useState<number | null>(null)
  const [name, setName] = useState('My knit')
  const [saved, setSaved] = useState<{ id: string; version: number } | null>(null)
  const [saveState, setSaveState] = useState<{ ok: boolean; text: string } | null>(null)
  const [height, setHeight] = useState('')
  // sizes of one template (the same triangles at other scales): previewed with a slider, meshed as one layout
  const [sizes, setSizes] = useState<{ mesh: MeshSummary; geometry: MeshGeometry; sizeCm: number }[]>([])
  const [morph, setMorph] = useState(0)
  const [sizeInput, setSizeInput] = useState('')
  const templateJob = useJob<TemplateResult>()
  const templateIds = useRef<string[]>([])
  const layoutJob = useJob<LayoutJobResult>()
  // the layout shown: the one the last meshing job stored, or the one a reopened design names (a resource: it
  // outlives the job that made it)
  const [openedLayoutId, setOpenedLayoutId] = useState<string | null>(null)
  const patternJob = useJob<PatternResult>()
  const layoutId = layoutJob.result?.layout_id ?? openedLayoutId
  const layoutQuery = useQuery({
    queryKey: ['knit', 'layout', layoutId], queryFn: () => getLayout(layoutId!), enabled: layoutId !== null, staleTime: Infinity,
  })
  const layout = layoutId !== null ? layoutQuery.data ?? null : null

  // the numbers as typed, checked at their fields against the server's bounds; a request only with valid ones
  const gridBounds = useMemo(() => boundsFrom(openapi.data, 'LayoutParams', 'grid_cm'), [openapi.data])
  const gridProblem = numberProblem(gridText, gridBounds, 'The stitch-patch size', 'cm')
  const gridCm = gridProblem ? null : Number(gridText)
  const metresBounds = useMemo(() => boundsFrom(openapi.data, 'PatternParams', 'metres_per_100g'), [openapi.data])
  const metresProblem = numberProblem(metresText, metresBounds, 'The yarn’s metres per 100 g', 'm')
  const metres = metresProblem ? null : Number(metresText)
  const gradedBounds = useMemo(() => listBoundsFrom(openapi.data, 'PatternParams', 'sizes'), [openapi.data])
  const graded = numberListProblem(gradedText, gradedBounds, 'The sizes', 'cm')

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

  const showMesh = useCallback(async (m: MeshSummary) => {
    // the triangles first: the summary, the size field and the rules appear with the shape they are about
    const g = await getMeshGeometry(m.id)
    setGeometry(g)
    setMesh(m)
    layoutJob.clearError()
  }, [layoutJob])

  // what was made from the layout is stale once it is meshed again; all of it, sizes too, once the shape changes
  const resetLayout = () => {
    setLabels({})
    setNamedPatches([])
    setSelectedPatch(null)
    patternJob.reset()
  }
  const resetDownstream = () => {
    resetLayout()
    layoutJob.reset()
    setOpenedLayoutId(null)
    templateJob.reset()
    setSizes([])
    setMorph(0)
  }

  const pickFixture = async (fixture: string) => {
    setProblem(null)
    try {
      const made = await createFixtureMesh(fixture)
      const s = made.annotations as unknown as Annotations
      setSource(null)
      // the shape comes with the composition it is meant for, placed: a first mesh needs no click on the view
      setAnnotations(suggestedAnnotations(s))
      setSuggested(s)
      setGridText(String(s.grid_cm ?? 2))
      resetDownstream()
      await showMesh(made.mesh)
    } catch (e) {
      setProblem(errorText(e))
    }
  }

  const upload = async (file: File, scale: number) => {
    setProblem(null)
    try {
      const m = await uploadMesh(file, scale)
      setSource({ file, scale })
      setSuggested(null)
      setAnnotations({ rules: [] })
      resetDownstream()
      await showMesh(m)
    } catch (e) {
      setProblem(errorText(e))
    }
  }

  // real size: the same triangles uploaded again at the scale that makes the shape as tall as asked; what was
  // placed on it scales with it
  const rescale = async () => {
    const want = Number(height)
    if (!mesh || !geometry || !(want > 0) || !box) return setProblem('give the real size in cm (a number above 0)')
    const factor = want / (Math.max(...box.size) || 1)
    const file = source?.file ?? new File([objText(geometry)], mesh.name.endsWith('.obj') ? mesh.name : `${mesh.name}.obj`)
    const scale = (source?.scale ?? 1) * factor
    const scaled = (p: number[]) => p.map((v) => Math.round(v * factor * 1000) / 1000)
    const kept = annotations
    await upload(file, scale)
    setAnnotations({
      ...kept,
      rules: kept.rules.map((r) => ({ ...r, at: scaled(r.at), spread_cm: r.spread_cm && r.spread_cm * factor })),
      strokes: kept.strokes?.map((s) => ({ ...s, points: s.points.map(scaled) })),
      seams: kept.seams?.map((s) => ({ ...s, points: s.points.map(scaled) })),
    })
  }

  const addSize = async () => {
    const want = Number(sizeInput)
    if (!mesh || !geometry || !box || !(want > 0)) return setProblem('give the size in cm (a number above 0)')
    const base = sizes[0] ?? { mesh, geometry, sizeCm: Math.round(Math.max(...box.size) * 10) / 10 }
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
  const template = templateJob.result ?? null
  const shownGeometry = useMemo<MeshGeometry | null>(() => {
    if (sizes.length < 2 || !geometry) return geometry
    return { ...geometry, vertices: morphAt(sizes.map((v) => v.geometry.vertices), morph) }
  }, [sizes, morph, geometry])
  // the template's one layout, each size's quad positions morphed like the surface
  const shownLayout = useMemo<KnitLayout | null>(() => {
    if (!template || sizes.length < 2) return layout
    // positions come in the order the meshes were sent; the slider goes by size
    const ids = templateIds.current
    const bySize = sizes.map((v) => template.positions_cm[ids.indexOf(v.mesh.id)]).filter(Boolean)
    if (bySize.length !== sizes.length) return layout
    const vertices = morphAt(bySize, morph)
    return {
      ...(layout ?? {}), helices: [],
      quad_mesh: { vertices, quads: template.quads, irregular: [], euler_characteristic: template.euler_characteristic },
      coarse_mesh: { patches: [{ id: 0, quads: template.quads.map((_, i) => i) }] },
    } as unknown as KnitLayout
  }, [template, sizes, morph, layout])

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
  const axisReach = Math.max(drawGrid * 1.5, box ? Math.max(...box.size) / 12 : 1)

  const mode: Mode = chosenRule ? 'place' : drawKind ? 'draw' : 'orbit'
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

  const meshIt = () => {
    if (!mesh || gridCm === null) return
    resetLayout()
    setOpenedLayoutId(null)
    void layoutJob.start(() => startLayout(mesh.id, rulesDoc, gridCm))
  }

  const generate = () => {
    if (!layoutId || metres === null || graded.problem) return
    void patternJob.start(() => startPattern(layoutId, labels, gauge, metres, graded.values))
  }

  // saved designs: the address names the design, so a reload (or another browser) opens it
  const save = async () => {
    const body = { name, mesh_id: mesh?.id ?? null, annotations: rulesDoc, layout_id: layout ? layoutId : null, labels, gauge,
      ...(metres !== null ? { metres_per_100g: metres } : {}) }
    try {
      const d = saved ? await saveSavedDesign(saved.id, saved.version, body) : await createSavedDesign(body)
      setSaved({ id: d.id, version: d.version })
      setSaveState({ ok: true, text: `Saved (version ${d.version})` })
      history.replaceState(null, '', `?design=${d.id}`)
      void queryClient.invalidateQueries({ queryKey: ['knit', 'designs'] })
    } catch (e) {
      setSaveState({ ok: false, text: errorText(e) })
    }
  }
  const open = useCallback(async (id: string) => {
    try {
      const d = await getSavedDesign(id)
      setSaved({ id: d.id, version: d.version })
      setName(d.name)
      const a = d.annotations as unknown as Annotations
      setAnnotations({ rules: a.rules ?? [], strokes: a.strokes, seams: a.seams, features: a.features })
      setGridText(String(a.grid_cm ?? 2))
      setSymmetryAxis(a.symmetry ? (a.symmetry.normal[0] ? 'x' : 'y') : 'off')
      setLabels(d.labels as Labels)
      setGauge(d.gauge)
      setMetresText(String(d.metres_per_100g))
      setSource(null)
      setSuggested(null)
      history.replaceState(null, '', `?design=${d.id}`)
      if (d.mesh_id) await showMesh(await getMesh(d.mesh_id))
      layoutJob.reset()
      patternJob.reset()
      setOpenedLayoutId(d.layout_id)
    } catch (e) {
      setSaveState({ ok: false, text: errorText(e) })
    }
  }, [showMesh, layoutJob, patternJob])
  const opened = useRef(false)
  useEffect(() => {
    const id = new URLSearchParams(location.search).get('design')
    if (id && !opened.current) {
      opened.current = true
      void open(id)
    }
  }, [open])

  const rules = vocabulary.data?.rules ?? []
  const fixtures = vocabulary.data?.fixtures ?? []
  const chosenTitle = rules.find((r) => r.code === chosenRule)?.title
  // the shape picker shows what is loaded: a shape from the list (also when a saved design brought it back), or
  // the person's own mesh
  const loadedFixture = mesh && !source ? fixtures.find((f) => mesh.name === `${f.name}.obj`) : undefined
  const pickerValue = loadedFixture?.name ?? (mesh ? OWN_MESH : '')
  const placedSuggestion = suggested !== null && suggested.rules.length > 0 &&
    JSON.stringify(annotations.rules) === JSON.stringify(suggested.rules)
  // where the chosen rule can go, for a keyboard (or a finger that cannot reach the view)
  const places = useMemo(() => {
    if (!chosenRule || !geometry) return []
    const mine = (suggested?.rules ?? []).filter((r) => r.rule === chosenRule).map((r) => r.at)
    return rulePlaces(geometry.vertices, geometry.triangles, mine, drawGrid)
  }, [chosenRule, geometry, suggested, drawGrid])
  const gridServerError = serverFieldError(layoutJob.error?.problem.errors, 'grid_cm') ??
    serverFieldError(templateJob.error?.problem.errors, 'grid_cm')
  const meshBlocked = !mesh || gridProblem !== null || (budget !== null && !budget.ok)
  return (
    <div className="knit-app">
      <section className="card knit-scene" aria-label="Shape">
        <div className="knit-toolbar">
          <select aria-label="Start from a shape" value={pickerValue} onChange={(e) => e.target.value && e.target.value !== OWN_MESH && void pickFixture(e.target.value)}>
            {!mesh && <option value="">Start from a shape…</option>}
            {fixtures.map((f) => (
              <option key={f.name} value={f.name}>{f.title}</option>
            ))}
            {mesh && !loadedFixture && <option value={OWN_MESH} disabled>{mesh.name} (your mesh)</option>}
          </select>
          <UploadMesh onFile={(f, unit) => void upload(f, UNITS_TO_CM[unit])} />
        </div>
        {problem && <p className="refusal" role="alert">{problem}</p>}
        {mesh && (
          <p className="knit-summary" data-testid="mesh-summary">
            <strong>{mesh.name}</strong>: {mesh.faces.toLocaleString()} triangles, {box?.size.map((v) => v.toFixed(1)).join(' × ')} cm,{' '}
            {mesh.boundaries === 0 ? 'closed' : `${mesh.boundaries} opening${mesh.boundaries > 1 ? 's' : ''}`}
            {mesh.genus ? `, ${mesh.genus} handle${mesh.genus > 1 ? 's' : ''}` : ''} (χ = {chi}).{' '}
            {mesh.notes.length ? `Clean-up: ${mesh.notes.join('; ')}.` : 'Nothing needed cleaning up.'}
          </p>
        )}
        <KnitView geometry={shownGeometry} layout={shownLayout} markers={markers} lines={lines} mode={mode}
          onPlace={place} onDraw={draw} onMove={move} onPickPatch={setSelectedPatch}
          selectedPatch={selectedPatch} namedPatches={namedPatches} />
        {sizes.length > 1 && (
          <label className="field inline morph">
            size {morphLabel(sizes.map((v) => v.sizeCm), morph)}
            <input type="range" aria-label="Morph between sizes" min={0} max={sizes.length - 1} step={0.05} value={morph}
              onChange={(e) => setMorph(Number(e.target.value))} />
          </label>
        )}
        <p className="knit-hint" role="status">
          {chosenRule
            ? `Click on the shape where “${chosenTitle}” goes, or choose a place in the list beside the rules.`
            : drawKind
              ? `Drag on the shape to draw ${DRAW_LABEL[drawKind]}.`
              : mesh
                ? layout ? 'Click a patch to label it (or open it in the list); drag to turn the view.' : 'Choose a rule, then click on the shape or choose a place to put it; drag a placed rule to move it.'
                : 'Start from a shape, or upload a mesh (OBJ, PLY, STL, OFF).'}
        </p>
        {budget && (
          <p className={budget.ok ? 'budget ok' : 'budget missing'} data-testid="budget" role="status">{budget.text}</p>
        )}
        {server && !server.ok && server.problems.length > 0 && !(budget && !budget.ok && server.problems.length === 1) && (
          <ul className="refusal" aria-label="Composition problems">{server.problems.map((p) => <li key={p}>{p}</li>)}</ul>
        )}
        <div className="knit-toolbar" role="group" aria-label="What a click does">
          <button type="button" aria-pressed={mode === 'orbit'} onClick={() => { setChosenRule(null); setDrawKind(null) }}>Turn the view</button>
          {(Object.keys(DRAW_LABEL) as DrawKind[]).map((k) => (
            <button key={k} type="button" aria-pressed={drawKind === k} disabled={!mesh}
              onClick={() => { setChosenRule(null); setDrawKind(drawKind === k ? null : k) }}>
              Draw {DRAW_LABEL[k]}
            </button>
          ))}
          <label className="field inline">
            symmetry
            <select aria-label="Symmetry" value={symmetryAxis} onChange={(e) => setSymmetryAxis(e.target.value as 'off' | 'x' | 'y')}>
              <option value="off">off</option>
              <option value="x">mirror left ↔ right (x)</option>
              <option value="y">mirror front ↔ back (y)</option>
            </select>
          </label>
        </div>
        {mesh && (
          <div className="knit-toolbar">
            <label className="field inline">
              real size of its longest side (cm)
              <input aria-label="Real size (cm)" type="number" min={1} step="any" value={height}
                placeholder={box ? Math.max(...box.size).toFixed(1) : ''} onChange={(e) => setHeight(e.target.value)} />
            </label>
            <button type="button" onClick={() => void rescale()} disabled={!height}>Scale to this size</button>
            <label className="field inline">
              another size (cm)
              <input aria-label="Another size (cm)" type="number" min={1} step="any" value={sizeInput}
                onChange={(e) => setSizeInput(e.target.value)} />
            </label>
            <button type="button" onClick={() => void addSize()} disabled={!sizeInput}>Add this size</button>
          </div>
        )}
        {sizes.length > 1 && (
          <p className="knit-summary" data-testid="sizes">
            Sizes of one template: {sizes.map((v) => `${v.sizeCm} cm`).join(', ')}. <button type="button" className="link"
              onClick={() => { setSizes([]); setMorph(0) }}>Forget the sizes</button>
          </p>
        )}
      </section>

      <section className="card knit-compose" aria-label="Composition">
        <h2>Composition</h2>
        {placedSuggestion && (
          <p className="muted" data-testid="suggested-note">
            This shape’s suggested rules are placed ({suggested!.rules.map((r) => r.rule).join(', ')}): mesh it as it is,
            or move, remove and add rules.
          </p>
        )}
        {suggested && suggested.rules.length > 0 && annotations.rules.length === 0 && (
          <button type="button" onClick={() => setAnnotations(suggestedAnnotations(suggested))}>
            Place the suggested rules ({suggested.rules.map((r) => r.rule).join(', ')})
          </button>
        )}
        <RuleMenu rules={rules} chosen={chosenRule} onChoose={(c) => { setDrawKind(null); setChosenRule(c) }} />
        {chosenRule && places.length > 0 && (
          <div className="places" role="group" aria-label={`Places for ${chosenRule}`}>
            <span className="muted">Place {chosenRule} at:</span>
            {places.map((p) => (
              <button key={p.key} type="button" onClick={() => place(p.at)}>
                {p.name} <span className="muted">({p.at.map((v) => v.toFixed(1)).join(', ')}) cm</span>
              </button>
            ))}
          </div>
        )}
        {annotations.rules.length > 0 && (
          <ol className="placed" aria-label="Placed rules">
            {annotations.rules.map((r, i) => (
              <li key={i}>
                <strong>{r.rule}</strong> {rules.find((x) => x.code === r.rule)?.title} at ({r.at.map((v) => v.toFixed(1)).join(', ')}) cm{' '}
                <select aria-label={`Axis of rule ${i + 1}`} value={axisName(r.axis)}
                  onChange={(e) => setAnnotations((a) => ({ ...a, rules: a.rules.map((x, j) => (j === i ? withAxis(x, e.target.value) : x)) }))}>
                  <option value="">axis: free</option>
                  <option value="x">along x</option>
                  <option value="y">along y</option>
                  <option value="z">along z</option>
                </select>{' '}
                <button type="button" className="link" aria-label={`Remove rule ${i + 1}`}
                  onClick={() => setAnnotations((a) => ({ ...a, rules: a.rules.filter((_, j) => j !== i) }))}>
                  remove
                </button>
              </li>
            ))}
          </ol>
        )}
        {(annotations.strokes?.length ?? 0) + (annotations.seams?.length ?? 0) + (annotations.features?.length ?? 0) > 0 && (
          <ul className="placed" aria-label="Strokes, seams and feature lines">
            {annotations.strokes?.map((s, i) => (
              <li key={`s${i}`}>{s.direction} stroke, {s.points.length} points{' '}
                <button type="button" className="link" onClick={() => setAnnotations((a) => ({ ...a, strokes: a.strokes?.filter((_, j) => j !== i) }))}>remove</button>
              </li>
            ))}
            {annotations.seams?.map((s, i) => (
              <li key={`m${i}`}>seam, {s.points.length} points{' '}
                <button type="button" className="link" onClick={() => setAnnotations((a) => ({ ...a, seams: a.seams?.filter((_, j) => j !== i) }))}>remove</button>
              </li>
            ))}
            {annotations.features?.map((s, i) => (
              <li key={`f${i}`}>feature line, {s.points.length} points{' '}
                <button type="button" className="link" onClick={() => setAnnotations((a) => ({ ...a, features: a.features?.filter((_, j) => j !== i) }))}>remove</button>
              </li>
            ))}
          </ul>
        )}
        <h2>Meshing</h2>
        <div className="knit-toolbar">
          <label className="field inline">
            stitch-patch size (cm)
            <input aria-label="Stitch-patch size (cm)" type="number" step={0.5} value={gridText}
              min={gridBounds.min} max={gridBounds.max} aria-invalid={gridProblem !== null || gridServerError !== null}
              aria-describedby="grid-error" onChange={(e) => setGridText(e.target.value)} />
          </label>
          <button type="button" onClick={meshIt} disabled={meshBlocked}>Mesh it</button>
          {sizes.length > 1 && (
            <button type="button" disabled={meshBlocked}
              onClick={() => {
                // the composition is placed on the first mesh: the one the rules were clicked on
                const ids = [mesh!.id, ...sizes.map((v) => v.mesh.id).filter((id) => id !== mesh!.id)]
                templateIds.current = ids
                void templateJob.start(() => startTemplate(ids, rulesDoc, gridCm!))
              }}>
              Mesh all {sizes.length} sizes as one template
            </button>
          )}
        </div>
        <p id="grid-error" className="field-error" role="alert" data-testid="grid-error">
          {gridProblem ?? (gridServerError ? `The stitch-patch size: ${gridServerError}` : '')}
        </p>
        {sizes.length > 1 && <JobProgress job={templateJob.job} onCancel={() => void templateJob.cancel()} />}
        {templateJob.error && !gridServerError && <p className="refusal" role="alert">{errorText(templateJob.error)}</p>}
        {template && sizes.length > 1 && (
          <p className="layout-summary" data-testid="template-summary">
            <strong>One layout for {template.variations} sizes</strong>: {template.quads.length} stitch patches in every size,{' '}
            {template.irregular.length} corners{template.helices ? `, ${template.helices} row${template.helices > 1 ? 's' : ''} that spiral${template.helices > 1 ? '' : 's'}` : ''} —
            the same rows and stitch counts along every side, the stitches growing with the size. Move the slider to see each size.
          </p>
        )}
        <JobProgress job={layoutJob.job} onCancel={() => void layoutJob.cancel()} />
        {layoutJob.error && !gridServerError && <p className="refusal" role="alert">{errorText(layoutJob.error)}</p>}
        {layoutId !== null && layoutQuery.error && <p className="refusal" role="alert">{errorText(layoutQuery.error)}</p>}
        {layout && <LayoutSummary layout={layout} />}
      </section>

      <section className="card knit-label" aria-label="Labelling and pattern">
        {layout && layoutId ? (
          <LabellingPanel layoutId={layoutId} layout={layout} labels={labels} onLabels={setLabels}
            textures={vocabulary.data?.textures ?? {}} selectedPatch={selectedPatch} onSelectPatch={setSelectedPatch}
            onNamed={setNamedPatches} colours={PATCH_COLOURS} />
        ) : (
          <p className="muted">Mesh the shape to label its patches: which way the rows go, seams, shaping and textures.</p>
        )}
        {layout && layoutId && (
          <PatternPanel job={patternJob} gauge={gauge} onGauge={setGauge} metres={metresText} onMetres={setMetresText}
            metresProblem={metresProblem} metresBounds={metresBounds} sizes={gradedText} onSizes={setGradedText}
            sizesProblem={graded.problem} onGenerate={generate} />
        )}
        <div className="knit-toolbar save-row">
          <input aria-label="Design name" value={name} onChange={(e) => setName(e.target.value)} />
          <button type="button" onClick={() => void save()} disabled={!mesh}>Save</button>
          <select aria-label="My designs" value="" onChange={(e) => e.target.value && void open(e.target.value)}>
            <option value="">My designs…</option>
            {(designs.data ?? []).map((d) => <option key={d.id} value={d.id}>{d.name} (v{d.version})</option>)}
          </select>
          {saveState && <span className={saveState.ok ? 'saved' : 'refusal'} role="status">{saveState.text}</span>}
        </div>
      </section>
    </div>
  )
}

/** The picker's entry for a mesh the person uploaded (it is not one of the shapes). */
const OWN_MESH = '(own mesh)'

/** A shape's suggested composition as the rules to place (its stitch-patch size is the size field's). */
function suggestedAnnotations(s: Annotations): Annotations {
  return { rules: s.rules ?? [], strokes: s.strokes, seams: s.seams, features: s.features }
}

function UploadMesh({ onFile }: { onFile: (file: File, unit: keyof typeof UNITS_TO_CM) => void }) {
  const [unit, setUnit] = useState<keyof typeof UNITS_TO_CM>('cm')
  return (
    <span className="upload-mesh">
      <label className="field inline">
        or upload a mesh
        <input type="file" aria-label="Upload a mesh" accept=".obj,.ply,.stl,.off"
          onChange={(e) => e.target.files?.[0] && onFile(e.target.files[0], unit)} />
      </label>
      <label className="field inline">
        in
        <select aria-label="Mesh unit" value={unit} onChange={(e) => setUnit(e.target.value as keyof typeof UNITS_TO_CM)}>
          {Object.keys(UNITS_TO_CM).map((u) => <option key={u} value={u}>{u}</option>)}
        </select>
      </label>
    </span>
  )
}

/** What the meshing made, in a knitter's words: how many patches (each knit as one piece of fabric), of how many
 * stitch patches, and anything to look at (a row that spirals, a place where the map folds over). */
function LayoutSummary({ layout }: { layout: KnitLayout }) {
  const q = layout.quad_mesh
  const patches = layout.coarse_mesh.patches.length
  const folds = layout.fold_overs_cm.length
  return (
    <div className="layout-summary" data-testid="layout-summary">
      <p>
        <strong>{patches} patch{patches === 1 ? '' : 'es'}</strong> of {q.quads.length.toLocaleString()} stitch patches
        ({layout.grid_cm.toLocaleString()} cm each), {q.irregular.length} corner{q.irregular.length === 1 ? '' : 's'};{' '}
        {layout.helices.length === 0 ? 'no row spirals' : `${layout.helices.length} row${layout.helices.length > 1 ? 's' : ''} spiral`};{' '}
        {folds ? `the layout folds over in ${folds} place${folds > 1 ? 's' : ''} (marked !)` : 'no fold-over'}.
      </p>
      {layout.helices.map((h, i) => (
        <p key={i} className="refusal" role="alert">
          A row spirals through {h.quads} stitch patches (drawn red): {h.suggestion}
        </p>
      ))}
      {layout.warnings.map((w) => <p key={w} className="muted">{w}</p>)}
    </div>
  )
}

const AXES: Record<string, number[]> = { x: [1, 0, 0], y: [0, 1, 0], z: [0, 0, 1] }
const axisName = (axis?: number[]) => Object.entries(AXES).find(([, v]) => axis && v.every((c, i) => c === axis[i]))?.[0] ?? ''
/** A rule with the direction its singularities lie along (C1, E2, E3, E5) or its patch's sides run (C2, C3, E4, E6). */
function withAxis(r: PlacedRule, name: string): PlacedRule {
  const { axis: _drop, ...rest } = r
  return name ? { ...rest, axis: AXES[name] } : rest
}

/** Which size the slider shows: one of them, or between two. */
function morphLabel(sizes: number[], s: number): string {
  const i = Math.floor(s), t = s - i
  if (t < 0.01 || i >= sizes.length - 1) return `${sizes[Math.min(Math.round(s), sizes.length - 1)]} cm`
  return `${(sizes[i] + t * (sizes[i + 1] - sizes[i])).toFixed(1)} cm (between ${sizes[i]} and ${sizes[i + 1]})`
}

/** The surface's triangles as OBJ text (to upload them again at another scale). */
function objText(g: MeshGeometry): string {
  return g.vertices.map((v) => `v ${v.join(' ')}`).join('\n') + '\n' +
    g.triangles.map((t) => `f ${t[0] + 1} ${t[1] + 1} ${t[2] + 1}`).join('\n') + '\n'
}
