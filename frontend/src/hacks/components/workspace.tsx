import { useEffect, useRef, useState } from 'react'
import {
  Color,
  Euler,
  GridHelper,
  Group,
  HemisphereLight,
  Mesh,
  MeshStandardMaterial,
  Object3D,
  type PerspectiveCamera,
  type Scene,
  Vector3,
  type WebGLRenderer,
} from 'three'
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js'
import type { OrbitControls } from 'three/addons/controls/OrbitControls.js'
import { TransformControls } from 'three/addons/controls/TransformControls.js'
import { createStage, fitTo } from '@/common/three-stage'
import { sceneUrl, type SolveResult } from '../api/hacks'
import { sceneMatrix, TO_GLTF } from '../model/frames'

/** A FabHaL frame the person moves with the gizmo: position (mm) and XYZ Euler angles (degrees), solver axes. */
export interface GizmoFrame {
  /** changes when the frame is another one (start ↔ target), so the gizmo is re-placed */
  key: string
  pos: number[]
  rot: number[]
  mode: 'translate' | 'rotate'
  onMove: (pos: number[], rot: number[]) => void
}

/** A primitive drawn as a handle over the scene: where it is (scene world, metres) and what it is. */
export interface Handle {
  key: string
  partId: string
  prim: string
  type: string
  label: string
  world: Vector3
  clickable: boolean
  selected: boolean
}

const PALETTE = ['#4c78a8', '#f58518', '#54a24b', '#b279a2', '#e45756', '#72b7b2', '#eeca3b', '#9d755d', '#bab0ac']
export const TYPE_COLOUR: Record<string, string> = {
  Rod: '#2f6db5', Hook: '#d9480f', Ring: '#2b8a3e', Clip: '#ae3ec9', Tube: '#1098ad', Edge: '#5c940d',
  Surface: '#868e96', Hemisphere: '#e67700',
}
/** A connection the answer says to fix (glue, tape, clip), marked in the scene where its two primitives meet. */
export interface FixMark {
  key: string
  /** its number in the list beside the verdict */
  n: number
  label: string
  world: Vector3
}

/**
 * The 3-D workspace: the solved assembly's real objects (the solve's glTF scene) in the pose gravity leaves them
 * (the rest pose, which the verdict judges), the designed pose as a faint grey ghost of every part that moved, with
 * orbit / pan / zoom and "fit to view". Primitives are small HTML handles laid over the canvas at their projected
 * positions, shown only while connecting (they would hide the parts otherwise) — a person clicks them (and tests
 * click them) like any button, and hovering one says what it is.
 */
