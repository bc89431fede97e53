import { toApiError } from '@/common/api-client'
import { type PointerEvent, useRef, useState } from 'react'
import type { ApiError } from '@/common/api-client'
import { ErrorBanner } from '@/common/error-banner'
import { type PhotoResult, type ScrapSet, deleteScrap, editScrap, inches } from '../api/sets'

type Point = [number, number]

/**
 * The photo with what extraction found drawn over it: outlines, inscribed rectangles, the 1-inch square.
 * Click an outline to correct it: drag its corner handles, then save; the server recomputes the scrap.
 */
export function PhotoOverlay({
  src,
  result,
  name,
  set,
  onChange,
}: {
  src: string
  result: PhotoResult
  name: string
  set: ScrapSet
  onChange: (s: ScrapSet) => void
}) {
  const { photo, added } = result
  const found = set.scraps.filter((s) => added.includes(s.id))
  const stroke = Math.max(2, photo.width_px / 300)
  const svg = useRef<SVGSVGElement>(null)
  const [editing, setEditing] = useState<{ id: string; points: Point[] } | null>(null)
  const [dragging, setDragging] = useState<number | null>(null)
  const [error, setError] = useState<ApiError | null>(null)

  const toPhoto = (e: PointerEvent): Point => {
    const m = svg.current!.getScreenCTM()!.inverse()
    const p = new DOMPoint(e.clientX, e.clientY).matrixTransform(m)
    return [Math.round(p.x), Math.round(p.y)]
  }
  const save = async () => {
    if (!editing) return
    try {
      onChange(await editScrap(set.id, editing.id, { polygon: editing.points }))
      setEditing(null)
    } catch (e) {
      setError(toApiError(e))
    }
  }

  const remove = async () => {
    if (!editing) return
    try {
      onChange(await deleteScrap(set.id, editing.id))
      setEditing(null)
    } catch (e) {
      setError(toApiError(e))
    }
  }

  return (
    <figure className="photo-overlay">
      <ErrorBanner error={error} onDismiss={() => setError(null)} />
      <svg
        ref={svg}
        viewBox={`0 0 ${photo.width_px} ${photo.height_px}`}
        role="img"
        aria-label={`${name}: ${found.length} scraps found, ${photo.pixels_per_inch.toFixed(0)} pixels per inch`}
        onPointerMove={(e) => {
          if (editing && dragging !== null) {
            const points = editing.points.slice()
            points[dragging] = toPhoto(e)
            setEditing({ ...editing, points })
          }
        }}
        onPointerUp={() => setDragging(null)}
      >
        <image href={src} width={photo.width_px} height={photo.height_px} />
        <polygon
          points={photo.square.map((p) => p.join(',')).join(' ')}
          fill="none"
          stroke="#00b4ff"
          strokeWidth={stroke}
        >
          <title>1-inch calibration square</title>
        </polygon>
        {found.map((s) =>
          s.source ? (
            <g key={s.id} data-scrap={s.id}>
              <polygon
                className="scrap-outline"
                points={(editing?.id === s.id ? editing.points : s.source.polygon).map((p) => p.join(',')).join(' ')}
                fill="rgba(0,0,0,0.01)"
                stroke={editing?.id === s.id ? '#ffd000' : '#3ddc84'}
                strokeWidth={stroke}
                style={{ cursor: 'pointer' }}
                onClick={() => editing?.id !== s.id && setEditing({ id: s.id, points: s.source!.polygon as Point[] })}
              >
                <title>{`${s.name}: click to correct its outline`}</title>
              </polygon>
              <rect
                className="scrap-rect"
                x={s.source.rect_px[0]}
                y={s.source.rect_px[1]}
                width={s.source.rect_px[2]}
                height={s.source.rect_px[3]}
                fill="none"
                stroke="#ffffff"
                strokeDasharray={`${stroke * 4} ${stroke * 2}`}
                strokeWidth={stroke}
                pointerEvents="none"
              />
              <text
                x={s.source.rect_px[0] + stroke * 4}
                y={s.source.rect_px[1] + stroke * 12}
                fontSize={stroke * 10}
                fill="#ffffff"
                stroke="#000000"
                strokeWidth={stroke / 3}
                pointerEvents="none"
              >
                {`${inches(s.width_in)} × ${inches(s.height_in)}`}
              </text>
              {editing?.id === s.id &&
                editing.points.map((p, k) => (
                  <circle
                    key={k}
                    className="vertex"
                    cx={p[0]}
                    cy={p[1]}
                    r={stroke * 4}
                    fill="#ffd000"
                    stroke="#000"
                    strokeWidth={stroke / 2}
                    style={{ cursor: 'move', touchAction: 'none' }}
                    onPointerDown={(e) => {
                      e.preventDefault()
                      setDragging(k)
                    }}
                    onDoubleClick={() =>
                      // a triangle is the least an outline can be
                      editing.points.length > 3 &&
                      setEditing({ ...editing, points: editing.points.filter((_, j) => j !== k) })
                    }
                  >
                    <title>Drag to move; double-click to remove this point</title>
                  </circle>
                ))}
              {editing?.id === s.id &&
                editing.points.map((p, k) => {
                  const q = editing.points[(k + 1) % editing.points.length]
                  const mid: Point = [Math.round((p[0] + q[0]) / 2), Math.round((p[1] + q[1]) / 2)]
                  return (
                    <circle
                      key={`m${k}`}
                      className="vertex-add"
                      cx={mid[0]}
                      cy={mid[1]}
                      r={stroke * 2.5}
                      fill="#ffffff"
                      stroke="#000"
                      strokeWidth={stroke / 2}
                      style={{ cursor: 'copy', touchAction: 'none' }}
                      onPointerDown={(e) => {
                        // a new point on this edge, dragged at once
                        e.preventDefault()
                        const points = editing.points.slice()
                        points.splice(k + 1, 0, mid)
                        setEditing({ ...editing, points })
                        setDragging(k + 1)
                      }}
                    >
                      <title>Drag to add a point here</title>
                    </circle>
                  )
                })}
            </g>
          ) : null,
        )}
      </svg>
      {editing && (
        <div className="outline-actions">
          <button type="button" onClick={() => void save()}>
            Save outline
          </button>{' '}
          <button type="button" onClick={() => setEditing(null)}>
            Cancel
          </button>{' '}
          <button type="button" className="secondary" onClick={() => void remove()}>
            Not a scrap: delete it
          </button>{' '}
          <span>
            Drag the yellow points to the scrap's real edges; drag a white point to add a corner, double-click a
            yellow one to remove it.
          </span>
        </div>
      )}
      <figcaption>
        {name}: {found.length} scraps found at {photo.pixels_per_inch.toFixed(1)} pixels per inch. Green: outline
        (click to correct it); dashed white: the rectangle that will be cut; blue: the 1-inch square.
      </figcaption>
    </figure>
  )
}
