import type { Design } from '../api/lca'

const CLASS_COLOURS: Record<string, string> = {
  ic: '#3b5bdb',
  resistor: '#c2a05a',
  capacitor: '#d9b36c',
  inductor: '#a07040',
  ferrite: '#705030',
  fuse: '#8f6a2e',
  diode: '#d6336c',
  led: '#f08c00',
  transistor: '#ae3ec9',
  connector: '#2b8a3e',
  crystal: '#1098ad',
  electromechanical: '#5c940d',
  unknown: '#868e96',
}

/** The board outline (mm, y up) with every part drawn at its placement and body size, coloured by class. */
export function BoardDrawing({ design, label }: { design: Design; label: string }) {
  const loops = design.board.outline
  const pts = loops.flat()
  const placed = design.components.filter((c) => !c.excluded && c.x_mm !== null && c.y_mm !== null)
  const xs = [...pts.map((p) => p[0]), ...placed.map((c) => c.x_mm as number)]
  const ys = [...pts.map((p) => p[1]), ...placed.map((c) => c.y_mm as number)]
  if (!xs.length) return <p className="notice">No outline or placements to draw (a BOM has none).</p>
  const x0 = Math.min(...xs) - 2
  const x1 = Math.max(...xs) + 2
  const y0 = Math.min(...ys) - 2
  const y1 = Math.max(...ys) + 2
  return (
    <svg
      className="board-drawing"
      role="img"
      aria-label={`Board of design ${label}: ${design.board.width_mm.toFixed(1)} × ${design.board.height_mm.toFixed(1)} mm with ${placed.length} parts`}
      viewBox={`${x0} ${-y1} ${x1 - x0} ${y1 - y0}`}
    >
      {loops.map((loop, k) => (
        <polygon
          key={k}
          points={loop.map(([x, y]) => `${x},${-y}`).join(' ')}
          fill={k === 0 ? '#1e5631' : '#f4f2ec'}
          stroke="#0b2e13"
          strokeWidth={0.3}
        />
      ))}
      {placed.map((c) => {
        const [w, h] = c.body_mm ?? [1, 1]
        const x = c.x_mm as number
        const y = -(c.y_mm as number)
        return (
          <rect
            key={c.ref}
            data-ref={c.ref}
            x={x - w / 2}
            y={y - h / 2}
            width={w}
            height={h}
            fill={CLASS_COLOURS[c.cls] ?? '#868e96'}
            opacity={c.layer === 'bottom' ? 0.45 : 0.9}
            transform={`rotate(${-c.rotation_deg} ${x} ${y})`}
          >
            <title>{`${c.ref} ${c.cls} ${c.mpn || c.value} (${c.package_norm || c.package})`}</title>
          </rect>
        )
      })}
    </svg>
  )
}
