import type { RuleEntry } from '../api/knit'

/** A small drawing of what each rule makes (seed Fig. 4.5): a tube closing, splitting, or a hole. */
function RuleIcon({ code }: { code: string }) {
  const tube = <path d="M8 34 V14 M40 34 V14" />
  const icons: Record<string, React.ReactNode> = {
    C1: <>{tube}<path d="M8 14 Q24 2 40 14" /><path d="M16 8 H32" strokeDasharray="2 2" /></>,
    C2: <>{tube}<path d="M8 14 L24 6 L40 14 M24 6 V14" /></>,
    C3: <>{tube}<rect x="14" y="4" width="20" height="10" /><path d="M8 14 L14 14 M34 14 L40 14" /></>,
    E1: <path d="M18 4 V18 L8 36 M30 4 V18 L40 36 M18 36 L24 24 L30 36" />,
    E2: <><path d="M18 4 V18 L8 36 M30 4 V18 L40 36 M18 36 L24 24 L30 36" /><path d="M24 18 V24" strokeDasharray="2 2" /></>,
    E3: <path d="M8 4 V36 M20 4 V16 L40 16 M20 28 L40 28 M20 28 V36" />,
    E4: <path d="M8 4 V36 M20 4 V14 L40 14 M20 30 L40 30 M20 30 V36 M20 14 V30" strokeDasharray="0" />,
    E5: <>{tube}<path d="M8 34 V14 M40 34 V14" /><ellipse cx="24" cy="24" rx="7" ry="5" /></>,
    E6: <>{tube}<rect x="17" y="19" width="14" height="10" /></>,
  }
  return (
    <svg viewBox="0 0 48 40" width="48" height="40" aria-hidden="true" fill="none" stroke="currentColor"
      strokeWidth="2" strokeLinecap="round" strokeLinejoin="round">
      {icons[code]}
    </svg>
  )
}

/** The index a rule adds: +1 for a contraction, −1 for an expansion. */
const sign = (r: RuleEntry) => (r.kind === 'contraction' ? '+1' : '−1')

/** The illustrated menu of the nine composition rules; choosing one waits for a click on the surface. */
export function RuleMenu({ rules, chosen, onChoose }: {
  rules: RuleEntry[]
  chosen: string | null
  onChoose: (code: string | null) => void
}) {
  return (
    <ul className="rule-menu" aria-label="Composition rules">
      {rules.map((r) => (
        <li key={r.code}>
          <button type="button" className={`rule-tile rule-${r.kind}${chosen === r.code ? ' chosen' : ''}`}
            aria-pressed={chosen === r.code} aria-label={`${r.title} (${r.code}) ${sign(r)}`}
            title={`${r.makes}: ${r.singularities.length} × ${r.singularities[0]} (sum ${r.index_sum})`}
            onClick={() => onChoose(chosen === r.code ? null : r.code)}>
            <RuleIcon code={r.code} />
            <span className="rule-title">{r.title}</span>
            <span className="rule-code">({r.code}) {sign(r)}</span>
          </button>
        </li>
      ))}
    </ul>
  )
}

/** A texture's chart as a little swatch: knit cells light, purl cells dark (right-side view, bottom row first);
 * a cable cross (F…f in front, B…b behind: the chart alphabet of the server's textures) drawn as two strands, the
 * one held in front drawn over the other. */
export function Swatch({ rows, size = 6 }: { rows: string[]; size?: number }) {
  const h = rows.length, w = Math.max(...rows.map((r) => r.length))
  const reps = { x: Math.max(1, Math.ceil(16 / w)), y: Math.max(1, Math.ceil(8 / h)) }
  const cells: React.ReactNode[] = []
  const crosses: React.ReactNode[] = []
  for (let y = 0; y < h * reps.y; y++)
    for (let x = 0; x < w * reps.x; x++) {
      const row = rows[y % h]
      const c = row[x % row.length]
      const top = (h * reps.y - 1 - y) * size
      if (c === 'p') cells.push(<rect key={`${x},${y}`} x={x * size} y={top} width={size} height={size} />)
      if ((c === 'F' || c === 'B') && row[(x - 1 + row.length) % row.length] !== c) {
        let half = 0
        while (row[(x + half) % row.length] === c) half++
        const [x0, x1, y0, y1] = [x * size, (x + 2 * half) * size, top + size, top]
        const rising = <line key="r" x1={x0} y1={y0} x2={x1} y2={y1} />
        const falling = <line key="f" x1={x0} y1={y1} x2={x1} y2={y0} />
        crosses.push(<g key={`c${x},${y}`}>{c === 'F' ? [falling, rising] : [rising, falling]}</g>)
      }
    }
  return (
    <svg className="swatch" width={w * reps.x * size} height={h * reps.y * size} aria-hidden="true">
      <rect width="100%" height="100%" fill="#f1e7d0" />
      <g fill="#8a6d3b">{cells}</g>
      <g stroke="#2f6f4f" strokeWidth={Math.max(1, size / 3)}>{crosses}</g>
    </svg>
  )
}
