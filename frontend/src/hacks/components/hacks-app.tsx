import { useQuery, useQueryClient } from '@tanstack/react-query'
import { useCallback, useEffect, useMemo, useRef, useState } from 'react'
import { Vector3 } from 'three'
import { errorText, isApiError, toApiError } from '@/common/api-client'
import { ErrorBanner } from '@/common/error-banner'
import { useJob } from '@/common/use-job'
import {
  type Diagnostic,
  type GalleryEntry,
  type Part,
  type ProgramCheck,
  type SearchResult,
  type SolveResult,
  type Bindings,
  type HackDesign,
  type UserPart,
  checkProgram,
  checkUserParts,
  createDesign,
  getConnectivity,
  getDesign,
  listDesigns,
  listGallery,
  listParts,
  saveDesign,
  sceneUrl,
  startSearch,
  startSolve,
} from '../api/hacks'
import { frameRows, primitiveWorld, timesInverse } from '../model/frames'
import {
  type History,
  type PrimRef,
  addConnectedPart,
  addConnection,
  historyOf,
  primRef,
  pushHistory,
  redo,
  removePart,
  setConnectionOptions,
  setFrame,
  undo,
} from '../model/program'
import { fixesOf, verdictWords } from '../model/verdict'
import { ConnectionTree } from './connection-tree'
import { FrameFields } from './frame-fields'
import { LibraryPanel } from './library-panel'
import { ObjectTagger } from './object-tagger'
import { ProgramEditor, type ShowAt } from './program-editor'
import { SearchPanel } from './search-panel'
import { SolveDetails, SolvePanel } from './solve-panel'
import type { OwnMesh } from './thumbnails'
import { type FixMark, type GizmoFrame, type Handle, Workspace } from './workspace'

const IDENTITY = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
const DRAFT_KEY = 'ecofab.hacks.draft'

/** What the person is doing with a click in the scene. */
type Pending =
  | { kind: 'attach'; part: Part; prim: string; primType: string } // a library part waits for where it goes
  | { kind: 'join'; from: Handle } // a primitive in the scene waits for the one it connects to
  | null

/** The answer of the pre-check for a program text: the check, or the problem that says where it is not FabHaL. */
interface Checked {
  text: string
  check: ProgramCheck | null
  problem: Diagnostic | null
}

async function checkText(text: string, parts: UserPart[], signal?: AbortSignal, bindings: Bindings = {}): Promise<Checked> {
  try {
    return { text, check: await checkProgram(text, parts, signal, bindings), problem: null }
  } catch (e) {
    if (isApiError(e) && e.status === 422) {
      const p = e.problem
      return {
        text,
        check: null,
        problem: { message: (p.detail ?? p.title).replace(/^line \d+(, column \d+)?: /, ''), line: (p.line as number) ?? null, col: (p.column as number) ?? null, severity: 'error' },
      }
    }
    throw e
  }
}

