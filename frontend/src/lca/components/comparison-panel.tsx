import { errorText } from '@/common/api-client'
import { useEffect, useRef, useState } from 'react'
import { estimateSentence } from '../model/estimate'
import { type SettleRequest, settleLabel } from '../model/settle'
import {
  type Comparison,
  type Design,
  type PartRow,
  type Result,
  type Rule,
  type RuleEntry,
  type RuleGroup,
  type SettleAction,
  type WhereToCut,
  addRule,
  deleteRule,
  groupByName,
  groupOf,
  kg,
  kgRange,
  matchReasons,
  shownDirection,
  updateRule,
} from '../api/lca'

/** A coverage share as a percentage; a direction that was not asked for has none. */
const share = (value: number | null | undefined) => (value == null ? 'not asked' : `${Math.round(value * 100)}%`)
const pct = (v: number) => `${(v * 100).toFixed(v < 0.1 ? 1 : 0)} %`

/** What a part's status means when no heuristic, rule or sum names it. */
const STATUS_TEXT: Record<string, string> = {
  unmatched: 'not covered yet: see what would settle it above',
  'not needed': 'the larger side did not need it for the proof',
  'not compared': 'not compared (that direction was not asked)',
  covered: 'covered',
  used: 'used by the proof',
  cancelled: 'cancelled as identical',
}

/**
 * One design's parts in the comparison: a row per part (class, quantity, footprint interval, what the proof did
 * with it) with how it was matched written out full width beneath its figures, so the sentences read at 390 px as
 * at 1280 (three columns squeezed them to 90 px). Parts cancelled as identical are listed on request.
 */
function PartTable({ side, rows, result, name }: { side: 'a' | 'b'; rows: PartRow[]; result: Result; name: string }) {
  const [showCancelled, setShowCancelled] = useState(false)
  const reasons = matchReasons(result, side)
  const label = side.toUpperCase()
  const other = side === 'a' ? 'B' : 'A'
  // what the proof leaves open first: that is what the page asks the user about
  const order: Record<string, number> = { unmatched: 0, covered: 1, used: 2, 'not needed': 3, cancelled: 4, 'not compared': 5 }
  const sorted = [...rows].sort((x, y) => (order[x.status] ?? 9) - (order[y.status] ?? 9))
  const cancelled = rows.filter((p) => p.status === 'cancelled').length
  const cls = (s: string) => (s === 'unmatched' ? 'unmatched' : s === 'not needed' || s === 'not compared' ? 'spare' : 'matched')
  const why = (p: PartRow) => {
    const r = reasons.get(p.part)
    if (p.kind !== 'nonics' || p.status === 'cancelled') return r ?? (p.by || STATUS_TEXT[p.status])
    // a pool: some of its passives may cancel piece by piece against the other pool, the rest is what its status says
    const rest = p.by && p.by !== p.status ? `${p.status}: ${p.by}` : STATUS_TEXT[p.status]
    const pair = result.cancelled.find((c) => (side === 'a' ? c.a : c.b) === p.part)
    return pair ? `${rest}; ${pair.reason} cancelled piece by piece with ${other}'s ${side === 'a' ? pair.b : pair.a}` : rest
  }
  return (
    <section className="part-side" aria-label={`Matching of design ${label}`}>
      <h3>
        {label}: {name} — {rows.length} parts compared
        {cancelled > 0 && (
          <>
            {' '}
            <button type="button" className="linklike" aria-expanded={showCancelled} onClick={() => setShowCancelled((v) => !v)}>
              {showCancelled ? `hide the ${cancelled} cancelled as identical` : `show the ${cancelled} cancelled as identical`}
            </button>
          </>
        )}
      </h3>
      <div className="part-rows" role="table" aria-label={`Parts of design ${label}`}>
        <div role="rowgroup">
          <div role="row" className="part-row part-head">
            <span role="columnheader">part</span>
            <span role="columnheader">class × qty</span>
            <span role="columnheader">footprint</span>
            <span role="columnheader">status</span>
          </div>
        </div>
        <div role="rowgroup">
          {sorted.map((p) => (
            <div
              role="row"
              key={p.part}
              className={`part-row ${cls(p.status)}`}
              data-part={p.part}
              // hidden, not left out: the row is still the part's, with its text, when shown again
              hidden={p.status === 'cancelled' && !showCancelled}
            >
              <span role="cell">
                <strong>{p.part}</strong> {p.kind === 'component' && p.name !== p.part && <span className="muted">{p.name}</span>}
              </span>
              <span role="cell">
                {p.cls}
                {p.quantity > 1 ? ` × ${p.quantity}` : ''}
              </span>
              <span role="cell">
                {p.cf_kg ? kgRange(p.cf_kg) : 'no figure'}
                {p.estimate ? ' (estimate)' : ''}
              </span>
              <span role="cell" className="status">
                {p.status}
              </span>
              <span role="cell" className="why">
                {why(p)}
                {p.source && <span className="muted"> · source: {p.source}</span>}
              </span>
            </div>
          ))}
        </div>
      </div>
    </section>
  )
}

