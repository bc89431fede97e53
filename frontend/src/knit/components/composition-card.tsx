import { errorText } from '@/common/api-client'
import { JobProgress } from '@/common/job-progress'
import type { KnitLayout, PlacedRule, RuleEntry } from '../api/knit'
import type { Composition } from '../hooks/use-composition'
import type { Layout } from '../hooks/use-layout'
import { RuleMenu } from './rule-menu'

/** The composition as a list (the rules placed, their axes, the lines drawn; each removable) and its meshing:
 * the stitch-patch size, Mesh it (or every size as one template), the job's progress and what it made. */
export function CompositionCard({ composition: c, rules, layouts, sizeCount, meshBlocked, onMesh, onMeshTemplate }: {
  composition: Composition
  rules: RuleEntry[]
  layouts: Layout
  sizeCount: number
  meshBlocked: boolean
  onMesh: () => void
  onMeshTemplate: () => void
}) {
  const { annotations, setAnnotations, suggested, chosenRule } = c
  const { layoutJob, templateJob, template, layout, layoutId, layoutQuery, gridServerError } = layouts
  return (
    <section className="card knit-compose" aria-label="Composition">
      <h2>Composition</h2>
      {c.placedSuggestion && (
        <p className="muted" data-testid="suggested-note">
          This shape’s suggested rules are placed ({suggested!.rules.map((r) => r.rule).join(', ')}): mesh it as it is,
          or move, remove and add rules.
        </p>
      )}
      {suggested && suggested.rules.length > 0 && annotations.rules.length === 0 && (
        <button type="button" onClick={c.placeSuggested}>
          Place the suggested rules ({suggested.rules.map((r) => r.rule).join(', ')})
        </button>
      )}
      <RuleMenu rules={rules} chosen={chosenRule} onChoose={c.chooseRule} />
      {chosenRule && c.places.length > 0 && (
        <div className="places" role="group" aria-label={`Places for ${chosenRule}`}>
          <span className="muted">Place {chosenRule} at:</span>
          {c.places.map((p) => (
            <button key={p.key} type="button" onClick={() => c.place(p.at)}>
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
          <input aria-label="Stitch-patch size (cm)" type="number" step={0.5} value={c.gridText}
            min={c.gridBounds.min} max={c.gridBounds.max} aria-invalid={c.gridProblem !== null || gridServerError !== null}
            aria-describedby="grid-error" onChange={(e) => c.setGridText(e.target.value)} />
        </label>
        <button type="button" onClick={onMesh} disabled={meshBlocked}>Mesh it</button>
        {sizeCount > 1 && (
          <button type="button" disabled={meshBlocked} onClick={onMeshTemplate}>
            Mesh all {sizeCount} sizes as one template
          </button>
        )}
      </div>
      <p id="grid-error" className="field-error" role="alert" data-testid="grid-error">
        {c.gridProblem ?? (gridServerError ? `The stitch-patch size: ${gridServerError}` : '')}
      </p>
      {sizeCount > 1 && <JobProgress job={templateJob.job} onCancel={() => void templateJob.cancel()} />}
      {templateJob.error && !gridServerError && <p className="refusal" role="alert">{errorText(templateJob.error)}</p>}
      {template && sizeCount > 1 && (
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
