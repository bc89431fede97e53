import { len, rgbCss, scrapImageUrl } from '../api/sets'
import { type InventoryScrap, type Session, rootScrapId } from '../api/sessions'

/** Live figures of the design: size, reused / wasted / unused area, pieces left per bin, new leftovers. */
export function MetricsPanel({
  session,
  setId,
  lookup,
}: {
  session: Session
  setId: string
  lookup: (id: string) => InventoryScrap | undefined
}) {
  const m = session.metrics
  const leftovers = session.inventory.filter((s) => s.parent_id)
  return (
    <section className="metrics" aria-label="Design figures">
      <table>
        <tbody>
          <tr>
            <th scope="row">Size (finished)</th>
            <td data-testid="metric-size">
              {len(m.finished_width_in)} × {len(m.finished_height_in)}
            </td>
          </tr>
          <tr>
            <th scope="row">Reused</th>
            <td data-testid="metric-reused">
              {m.reused_in2.toFixed(1)} in² ({m.reused_pct.toFixed(1)}%)
            </td>
          </tr>
          <tr>
            <th scope="row">Wasted</th>
            <td data-testid="metric-wasted">
              {m.wasted_in2.toFixed(1)} in² ({m.wasted_pct.toFixed(1)}%)
            </td>
          </tr>
          <tr>
            <th scope="row">Unused</th>
            <td data-testid="metric-unused">
              {m.unused_in2.toFixed(1)} in² ({m.unused_pct.toFixed(1)}%)
            </td>
          </tr>
          <tr>
            <th scope="row">Strips</th>
            <td data-testid="metric-strips">{m.strips}</td>
          </tr>
        </tbody>
      </table>
      {m.strips > 0 && (
        <p className={m.complete ? 'good' : 'muted'} data-testid="block-complete">
          {m.complete ? 'A whole block.' : `Not a whole block yet: ${m.incomplete_reason}.`}
        </p>
      )}
      <h4>Pieces left</h4>
      <ul className="bins-left" aria-label="Pieces left per bin">
        {Object.entries(session.bins_left).map(([bin, n]) => (
          <li key={bin}>
            {bin}: <strong>{n}</strong>
          </li>
        ))}
        {!Object.keys(session.bins_left).length && <li>{m.pieces_left} pieces (no bins)</li>}
      </ul>
      {leftovers.length > 0 && (
        <>
          <h4>Cut-offs back in the library</h4>
          <ul className="library leftovers" aria-label="Leftovers">
            {leftovers.map((s) => {
              const root = lookup(rootScrapId(s.id))
              return (
                <li key={s.id} className="scrap-card">
                  {s.image ? (
                    <img src={scrapImageUrl(setId, rootScrapId(s.id))} alt={s.name} width={56} height={56} />
                  ) : (
                    <span className="swatch small" style={{ background: rgbCss(s.dominant_rgb) }} aria-hidden="true" />
                  )}
                  <span className="scrap-name">{root?.name ?? s.name} (cut-off)</span>
                  <span className="scrap-size">
                    {len(s.width_in)} × {len(s.height_in)}
                  </span>
                </li>
              )
            })}
          </ul>
        </>
      )}
    </section>
  )
}
