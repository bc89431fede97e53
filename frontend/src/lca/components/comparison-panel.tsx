import { errorText } from '@/common/api-client'
import { useState } from 'react'
import { estimateSentence } from '../model/estimate'
import {
  type Comparison,
  type Design,
  type LciPart,
  type Result,
  type Rule,
  type RuleEntry,
  addRule,
  deleteRule,
  groupByName,
  kg,
  matchReasons,
  updateRule,
} from '../api/lca'

/** A coverage share as a percentage; a direction that was not asked for has none. */
const share = (value: number | null | undefined) => (value == null ? 'not asked' : `${Math.round(value * 100)}%`)

function PartTable({ side, lci, result }: { side: 'a' | 'b'; lci: LciPart[]; result: Result }) {
  const reasons = matchReasons(result, side)
  const label = side.toUpperCase()
  const dir = result.verdict === 'B>A' ? result.b_over_a : (result.a_over_b ?? result.b_over_a)
  // the larger side need not use every part: what it leaves is "not needed", not "unmatched"
  const bigger = dir?.x.toLowerCase() === side
  const rows = [...lci].sort((x, y) => Number(reasons.has(x.id) || bigger) - Number(reasons.has(y.id) || bigger))
  return (
    <table className="match-table" aria-label={`Parts of design ${label}`}>
      <thead>
        <tr>
          <th>part</th>
          <th>class</th>
          <th>matched by</th>
        </tr>
      </thead>
      <tbody>
        {rows.map((p) => {
          const why = reasons.get(p.id)
          return (
            <tr key={p.id} className={why ? 'matched' : bigger ? 'spare' : 'unmatched'} data-part={p.id}>
              <td>
                {p.id} <span className="muted">{p.kind === 'component' ? p.name : ''}</span>
              </td>
              <td>{p.cls}</td>
              <td>{why ?? (bigger ? 'not needed' : 'unmatched')}</td>
            </tr>
          )
        })}
      </tbody>
    </table>
  )
}

/** A and B parts in two columns with a line per chosen heuristic edge or rule, dashed for cancellations. */
function Bipartite({ lciA, lciB, result }: { lciA: LciPart[]; lciB: LciPart[]; result: Result }) {
  const dir = result.verdict === 'B>A' ? result.b_over_a : (result.a_over_b ?? result.b_over_a)
  const rowH = 14
  const h = Math.max(lciA.length, lciB.length) * rowH + 20
  const ya = new Map(lciA.map((p, k) => [p.id, 14 + k * rowH]))
  const yb = new Map(lciB.map((p, k) => [p.id, 14 + k * rowH]))
  const lines: { a: string; b: string; kind: string }[] = []
  for (const c of result.cancelled) lines.push({ a: c.a, b: c.b, kind: 'cancelled' })
  for (const e of dir?.chosen_edges ?? []) {
    const as_ = dir!.x === 'A' ? e.x : e.y
    const bs = dir!.x === 'A' ? e.y : e.x
    for (const a of as_) for (const b of bs) lines.push({ a, b, kind: e.label.startsWith('user rule') ? 'rule' : 'edge' })
  }
  return (
    <svg className="bipartite" role="img" aria-label={`Chosen edges: ${lines.length} links between A and B`} viewBox={`0 0 420 ${h}`}>
      {lines.map((l, k) =>
        ya.has(l.a) && yb.has(l.b) ? (
          <line
            key={k}
            className={`link ${l.kind}`}
            x1={120}
            y1={ya.get(l.a)! - 4}
            x2={300}
            y2={yb.get(l.b)! - 4}
            stroke={l.kind === 'rule' ? '#1c7ed6' : l.kind === 'cancelled' ? '#adb5bd' : '#2f7d4a'}
            strokeDasharray={l.kind === 'cancelled' ? '3 2' : undefined}
          />
        ) : null,
      )}
      {lciA.map((p) => (
        <text key={`a${p.id}`} x={115} y={ya.get(p.id)} textAnchor="end" fontSize={10}>
          {p.id}
        </text>
      ))}
      {lciB.map((p) => (
        <text key={`b${p.id}`} x={305} y={yb.get(p.id)} fontSize={10}>
          {p.id}
        </text>
      ))}
    </svg>
  )
}

