import { useCallback, useState } from 'react'
import { errorText } from '@/common/api-client'
import {
  type Annotations,
  type MeshGeometry,
  type MeshSummary,
  createFixtureMesh,
  getMesh,
  getMeshGeometry,
  uploadMesh,
} from '../api/knit'

/** The shape on the page: a mesh of the list or the person's own, its triangles, and what went wrong loading it. */
export function useShape() {
  const [mesh, setMesh] = useState<MeshSummary | null>(null)
  const [geometry, setGeometry] = useState<MeshGeometry | null>(null)
  // the person's own file and the scale it was read at (to upload it again at another size)
  const [source, setSource] = useState<{ file: File; scale: number } | null>(null)
  const [problem, setProblem] = useState<string | null>(null)

  // the triangles first: the summary, the size field and the rules appear with the shape they are about
  const show = useCallback(async (m: MeshSummary) => {
    const g = await getMeshGeometry(m.id)
    setGeometry(g)
    setMesh(m)
  }, [])

  /** A shape of the list; ``apply`` takes the composition it comes with, before the shape is shown. */
  const fromFixture = async (name: string, apply: (suggested: Annotations) => void) => {
    setProblem(null)
    try {
      const made = await createFixtureMesh(name)
      setSource(null)
      apply(made.annotations)
      await show(made.mesh)
      return true
    } catch (e) {
      setProblem(errorText(e))
      return false
    }
  }

  /** The person's mesh, read at ``scale`` (cm per unit); ``apply`` forgets what was made from the last shape. */
  const fromFile = async (file: File, scale: number, apply: () => void) => {
    setProblem(null)
    try {
      const m = await uploadMesh(file, scale)
      setSource({ file, scale })
      apply()
      await show(m)
      return true
    } catch (e) {
      setProblem(errorText(e))
      return false
    }
  }

  /** The mesh a saved design names (no file of the person's: the stored mesh is the source). */
  const reopen = useCallback(async (meshId: string | null) => {
    setSource(null)
    if (meshId) await show(await getMesh(meshId))
  }, [show])

  const box = mesh?.bounding_box_cm
  const longest = box ? Math.max(...box.size) : null
  return { mesh, geometry, source, problem, setProblem, box, longest, fromFixture, fromFile, reopen }
}

export type Shape = ReturnType<typeof useShape>
