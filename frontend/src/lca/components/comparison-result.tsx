import { estimateSentence } from '../model/estimate'
import { settleLabel } from '../model/settle'
import { type Design, type Result, type SettleAction, type WhereToCut, kg, kgRange } from '../api/lca'
import { MatchedPairs, PartTable } from './part-table'

/** A coverage share as a percentage; a direction that was not asked for has none. */
const share = (value: number | null | undefined) => (value == null ? 'not asked' : `${Math.round(value * 100)}%`)
const pct = (v: number) => `${(v * 100).toFixed(v < 0.1 ? 1 : 0)} %`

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
        {result.conflicts.length} conflicts removed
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