function entriesFor(groups: { name: string; ids: string[] }[], picked: Record<string, number>): RuleEntry[] {
  const out: RuleEntry[] = []
  for (const g of groups) {
    const q = picked[g.name] ?? 0
    if (!q) continue
    out.push(g.ids.length === 1 ? { part: g.ids[0] } : { name: g.name, quantity: q })
  }
  return out
}

function RuleSide({
  side,
  groups,
  picked,
  setPicked,
}: {
  side: 'A' | 'B'
  groups: { name: string; ids: string[]; cls: string }[]
  picked: Record<string, number>
  setPicked: (p: Record<string, number>) => void
}) {
  return (
    <fieldset className="rule-side">
      <legend>Parts of {side}</legend>
      <ul>
        {groups.map((g) => (
          <li key={g.name}>
            <label>
              <input
                type="checkbox"
                aria-label={`${side}: ${g.name === g.ids[0] ? g.name : `${g.name} (${g.ids.join(', ')})`}`}
                checked={(picked[g.name] ?? 0) > 0}
                // a grouped line takes the whole group: a rule over "(J3, J4)" that silently covered one part misled
                onChange={(e) => setPicked({ ...picked, [g.name]: e.target.checked ? g.ids.length : 0 })}
              />{' '}
              {g.name === g.ids[0] ? g.name : `${g.name} (${g.ids.join(', ')})`}{' '}
              <span className="muted">({g.cls}{g.ids.length > 1 ? ` × ${g.ids.length}` : ''})</span>
            </label>
            {g.ids.length > 1 && (picked[g.name] ?? 0) > 0 && (
              <span className="rule-quantity">
                take{' '}
                <select
                  aria-label={`quantity of ${g.name} (${side})`}
                  value={picked[g.name]}
                  onChange={(e) => setPicked({ ...picked, [g.name]: Number(e.target.value) })}
                >
                  {g.ids.map((_, k) => (
                    <option key={k} value={k + 1}>
                      {k + 1 === g.ids.length ? `all ${k + 1}` : k + 1}
                    </option>
                  ))}
                </select>{' '}
                of {g.ids.length}
              </span>
            )}
          </li>
        ))}
      </ul>
    </fieldset>
  )
}

