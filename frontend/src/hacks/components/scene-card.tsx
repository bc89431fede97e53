import type { GalleryEntry, UserPart } from '../api/hacks'
import type { Interaction } from '../hooks/use-interaction'
import type { Program } from '../hooks/use-program'
import type { useScene } from '../hooks/use-scene'
import type { useSolve } from '../hooks/use-solve'
import { redo, undo } from '../model/program'
import { ObjectTagger } from './object-tagger'
import { SolveDetails, SolvePanel } from './solve-panel'
import { type GizmoFrame, type Handle, Workspace } from './workspace'

/** The workspace: the gallery, undo and redo, the view's controls and the gizmo; the solve's progress and verdict,
 * the answer at rest (and as designed, grey) with its handles, ghost and fixes; what a click does now. */
export function SceneCard({ gallery, program, solving, scene, ui, gizmo, onOpenGallery, onPick, onTagged }: {
  gallery: GalleryEntry[]
  program: Program
  solving: ReturnType<typeof useSolve>
  scene: ReturnType<typeof useScene>
  ui: Interaction
  gizmo: GizmoFrame | null
  onOpenGallery: (g: GalleryEntry) => void
  onPick: (h: Handle) => void
  onTagged: (part: UserPart) => Promise<string | null>
}) {
  const { history, setHistory, check, text, ok } = program
  const { result, solve, current } = solving
  const { pending, connecting } = ui
  return (
    <section className="hacks-scene card" aria-label="Workspace">
      <div className="hacks-toolbar">
        <select
          aria-label="Open from the gallery"
          value=""
          onChange={(e) => {
            const g = gallery.find((x) => x.name === e.target.value)
            if (g) onOpenGallery(g)
          }}
        >
          <option value="">Open from the gallery…</option>
          {gallery.map((g) => (
            <option key={g.name} value={g.name}>
              {g.title}
              {Object.keys(g.parameters).length ? ' (program search)' : ''}
            </option>
          ))}
        </select>
        <button type="button" onClick={() => setHistory(undo)} disabled={!history.past.length}>
          Undo
        </button>
        <button type="button" onClick={() => setHistory(redo)} disabled={!history.future.length}>
          Redo
        </button>
        <button type="button" onClick={ui.fit}>
          Fit to view
        </button>
        <button type="button" aria-pressed={ui.showHandles} disabled={!result}
          title="Show the primitives, click one, then the one to connect it to"
          onClick={() => {
            ui.setPending(null)
            ui.setConnecting((c) => !(c || pending !== null))
          }}>
          Connect primitives
        </button>
        <label className="check">
          <input type="checkbox" checked={ui.showDesigned} onChange={(e) => ui.setShowDesigned(e.target.checked)} />
          designed pose (grey)
        </label>
        <select className="narrow" aria-label="Gizmo" value={ui.gizmoOn ?? ''}
          onChange={(e) => ui.setGizmoOn((e.target.value || null) as 'start' | 'target' | null)}>
          <option value="">No gizmo</option>
          <option value="start" disabled={!check?.starts[0]?.frame}>Gizmo on the start</option>
          <option value="target" disabled={!check?.end?.frame}>Gizmo on the target</option>
        </select>
        {ui.gizmoOn && (
          <span className="segmented" role="group" aria-label="Gizmo mode">
            <button type="button" aria-pressed={ui.gizmoMode === 'translate'} onClick={() => ui.setGizmoMode('translate')}>
              Move
            </button>
            <button type="button" aria-pressed={ui.gizmoMode === 'rotate'} onClick={() => ui.setGizmoMode('rotate')}>
              Turn
            </button>
          </span>
        )}
      </div>
      {ui.tagging && <ObjectTagger onClose={() => ui.setTagging(false)} onSave={onTagged} />}
      <SolvePanel solve={solve} result={result} current={current} />
      <Workspace
        jobId={solving.jobId}
        result={result}
        handles={scene.handles}
        selectedPart={ui.selectedPart}
        onPick={onPick}
        fitSignal={ui.fitSignal}
        showHandles={ui.showHandles}
        showDesigned={ui.showDesigned}
        fixes={scene.fixMarks}
        target={scene.target}
        ghost={scene.ghost}
        gizmo={gizmo}
      />
      <p className="hacks-hint" role="status">
        {pending?.kind === 'attach'
          ? `Click where ${pending.part.name}.${pending.prim} (${pending.primType}) should connect — only primitives it can connect to are lit.`
          : pending?.kind === 'join'
            ? `Selected ${pending.from.label}: click the primitive to connect it to.`
            : connecting
              ? 'Click a primitive, then the one to connect it to.'
              : result
                ? 'At rest, as gravity leaves it' + (ui.showDesigned ? ' (grey: as designed)' : '') +
                  '. Pick a part in the library to add it, or press Connect primitives.'
                : text
                ? 'Checking and solving…'
                : 'Open a program from the gallery, or start from an environment in the library.'}
        {ui.showHandles && (
          <button type="button" className="link" onClick={ui.cancel}>
            Cancel
          </button>
        )}
      </p>
      {result && !current && !ok && (
        <p className="muted" role="status">
          The scene shows the last version that checked; fix the problems in the program to see this one.
        </p>
      )}
      {program.refusal && (
        <p className="refusal" role="alert">
          {program.refusal}
        </p>
      )}
      {result && <SolveDetails result={result} onShowLine={ui.showLine} />}
    </section>
  )
}
