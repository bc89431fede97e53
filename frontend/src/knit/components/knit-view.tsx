import { useEffect, useRef, useState } from 'react'
import {
  BufferGeometry,
  Color,
  DoubleSide,
  Float32BufferAttribute,
  Group,
  Line,
  LineBasicMaterial,
  LineSegments,
  Mesh,
  MeshStandardMaterial,
  Raycaster,
  Vector2,
  Vector3,
} from 'three'
import { type Stage, createStage, fitTo } from '@/common/three-stage'
import type { KnitLayout, MeshGeometry } from '../api/knit'

/** What the view draws of a layout: its quads and which patch each is in (a stored layout, or a template's
 * quads at one size). */
export interface DrawnLayout {
  quad_mesh: Pick<KnitLayout['quad_mesh'], 'vertices' | 'quads'>
  coarse_mesh: { patches: Pick<KnitLayout['coarse_mesh']['patches'][number], 'id' | 'quads'>[] }
}

/** A point drawn over the surface as an HTML handle (a rule, its mirror image, a singularity of the layout). */
export interface Marker {
  key: string
  at: number[]
  label: string
  colour: string
  /** can be dragged across the surface (a placed rule) */
  movable?: boolean
  small?: boolean
}

/** A polyline on the surface: a stroke, a seam, a helix. */
export interface Polyline {
  key: string
  points: number[][]
  colour: string
  width?: number
}

export const PATCH_COLOURS = ['#4c78a8', '#f58518', '#54a24b', '#b279a2', '#72b7b2', '#eeca3b', '#9d755d', '#ff9da6',
  '#bab0ac', '#86bcb6']
const NAMED = '#e03131'

export type Mode = 'orbit' | 'place' | 'draw'

/**
 * The surface in 3-D (cm, z up), with orbit / pan / zoom. In ``place`` mode a click on the surface says where
 * (``onPlace``); in ``draw`` mode a drag draws a polyline on it (``onDraw``); markers are HTML handles laid over the
 * canvas — a movable one is dragged across the surface. With a layout, its quads are drawn over the surface in
 * their patch's colour (the named patches of an explanation red) and a click picks a patch.
 */