export function Workspace({
  jobId,
  result,
  handles,
  selectedPart,
  onPick,
  fitSignal,
  showHandles,
  showDesigned,
  fixes = [],
  target,
  ghost,
  gizmo,
}: {
  jobId: string | null
  result: SolveResult | null
  handles: Handle[]
  selectedPart: string | null
  onPick: (h: Handle) => void
  fitSignal: number
  /** the primitives are drawn as handles only while the person connects */
  showHandles: boolean
  /** the designed pose drawn as a ghost behind the rest pose */
  showDesigned: boolean
  /** connections to fix, marked where they meet */
  fixes?: FixMark[]
  /** where the target primitive is wanted (scene world), drawn as a ring marker */
  target?: Vector3 | null
  /** the target part drawn as a ghost where it is wanted: its part id and solver frame (4×4 rows, mm) */
  ghost?: { partId: string; rows: number[][] } | null
  /** the start or target frame under a move / turn gizmo (three.js TransformControls) */
  gizmo?: GizmoFrame | null
}) {
  const host = useRef<HTMLDivElement>(null)
  const three = useRef<{
    renderer: WebGLRenderer
    scene: Scene
    camera: PerspectiveCamera
    controls: OrbitControls
    transform: TransformControls
    anchor: Object3D
    assembly: Object3D | null
    render: () => void
  } | null>(null)
  const [, setTick] = useState(0) // re-projects the handles when the camera moves
  const [hover, setHover] = useState<string | null>(null)
  const [loadError, setLoadError] = useState<string | null>(null)
  const [ghostOf, setGhostOf] = useState<string | null>(null)
  const [drawn, setDrawn] = useState<string[]>([])
  const designedGhost = useRef<Object3D | null>(null)
  const showDesignedRef = useRef(showDesigned)
  showDesignedRef.current = showDesigned
  // what a finished drag reports: read through a ref so the renderer's listener, made once, sees the latest props
  const gizmoDone = useRef<() => void>(() => {})

  // the renderer, once
  useEffect(() => {
    const stage = createStage(host.current!, { onRender: () => setTick((t) => t + 1) })
    const { scene, camera, renderer, controls, render } = stage
    scene.add(new HemisphereLight('#ffffff', '#8a8f98', 1.2))
    scene.add(new GridHelper(4, 40, '#b8c0cc', '#dde2e8'))
    // The gizmo moves an anchor inside a group that is the solver → scene transform, so the anchor's own position
    // is the frame's millimetres and its rotation the frame's, in the solver's z-up axes.
    const solverSpace = new Group()
    solverSpace.matrixAutoUpdate = false
    solverSpace.matrix.copy(TO_GLTF)
    const anchor = new Object3D()
    solverSpace.add(anchor)
    scene.add(solverSpace)
    const transform = new TransformControls(camera, renderer.domElement)
    transform.setSpace('local')
    transform.addEventListener('dragging-changed', (e) => {
      controls.enabled = !e.value // orbiting while dragging a handle would turn the view under the pointer
      if (!e.value) gizmoDone.current()
    })
    transform.addEventListener('change', render)
    scene.add(transform.getHelper())
    three.current = { renderer, scene, camera, controls, transform, anchor, assembly: null, render }
    return () => {
      transform.dispose()
      stage.dispose()
      three.current = null
    }
  }, [])

  // the solved scene: load, colour, place every part at rest; a grey ghost of the parts the designed pose has
  // elsewhere (more than a millimetre or a degree from rest)
  useEffect(() => {
    const t = three.current
    if (!t || !jobId || !result) return
    let cancelled = false
    new GLTFLoader().load(
      sceneUrl(jobId),
      (gltf) => {
        if (cancelled) return
        if (t.assembly) t.scene.remove(t.assembly)
        const root = gltf.scene
        const ids = Object.keys(result.parts)
        const placed = new Set<Object3D>()
        const designed = new Group()
        designed.name = 'designed-ghost'
        root.traverse((o) => {
          const id = ids.find((p) => o.name === p)
          if (!id || placed.has(o)) return
          placed.add(o)
          const pose = result.parts[id]
          o.matrixAutoUpdate = false
          o.matrix.copy(sceneMatrix(pose.matrix))
          const fell = result.fell_off.includes(id)
          const colour = fell ? '#e03131' : PALETTE[ids.indexOf(id) % PALETTE.length]
          o.traverse((m) => {
            if (m instanceof Mesh) {
              m.material = new MeshStandardMaterial({ color: colour, roughness: 0.55, metalness: 0.1 })
              m.userData.partId = id
            }
          })
          if (moved(pose.designed_matrix, pose.matrix)) {
            const copy = o.clone(true)
            copy.name = `${id} as designed`
            copy.matrix.copy(sceneMatrix(pose.designed_matrix))
            copy.traverse((m) => {
              if (m instanceof Mesh) {
                m.material = DESIGNED_MATERIAL
                m.userData.partId = undefined
              }
            })
            designed.add(copy)
          }
        })
        root.updateMatrixWorld(true)
        designed.visible = showDesignedRef.current
        root.add(designed)
        designedGhost.current = designed
        setGhostOf(null)
        if (ghost) {
          const original = root.getObjectByName(ghost.partId)
          if (original) {
            const copy = original.clone(true)
            copy.name = 'target-ghost'
            copy.matrixAutoUpdate = false
            copy.matrix.copy(sceneMatrix(ghost.rows))
            copy.traverse((m) => {
              if (m instanceof Mesh) {
                m.material = new MeshStandardMaterial({ color: '#e03131', transparent: true, opacity: 0.28, depthWrite: false })
                m.userData.partId = undefined
              }
            })
            root.add(copy)
            setGhostOf(ghost.partId)
          }
        }
        t.scene.add(root)
        t.assembly = root
        setDrawn(ids)
        fit(t, root)
      },
      undefined,
      () => !cancelled && setLoadError('the solved scene could not be loaded; solve again'),
    )
    return () => {
      cancelled = true
    }
  }, [jobId, result, ghost])

  useEffect(() => {
    const t = three.current
    if (!t || !designedGhost.current) return
    designedGhost.current.visible = showDesigned
    t.render()
  }, [showDesigned])

  // the selected part glows
  useEffect(() => {
    const t = three.current
    if (!t?.assembly) return
    t.assembly.traverse((m) => {
      if (m instanceof Mesh && m.material instanceof MeshStandardMaterial) {
        m.material.emissive = new Color(m.userData.partId && m.userData.partId === selectedPart ? '#ffd43b' : '#000000')
        m.material.emissiveIntensity = 0.45
      }
    })
    t.render()
  }, [selectedPart, result])

  useEffect(() => {
    const t = three.current
    if (t?.assembly) fit(t, t.assembly)
  }, [fitSignal])

  // the gizmo on the start or target frame
  const gizmoPlace = gizmo ? `${gizmo.key} ${gizmo.pos.join(',')} ${gizmo.rot.join(',')}` : null
  useEffect(() => {
    const t = three.current
    if (!t) return
    if (!gizmo) {
      t.transform.detach()
      t.render()
      return
    }
    t.anchor.position.set(gizmo.pos[0], gizmo.pos[1], gizmo.pos[2])
    t.anchor.rotation.copy(new Euler(...(gizmo.rot.map((d) => (d * Math.PI) / 180) as [number, number, number]), 'ZYX'))
    t.transform.attach(t.anchor)
    t.render()
    // the frame is re-placed only when the program says another one; the mode may change on its own
  }, [gizmoPlace]) // eslint-disable-line react-hooks/exhaustive-deps
  useEffect(() => {
    const t = three.current
    if (!t || !gizmo) return
    t.transform.setMode(gizmo.mode)
    t.render()
  }, [gizmo?.mode]) // eslint-disable-line react-hooks/exhaustive-deps
  gizmoDone.current = () => {
    const t = three.current
    if (!t || !gizmo) return
    const e = new Euler().setFromQuaternion(t.anchor.quaternion, 'ZYX')
    const round = (v: number) => Math.round(v * 10) / 10 + 0 // one decimal, and never "-0"
    gizmo.onMove(t.anchor.position.toArray().map(round), [e.x, e.y, e.z].map((r) => round((r * 180) / Math.PI)))
  }

  const t = three.current
  const size = host.current ? { w: host.current.clientWidth, h: host.current.clientHeight } : { w: 0, h: 0 }
  return (
    <div className="hacks-workspace" ref={host} data-testid="workspace" data-ghost={ghostOf ?? undefined}
      data-parts={drawn.join(' ')} data-gizmo={gizmo ? `${gizmo.key} ${gizmo.mode}` : undefined}>
      {loadError && <p className="error-banner" role="alert">{loadError}</p>}
      <div className="handles" role="group" aria-label="Primitives in the scene">
        {t && target && (() => {
          const p = target.clone().project(t.camera)
          if (p.z > 1) return null
          return (
            <span className="target-marker" data-testid="target-marker" title="where the target should be"
              style={{ left: ((p.x + 1) / 2) * size.w, top: ((1 - p.y) / 2) * size.h }} />
          )
        })()}
        {t &&
          fixes.map((f) => {
            const p = f.world.clone().project(t.camera)
            if (p.z > 1) return null
            return (
              <span key={f.key} className="fix-marker" data-fix={f.label} title={`fix ${f.label}`}
                style={{ left: ((p.x + 1) / 2) * size.w, top: ((1 - p.y) / 2) * size.h }}>
                <span className="fix-n">{f.n}</span>
              </span>
            )
          })}
        {t &&
          showHandles &&
          handles.map((h) => {
            const p = h.world.clone().project(t.camera)
            if (p.z > 1) return null
            const x = ((p.x + 1) / 2) * size.w, y = ((1 - p.y) / 2) * size.h
            return (
              <button
                key={h.key}
                type="button"
                className={`handle${h.clickable ? '' : ' dim'}${h.selected ? ' selected' : ''}`}
                style={{ left: x, top: y, background: TYPE_COLOUR[h.type.replace(/(Flex|Ctl)$/, '')] ?? '#495057' }}
                disabled={!h.clickable}
                aria-label={h.label}
                data-prim={`${h.partId}.${h.prim}`}
                onPointerEnter={() => setHover(h.key)}
                onPointerLeave={() => setHover((k) => (k === h.key ? null : k))}
                onClick={() => onPick(h)}
              >
                {hover === h.key && <span className="handle-tip">{h.label}</span>}
              </button>
            )
          })}
      </div>
    </div>
  )
}

// the designed pose behind the rest pose: faint, and never hiding what is in front of it
const DESIGNED_MATERIAL = new MeshStandardMaterial({ color: '#868e96', transparent: true, opacity: 0.18, depthWrite: false })

/** Whether a part's designed pose is visibly elsewhere than its rest pose: over 1 mm, or over about 1°. */
function moved(designed: number[][], rest: number[][]): boolean {
  const shift = Math.hypot(designed[0][3] - rest[0][3], designed[1][3] - rest[1][3], designed[2][3] - rest[2][3])
  // trace of Rdᵀ·Rr = 1 + 2 cos θ
  let trace = 0
  for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) trace += designed[j][i] * rest[j][i]
  const angle = Math.acos(Math.max(-1, Math.min(1, (trace - 1) / 2)))
  return shift > 1 || angle > Math.PI / 180
}

function fit(t: { camera: PerspectiveCamera; controls: OrbitControls; render: () => void }, root: Object3D) {
  fitTo(t, root)
  t.render()
}