/** The proof's pairs, one line each: which parts of the larger side cover which of the other, and why. */
function MatchedPairs({ result }: { result: Result }) {
  const dir = shownDirection(result)
  if (!dir || !dir.chosen_edges.length) return null
  const other = dir.x === 'A' ? 'B' : 'A'
  return (
    <section aria-label="Matched pairs" className="matched-pairs">
      <h3>
        The proof's pairs ({dir.x} &gt; {other})
      </h3>
      <ul>
        {dir.chosen_edges.map((e, k) => (
          <li key={k}>
            <strong>
              {dir.x}'s {e.x.join(' + ')}
            </strong>{' '}
            ≥{' '}
            <strong>
              {other}'s {e.y.join(' + ')}
            </strong>{' '}
            — {e.label}: {e.reason}
            {e.balance_kg !== 0 && (
              <span className="muted">
                {' '}
                ({e.balance_kg > 0 ? `pays ${kg(e.balance_kg)} into` : `takes ${kg(-e.balance_kg)} from`} the footprint sum)
              </span>
            )}
          </li>
        ))}
      </ul>
    </section>
  )
}

function entriesFor(groups: RuleGroup[], picked: Record<string, number>): RuleEntry[] {
  const out: RuleEntry[] = []
  for (const g of groups) {
    const q = picked[g.name] ?? 0
    if (!q) continue
    out.push(g.ids.length === 1 ? { part: g.ids[0] } : { name: g.name, quantity: q })
  }
  return out
}

const groupText = (g: RuleGroup) =>
  g.name === g.ids[0] ? (g.pooled ? `${g.name} (pool of ${g.pieces} passives)` : g.name) : `${g.name} (${g.ids.join(', ')})`

