import { useState } from 'react'
import { errorText } from '@/common/api-client'
import { SavedDesignRow } from '@/common/saved-design-row'
import { useSavedDesign } from '@/common/use-saved-design'
import { type GalleryEntry, type HackDesign, type Part, createDesign, getDesign, listDesigns, saveDesign } from '../api/hacks'
import { useInteraction } from '../hooks/use-interaction'
import { useLibrary } from '../hooks/use-library'
import { useProgram } from '../hooks/use-program'
import { useScene } from '../hooks/use-scene'
import { useSolve } from '../hooks/use-solve'
import { type PrimRef, addConnectedPart, addConnection, primRef } from '../model/program'
import { LibraryPanel } from './library-panel'
import { ProgramCard } from './program-card'
import { SceneCard } from './scene-card'
import type { GizmoFrame, Handle } from './workspace'

type DesignBody = Parameters<typeof createDesign>[0]
const SAVED_DESIGNS = {
  list: listDesigns, get: getDesign, create: createDesign,
  save: (id: string, version: number, body: DesignBody) => saveDesign(id, { ...body, version }),
}

/** The FabHacks page: a program of parts and connections (typed, or built by clicks in the scene), pre-checked
 * and solved as a job for where gravity leaves it, the library and the person's own parts, saved designs. */
export function HacksApp() {
  const library = useLibrary()
  const program = useProgram(library.userParts)
  const { text, check, edit, tryEdit } = program
  const solving = useSolve(text, program.ok, library.userParts, program.preview)
  const ui = useInteraction()
  const { pending, setPending } = ui
  const scene = useScene(solving.result, check, library.byClass, pending, library.connects)
  const [name, setName] = useState('My hack')

  // a saved design named in the address opens here, in any browser
  const saved = useSavedDesign('hacks', SAVED_DESIGNS, async (d: HackDesign) => {
    setName(d.name)
    library.setOwned(d.owned)
    await library.setUserParts(d.parts)
    program.open(d.program)
  })

  // the gizmo edits the same Frame(…) line as the fields beside the program
  const gizmoPlaced = ui.gizmoOn === 'start' ? check?.starts[0] : ui.gizmoOn === 'target' ? check?.end : null
  // (a new object each render: the workspace re-places the gizmo only when the frame it shows changes)
  const gizmo: GizmoFrame | null =
    ui.gizmoOn && gizmoPlaced?.frame && gizmoPlaced.line
      ? {
          key: ui.gizmoOn,
          pos: gizmoPlaced.frame.pos,
          rot: gizmoPlaced.frame.rot,
          mode: ui.gizmoMode,
          onMove: (pos, rot) => program.moveFrame(ui.gizmoOn === 'start' ? 'Start' : 'Target', gizmoPlaced.line!, pos, rot),
        }
      : null

  const pick = async (h: Handle) => {
    if (!check) return
    const to: PrimRef = primRef(check, h.partId, h.prim)
    if (pending?.kind === 'attach') {
      try {
        const { text: next } = addConnectedPart(text, pending.part.name, pending.prim, to)
        if (await tryEdit(next, `Connecting ${pending.part.name}.${pending.prim} to ${to.ref}.${to.prim}`)) setPending(null)
      } catch (e) {
        program.setRefusal(errorText(e))
      }
    } else if (pending?.kind === 'join') {
      const from = primRef(check, pending.from.partId, pending.from.prim)
      if (await tryEdit(addConnection(text, from, to), `Connecting ${from.ref}.${from.prim} to ${to.ref}.${to.prim}`)) {
        setPending(null)
        ui.setConnecting(false)
      }
    } else {
      ui.setSelectedPart(h.partId)
      setPending({ kind: 'join', from: h })
    }
  }
  const openGallery = (g: GalleryEntry) => {
    setPending(null)
    ui.setSelectedPart(null)
    edit(g.program)
  }
  const startFrom = (env: Part) => {
    setPending(null)
    edit(
      `ASSEMBLY = Assembly()\nENV_start = Environment({"${env.name.toLowerCase()}": ${env.name}()})\n` +
        `ASSEMBLY.start_with(ENV_start, Frame([0, 0, 0], [0, 0, 0]))\n`,
    )
  }
  const startFromRod = (length: number | string, radius: number | string, height: number | string) => {
    setPending(null)
    ui.setSelectedPart(null)
    edit(
      `ASSEMBLY = Assembly()\nrod = Rod({"length": ${length}, "radius": ${radius}})\n` +
        `ENV_start = Environment({"rod": rod})\n` +
        `ASSEMBLY.start_with(ENV_start.rod, Frame([0, 0, ${height}], [90, 0, 90]))\n`,
    )
  }
  const familyEntry = library.gallery.data?.find((g) => g.program === text && Object.keys(g.parameters).length > 0) ?? null

  return (
    <div className="hacks-app">
      <SceneCard gallery={library.gallery.data ?? []} program={program} solving={solving} scene={scene} ui={ui} gizmo={gizmo}
        onOpenGallery={openGallery} onPick={(h) => void pick(h)} onTagged={library.addTagged} />
      <LibraryPanel
        parts={library.allParts}
        owned={library.owned}
        onOwned={library.setOwnedCount}
        onUserParts={(f) => void library.addUserPartsFile(f).then((refusal) => program.setRefusal(refusal))}
        onTagOwnObject={() => ui.setTagging(true)}
        ownMeshes={library.ownMeshes}
        error={library.parts.error}
        connects={library.connects}
        sceneTypes={new Set(scene.handles.map((h) => h.type))}
        hasDesign={!!check}
        onAttach={(part, prim, primType) => {
          program.setRefusal(null)
          setPending({ kind: 'attach', part, prim, primType })
        }}
        onStartFrom={startFrom}
        onStartFromRod={startFromRod}
      />
      <ProgramCard program={program} solving={solving} ui={ui} owned={library.owned} familyEntry={familyEntry}
        savedRow={
          <SavedDesignRow className="hacks-toolbar hacks-design-row" name={name} onName={setName}
            onSave={() => void saved.save({ name, program: text, owned: library.owned, parts: library.userParts })}
            canSave={!!text.trim()} designs={saved.designs.data ?? []} onOpen={(id) => void saved.open(id)}
            status={saved.status} />
        } />
    </div>
  )
}