/** Screen 3: build a rule by ticking parts with quantities and a comparator; the rule table. */
export function RulesPanel({
  comparison,
  designA,
  designB,
  onChange,
}: {
  comparison: Comparison
  designA: Design
  designB: Design
  onChange: (c: Comparison) => void
}) {
  const cancelledA = new Set(comparison.result?.cancelled.map((c) => c.a))
  const cancelledB = new Set(comparison.result?.cancelled.map((c) => c.b))
  const groupsA = groupByName(designA.lci.filter((p) => !cancelledA.has(p.id)))
  const groupsB = groupByName(designB.lci.filter((p) => !cancelledB.has(p.id)))
  const [pa, setPa] = useState<Record<string, number>>({})
  const [pb, setPb] = useState<Record<string, number>>({})
  const [op, setOp] = useState<Rule['op']>('>=')
  const [note, setNote] = useState('')
  const [editingId, setEditingId] = useState<string | null>(null)
  const [error, setError] = useState<string | null>(null)
  // While a rule is being saved the builder is locked: the form is cleared when the answer comes, and ticks made
  // for the next rule in the meantime would be wiped (or sent half-made) otherwise.
  const [saving, setSaving] = useState(false)

  const submit = async () => {
    setError(null)
    setSaving(true)
    const rule: Rule = { a: entriesFor(groupsA, pa), b: entriesFor(groupsB, pb), op, note }
    try {
      onChange(editingId ? await updateRule(comparison.id, editingId, rule) : await addRule(comparison.id, rule))
      setPa({})
      setPb({})
      setNote('')
      setEditingId(null)
    } catch (e) {
      setError(errorText(e))
    } finally {
      setSaving(false)
    }
  }
  const edit = (r: Rule & { id: string }) => {
    const pick = (entries: RuleEntry[], groups: { name: string; ids: string[] }[]) =>
      Object.fromEntries(
        entries.map((e) => [e.name ?? groups.find((g) => g.ids.includes(e.part!))?.name ?? e.part!, e.quantity ?? 1]),
      )
    setPa(pick(r.a, groupsA))
    setPb(pick(r.b, groupsB))
    setOp(r.op)
    setNote(r.note ?? '')
    setEditingId(r.id)
  }
  // the parts each rule took, as the last comparison bound them ("2 × PPTC081LFBN-RC: J3, J4")
  const bound = new Map((comparison.result?.rules ?? []).map((r) => [r.id, r]))
  const side = (entries: RuleEntry[], ids: string[] | undefined) => {
    let k = 0
    return entries
      .map((e) => {
        if (e.part) {
          k += 1
          return e.part
        }
        const q = e.quantity ?? 1
        const taken = ids?.slice(k, k + q)
        k += q
        return `${q} × ${e.name}${taken?.length ? ` (${taken.join(', ')})` : ''}`
      })
      .join(' + ')
  }
  return (
    <section className="card rules" aria-labelledby="rules-title">
      <h2 id="rules-title">Rules</h2>
      <p className="muted">
        Tick parts of A and of B that you know how to compare (for example a big connector against two small ones), choose
        the comparator, and add the rule. Press Update to run the comparison with your rules.
      </p>
      <fieldset className="rule-builder" disabled={saving} aria-busy={saving}>
        <RuleSide side="A" groups={groupsA} picked={pa} setPicked={setPa} />
        <div className="rule-op">
          <label>
            A{' '}
            <select aria-label="Comparator" value={op} onChange={(e) => setOp(e.target.value as Rule['op'])}>
              <option value=">=">≥</option>
              <option value="<=">≤</option>
              <option value="=">=</option>
            </select>{' '}
            B
          </label>
          <label>
            Why <input aria-label="Rule note" value={note} onChange={(e) => setNote(e.target.value)} />
          </label>
          <button type="button" onClick={() => void submit()}>
            {saving ? 'Saving the rule…' : editingId ? `Save rule ${editingId}` : 'Add rule'}
          </button>
          {error && (
            <p role="alert" className="upload-error">
              {error}
            </p>
          )}
        </div>
        <RuleSide side="B" groups={groupsB} picked={pb} setPicked={setPb} />
      </fieldset>
      <div className="table-wide">
      <table className="rule-table" aria-label="Rule table">
        <tbody>
          {comparison.rules.map((r) => (
            <tr key={r.id}>
              <td>{r.id}</td>
              <td>
                {side(r.a, bound.get(r.id)?.a)} {r.op === '>=' ? '≥' : r.op === '<=' ? '≤' : '='}{' '}
                {side(r.b, bound.get(r.id)?.b)}
              </td>
              <td className="muted">{r.note}</td>
              <td>
                <button type="button" className="secondary" aria-label={`Edit rule ${r.id}`} onClick={() => edit(r)}>
                  Edit
                </button>{' '}
                <button
                  type="button"
                  className="secondary"
                  aria-label={`Delete rule ${r.id}`}
                  onClick={() => void deleteRule(comparison.id, r.id).then(onChange)}
                >
                  Delete
                </button>
              </td>
            </tr>
          ))}
          {!comparison.rules.length && (
            <tr>
              <td>No rules yet.</td>
            </tr>
          )}
        </tbody>
      </table>
      </div>
    </section>
  )
}

