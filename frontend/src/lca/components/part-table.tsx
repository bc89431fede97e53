import { useState } from 'react'
import { type PartRow, type Result, kg, kgRange, matchReasons, shownDirection } from '../api/lca'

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
export function PartTable({ side, rows, result, name }: { side: 'a' | 'b'; rows: PartRow[]; result: Result; name: string }) {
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
export function MatchedPairs({ result }: { result: Result }) {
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

