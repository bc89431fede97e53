import { useState } from 'react'
import { FileDrop } from '@/common/file-drop'
import type { KnitFixtureEntry, KnitLayout, RuleEntry } from '../api/knit'
import type { Composition, DrawKind, SymmetryAxis } from '../hooks/use-composition'
import type { Shape } from '../hooks/use-shape'
import type { useSizes } from '../hooks/use-sizes'
import { morphLabel } from '../model/morph'
import { type DrawnLayout, KnitView, type Marker, type Polyline } from './knit-view'

const UNITS_TO_CM = { cm: 1, mm: 0.1, m: 100, in: 2.54 } as const
type Unit = keyof typeof UNITS_TO_CM
export const DRAW_LABEL: Record<DrawKind, string> = {
  course: 'a course stroke', wale: 'a wale stroke', seam: 'a seam', feature: 'a feature line',
}
/** The picker's entry for a mesh the person uploaded (it is not one of the shapes). */
const OWN_MESH = '(own mesh)'

/** The shape: a shape of the list or the person's mesh, its summary, the view (a click places, draws or turns it),
 * the running budget and the server's problems with the composition, the symmetry, its real size and its sizes. */
export function ShapeCard({ shape, sizes, composition: c, fixtures, rules, layout, shownLayout, marks, selectedPatch,
  namedPatches, onPickPatch, onFixture, onUpload, onRescale }: {
  shape: Shape
  sizes: ReturnType<typeof useSizes>
  composition: Composition
  fixtures: KnitFixtureEntry[]
  rules: RuleEntry[]
  layout: KnitLayout | null
  shownLayout: DrawnLayout | null
  marks: { markers: Marker[]; lines: Polyline[] }
  selectedPatch: number | null
  namedPatches: number[]
  onPickPatch: (patch: number | null) => void
  onFixture: (name: string) => void
  onUpload: (file: File, scale: number) => void
  onRescale: (heightCm: number) => void
}) {
  const [height, setHeight] = useState('')
  const { mesh, box } = shape
  // the shape picker shows what is loaded: a shape from the list (also when a saved design brought it back), or
  // the person's own mesh
  const loadedFixture = mesh && !shape.source ? fixtures.find((f) => mesh.name === `${f.name}.obj`) : undefined
  const pickerValue = loadedFixture?.name ?? (mesh ? OWN_MESH : '')
  const chosenTitle = rules.find((r) => r.code === c.chosenRule)?.title
  const { budget, server } = c
  return (
    <section className="card knit-scene" aria-label="Shape">
      <div className="knit-toolbar">
        <select aria-label="Start from a shape" value={pickerValue} onChange={(e) => e.target.value && e.target.value !== OWN_MESH && onFixture(e.target.value)}>
          {!mesh && <option value="">Start from a shape…</option>}
          {fixtures.map((f) => (
            <option key={f.name} value={f.name}>{f.title}</option>
          ))}
          {mesh && !loadedFixture && <option value={OWN_MESH} disabled>{mesh.name} (your mesh)</option>}
        </select>
        <UploadMesh onFile={(f, unit) => onUpload(f, UNITS_TO_CM[unit])} />
      </div>
      {shape.problem && <p className="refusal" role="alert">{shape.problem}</p>}
      {mesh && (
        <p className="knit-summary" data-testid="mesh-summary">
          <strong>{mesh.name}</strong>: {mesh.faces.toLocaleString()} triangles, {box?.size.map((v) => v.toFixed(1)).join(' × ')} cm,{' '}
          {mesh.boundaries === 0 ? 'closed' : `${mesh.boundaries} opening${mesh.boundaries > 1 ? 's' : ''}`}
          {mesh.genus ? `, ${mesh.genus} handle${mesh.genus > 1 ? 's' : ''}` : ''} (χ = {mesh.euler_characteristic}).{' '}
          {mesh.notes.length ? `Clean-up: ${mesh.notes.join('; ')}.` : 'Nothing needed cleaning up.'}
        </p>
      )}
      <KnitView geometry={sizes.shownGeometry} layout={shownLayout} markers={marks.markers} lines={marks.lines} mode={c.mode}
        onPlace={c.place} onDraw={c.draw} onMove={c.move} onPickPatch={onPickPatch}
        selectedPatch={selectedPatch} namedPatches={namedPatches} />
      {sizes.several && (
        <label className="field inline morph">
          size {morphLabel(sizes.sizes.map((v) => v.sizeCm), sizes.morph)}
          <input type="range" aria-label="Morph between sizes" min={0} max={sizes.sizes.length - 1} step={0.05} value={sizes.morph}
            onChange={(e) => sizes.setMorph(Number(e.target.value))} />
        </label>
      )}
      <p className="knit-hint" role="status">
        {c.chosenRule
          ? `Click on the shape where “${chosenTitle}” goes, or choose a place in the list beside the rules.`
          : c.drawKind
            ? `Drag on the shape to draw ${DRAW_LABEL[c.drawKind]}.`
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
        <button type="button" aria-pressed={c.mode === 'orbit'} onClick={() => c.chooseDraw(null)}>Turn the view</button>
        {(Object.keys(DRAW_LABEL) as DrawKind[]).map((k) => (
          <button key={k} type="button" aria-pressed={c.drawKind === k} disabled={!mesh}
            onClick={() => c.chooseDraw(c.drawKind === k ? null : k)}>
            Draw {DRAW_LABEL[k]}
          </button>
        ))}
        <label className="field inline">
          symmetry
          <select aria-label="Symmetry" value={c.symmetryAxis} onChange={(e) => c.setSymmetryAxis(e.target.value as SymmetryAxis)}>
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
              placeholder={shape.longest !== null ? shape.longest.toFixed(1) : ''} onChange={(e) => setHeight(e.target.value)} />
          </label>
          <button type="button" onClick={() => onRescale(Number(height))} disabled={!height}>Scale to this size</button>
          <label className="field inline">
            another size (cm)
            <input aria-label="Another size (cm)" type="number" min={1} step="any" value={sizes.sizeInput}
              onChange={(e) => sizes.setSizeInput(e.target.value)} />
          </label>
          <button type="button" onClick={() => void sizes.addSize()} disabled={!sizes.sizeInput}>Add this size</button>
        </div>
      )}
      {sizes.several && (
        <p className="knit-summary" data-testid="sizes">
          Sizes of one template: {sizes.sizes.map((v) => `${v.sizeCm} cm`).join(', ')}. <button type="button" className="link"
            onClick={sizes.forget}>Forget the sizes</button>
        </p>
      )}
    </section>
  )
}

function UploadMesh({ onFile }: { onFile: (file: File, unit: Unit) => void }) {
  const [unit, setUnit] = useState<Unit>('cm')
  return (
    <span className="upload-mesh">
      <FileDrop className="field inline" ariaLabel="Upload a mesh" accept=".obj,.ply,.stl,.off" onFiles={([f]) => onFile(f, unit)}>
        or upload a mesh
      </FileDrop>
      <label className="field inline">
        in
        <select aria-label="Mesh unit" value={unit} onChange={(e) => setUnit(e.target.value as Unit)}>
          {Object.keys(UNITS_TO_CM).map((u) => <option key={u} value={u}>{u}</option>)}
        </select>
      </label>
    </span>
  )
}
