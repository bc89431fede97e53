import { AmbientLight, Box3, BufferGeometry, Color, DirectionalLight, Float32BufferAttribute, Mesh, MeshStandardMaterial,
  type Object3D, PerspectiveCamera, Scene, Vector3, WebGLRenderer } from 'three'
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js'
import { partMeshUrl } from '../api/hacks'

/** Library thumbnails rendered in the browser from each part's own mesh, one at a time by one small offscreen
 * renderer (software WebGL is slow: a queue keeps the page responsive), cached for the visit. */
const cache = new Map<string, Promise<string>>()
let renderer: WebGLRenderer | null = null
let queue: Promise<unknown> = Promise.resolve()
const SIZE = 96

/** A user's own object's display mesh (vertices mm, faces as vertex indices), drawn instead of a library mesh. */
export interface OwnMesh {
  vertices: number[][]
  faces: number[][]
}

export function thumbnail(name: string, own?: OwnMesh): Promise<string> {
  const key = own ? `own:${name}:${own.vertices.length}:${own.faces.length}` : name
  let hit = cache.get(key)
  if (!hit) {
    hit = new Promise<string>((resolve, reject) => {
      queue = queue.then(() => render(name, own).then(resolve, reject))
    })
    cache.set(key, hit)
  }
  return hit
}

/** A three.js mesh of an own object's arrays. */
export function ownMeshObject(own: OwnMesh): Mesh {
  const g = new BufferGeometry()
  g.setAttribute('position', new Float32BufferAttribute(own.vertices.flat(), 3))
  g.setIndex(own.faces.flat())
  g.computeVertexNormals()
  return new Mesh(g)
}

async function render(name: string, own?: OwnMesh): Promise<string> {
  renderer ??= new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true, alpha: true })
  renderer.setSize(SIZE, SIZE, false)
  const gltf: { scene: Object3D } = own ? { scene: ownMeshObject(own) } : await new GLTFLoader().loadAsync(partMeshUrl(name))
  const scene = new Scene()
  scene.background = new Color('#ffffff')
  scene.add(new AmbientLight('#ffffff', 0.9))
  const sun = new DirectionalLight('#ffffff', 2)
  sun.position.set(1, 2, 3)
  scene.add(sun)
  gltf.scene.traverse((m) => {
    if (m instanceof Mesh) m.material = new MeshStandardMaterial({ color: '#4c78a8', roughness: 0.5 })
  })
  scene.add(gltf.scene)
  const box = new Box3().setFromObject(gltf.scene)
  const centre = box.getCenter(new Vector3())
  const radius = box.getSize(new Vector3()).length() / 2 || 0.05
  const camera = new PerspectiveCamera(35, 1, radius / 100, radius * 100)
  camera.position.copy(centre.clone().add(new Vector3(0.7, 0.5, 0.9).normalize().multiplyScalar(radius * 3.2)))
  camera.lookAt(centre)
  renderer.render(scene, camera)
  return renderer.domElement.toDataURL('image/png')
}