/** Screen 2: the verdict, both parts tables (unmatched first), the chosen edges, and what is missing. */
export function ComparisonResult({ result, designA, designB }: { result: Result; designA: Design; designB: Design }) {
  const key = result.verdict === 'B>A' ? 'b_over_a' : result.a_over_b ? 'a_over_b' : 'b_over_a'
  // the explained parts are those of the side being covered: B when A > B is asked, A for B > A
  const smaller = key === 'a_over_b' ? 'B' : 'A'
  return (
    <>
      <p className={`verdict verdict-${result.verdict.replace('>', 'gt')}`} role="status" data-testid="verdict">
        {result.sentence}
      </p>
      {result.verdict === 'undecided' && (
        <p className="estimate-vs-verdict" data-testid="estimate-vs-verdict">
          {estimateSentence(result, designA.footprint.total_kg, designB.footprint.total_kg)}
        </p>
      )}
      <p className="muted">
        Coverage: {share(result.coverage_b)} of B (A &gt; B), {share(result.coverage_a)} of A (B &gt; A) ·{' '}
        {result.cancelled.length} identical parts cancelled · {result.edges.length} heuristic edges · {result.conflicts.length}{' '}
        conflicts removed · {result.seconds.toFixed(3)} s ({result.solver})
      </p>
      <div className="match-grid table-wide">
        <PartTable side="a" lci={designA.lci} result={result} />
        <Bipartite lciA={designA.lci} lciB={designB.lci} result={result} />
        <PartTable side="b" lci={designB.lci} result={result} />
      </div>
      {/* a direction that was not solved has no explanations */}
      {(result.explanations[key] ?? []).length > 0 && (
        <section aria-label="What is missing">
          <h3>Unmatched parts: what is missing, and what would settle it</h3>
          <ul className="explanations">
            {(result.explanations[key] ?? []).map((e) => (
              <li key={e.part}>
                <strong>
                  {smaller}'s {e.part}
                </strong>{' '}
                ({e.name}, {e.cls}) is not covered. {e.why.join(' ')} <em>What would settle it:</em>{' '}
                {e.what_would_settle_it.join(' ')}
              </li>
            ))}
          </ul>
        </section>
      )}
    </>
  )
}

/** Screen 4: the absolute estimates with their ranges, by category, as bars with low–high whiskers. */
export function FootprintChart({ designA, designB }: { designA: Design; designB: Design }) {
  const cats = ['board', 'ics', 'passives', 'other'] as const
  const colours = { board: '#2b8a3e', ics: '#3b5bdb', passives: '#d9b36c', other: '#868e96' }
  const max = Math.max(designA.footprint.total_kg[2], designB.footprint.total_kg[2])
  const scale = (v: number) => (v / max) * 360
  const row = (d: Design, y: number, label: string) => {
    let x = 60
    return (
      <g key={label}>
        <text x={0} y={y + 14} fontSize={12}>
          {label}
        </text>
        {cats.map((c) => {
          const w = scale(d.footprint.by_category_kg[c][1])
          const r = (
            <rect key={c} x={x} y={y} width={Math.max(w, 0)} height={20} fill={colours[c]}>
              <title>{`${c}: ${kg(d.footprint.by_category_kg[c][1])} (${kg(d.footprint.by_category_kg[c][0])}–${kg(d.footprint.by_category_kg[c][2])})`}</title>
            </rect>
          )
          x += w
          return r
        })}
        <line x1={60 + scale(d.footprint.total_kg[0])} x2={60 + scale(d.footprint.total_kg[2])} y1={y + 28} y2={y + 28} stroke="#333" />
        <text x={60 + scale(d.footprint.total_kg[2]) + 4} y={y + 32} fontSize={10}>
          {kg(d.footprint.total_kg[1])} ({kg(d.footprint.total_kg[0])}–{kg(d.footprint.total_kg[2])})
        </text>
      </g>
    )
  }
  return (
    <section className="card" aria-labelledby="footprint-title">
      <h2 id="footprint-title">Absolute footprint estimate</h2>
      <svg className="footprint-chart" role="img" aria-label="Footprint by category" viewBox="0 0 520 100">
        {row(designA, 4, 'A')}
        {row(designB, 52, 'B')}
      </svg>
      <p className="legend">
        {cats.map((c) => (
          <span key={c}>
            <span className="swatch small" style={{ background: colours[c], width: 12, height: 12 }} /> {c}{' '}
          </span>
        ))}
        · bars: central estimate, whisker: low–high range (kg CO2e). Partial information:{' '}
        {[...designA.footprint.partial, ...designB.footprint.partial].length} parts.
      </p>
    </section>
  )
}
