import { useQuery } from '@tanstack/react-query'
import { useState } from 'react'
import { useOpenApi } from '@/common/use-openapi'
import { queryKeys } from '@/common/query-keys'
import { SavedDesignRow } from '@/common/saved-design-row'
import { useSavedDesign } from '@/common/use-saved-design'
import { createSavedDesign, getSavedDesign, getVocabulary, type KnitDesign, listSavedDesigns, saveSavedDesign } from '../api/knit'
import { useComposition } from '../hooks/use-composition'
import { useLayout } from '../hooks/use-layout'
import { usePattern } from '../hooks/use-pattern'
import { useSceneMarks } from '../hooks/use-scene-marks'
import { useShape } from '../hooks/use-shape'
import { useShownLayout, useSizes } from '../hooks/use-sizes'
import { scaledAnnotations } from '../model/composition'
import { objText } from '../model/morph'
import { CompositionCard } from './composition-card'
import { PATCH_COLOURS } from './knit-view'
import { LabellingPanel } from './labelling-panel'
import { PatternPanel } from './pattern-panel'
import { ShapeCard } from './shape-card'

const SAVED_DESIGNS = { list: listSavedDesigns, get: getSavedDesign, create: createSavedDesign, save: saveSavedDesign }

/** The knit-template page: a shape, its composition placed by clicking, a quad layout meshed as a job, labels,
 * and the pattern (stitch charts, hand instructions, knitout checked on a virtual machine, yarn). */
export function KnitApp() {
  const vocabulary = useQuery({ queryKey: queryKeys.reference('knit', 'vocabulary'), queryFn: getVocabulary, staleTime: Infinity })
  // the bounds and defaults the server validates the numbers with, from its OpenAPI document
  const openapi = useOpenApi().data
  const shape = useShape()
  const composition = useComposition(shape.mesh, shape.geometry, openapi)
  const layouts = useLayout()
  const pattern = usePattern(openapi)
  const sizes = useSizes(shape)
  const shownLayout = useShownLayout(layouts.template, layouts.templateIds, sizes.sizes, sizes.morph, layouts.layout)
  const marks = useSceneMarks(composition, layouts.layout, shape.longest)
  const [name, setName] = useState('My knit')
  const { mesh, geometry } = shape
  const { layout, layoutId } = layouts

  // what was made from the layout is stale once it is meshed again; all of it, sizes too, once the shape changes
  const resetDownstream = () => {
    pattern.reset()
    layouts.reset()
    sizes.forget()
  }
  const pickFixture = (fixture: string) => shape.fromFixture(fixture, (suggested) => {
    // the shape comes with the composition it is meant for, placed: a first mesh needs no click on the view
    composition.suggest(suggested)
    resetDownstream()
  })
  const upload = (file: File, scale: number) => shape.fromFile(file, scale, () => {
    composition.clear()
    resetDownstream()
  })
  // real size: the same triangles uploaded again at the scale that makes the shape as tall as asked; what was
  // placed on it scales with it
  const rescale = async (want: number) => {
    if (!mesh || !geometry || !(want > 0) || shape.longest === null) return shape.setProblem('give the real size in cm (a number above 0)')
    const factor = want / (shape.longest || 1)
    const file = shape.source?.file ?? new File([objText(geometry)], mesh.name.endsWith('.obj') ? mesh.name : `${mesh.name}.obj`)
    const kept = composition.annotations
    if (await upload(file, (shape.source?.scale ?? 1) * factor)) composition.setAnnotations(scaledAnnotations(kept, factor))
  }

  const meshIt = () => {
    if (!mesh || composition.gridCm === null) return
    pattern.reset()
    layouts.mesh(mesh.id, composition.rulesDoc, composition.gridCm)
  }
  // the composition is placed on the first mesh: the one the rules were clicked on
  const meshTemplate = () => {
    if (!mesh || composition.gridCm === null) return
    const ids = [mesh.id, ...sizes.sizes.map((v) => v.mesh.id).filter((id) => id !== mesh.id)]
    layouts.meshTemplate(ids, composition.rulesDoc, composition.gridCm)
  }

  // saved designs: the address names the design, so a reload (or another browser) opens it
  const saved = useSavedDesign('knit', SAVED_DESIGNS, async (d: KnitDesign) => {
    setName(d.name)
    composition.restore(d.annotations)
    pattern.restore(d)
    await shape.reopen(d.mesh_id)
    layouts.reopen(d.layout_id)
  })
  const save = () => void saved.save({
    name, mesh_id: mesh?.id ?? null, annotations: composition.rulesDoc, layout_id: layout ? layoutId : null,
    labels: pattern.labels, gauge: pattern.gauge, ...(pattern.metres !== null ? { metres_per_100g: pattern.metres } : {}),
  })

  const rules = vocabulary.data?.rules ?? []
  const meshBlocked = !mesh || composition.gridProblem !== null || (composition.budget !== null && !composition.budget.ok)
  return (
    <div className="knit-app">
      <ShapeCard shape={shape} sizes={sizes} composition={composition} fixtures={vocabulary.data?.fixtures ?? []} rules={rules}
        layout={layout} shownLayout={shownLayout} marks={marks} selectedPatch={pattern.selectedPatch}
        namedPatches={pattern.namedPatches} onPickPatch={pattern.setSelectedPatch} onFixture={(f) => void pickFixture(f)}
        onUpload={(f, scale) => void upload(f, scale)} onRescale={(h) => void rescale(h)} />
      <CompositionCard composition={composition} rules={rules} layouts={layouts} sizeCount={sizes.sizes.length}
        meshBlocked={meshBlocked} onMesh={meshIt} onMeshTemplate={meshTemplate} />
      <section className="card knit-label" aria-label="Labelling and pattern">
        {layout && layoutId ? (
          <LabellingPanel layoutId={layoutId} layout={layout} labels={pattern.labels} onLabels={pattern.setLabels}
            textures={vocabulary.data?.textures ?? {}} selectedPatch={pattern.selectedPatch} onSelectPatch={pattern.setSelectedPatch}
            onNamed={pattern.setNamedPatches} colours={PATCH_COLOURS} />
        ) : (
          <p className="muted">Mesh the shape to label its patches: which way the rows go, seams, shaping and textures.</p>
        )}
        {layout && layoutId && (
          <PatternPanel job={pattern.patternJob} gauge={pattern.gauge} onGauge={pattern.setGauge} metres={pattern.metresText}
            onMetres={pattern.setMetresText} metresProblem={pattern.metresProblem} metresBounds={pattern.metresBounds}
            sizes={pattern.gradedText} onSizes={pattern.setGradedText} sizesProblem={pattern.graded.problem}
            onGenerate={() => pattern.generate(layoutId)} />
        )}
        <SavedDesignRow className="knit-toolbar save-row" name={name} onName={setName} onSave={save} canSave={!!mesh}
          designs={saved.designs.data ?? []} onOpen={(id) => void saved.open(id)} status={saved.status} />
      </section>
    </div>
  )
}
