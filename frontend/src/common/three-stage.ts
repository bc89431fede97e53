import { AmbientLight, Box3, Color, DirectionalLight, type Object3D, PerspectiveCamera, Scene, Vector3, WebGLRenderer } from 'three'
import { OrbitControls } from 'three/addons/controls/OrbitControls.js'

/** A three.js view in a host element: renderer, scene with soft lights, a camera with orbit / pan / zoom, kept at
 * the host's size. The 3-D views of the tools (FabHacks' workspace and object tagger, the knit shape) share it. */
export interface Stage {
  renderer: WebGLRenderer
  scene: Scene
  camera: PerspectiveCamera
  controls: OrbitControls
  /** draw a frame (and call ``onRender``, e.g. to re-project HTML handles) */
  render: () => void
  dispose: () => void
}

export function createStage(el: HTMLElement, { onRender, sun = 1.8, ambient = 0.5 }: {
  onRender?: () => void
  sun?: number
  ambient?: number
} = {}): Stage {
  const renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true }) // screenshots read it back
  renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2))
  el.prepend(renderer.domElement)
  const scene = new Scene()
  scene.background = new Color('#f4f6f8')
  scene.add(new AmbientLight('#ffffff', ambient))
  const key = new DirectionalLight('#ffffff', sun)
  key.position.set(2, 4, 3)
  const fill = new DirectionalLight('#ffffff', sun / 3)
  fill.position.set(-3, -2, -4)
  scene.add(key, fill)
  const camera = new PerspectiveCamera(40, 1, 0.005, 1e6)
  camera.position.set(1.2, 1.0, 1.6)
  const controls = new OrbitControls(camera, renderer.domElement)
  controls.enableDamping = false
  const render = () => {
    renderer.render(scene, camera)
    onRender?.()
  }
  controls.addEventListener('change', render)
  const resize = () => {
    const w = el.clientWidth, h = el.clientHeight
    renderer.setSize(w, h, false)
    renderer.domElement.style.width = '100%'
    renderer.domElement.style.height = '100%'
    camera.aspect = w / Math.max(h, 1)
    camera.updateProjectionMatrix()
    render()
  }
  const observer = new ResizeObserver(resize)
  observer.observe(el)
  resize()
  return {
    renderer, scene, camera, controls, render,
    dispose: () => {
      observer.disconnect()
      controls.dispose()
      renderer.dispose()
      renderer.domElement.remove()
    },
  }
}

/** Point the camera at ``obj`` from ``direction`` (world axes) so that all of it is in view. */
export function fitTo(stage: Pick<Stage, 'camera' | 'controls'>, obj: Object3D, direction: number[] = [0.6, 0.45, 0.8]) {
  obj.updateMatrixWorld(true)
  const box = new Box3().setFromObject(obj)
  if (box.isEmpty()) return
  const centre = box.getCenter(new Vector3())
  const radius = box.getSize(new Vector3()).length() / 2 || 0.2
  const distance = radius / Math.sin(((stage.camera.fov / 2) * Math.PI) / 180)
  stage.camera.position.copy(centre.clone().add(new Vector3(...direction).normalize().multiplyScalar(distance * 1.05)))
  stage.camera.near = distance / 100
  stage.camera.far = distance * 100
  stage.camera.updateProjectionMatrix()
  stage.controls.target.copy(centre)
  stage.controls.update()
}