function RuleSide({
  side,
  groups,
  picked,
  setPicked,
  highlight,
  listRef,
}: {
  side: 'A' | 'B'
  groups: RuleGroup[]
  picked: Record<string, number>
  setPicked: (p: Record<string, number>) => void
  highlight?: string
  listRef?: React.Ref<HTMLFieldSetElement>
}) {
  return (
    <fieldset className="rule-side" ref={listRef}>
      <legend>Parts of {side}</legend>
      <ul>
        {groups.map((g) => (
          <li key={g.name} className={highlight === g.name ? 'settling' : undefined}>
            <label>
              <input
                type="checkbox"
                // (a pool keeps its plain name as its label: "B: NonICs")
                aria-label={`${side}: ${g.name === g.ids[0] ? g.name : `${g.name} (${g.ids.join(', ')})`}`}
                checked={(picked[g.name] ?? 0) > 0}
                // a grouped line takes the whole group: a rule over "(J3, J4)" that silently covered one part misled
                onChange={(e) => setPicked({ ...picked, [g.name]: e.target.checked ? g.ids.length : 0 })}
              />{' '}
              {groupText(g)} <span className="muted">({g.cls}{g.ids.length > 1 ? ` × ${g.ids.length}` : ''})</span>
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

/**
 * Screen 3: build a rule by ticking parts with quantities and a comparator; the rule table with whether the last
 * result's proof used each rule and, if not, why. The parts offered are the result's rule targets (what
 * cancellation left, pools included); a verdict's "settle this" ticks its part here.
 */
export function RulesPanel({
  comparison,
  designA,
  designB,
  onChange,
  settle,
}: {
  comparison: Comparison
  designA: Design
  designB: Design
  onChange: (c: Comparison) => void
  settle?: SettleRequest | null
}) {
  const targets = comparison.result?.rule_targets
  const groupsA = groupByName(targets ? targets.a : designA.lci)
  const groupsB = groupByName(targets ? targets.b : designB.lci)
  const [pa, setPa] = useState<Record<string, number>>({})
  const [pb, setPb] = useState<Record<string, number>>({})
  const [op, setOp] = useState<Rule['op']>('>=')
  const [note, setNote] = useState('')
  const [editingId, setEditingId] = useState<string | null>(null)
  const [error, setError] = useState<string | null>(null)
  const [settling, setSettling] = useState<{ side: 'A' | 'B'; group: string; part: string; against: 'A' | 'B' } | null>(null)
  // While a rule is being saved the builder is locked: the form is cleared when the answer comes, and ticks made
  // for the next rule in the meantime would be wiped (or sent half-made) otherwise.
  const [saving, setSaving] = useState(false)
  const section = useRef<HTMLElement>(null)
  const sideA = useRef<HTMLFieldSetElement>(null)
  const sideB = useRef<HTMLFieldSetElement>(null)

  // "settle this" with a rule: tick the part on its side, and bring the builder to the user with the other side's
  // parts to choose from (the part asked about is the smaller: A ≥ B when it is B's, A ≤ B when it is A's)
  const settleN = settle?.open === 'rule' ? settle.n : undefined
  useEffect(() => {
    if (!settle || settle.open !== 'rule') return
    const groups = settle.side === 'a' ? groupsA : groupsB
    const g = groupOf(groups, settle.part)
    if (!g) {
      setError(`${settle.side.toUpperCase()}'s ${settle.part} is not among the parts a rule may name.`)
      return
    }
    const tick = (p: Record<string, number>) => ({ ...p, [g.name]: g.ids.length })
    if (settle.side === 'a') setPa(tick)
    else setPb(tick)
    setOp(settle.side === 'b' ? '>=' : '<=')
    setEditingId(null)
    setError(null)
    setSettling({ side: settle.side === 'a' ? 'A' : 'B', group: g.name, part: settle.part, against: settle.against === 'a' ? 'A' : 'B' })
    section.current?.scrollIntoView({ block: 'start' })
    const other = settle.against === 'a' ? sideA.current : sideB.current
    other?.querySelector('input')?.focus({ preventScroll: true })
    // one request per press (settle.n)
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [settleN])

  const submit = async () => {
    setError(null)
    setSaving(true)
    const rule: Rule = { a: entriesFor(groupsA, pa), b: entriesFor(groupsB, pb), op, note }
    try {
      const body = { ...rule, version: comparison.version } as Rule
      onChange(editingId ? await updateRule(comparison.id, editingId, body) : await addRule(comparison.id, body))
      setPa({})
      setPb({})
      setNote('')
      setEditingId(null)
      setSettling(null)
    } catch (e) {
      setError(errorText(e))
    } finally {
      setSaving(false)
    }
  }
  const edit = (r: Rule & { id: string }) => {
    const pick = (entries: RuleEntry[], groups: RuleGroup[]) =>
      Object.fromEntries(entries.map((e) => [e.name ?? groupOf(groups, e.part!)?.name ?? e.part!, e.quantity ?? 1]))
    setPa(pick(r.a, groupsA))
    setPb(pick(r.b, groupsB))
    setOp(r.op)
    setNote(r.note ?? '')
    setEditingId(r.id)
    setSettling(null)
  }
  // the parts each rule took, and whether the proof used it, as the last comparison bound them
  const bound = new Map((comparison.result?.rules ?? []).map((r) => [r.id, r]))
  const sideText = (entries: RuleEntry[], ids: string[] | undefined) => {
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
    <section className="card rules" aria-labelledby="rules-title" ref={section}>
      <h2 id="rules-title">Rules</h2>
      <p className="muted">
        Tick parts of A and of B that you know how to compare (for example a big connector against two small ones, or a
        pool of passives against a part), choose the comparator, and add the rule. Press Update to run the comparison
        with your rules.
      </p>
      {settling && (
        <p className="notice" role="status" data-testid="rule-settling">
          {settling.side}'s {settling.part} is ticked: tick the parts of {settling.against} it is compared with, check
          the comparator, say why, and add the rule.
        </p>
      )}
      <fieldset className="rule-builder" disabled={saving} aria-busy={saving}>
        <RuleSide
          side="A"
          groups={groupsA}
          picked={pa}
          setPicked={setPa}
          highlight={settling?.side === 'A' ? settling.group : undefined}
          listRef={sideA}
        />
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
        <RuleSide
          side="B"
          groups={groupsB}
          picked={pb}
          setPicked={setPb}
          highlight={settling?.side === 'B' ? settling.group : undefined}
          listRef={sideB}
        />
      </fieldset>
      <div className="table-wide">
        <table className="rule-table" aria-label="Rule table">
          <tbody>
            {comparison.rules.map((r) => {
              const state = bound.get(r.id)
              return (
                <tr key={r.id} data-rule={r.id}>
                  <td>{r.id}</td>
                  <td>
                    {sideText(r.a, state?.a)} {r.op === '>=' ? '≥' : r.op === '<=' ? '≤' : '='} {sideText(r.b, state?.b)}
                    {r.note && <span className="muted"> — {r.note}</span>}
                  </td>
                  <td className={`rule-state ${state ? (state.used ? 'used' : 'unused') : ''}`} data-testid={`rule-state-${r.id}`}>
                    {!state
                      ? 'not run yet: press Update'
                      : state.used
                        ? 'used by the proof'
                        : `not used (${state.status})${state.reason ? `: ${state.reason}` : ''}`}
                  </td>
                  <td>
                    <button type="button" className="secondary" aria-label={`Edit rule ${r.id}`} onClick={() => edit(r)}>
                      Edit
                    </button>{' '}
                    <button
                      type="button"
                      className="secondary"
                      aria-label={`Delete rule ${r.id}`}
                      onClick={() =>
                        void deleteRule(comparison.id, r.id)
                          .then(onChange)
                          .catch((e: unknown) => setError(errorText(e)))
                      }
                    >
                      Delete
                    </button>
                  </td>
                </tr>
              )
            })}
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

/** The parts that dominate each board's footprint, and the swaps that would close the gap on the larger. */
function WhereToCutTable({ cut }: { cut: WhereToCut }) {
  return (
    <section aria-label="Where to cut" className="where-to-cut">
      <h3>Where to cut</h3>
      <p className="muted">
        {cut.larger} is larger by {kg(cut.gap_kg)} (central estimates of the parts compared). {cut.note}
      </p>
      {(['a', 'b'] as const).map((side) => (
        <div key={side} className="table-wide">
          <table className="cut-table" aria-label={`Top parts of design ${side.toUpperCase()}`}>
            <caption>
              Top parts of {side.toUpperCase()} (of {kgRange(cut.totals_kg[side])})
            </caption>
            <thead>
              <tr>
                <th>part</th>
                <th>share</th>
                <th>footprint</th>
              </tr>
            </thead>
            <tbody>
              {(cut.dominant[side] ?? []).map((p) => (
                <tr key={p.part}>
                  <td>
                    {p.part} <span className="muted">{p.name !== p.part ? p.name : ''} ({p.cls}{p.quantity > 1 ? ` × ${p.quantity}` : ''})</span>
                  </td>
                  <td>{pct(p.share)}</td>
                  <td>
                    {kgRange(p.cf_kg)}
                    {p.estimate ? ' (estimate)' : ''}
                  </td>
                </tr>
              ))}
            </tbody>
          </table>
        </div>
      ))}
      <div className="table-wide">
        <table className="cut-table" aria-label="Swaps">
          <caption>Swaps on {cut.larger} that would close the gap</caption>
          <thead>
            <tr>
              <th>swap</th>
              <th>saves</th>
              <th>so far</th>
            </tr>
          </thead>
          <tbody>
            {cut.swaps.map((s, k) => (
              <tr key={k} className={s.closes_gap ? 'closes' : undefined}>
                <td>{s.what}</td>
                <td>{kgRange(s.saving_kg)}</td>
                <td>
                  {kg(s.cumulative_kg)}
                  {s.closes_gap ? ' — closes the gap' : ''}
                </td>
              </tr>
            ))}
            {!cut.swaps.length && (
              <tr>
                <td colSpan={3}>No swap of a smaller package or fewer layers is known for these parts.</td>
              </tr>
            )}
          </tbody>
        </table>
      </div>
    </section>
  )
}

/**
 * Screen 2: the verdict, how the inventories became the parts counted, each design's parts (unmatched first),
 * the proof's pairs, what is missing with a "settle this" per open part, and where to cut.
 */
export function ComparisonResult({
  result,
  designA,
  designB,
  onSettle,
}: {
  result: Result
  designA: Design
  designB: Design
  onSettle: (action: SettleAction) => void
}) {
  const key = result.verdict === 'B>A' ? 'b_over_a' : result.a_over_b ? 'a_over_b' : 'b_over_a'
  // the explained parts are those of the side being covered: B when A > B is asked, A for B > A
  const smaller = key === 'a_over_b' ? 'B' : 'A'
  const open = result.explanations[key] ?? []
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
      <ul className="counts" aria-label="How the parts were counted">
        <li data-testid="counts-a">{result.counts.a.sentence}</li>
        <li data-testid="counts-b">{result.counts.b.sentence}</li>
      </ul>
      <p className="muted">
        Coverage: {share(result.coverage_b)} of B (A &gt; B), {share(result.coverage_a)} of A (B &gt; A) · size
        tolerance {Math.round(result.tolerance * 100)} % · {result.edges.length} heuristic edges ·{' '}
        {result.conflicts.length} conflicts removed · {result.seconds.toFixed(3)} s ({result.solver})
      </p>
      {open.length > 0 && (
        <section aria-label="What is missing" className="what-is-missing">
          <h3>Unmatched parts: what is missing, and what would settle it</h3>
          <ul className="explanations">
            {open.map((e) => (
              <li key={e.part} data-part={e.part}>
                <strong>
                  {smaller}'s {e.part}
                </strong>{' '}
                ({e.name}, {e.cls}) is not covered. {e.why.join(' ')} <em>What would settle it:</em>{' '}
                {e.what_would_settle_it.join(' ')}
                <span className="settle-buttons">
                  {e.settle.map((s, k) => (
                    <button key={k} type="button" className="secondary" onClick={() => onSettle(s)}>
                      {settleLabel(s)}
                    </button>
                  ))}
                </span>
              </li>
            ))}
          </ul>
        </section>
      )}
      <div className="match-stack">
        <PartTable side="a" rows={result.parts.a} result={result} name={designA.name} />
        <PartTable side="b" rows={result.parts.b} result={result} name={designB.name} />
      </div>
      <MatchedPairs result={result} />
      {result.where_to_cut && <WhereToCutTable cut={result.where_to_cut} />}
      {result.heuristics.length > 0 && (
        <details className="heuristics">
          <summary>Heuristics the result used, with their sources ({result.heuristics.length})</summary>
          <ul>
            {result.heuristics.map((h) => (
              <li key={h.name}>
                <strong>{h.name}</strong>: {h.source}
              </li>
            ))}
          </ul>
        </details>
      )}
    </>
  )
}

/** Screen 4: the absolute estimates with their ranges, by category, as bars with low–high whiskers. */
export function FootprintChart({ designA, designB }: { designA: Design; designB: Design }) {
  const cats = ['board', 'ics', 'passives', 'other'] as const
  const colours = { board: '#2b8a3e', ics: '#3b5bdb', passives: '#d9b36c', other: '#868e96' }
  const max = Math.max(designA.footprint.total_kg[2], designB.footprint.total_kg[2])
  const scale = (v: number) => (v / max) * 300
  const row = (d: Design, y: number, label: string) => {
    let x = 30
    return (
      <g key={label}>
        <text x={0} y={y + 14} fontSize={12}>
          {label}
        </text>
        {cats.map((c) => {
          const w = scale(d.footprint.by_category_kg[c][1])
          const r = (
            <rect key={c} x={x} y={y} width={Math.max(w, 0)} height={20} fill={colours[c]}>
              <title>{`${c}: ${kgRange(d.footprint.by_category_kg[c])}`}</title>
            </rect>
          )
          x += w
          return r
        })}
        <line x1={30 + scale(d.footprint.total_kg[0])} x2={30 + scale(d.footprint.total_kg[2])} y1={y + 28} y2={y + 28} stroke="#333" />
      </g>
    )
  }
  return (
    <section className="card" aria-labelledby="footprint-title">
      <h2 id="footprint-title">Absolute footprint estimate</h2>
      <svg className="footprint-chart" role="img" aria-label="Footprint by category" viewBox="0 0 340 90">
        {row(designA, 4, 'A')}
        {row(designB, 52, 'B')}
      </svg>
      {/* the totals as text beside the bars: a label inside the drawing was cut at its edge */}
      <p data-testid="footprint-totals">
        A: {kgRange(designA.footprint.total_kg)} · B: {kgRange(designB.footprint.total_kg)}
      </p>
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
