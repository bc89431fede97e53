import { type Design, kgRange } from '../api/lca'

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
