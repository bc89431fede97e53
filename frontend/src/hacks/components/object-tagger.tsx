import { useEffect, useRef, useState } from 'react'
import {
  ArrowHelper,
  Box3,
  BufferGeometry,
  Group,
  Mesh,
  MeshStandardMaterial,
  Raycaster,
  Vector2,
  Vector3,
} from 'three'
import { type Stage, createStage } from '@/common/three-stage'
import { OBJLoader } from 'three/addons/loaders/OBJLoader.js'
import { PLYLoader } from 'three/addons/loaders/PLYLoader.js'
import { STLLoader } from 'three/addons/loaders/STLLoader.js'
import { mergeVertices } from 'three/addons/utils/BufferGeometryUtils.js'
import { errorText } from '@/common/api-client'
import { FileDrop } from '@/common/file-drop'
import { type UserPart, simplifyObjectMesh } from '../api/hacks'
import { KINDS, type Kind, type Measured, asFrame, measure, neighbourhood } from '../model/measure'

/** What one unit of the file is in millimetres (a mesh file carries no unit). */
const UNITS = { mm: 1, cm: 10, m: 1000, in: 25.4 } as const
const MAX_FILE_BYTES = 20 * 2 ** 20

interface Tag {
  name: string
  measured: Measured
}

/** My own objects (the seed's tagging plugin, Fig. 4.18): load the mesh of something one owns, click where it
 * connects, say what kind of primitive is there; its axis and sizes are measured from the mesh (and editable),
 * and the result is saved as one of the user's own parts. */