export function HacksApp() {
  const parts = useQuery({ queryKey: ['hacks', 'parts'], queryFn: listParts, staleTime: Infinity })
  const gallery = useQuery({ queryKey: ['hacks', 'gallery'], queryFn: listGallery, staleTime: Infinity })
  const connectivity = useQuery({ queryKey: ['hacks', 'connectivity'], queryFn: getConnectivity, staleTime: Infinity })
  const [history, setHistory] = useState<History>(() => historyOf(localStorage.getItem(DRAFT_KEY) ?? ''))
  const text = history.present
  const [checked, setChecked] = useState<Checked | null>(null)
  const [checkError, setCheckError] = useState<unknown>(null)
  const [pending, setPending] = useState<Pending>(null)
  const [refusal, setRefusal] = useState<string | null>(null)
  const [selectedPart, setSelectedPart] = useState<string | null>(null)
  const [fitSignal, setFitSignal] = useState(0)
  // the primitives are shown (as handles to click) only while connecting: otherwise they hide the parts
  const [connecting, setConnecting] = useState(false)
  const [showDesigned, setShowDesigned] = useState(true)
  // a Start / Target change the page could not write into the program, said beside the fields
  const [frameProblem, setFrameProblem] = useState<string | null>(null)
  const [showAt, setShowAt] = useState<ShowAt | null>(null)
  // the saved design this page edits (null until first saved), its owned-part counts and the user's own parts
  const [saved, setSaved] = useState<HackDesign | null>(null)
  const [name, setName] = useState('My hack')
  const [owned, setOwned] = useState<Record<string, number>>({})
  const [userParts, setUserParts] = useState<UserPart[]>([])
  const [userPartViews, setUserPartViews] = useState<Part[]>([])
  // a search variant shown in the scene: the family's free names bound to its values (cleared by any edit)
  const [preview, setPreview] = useState<Bindings>({})
  const [tagging, setTagging] = useState(false)
  // which frame the gizmo is on, and whether it moves or turns it
  const [gizmoOn, setGizmoOn] = useState<'start' | 'target' | null>(null)
  const [gizmoMode, setGizmoMode] = useState<'translate' | 'rotate'>('translate')
  const [saveState, setSaveState] = useState<{ ok: boolean; text: string } | null>(null)
  const queryClient = useQueryClient()
  const designs = useQuery({ queryKey: ['hacks', 'designs'], queryFn: listDesigns })
  const solve = useJob<SolveResult>()
  const search = useJob<SearchResult>()
  const solvedText = useRef<string | null>(null)

  const ownMeshes = useMemo(
    () => Object.fromEntries(userParts.filter((p) => p.mesh).map((p) => [p.name as string, p.mesh as OwnMesh])),
    [userParts],
  )
  const allParts = useMemo(() => [...(parts.data ?? []), ...userPartViews], [parts.data, userPartViews])
  const byClass = useMemo(() => new Map(allParts.map((p) => [p.name, p])), [allParts])
  const connectable = useMemo(
    () => new Set((connectivity.data?.pairs ?? []).map((p) => [...p].sort().join('|'))),
    [connectivity.data],
  )
  // a primitive's type names its variant too (HookFlex, RodCtl): Table 4.2 is about the base kind
  const connects = useCallback(
    (a: string, b: string) => connectable.has([baseKind(a), baseKind(b)].sort().join('|')),
    [connectable],
  )

  useEffect(() => {
    if (text) localStorage.setItem(DRAFT_KEY, text)
  }, [text])

  // every version of the text is pre-checked (milliseconds); a clean one is solved as a job
  useEffect(() => {
    if (!text.trim()) {
      setChecked(null)
      return
    }
    const ctl = new AbortController()
    const timer = setTimeout(() => {
      checkText(text, userParts, ctl.signal, preview).then(
        (c) => {
          setChecked(c)
          setCheckError(null)
        },
        (e) => !ctl.signal.aborted && setCheckError(e),
      )
    }, 250)
    return () => {
      clearTimeout(timer)
      ctl.abort()
    }
  }, [text, userParts, preview])

  const ok = checked?.text === text && checked.check?.ok === true
  const solveKey = `${text}\u0000${JSON.stringify(preview)}`
  useEffect(() => {
    if (!ok || solvedText.current === solveKey) return
    solvedText.current = solveKey
    void solve.start(() => startSolve(text, userParts, preview))
  }, [ok, text, solve, userParts, preview, solveKey])

  // a saved design named in the address opens here, in any browser
  const openDesign = useCallback(async (id: string) => {
    try {
      const d = await getDesign(id)
      setSaved(d)
      setName(d.name)
      setOwned(d.owned)
      setUserParts(d.parts)
      setUserPartViews(d.parts.length ? await checkUserParts(d.parts) : [])
      setHistory(historyOf(d.program))
      const url = new URL(window.location.href)
      url.searchParams.set('design', id)
      window.history.replaceState(null, '', url)
    } catch (e) {
      setSaveState({ ok: false, text: errorText(e) })
    }
  }, [])
  useEffect(() => {
    const id = new URLSearchParams(window.location.search).get('design')
    if (id) void openDesign(id)
  }, [openDesign])

  const save = async () => {
    const body = { name, program: text, owned, parts: userParts }
    try {
      const d = saved ? await saveDesign(saved.id, { ...body, version: saved.version }) : await createDesign(body)
      setSaved(d)
      setSaveState({ ok: true, text: `Saved (version ${d.version})` })
      const url = new URL(window.location.href)
      url.searchParams.set('design', d.id)
      window.history.replaceState(null, '', url)
      void queryClient.invalidateQueries({ queryKey: ['hacks', 'designs'] })
    } catch (e) {
      setSaveState({ ok: false, text: errorText(e) })
    }
  }

  const addUserParts = async (file: File) => {
    try {
      let parsed: unknown
      try {
        parsed = JSON.parse(await file.text())
      } catch (e) {
        throw new Error(`${file.name} is not JSON (${e instanceof Error ? e.message : String(e)})`)
      }
      const list = (Array.isArray(parsed) ? parsed : [parsed]) as UserPart[]
      const next = [...userParts.filter((p) => !list.some((q) => q.name === p.name)), ...list]
      setUserPartViews(await checkUserParts(next))
      setUserParts(next)
      setRefusal(null)
    } catch (e) {
      setRefusal(`${file.name} refused: ${errorText(e)}`)
    }
  }

  const edit = (next: string) => {
    setRefusal(null)
    setFrameProblem(null)
    setPreview({})
    setHistory((h) => pushHistory(h, next))
  }

  /** A click-built change: checked before it is kept, so a refused connection says why and changes nothing. */
  const tryEdit = async (next: string, what: string) => {
    const c = await checkText(next, userParts)
    const error = c.problem ?? c.check?.diagnostics.find((d) => d.severity === 'error') ?? null
    if (error) {
      setRefusal(`${what} refused: ${error.message}`)
      return false
    }
    setRefusal(null)
    setHistory((h) => pushHistory(h, next))
    return true
  }

  const result = solve.job?.status === 'succeeded' ? (solve.result ?? null) : null
  const check = checked?.check ?? null
  const handles: Handle[] = useMemo(() => {
    if (!result || !check) return []
    const out: Handle[] = []
    for (const p of check.parts) {
      const pose = result.parts[p.id]
      if (!pose) continue
      const prims = p.primitive
        ? [{ name: p.id, type: p.primitive, base: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]] }]
        : (byClass.get(p.type ?? '')?.primitives ?? [])
      for (const prim of prims) {
        const world: Vector3 = primitiveWorld(pose.matrix, prim.base)
        const ref = primRef(check, p.id, prim.name)
        let clickable = true
        if (pending?.kind === 'attach') clickable = connects(pending.primType, prim.type)
        if (pending?.kind === 'join') clickable = p.id !== pending.from.partId && connects(pending.from.type, prim.type)
        out.push({
          key: `${p.id}.${prim.name}`,
          partId: p.id,
          prim: prim.name,
          type: prim.type,
          label: `${ref.ref}.${ref.prim} · ${prim.type}`,
          world,
          clickable,
          selected: pending?.kind === 'join' && pending.from.key === `${p.id}.${prim.name}`,
        })
      }
    }
    return out
  }, [result, check, byClass, pending, connects])

  // the target part where it is wanted: the frame that puts its target primitive at the end frame, position and
  // turn (the solver matches the turn only up to the primitive's symmetry, so this is one of the wanted poses)
  const ghost = useMemo(() => {
    if (!result || !check?.end?.frame) return null
    const [head, primName] = check.end.ref.split('.')
    const env = check.environments.find((e) => e.id === head)
    const partId = env ? Object.values(env.members)[0] : head
    const pose = result.parts[partId]
    const cls = check.parts.find((p) => p.id === partId)?.type
    // the end is a primitive of a part, or the part itself (its own frame: no base)
    const base = primName ? byClass.get(cls ?? '')?.primitives.find((p) => p.name === primName)?.base : IDENTITY
    if (!pose || !base) return null
    const at = primitiveMm(pose.designed_matrix, base)
    const { pos, rot } = check.end.frame
    if (Math.hypot(...pos.map((v, i) => v - at[i])) < 1) return null // it is there already: no ghost over the part
    return { partId, rows: timesInverse(frameRows(pos, rot), base) }
  }, [result, check, byClass])

  /** A Start / Target change written into the program; what cannot be written is said beside the fields. */
  const moveFrame = (label: string, line: number, pos: number[], rot: number[]) => {
    let next: string
    try {
      next = setFrame(text, line, pos, rot)
    } catch (e) {
      setFrameProblem(`${label} not changed: ${e instanceof Error ? e.message : String(e)}`)
      return
    }
    edit(next)
  }

  // the gizmo edits the same Frame(…) line as the fields beside the program
  const gizmoPlaced = gizmoOn === 'start' ? check?.starts[0] : gizmoOn === 'target' ? check?.end : null
  // (a new object each render: the workspace re-places the gizmo only when the frame it shows changes)
  const gizmo: GizmoFrame | null =
    gizmoOn && gizmoPlaced?.frame && gizmoPlaced.line
      ? {
          key: gizmoOn,
          pos: gizmoPlaced.frame.pos,
          rot: gizmoPlaced.frame.rot,
          mode: gizmoMode,
          onMove: (pos, rot) => moveFrame(gizmoOn === 'start' ? 'Start' : 'Target', gizmoPlaced.line!, pos, rot),
        }
      : null

  // the connections the answer says to fix, numbered as in the list and marked where their primitives are at rest
  const fixMarks = useMemo<FixMark[]>(() => {
    if (!result || !check) return []
    return fixesOf(result).flatMap((f, i) => {
      const a = primitiveAtRest(check, result, byClass, f.a), b = primitiveAtRest(check, result, byClass, f.b)
      const at = a && b ? a.clone().add(b).multiplyScalar(0.5) : (a ?? b)
      return at ? [{ key: `${i} ${f.a} ${f.b}`, n: i + 1, label: `${f.a} ↔ ${f.b}`, world: at }] : []
    })
  }, [result, check, byClass])

  const pick = async (h: Handle) => {
    if (!check) return
    const to: PrimRef = primRef(check, h.partId, h.prim)
    if (pending?.kind === 'attach') {
      try {
        const { text: next } = addConnectedPart(text, pending.part.name, pending.prim, to)
        if (await tryEdit(next, `Connecting ${pending.part.name}.${pending.prim} to ${to.ref}.${to.prim}`)) setPending(null)
      } catch (e) {
        setRefusal(errorText(e))
      }
    } else if (pending?.kind === 'join') {
      const from = primRef(check, pending.from.partId, pending.from.prim)
      if (await tryEdit(addConnection(text, from, to), `Connecting ${from.ref}.${from.prim} to ${to.ref}.${to.prim}`)) {
        setPending(null)
        setConnecting(false)
      }
    } else {
      setSelectedPart(h.partId)
      setPending({ kind: 'join', from: h })
    }
  }

  const openGallery = (g: GalleryEntry) => {
    setPending(null)
    setSelectedPart(null)
    edit(g.program)
  }
  const startFrom = (env: Part) => {
    setPending(null)
    edit(
      `ASSEMBLY = Assembly()\nENV_start = Environment({"${env.name.toLowerCase()}": ${env.name}()})\n` +
        `ASSEMBLY.start_with(ENV_start, Frame([0, 0, 0], [0, 0, 0]))\n`,
    )
  }
  const diagnostics: Diagnostic[] = checked?.text === text ? (checked.problem ? [checked.problem] : (checked.check?.diagnostics ?? [])) : []
  const familyEntry = gallery.data?.find((g) => g.program === text && Object.keys(g.parameters).length > 0) ?? null
  const usedParts = check ? check.parts.map((p) => p.type ?? p.primitive ?? p.id) : []
  const usedCount = count(usedParts.map((p) => p.split('(')[0]))
  const overOwned = Object.entries(usedCount).filter(([k, n]) => owned[k] !== undefined && n > owned[k])

  return (
    <div className="hacks-app">
      <section className="hacks-scene card" aria-label="Workspace">
        <div className="hacks-toolbar">
          <select
            aria-label="Open from the gallery"
            value=""
            onChange={(e) => {
              const g = gallery.data?.find((x) => x.name === e.target.value)
              if (g) openGallery(g)
            }}
          >
            <option value="">Open from the gallery…</option>
            {(gallery.data ?? []).map((g) => (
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
          <button type="button" onClick={() => setFitSignal((n) => n + 1)}>
            Fit to view
          </button>
          <button type="button" aria-pressed={connecting || pending !== null} disabled={!result}
            title="Show the primitives, click one, then the one to connect it to"
            onClick={() => {
              setPending(null)
              setConnecting((c) => !(c || pending !== null))
            }}>
            Connect primitives
          </button>
          <label className="check">
            <input type="checkbox" checked={showDesigned} onChange={(e) => setShowDesigned(e.target.checked)} />
            designed pose (grey)
          </label>
          <select className="narrow" aria-label="Gizmo" value={gizmoOn ?? ''}
            onChange={(e) => setGizmoOn((e.target.value || null) as 'start' | 'target' | null)}>
            <option value="">No gizmo</option>
            <option value="start" disabled={!check?.starts[0]?.frame}>Gizmo on the start</option>
            <option value="target" disabled={!check?.end?.frame}>Gizmo on the target</option>
          </select>
          {gizmoOn && (
            <span className="segmented" role="group" aria-label="Gizmo mode">
              <button type="button" aria-pressed={gizmoMode === 'translate'} onClick={() => setGizmoMode('translate')}>
                Move
              </button>
              <button type="button" aria-pressed={gizmoMode === 'rotate'} onClick={() => setGizmoMode('rotate')}>
                Turn
              </button>
            </span>
          )}
        </div>
        {tagging && (
          <ObjectTagger
            onClose={() => setTagging(false)}
            onSave={async (part) => {
              const next = [...userParts.filter((p) => p.name !== part.name), part]
              try {
                setUserPartViews(await checkUserParts(next))
                setUserParts(next)
                return null
              } catch (e) {
                return errorText(e)
              }
            }}
          />
        )}
        <SolvePanel solve={solve} result={result} current={solvedText.current === solveKey} />
        <Workspace
          jobId={result ? solve.job!.id : null}
          result={result}
          handles={handles}
          selectedPart={selectedPart}
          onPick={(h) => void pick(h)}
          fitSignal={fitSignal}
          showHandles={connecting || pending !== null}
          showDesigned={showDesigned}
          fixes={fixMarks}
          target={check?.end?.frame ? targetWorld(check.end.frame.pos) : null}
          ghost={ghost}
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
                  ? 'At rest, as gravity leaves it' + (showDesigned ? ' (grey: as designed)' : '') +
                    '. Pick a part in the library to add it, or press Connect primitives.'
                  : text
                  ? 'Checking and solving…'
                  : 'Open a program from the gallery, or start from an environment in the library.'}
          {(pending || connecting) && (
            <button type="button" className="link" onClick={() => {
              setPending(null)
              setConnecting(false)
            }}>
              Cancel
            </button>
          )}
        </p>
        {result && solvedText.current !== solveKey && !ok && (
          <p className="muted" role="status">
            The scene shows the last version that checked; fix the problems in the program to see this one.
          </p>
        )}
        {refusal && (
          <p className="refusal" role="alert">
            {refusal}
          </p>
        )}
        {result && <SolveDetails result={result} onShowLine={(line) => setShowAt({ line, seq: Date.now() })} />}
      </section>

      <LibraryPanel
        parts={allParts}
        owned={owned}
        onOwned={(part, n) =>
          setOwned((o) => {
            const next = { ...o }
            if (n === null) delete next[part]
            else next[part] = n
            return next
          })
        }
        onUserParts={(f) => void addUserParts(f)}
        onTagOwnObject={() => setTagging(true)}
        ownMeshes={ownMeshes}
        error={parts.error}
        connects={connects}
        sceneTypes={new Set(handles.map((h) => h.type))}
        hasDesign={!!check}
        onAttach={(part, prim, primType) => {
          setRefusal(null)
          setPending({ kind: 'attach', part, prim, primType })
        }}
        onStartFrom={startFrom}
        onStartFromRod={(length, radius, height) => {
          setPending(null)
          setSelectedPart(null)
          edit(
            `ASSEMBLY = Assembly()\nrod = Rod({"length": ${length}, "radius": ${radius}})\n` +
              `ENV_start = Environment({"rod": rod})\n` +
              `ASSEMBLY.start_with(ENV_start.rod, Frame([0, 0, ${height}], [90, 0, 90]))\n`,
          )
        }}
      />

      <section className="card hacks-program" aria-label="Program">
        <h2>Program</h2>
        <div className="hacks-toolbar hacks-design-row">
          <input aria-label="Design name" value={name} onChange={(e) => setName(e.target.value)} />
          <button type="button" onClick={() => void save()} disabled={!text.trim()}>
            Save
          </button>
          <select aria-label="My designs" value="" onChange={(e) => e.target.value && void openDesign(e.target.value)}>
            <option value="">My designs…</option>
            {(designs.data ?? []).map((d) => (
              <option key={d.id} value={d.id}>
                {d.name} (v{d.version})
              </option>
            ))}
          </select>
          {saveState && (
            <span className={saveState.ok ? 'saved' : 'refusal'} role="status">
              {saveState.text}
            </span>
          )}
        </div>
        <ErrorBanner error={checkError ? toApiError(checkError) : null} />
        <ProgramEditor text={text} diagnostics={diagnostics} onChange={edit} showAt={showAt} />
        {check?.starts[0]?.frame && (
          <FrameFields key={`start ${JSON.stringify(check.starts[0].frame)}`} label="Start" placed={check.starts[0]}
            onChange={(line, pos, rot) => moveFrame('Start', line, pos, rot)} />
        )}
        {check?.end?.frame && (
          <FrameFields key={`end ${JSON.stringify(check.end.frame)}`} label="Target" placed={check.end}
            onChange={(line, pos, rot) => moveFrame('Target', line, pos, rot)} />
        )}
        {frameProblem && (
          <p className="refusal" role="alert">
            {frameProblem}
          </p>
        )}
        {check?.end?.frame && (
          // the answer beside the fields too: on a phone the verdict above the scene is a screen away from here
          <p className="frame-verdict muted" role="status" aria-label="Answer for this target">
            {result && solvedText.current === solveKey
              ? `${verdictWords(result.verdict)}: at rest ${result.target_error_mm.toFixed(1)} mm / ` +
                `${result.target_error_deg.toFixed(1)}° from this target`
              : solve.job?.status === 'failed'
                ? 'The solve failed: see above the scene.'
                : 'Solving for this target…'}
          </p>
        )}
        {check && (
          <ConnectionTree
            check={check}
            selected={selectedPart}
            onSelect={setSelectedPart}
            onDelete={(id) => {
              setSelectedPart(null)
              edit(removePart(text, id))
            }}
            onOptions={(line, opts) => {
              try {
                edit(setConnectionOptions(text, line, opts))
              } catch (e) {
                setRefusal(errorText(e))
              }
            }}
          />
        )}
        {overOwned.length > 0 && (
          <p className="refusal" role="status">
            You own fewer than this design uses: {overOwned.map(([k, n]) => `${n} × ${k} (you own ${owned[k]})`).join(', ')}
          </p>
        )}
        {familyEntry && (
          <SearchPanel entry={familyEntry} search={search} owned={owned} previewing={preview}
            onPreview={setPreview}
            onSearch={(p) => void search.start(() => startSearch(text, p, owned))} />
        )}
        <div className="hacks-exports">
          {result && (
            <a href={sceneUrl(solve.job!.id)} download>
              Download the scene (glTF)
            </a>
          )}
          {text && (
            <a href={`data:text/plain;charset=utf-8,${encodeURIComponent(text)}`} download="hack.fabhal">
              Download the program
            </a>
          )}
        </div>
        {usedParts.length > 0 && (
          <p className="hacks-used">
            Parts used: {Object.entries(count(usedParts)).map(([k, n]) => `${n} × ${k}`).join(', ')}
          </p>
        )}
      </section>
    </div>
  )
}

/** A primitive's position (mm, solver frame): the part's frame times the primitive's base frame. */
function primitiveMm(part: number[][], base: number[][]): number[] {
  return [0, 1, 2].map((i) => part[i][0] * base[0][3] + part[i][1] * base[1][3] + part[i][2] * base[2][3] + part[i][3])
}

/** Where the target primitive should end, in the scene (the marker drawn where the design is wanted to reach). */
function targetWorld(pos: number[]): Vector3 {
  return primitiveWorld([[1, 0, 0, pos[0]], [0, 1, 0, pos[1]], [0, 0, 1, pos[2]], [0, 0, 0, 1]],
    [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
}

/** Where a primitive the program names ("PART_hanger.hook1", "ENV_start.rod") is at rest, in the scene; null when
 * the answer does not place it. An environment's member is named by its member name (a lone primitive) or by a
 * primitive of its part. */
function primitiveAtRest(check: ProgramCheck, result: SolveResult, byClass: Map<string, Part>, ref: string): Vector3 | null {
  const [head, prim = ''] = ref.split('.')
  const env = check.environments.find((e) => e.id === head)
  const typeOf = (id: string) => check.parts.find((p) => p.id === id)
  let partId = head, primName = prim
  if (env) {
    if (env.members[prim]) {
      partId = env.members[prim]
      primName = ''
    } else {
      const ids = Object.values(env.members)
      partId = ids.find((id) => byClass.get(typeOf(id)?.type ?? '')?.primitives.some((p) => p.name === prim)) ?? ids[0]
    }
  }
  const pose = result.parts[partId]
  const part = typeOf(partId)
  if (!pose || !part) return null
  const base = !primName || part.primitive ? IDENTITY : byClass.get(part.type ?? '')?.primitives.find((p) => p.name === primName)?.base
  return base ? primitiveWorld(pose.matrix, base) : null
}

/** The kind of primitive a type is a variant of: HookFlex → Hook, RodCtl → Rod (backend primitives._VARIANTS). */
export const baseKind = (type: string) => type.replace(/(Flex|Ctl)$/, '')

function count(xs: string[]): Record<string, number> {
  const out: Record<string, number> = {}
  for (const x of xs) out[x] = (out[x] ?? 0) + 1
  return out
}
