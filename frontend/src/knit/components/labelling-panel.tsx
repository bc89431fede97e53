import { useEffect, useState } from 'react'
import { errorText } from '@/common/api-client'
import { type DesignResult, type KnitLayout, type Labels, type PatchLabel, checkDesign } from '../api/knit'
import { Swatch } from './rule-menu'

const SIDES = { N: 'north', E: 'east', S: 'south', W: 'west' } as const
/** The shaping labels in a knitter's words (the API's codes stay in the requests). */
const SHAPING: Record<NonNullable<PatchLabel['shaping']>, string> = {
  none: 'no shaping', incdec: 'increases / decreases', 'short-rows': 'short rows',
}

/** Labels per patch (orientation, shaping, lean, texture) and per side (seam enforced / forbidden), equal-count
 * pairs; every edit is checked by the server (Z3, well under a second) and an unsat answer is explained in words,
 * its patches drawn red in the scene. "Complete for me" fills in the rest with the fewest seams. */
export function LabellingPanel({ layoutId, layout, labels, onLabels, textures, selectedPatch, onSelectPatch, onNamed,
  colours }: {
  layoutId: string
  layout: KnitLayout
  labels: Labels
  onLabels: (l: Labels) => void
  textures: Record<string, string[]>
  selectedPatch: number | null
  onSelectPatch: (p: number | null) => void
  onNamed: (patches: number[]) => void
  colours: string[]
}) {
  const [answer, setAnswer] = useState<DesignResult | null>(null)
  const [problem, setProblem] = useState<string | null>(null)
  const [checking, setChecking] = useState(false)
  const [pair, setPair] = useState<[string, string]>(['', ''])

  useEffect(() => {
    const ctl = new AbortController()
    setChecking(true)
    checkDesign(layoutId, labels, false, ctl.signal).then(
      (r) => {
        if (ctl.signal.aborted) return // an answer to labels since changed: the newer one decides
        setAnswer(r)
        setProblem(null)
        setChecking(false)
        onNamed(r.result.knittable ? [] : r.result.patches_named)
      },
      (e) => {
        if (ctl.signal.aborted) return
        setProblem(errorText(e))
        setChecking(false)
      },
    )
    return () => ctl.abort()
  }, [layoutId, labels, onNamed])

  const complete = async () => {
    try {
      const r = await checkDesign(layoutId, labels, true)
      setAnswer(r)
      if (r.result.knittable && r.result.labels) {
        const l = r.result.labels
        onLabels({
          patches: l.patches.map((p) => clean({ patch: p.patch, orientation: p.orientation, shaping: p.shaping, lean: p.lean, texture: p.texture })),
          seams: l.seams,
          equal_counts: l.equal_counts,
          ...(Object.keys(l.textures).length ? { textures: l.textures } : {}),
        })
      } else onNamed(r.result.patches_named)
    } catch (e) {
      setProblem(errorText(e))
    }
  }

  const patchLabel = (id: number): PatchLabel => labels.patches?.find((p) => p.patch === id) ?? { patch: id }
  const setPatch = (id: number, change: Partial<PatchLabel>) => {
    const next = clean({ ...patchLabel(id), ...change })
    onLabels({ ...labels, patches: [...(labels.patches ?? []).filter((p) => p.patch !== id), next].sort((a, b) => a.patch - b.patch) })
  }
  const seamOf = (side: number) => labels.seams?.find((s) => s.side === side)?.seam
  const setSeam = (side: number, twin: number | null, value: '' | 'yes' | 'no') => {
    const rest = (labels.seams ?? []).filter((s) => s.side !== side && s.side !== twin)
    onLabels({ ...labels, seams: value ? [...rest, { side, seam: value === 'yes' }] : rest })
  }

  const sides = answer?.sides ?? []
  const patches = answer?.patches ?? layout.coarse_mesh.patches.map((p) => ({ id: p.id, quads: p.quads.length, tube: false }))
  const result = answer?.result
  return (
    <div className="labelling" role="group" aria-label="Labelling">
      <h2>Labelling</h2>
      <div className="knit-toolbar">
        <button type="button" onClick={() => void complete()}>Complete for me</button>
        <button type="button" className="link" onClick={() => onLabels({})}>Clear labels</button>
      </div>
      {problem && <p className="refusal" role="alert">{problem}</p>}
      {result && !problem && (
        <div className={result.knittable ? 'verdict' : 'refusal'} data-testid="knittable" role="status">
          {result.knittable
            ? `Knittable${checking ? ' (checking…)' : ''}: ${result.pieces.length} piece${result.pieces.length > 1 ? 's' : ''}` +
              (result.seams.length ? `, seams on sides ${result.seams.join(', ')}` : ', no seams')
            : 'Not knittable as labelled:'}
          {!result.knittable && <ul>{result.explanation.map((x) => <li key={x}>{x}</li>)}</ul>}
          {result.shaping_notes.length > 0 && (
            <ul className="shaping-notes" data-testid="shaping-notes" aria-label="What the shaping does">
              {result.shaping_notes.map((x) => <li key={x}>{x}</li>)}
            </ul>
          )}
        </div>
      )}
      <ul className="patch-list" aria-label="Patches">
        {patches.map((p) => {
          const l = patchLabel(p.id)
          const open = selectedPatch === p.id
          return (
            <li key={p.id} className={open ? 'open' : ''}>
              <button type="button" className="patch-head" aria-expanded={open} onClick={() => onSelectPatch(open ? null : p.id)}>
                <span className="dot" style={{ background: colours[p.id % colours.length] }} />
                Patch {p.id} · {p.quads} stitch patches{p.tube ? ' · a tube' : ''}
                {l.texture ? ` · ${l.texture}` : ''}{l.shaping ? ` · ${SHAPING[l.shaping]}` : ''}
              </button>
              {open && (
                <div className="patch-form" role="group" aria-label={`Labels of patch ${p.id}`}>
                  <label className="field">
                    rows progress towards
                    <select aria-label={`Orientation of patch ${p.id}`} value={l.orientation ?? ''}
                      onChange={(e) => setPatch(p.id, { orientation: (e.target.value || undefined) as PatchLabel['orientation'] })}>
                      <option value="">(free)</option>
                      {Object.entries(SIDES).map(([k, v]) => <option key={k} value={k}>{v} ({k})</option>)}
                    </select>
                  </label>
                  <label className="field">
                    shaping
                    <select aria-label={`Shaping of patch ${p.id}`} value={l.shaping ?? ''}
                      onChange={(e) => setPatch(p.id, { shaping: (e.target.value || undefined) as PatchLabel['shaping'] })}>
                      <option value="">(free)</option>
                      {Object.entries(SHAPING).map(([k, v]) => <option key={k} value={k}>{v}</option>)}
                    </select>
                  </label>
                  <label className="field">
                    leaning
                    <select aria-label={`Lean of patch ${p.id}`} value={l.lean ?? ''}
                      onChange={(e) => setPatch(p.id, { lean: (e.target.value || undefined) as PatchLabel['lean'] })}>
                      <option value="">(free)</option>
                      <option value="even">spread evenly</option>
                      <option value="left">to the left</option>
                      <option value="right">to the right</option>
                    </select>
                  </label>
                  <fieldset className="textures">
                    <legend>texture</legend>
                    {Object.entries(textures).map(([name, rows]) => (
                      <label key={name} className={`texture${l.texture === name ? ' chosen' : ''}`}>
                        <input type="radio" name={`texture-${p.id}`} aria-label={`Texture ${name} for patch ${p.id}`}
                          checked={l.texture === name} onChange={() => setPatch(p.id, { texture: name })} />
                        <Swatch rows={rows} />
                        <span>{name}</span>
                      </label>
                    ))}
                  </fieldset>
                  <table className="sides">
                    <caption>sides of patch {p.id}</caption>
                    <tbody>
                      {sides.filter((s) => s.patch === p.id).map((s) => (
                        <tr key={s.id}>
                          <th scope="row">side {s.id} ({s.facing})</th>
                          <td>{s.other === null ? 'an edge' : `to patch ${s.other}`} · {s.quads_along} along · {s.length_cm.toFixed(1)} cm</td>
                          <td>
                            {s.twin !== null && (
                              <select aria-label={`Seam on side ${s.id}`} value={seamOf(s.id) === undefined ? (s.twin !== null && seamOf(s.twin) !== undefined ? (seamOf(s.twin) ? 'yes' : 'no') : '') : seamOf(s.id) ? 'yes' : 'no'}
                                onChange={(e) => setSeam(s.id, s.twin, e.target.value as '' | 'yes' | 'no')}>
                                <option value="">seam: free</option>
                                <option value="yes">seam here</option>
                                <option value="no">no seam</option>
                              </select>
                            )}
                          </td>
                        </tr>
                      ))}
                    </tbody>
                  </table>
                </div>
              )}
            </li>
          )
        })}
      </ul>
      <fieldset className="equal-counts">
        <legend>same number of stitches along</legend>
        <select aria-label="First side" value={pair[0]} onChange={(e) => setPair([e.target.value, pair[1]])}>
          <option value="">side…</option>
          {sides.map((s) => <option key={s.id} value={s.id}>side {s.id} (patch {s.patch}, {s.facing})</option>)}
        </select>
        <select aria-label="Second side" value={pair[1]} onChange={(e) => setPair([pair[0], e.target.value])}>
          <option value="">side…</option>
          {sides.map((s) => <option key={s.id} value={s.id}>side {s.id} (patch {s.patch}, {s.facing})</option>)}
        </select>
        <button type="button" disabled={!pair[0] || !pair[1] || pair[0] === pair[1]}
          onClick={() => {
            onLabels({ ...labels, equal_counts: [...(labels.equal_counts ?? []), [Number(pair[0]), Number(pair[1])]] })
            setPair(['', ''])
          }}>
          Add
        </button>
        {(labels.equal_counts ?? []).map(([a, b], i) => (
          <span key={i} className="pair">
            {a} = {b}{' '}
            <button type="button" className="link" aria-label={`Remove ${a} = ${b}`}
              onClick={() => onLabels({ ...labels, equal_counts: labels.equal_counts?.filter((_, j) => j !== i) })}>×</button>
          </span>
        ))}
      </fieldset>
    </div>
  )
}

/** A patch label without the fields left free (the server reads a missing field as free); a value outside the
 * vocabulary is left free too. */
function clean(l: { patch: number; orientation?: string | null; shaping?: string | null; lean?: string | null; texture?: string | null }): PatchLabel {
  const out: PatchLabel = { patch: l.patch }
  const orientation = oneOf(l.orientation, ORIENTATIONS)
  const shaping = oneOf(l.shaping, SHAPINGS)
  const lean = oneOf(l.lean, LEANS)
  if (orientation) out.orientation = orientation
  if (shaping) out.shaping = shaping
  if (lean) out.lean = lean
  if (l.texture) out.texture = l.texture
  return out
}

const ORIENTATIONS = ['N', 'E', 'S', 'W'] as const
const SHAPINGS = ['none', 'incdec', 'short-rows'] as const
const LEANS = ['even', 'left', 'right'] as const
function oneOf<T extends string>(value: string | null | undefined, allowed: readonly T[]): T | undefined {
  return allowed.find((a) => a === value)
}
