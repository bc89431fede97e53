import type { ReactNode } from 'react'
import { len, rgbCss, scrapImageUrl } from '../api/sets'
import {
  type InventoryScrap,
  type PlacedPiece,
  type Session,
  type StripOption,
  rootScrapId,
  rulerTicks,
} from '../api/sessions'

const RULER_IN = 1.1 // room for the rulers, inches of drawing
const MAX_PX = 560

/** Where a scrap's photo and colour come from: the original scrap, for leftovers too. */
export function scrapLookup(session: Session): (id: string) => InventoryScrap | undefined {
  const byId = new Map<string, InventoryScrap>()
  for (const s of session.originals) byId.set(s.id, s)
  for (const s of session.inventory) byId.set(s.id, s)
  return (id) => byId.get(id) ?? byId.get(rootScrapId(id))
}

/** One fabric rectangle, in drawing inches: the photo (turned with the piece) or its colour. */
export function FabricRect({
  x,
  y,
  w,
  h,
  scrap,
  setId,
  rotated,
  stroke = '#fff',
}: {
  x: number
  y: number
  w: number
  h: number
  scrap: InventoryScrap | undefined
  setId: string
  rotated: boolean
  stroke?: string
}) {
  const fill = scrap ? rgbCss(scrap.dominant_rgb) : '#ccc'
  let photo: ReactNode = null
  if (scrap?.image) {
    const href = scrapImageUrl(setId, rootScrapId(scrap.id))
    photo = rotated ? (
      // the photo is turned with the piece: draw it with swapped sides, then rotate about the centre
      <image
        href={href}
        x={x + w / 2 - h / 2}
        y={y + h / 2 - w / 2}
        width={h}
        height={w}
        preserveAspectRatio="xMidYMid slice"
        transform={`rotate(90 ${x + w / 2} ${y + h / 2})`}
      />
    ) : (
      <image href={href} x={x} y={y} width={w} height={h} preserveAspectRatio="xMidYMid slice" />
    )
  }
  return (
    <g>
      <rect x={x} y={y} width={w} height={h} fill={fill} />
      {photo}
      <rect x={x} y={y} width={w} height={h} fill="none" stroke={stroke} strokeWidth={0.04} />
    </g>
  )
}

function extent(boxes: readonly (readonly number[])[]): [number, number, number, number] {
  const xs = boxes.flatMap((b) => [b[0], b[2]])
  const ys = boxes.flatMap((b) => [b[1], b[3]])
  return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)]
}

/**
 * The patchwork so far at true relative scale (drawing units are inches), with rulers, its size, the
 * side the next strip goes to, a hovered option's preview and the target size overlay.
 */