export function ObjectTagger({ onSave, onClose }: { onSave: (part: UserPart) => Promise<string | null>; onClose: () => void }) {
  const host = useRef<HTMLDivElement>(null)
  const world = useRef<(Stage & { object: Group }) | null>(null)
  const geometry = useRef<BufferGeometry | null>(null)
  const [unit, setUnit] = useState<keyof typeof UNITS>('mm')
  const [kind, setKind] = useState<Kind>('Rod')
  const [tags, setTags] = useState<Tag[]>([])
  const [name, setName] = useState('MyObject')
  const [grams, setGrams] = useState('200')
  const [problem, setProblem] = useState<string | null>(null)
  const [loaded, setLoaded] = useState<string | null>(null)
  // the file as loaded, with the unit it was read in (the tags are measured in that scale)
  const [file, setFile] = useState<{ file: File; unit: string } | null>(null)
  const [saving, setSaving] = useState(false)

  useEffect(() => {
    const stage = createStage(host.current!, { sun: 2, ambient: 0.8 })
    const object = new Group()
    stage.scene.add(object)
    stage.camera.position.set(300, 200, 400)
    world.current = { ...stage, object }
    return () => stage.dispose()
  }, [])

  const load = async (file: File) => {
    setProblem(null)
    if (file.size > MAX_FILE_BYTES) return setProblem(`${file.name} is larger than 20 MB: decimate it first`)
    const ext = file.name.toLowerCase().split('.').pop()
    let g: BufferGeometry
    try {
      if (ext === 'obj') {
        const group = new OBJLoader().parse(await file.text())
        const first = group.children.find((c) => c instanceof Mesh) as Mesh | undefined
        if (!first) throw new Error('it has no faces')
        g = first.geometry as BufferGeometry
      } else if (ext === 'stl') g = new STLLoader().parse(await file.arrayBuffer())
      else if (ext === 'ply') g = new PLYLoader().parse(await file.arrayBuffer())
      else throw new Error('give an .obj, .stl or .ply file')
    } catch (e) {
      return setProblem(`${file.name} could not be read: ${e instanceof Error ? e.message : String(e)}`)
    }
    g.deleteAttribute('normal')
    g.deleteAttribute('uv')
    g = mergeVertices(g)
    g.scale(UNITS[unit], UNITS[unit], UNITS[unit])
    g.computeVertexNormals()
    geometry.current = g
    setFile({ file, unit })
    const w = world.current!
    w.object.clear()
    w.object.add(new Mesh(g, new MeshStandardMaterial({ color: '#adb5bd', roughness: 0.6 })))
    const box = new Box3().setFromObject(w.object)
    const centre = box.getCenter(new Vector3()), size = box.getSize(new Vector3()).length()
    w.camera.position.copy(centre.clone().add(new Vector3(0.6, 0.5, 0.8).normalize().multiplyScalar(size * 1.3)))
    w.camera.near = size / 1000
    w.camera.far = size * 100
    w.camera.updateProjectionMatrix()
    w.controls.target.copy(centre)
    w.controls.update()
    setTags([])
    setLoaded(`${file.name}: ${g.getAttribute('position').count} vertices, ${size.toFixed(0)} mm across`)
    w.render()
  }

  // a click (not a drag) on the object tags a primitive there
  const down = useRef<{ x: number; y: number } | null>(null)
  const click = (e: React.PointerEvent) => {
    const start = down.current
    down.current = null
    const w = world.current, g = geometry.current
    if (!w || !g || !start || Math.hypot(e.clientX - start.x, e.clientY - start.y) > 4) return
    const rect = w.renderer.domElement.getBoundingClientRect()
    const ndc = new Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1)
    const ray = new Raycaster()
    ray.setFromCamera(ndc, w.camera)
    const hit = ray.intersectObject(w.object, true)[0]
    if (!hit?.face) return
    const size = new Box3().setFromObject(w.object).getSize(new Vector3()).length()
    const vertices = g.getAttribute('position').array as Float32Array
    const near = neighbourhood(vertices, hit.point, size * 0.06)
    const m = measure(kind, near, hit.point, hit.face.normal.clone().normalize(), vertices)
    const base = kind.toLowerCase()
    const used = new Set(tags.map((t) => t.name))
    let tagName = base
    for (let i = 2; used.has(tagName); i++) tagName = `${base}${i}`
    setTags([...tags, { name: tagName, measured: m }])
    w.object.add(new ArrowHelper(m.z, m.origin, size * 0.15, '#d9480f'))
    w.render()
  }

  const setShape = (i: number, key: string, value: number) =>
    setTags(tags.map((t, j) => (j === i ? { ...t, measured: { ...t.measured, shape: { ...t.measured.shape, [key]: value } } } : t)))

  const save = async () => {
    if (!/^[A-Za-z_][A-Za-z0-9_]*$/.test(name)) return setProblem('the name must be one word a program can call (letters, digits, _)')
    if (!tags.length) return setProblem('click the object where it connects to tag at least one primitive')
    const part: UserPart = {
      name,
      mass_g: Number(grams) || undefined,
      attach_length: 0,
      prims: tags.map((t) => ({ var: t.name, type: t.measured.kind, params: t.measured.shape, ...asFrame(t.measured),
        is_open: t.measured.kind === 'Hook', is_open_for_connect: true })),
    }
    const g = geometry.current
    if (g) {
      g.computeBoundingBox()
      part.attach_length = g.boundingBox!.getSize(new Vector3()).length() / 2
    }
    setSaving(true)
    try {
      // the object itself, simplified by the server, is drawn in the scene and kept with the part (and the design)
      if (file) {
        const m = await simplifyObjectMesh(file.file, file.unit)
        part.mesh = { vertices: m.vertices, faces: m.faces }
      }
      const refused = await onSave(part)
      if (refused) setProblem(refused)
      else onClose()
    } catch (e) {
      setProblem(errorText(e))
    } finally {
      setSaving(false)
    }
  }

  return (
    <section className="object-tagger" aria-label="Tag my own object">
      <h3>My own object</h3>
      <div className="tagger-row">
        <FileDrop className="field" accept=".obj,.stl,.ply" ariaLabel="Object mesh" onFiles={([f]) => void load(f)}>
          Mesh (OBJ, STL, PLY)
        </FileDrop>
        <label className="field">
          its unit
          <select aria-label="Mesh unit" value={unit} onChange={(e) => setUnit(e.target.value as keyof typeof UNITS)}>
            {Object.keys(UNITS).map((u) => <option key={u}>{u}</option>)}
          </select>
        </label>
      </div>
      {loaded && <p className="muted">{loaded}</p>}
      <label className="field">
        Click on the object to tag a
        <select aria-label="Primitive kind to tag" value={kind} onChange={(e) => setKind(e.target.value as Kind)}>
          {KINDS.map((k) => <option key={k}>{k}</option>)}
        </select>
      </label>
      <div className="tagger-view" ref={host} data-testid="tagger-view"
        onPointerDown={(e) => (down.current = { x: e.clientX, y: e.clientY })} onPointerUp={click} />
      {tags.length > 0 && (
        <ul className="tags" aria-label="Tagged primitives">
          {tags.map((t, i) => (
            <li key={t.name}>
              <strong>{t.name}</strong> {t.measured.kind}
              {Object.entries(t.measured.shape).map(([k, v]) => (
                <label key={k} className="field inline">
                  {k}
                  <input type="number" step="any" value={v} aria-label={`${t.name} ${k}`}
                    onChange={(e) => setShape(i, k, Number(e.target.value))} />
                </label>
              ))}
              <button type="button" className="link danger" onClick={() => setTags(tags.filter((_, j) => j !== i))}>
                remove
              </button>
            </li>
          ))}
        </ul>
      )}
      <div className="tagger-row">
        <label className="field">
          Name
          <input aria-label="Object name" value={name} onChange={(e) => setName(e.target.value)} />
        </label>
        <label className="field">
          Weight (g)
          <input type="number" min={0} aria-label="Object weight (g)" value={grams} onChange={(e) => setGrams(e.target.value)} />
        </label>
      </div>
      {problem && <p className="refusal" role="alert">{problem}</p>}
      <button type="button" onClick={() => void save()} disabled={saving}>
        {saving ? 'Saving…' : 'Save to my parts'}
      </button>{' '}
      <button type="button" className="link" onClick={onClose}>Close</button>
    </section>
  )
}