export function KnitView({
  geometry,
  layout,
  markers,
  lines,
  mode,
  onPlace,
  onDraw,
  onMove,
  onPickPatch,
  selectedPatch,
  namedPatches,
}: {
  geometry: MeshGeometry | null
  layout: DrawnLayout | null
  markers: Marker[]
  lines: Polyline[]
  mode: Mode
  onPlace?: (at: number[]) => void
  onDraw?: (points: number[][]) => void
  onMove?: (key: string, at: number[]) => void
  onPickPatch?: (patch: number) => void
  selectedPatch?: number | null
  namedPatches?: number[]
}) {
  const host = useRef<HTMLDivElement>(null)
  const three = useRef<{
    renderer: Stage['renderer']
    scene: Stage['scene']
    camera: Stage['camera']
    controls: Stage['controls']
    root: Group
    surface: Mesh | null
    quads: Mesh | null
    quadPatch: number[]
    extras: Group
    render: () => void
    dispose: () => void
  } | null>(null)
  const [, setTick] = useState(0)
  const drawing = useRef<number[][] | null>(null)
  const dragging = useRef<string | null>(null)
  const [draft, setDraft] = useState<number[][] | null>(null)

  useEffect(() => {
    const stage = createStage(host.current!, { onRender: () => setTick((n) => n + 1), sun: 1.6, ambient: 0.7 })
    const root = new Group()
    root.rotation.x = -Math.PI / 2 // our z up is three.js's y up
    stage.scene.add(root)
    const extras = new Group()
    root.add(extras)
    three.current = { ...stage, root, surface: null, quads: null, quadPatch: [], extras }
    return () => {
      stage.dispose()
      three.current = null
    }
  }, [])

  // the surface
  useEffect(() => {
    const t = three.current
    if (!t) return
    if (t.surface) t.root.remove(t.surface)
    t.surface = null
    if (geometry) {
      const g = new BufferGeometry()
      g.setAttribute('position', new Float32BufferAttribute(geometry.vertices.flat(), 3))
      g.setIndex(geometry.triangles.flat())
      g.computeVertexNormals()
      const mesh = new Mesh(g, new MeshStandardMaterial({ color: '#c9ced6', roughness: 0.7, side: DoubleSide,
        polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 }))
      t.root.add(mesh)
      t.surface = mesh
      fit(t, mesh)
    }
    t.render()
  }, [geometry])

  // the quad layout over it, patches in colours
  useEffect(() => {
    const t = three.current
    if (!t) return
    if (t.quads) t.root.remove(t.quads)
    t.quads = null
    t.quadPatch = []
    if (layout) {
      const V = layout.quad_mesh.vertices
      const patchOf = new Map<number, number>()
      layout.coarse_mesh.patches.forEach((p) => p.quads.forEach((q) => patchOf.set(q, p.id)))
      const pos: number[] = [], col: number[] = [], edges: number[] = []
      const named = new Set(namedPatches ?? [])
      layout.quad_mesh.quads.forEach((q, i) => {
        const patch = patchOf.get(i) ?? 0
        const c = new Color(named.has(patch) ? NAMED : PATCH_COLOURS[patch % PATCH_COLOURS.length])
        if (patch === selectedPatch) c.lerp(new Color('#ffffff'), 0.45)
        for (const k of [0, 1, 2, 0, 2, 3]) {
          pos.push(...V[q[k]])
          col.push(c.r, c.g, c.b)
        }
        t.quadPatch.push(patch, patch)
        for (let k = 0; k < 4; k++) edges.push(...V[q[k]], ...V[q[(k + 1) % 4]])
      })
      const g = new BufferGeometry()
      g.setAttribute('position', new Float32BufferAttribute(pos, 3))
      g.setAttribute('color', new Float32BufferAttribute(col, 3))
      g.computeVertexNormals()
      const mesh = new Mesh(g, new MeshStandardMaterial({ vertexColors: true, roughness: 0.6, side: DoubleSide }))
      const eg = new BufferGeometry()
      eg.setAttribute('position', new Float32BufferAttribute(edges, 3))
      mesh.add(new LineSegments(eg, new LineBasicMaterial({ color: '#1d2a22', transparent: true, opacity: 0.35 })))
      t.root.add(mesh)
      t.quads = mesh
    }
    if (t.surface) t.surface.visible = !layout
    t.render()
  }, [layout, selectedPatch, namedPatches])

  // strokes, seams, helices
  useEffect(() => {
    const t = three.current
    if (!t) return
    t.extras.clear()
    for (const l of [...lines, ...(draft ? [{ key: 'draft', points: draft, colour: '#212529' }] : [])]) {
      if (l.points.length < 2) continue
      const g = new BufferGeometry()
      g.setAttribute('position', new Float32BufferAttribute(l.points.flat(), 3))
      t.extras.add(new Line(g, new LineBasicMaterial({ color: l.colour, linewidth: l.width ?? 2, depthTest: false })))
    }
    t.render()
  }, [lines, draft])

  const hit = (clientX: number, clientY: number): { at: number[]; patch: number | null } | null => {
    const t = three.current
    const target = t?.quads ?? t?.surface
    if (!t || !target) return null
    const rect = t.renderer.domElement.getBoundingClientRect()
    const ndc = new Vector2(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1)
    const ray = new Raycaster()
    ray.setFromCamera(ndc, t.camera)
    const h = ray.intersectObject(target, false)[0]
    if (!h) return null
    const local = t.root.worldToLocal(h.point.clone())
    const patch = t.quads && h.faceIndex != null ? t.quadPatch[h.faceIndex] ?? null : null
    return { at: local.toArray().map((v) => Math.round(v * 1000) / 1000), patch }
  }

  const down = useRef<{ x: number; y: number } | null>(null)
  const onPointerDown = (e: React.PointerEvent) => {
    down.current = { x: e.clientX, y: e.clientY }
    const t = three.current
    if (mode === 'draw' && t) {
      const h = hit(e.clientX, e.clientY)
      if (h) {
        t.controls.enabled = false
        drawing.current = [h.at]
        setDraft([h.at])
        ;(e.target as HTMLElement).setPointerCapture?.(e.pointerId)
      }
    }
  }
  const onPointerMove = (e: React.PointerEvent) => {
    if (dragging.current) {
      const h = hit(e.clientX, e.clientY)
      if (h) onMove?.(dragging.current, h.at)
      return
    }
    if (drawing.current) {
      const h = hit(e.clientX, e.clientY)
      if (h) {
        drawing.current.push(h.at)
        setDraft([...drawing.current])
      }
    }
  }
  const onPointerUp = (e: React.PointerEvent) => {
    const t = three.current
    if (t) t.controls.enabled = true
    if (dragging.current) {
      dragging.current = null
      return
    }
    if (drawing.current) {
      const pts = drawing.current
      drawing.current = null
      setDraft(null)
      if (pts.length > 1) onDraw?.(pts)
      return
    }
    const start = down.current
    down.current = null
    if (!start || Math.hypot(e.clientX - start.x, e.clientY - start.y) > 4) return // a drag turned the view
    const h = hit(e.clientX, e.clientY)
    if (!h) return
    if (mode === 'place') onPlace?.(h.at)
    else if (h.patch !== null) onPickPatch?.(h.patch)
  }

  const look = (view: View) => {
    const t = three.current
    const target = t?.quads ?? t?.surface
    if (!t || !target) return
    fit(t, target, view)
    t.render()
  }

  const t = three.current
  const size = host.current ? { w: host.current.clientWidth, h: host.current.clientHeight } : { w: 0, h: 0 }
  return (
    <div className={`knit-view mode-${mode}`} ref={host} data-testid="knit-view"
      onPointerDown={onPointerDown} onPointerMove={onPointerMove} onPointerUp={onPointerUp}>
      <div className="knit-views" role="group" aria-label="View from" onPointerDown={(e) => e.stopPropagation()}
        onPointerUp={(e) => e.stopPropagation()}>
        {(Object.keys(VIEWS) as View[]).map((v) => (
          <button key={v} type="button" onClick={() => look(v)}>{v}</button>
        ))}
      </div>
      <div className="knit-markers" role="group" aria-label="On the surface">
        {t &&
          markers.map((m) => {
            const p = new Vector3(...m.at).applyMatrix4(t.root.matrixWorld).project(t.camera)
            if (p.z > 1) return null
            return (
              <button key={m.key} type="button" aria-label={m.label} title={m.label}
                className={`knit-marker${m.movable ? ' movable' : ''}${m.small ? ' small' : ''}`}
                data-key={m.key}
                style={{ left: ((p.x + 1) / 2) * size.w, top: ((1 - p.y) / 2) * size.h, background: m.colour }}
                onPointerDown={(e) => {
                  if (!m.movable) return
                  e.stopPropagation()
                  dragging.current = m.key
                  if (three.current) three.current.controls.enabled = false
                  host.current?.setPointerCapture?.(e.pointerId)
                }}
                onPointerUp={(e) => e.stopPropagation()} // a click on a marker places nothing under it
              >
                <span className="knit-marker-text">{m.label.split(':')[0]}</span>
              </button>
            )
          })}
      </div>
    </div>
  )
}

/** Where the camera looks from, in three.js's y-up world (our z up): top, front (−y), side (+x), or aslant. */
const VIEWS = { top: [0, 1, 0.0001], front: [0, 0, 1], side: [1, 0, 0], aslant: [0.6, 0.55, 0.8] } as const
export type View = keyof typeof VIEWS

function fit(t: Pick<Stage, 'camera' | 'controls'>, obj: Mesh, view: View = 'aslant') {
  fitTo(t, obj, [...VIEWS[view]])
}