export function PatchworkCanvas({
  session,
  setId,
  preview,
}: {
  session: Session
  setId: string
  preview: StripOption | null
}) {
  const lookup = scrapLookup(session)
  const [bx0, by0, bx1, by1] = session.bbox
  const boxes: (readonly number[])[] = [[bx0, by0, bx1, by1]]
  const cx = (bx0 + bx1) / 2
  const cy = (by0 + by1) / 2
  const t = session.target
  const targetBox: [number, number, number, number] | null = t
    ? [cx - t.width_in / 2, cy - t.height_in / 2, cx + t.width_in / 2, cy + t.height_in / 2]
    : null
  if (targetBox) boxes.push(targetBox)
  if (preview?.preview) boxes.push(preview.preview.bbox)
  if (session.next_edge) {
    const [ex0, ey0, ex1, ey1] = session.next_edge
    boxes.push([ex0, ey0, ex1, ey1])
  }
  const [x0, y0, x1, y1] = extent(boxes)
  const w = Math.max(x1 - x0, 4)
  const h = Math.max(y1 - y0, 4)
  const pxPerIn = Math.min(MAX_PX / (w + RULER_IN + 0.4), 60)
  const vb = [x0 - RULER_IN, y0 - RULER_IN, w + RULER_IN + 0.4, h + RULER_IN + 0.4]
  const m = session.metrics
  const finishedW = bx1 - bx0
  const finishedH = by1 - by0
  const edge = session.next_edge
  const piece = (p: PlacedPiece, key: string, stroke?: string) => (
    <FabricRect
      key={key}
      x={p.x_in}
      y={p.y_in}
      w={p.width_in}
      h={p.height_in}
      scrap={lookup(p.scrap_id)}
      setId={setId}
      rotated={p.rotated}
      stroke={stroke}
    />
  )
  const big = targetBox && finishedW >= t!.width_in - 1e-6 && finishedH >= t!.height_in - 1e-6
  return (
    <figure className="patchwork-canvas">
      <svg
        role="img"
        aria-label={`Patchwork, ${len(finishedW)} by ${len(finishedH)} finished`}
        viewBox={vb.join(' ')}
        width={vb[2] * pxPerIn}
        height={vb[3] * pxPerIn}
        data-px-per-in={pxPerIn.toFixed(3)}
      >
        <rect x={vb[0]} y={vb[1]} width={vb[2]} height={vb[3]} fill="#f4f2ec" />
        {/* rulers along the top and left, in inches from the patchwork's corner */}
        <g className="ruler" fontSize={0.32} fill="#555">
          {rulerTicks(x1 - bx0, pxPerIn, x0 - bx0).map(({ at, label }) => (
            <g key={`x${at}`}>
              <line x1={bx0 + at} x2={bx0 + at} y1={y0 - 0.35} y2={y0 - (label ? 0.6 : 0.48)} stroke="#777" strokeWidth={0.03} />
              {label && (
                <text x={bx0 + at} y={y0 - 0.7} textAnchor="middle">
                  {label}
                </text>
              )}
            </g>
          ))}
          {rulerTicks(y1 - by0, pxPerIn, y0 - by0).map(({ at, label }) => (
            <g key={`y${at}`}>
              <line y1={by0 + at} y2={by0 + at} x1={x0 - 0.35} x2={x0 - (label ? 0.6 : 0.48)} stroke="#777" strokeWidth={0.03} />
              {label && (
                <text x={x0 - 0.7} y={by0 + at + 0.11} textAnchor="end">
                  {label}
                </text>
              )}
            </g>
          ))}
        </g>
        <g className="placed">{session.placed.map((p, k) => piece(p, `p${k}`))}</g>
        {preview?.preview && (
          <g className="preview" opacity={0.8} data-testid="canvas-preview">
            {preview.preview.placed.map((p, k) => piece(p, `v${k}`, '#ff8a00'))}
          </g>
        )}
        {edge && !preview && (
          // a band, not a line: it straddles the edge the next strip is sewn to
          <rect
            className="next-edge"
            data-testid="next-edge"
            x={Math.min(edge[0], edge[2]) - 0.09}
            y={Math.min(edge[1], edge[3]) - 0.09}
            width={Math.abs(edge[2] - edge[0]) + 0.18}
            height={Math.abs(edge[3] - edge[1]) + 0.18}
            fill="#ff8a00"
            opacity={0.85}
          >
            <title>Next strip goes here</title>
          </rect>
        )}
        {targetBox && (
          <g className="target" data-testid="target-overlay">
            <rect
              x={targetBox[0]}
              y={targetBox[1]}
              width={t!.width_in}
              height={t!.height_in}
              fill="none"
              stroke={big ? '#2f7d4a' : '#b03a2e'}
              strokeWidth={0.08}
              strokeDasharray="0.4 0.2"
            />
            <text x={targetBox[0] + 0.15} y={targetBox[3] - 0.2} fontSize={0.4} fill={big ? '#2f7d4a' : '#b03a2e'}>
              {t!.label} {len(t!.width_in)} × {len(t!.height_in)}
            </text>
          </g>
        )}
      </svg>
      <figcaption>
        <strong data-testid="design-size">
          {session.placed.length ? `${len(finishedW)} × ${len(finishedH)}` : 'nothing sewn yet'}
        </strong>{' '}
        finished{session.placed.length ? ` (cut ${len(m.width_in)} × ${len(m.height_in)} with seam allowance)` : ''}
        {session.next_side && (
          <>
            {' · '}next: a {len(session.next_side.target_in)} strip for the <em>{session.next_side.side}</em> side
          </>
        )}
        {targetBox && (
          <span role="status" className={big ? 'good' : 'bad'}>
            {' · '}
            {big ? `large enough for the ${t!.label.toLowerCase()}` : `not yet as large as the ${t!.label.toLowerCase()}`}
          </span>
        )}
      </figcaption>
    </figure>
  )
}
