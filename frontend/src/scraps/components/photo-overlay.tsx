import { toApiError } from '@/common/api-client'
import { type PointerEvent, type MouseEvent, useRef, useState } from 'react'
import type { ApiError } from '@/common/api-client'
import { ErrorBanner } from '@/common/error-banner'
import {
  type Photo,
  type Point,
  type ScrapSet,
  addOutline,
  deleteScrap,
  editScrap,
  len,
  photoUrl,
  setPhotoScale,
} from '../api/sets'

/** The last change, said in words, and how to take it back. */
interface Done {
  text: string
  undo: () => Promise<ScrapSet>
}

/**
 * A photo of the set with what extraction found drawn over it: outlines, inscribed rectangles, the 1-inch square,
 * and (orange) regions it was unsure of. It is read from the set, so it reopens after a reload. Click an outline
 * to correct it (drag its corner handles, then save); "Add a scrap" takes a missed one by clicking its corners.
 * Every save, addition and deletion is confirmed in words with an Undo.
 */
export function PhotoOverlay({
  set,
  photo,
  onChange,
}: {
  set: ScrapSet
  photo: Photo
  onChange: (s: ScrapSet) => void
}) {
  const found = set.scraps.filter((s) => s.source?.photo === photo.id)
  const stroke = Math.max(2, photo.width_px / 300)
  const svg = useRef<SVGSVGElement>(null)
  const [editing, setEditing] = useState<{ id: string; points: Point[] } | null>(null)
  const [adding, setAdding] = useState<Point[] | null>(null)
  const [dragging, setDragging] = useState<number | null>(null)
  const [error, setError] = useState<ApiError | null>(null)
  const [done, setDone] = useState<Done | null>(null)
  const [scale, setScale] = useState(String(photo.pixels_per_inch))

  const toPhoto = (e: PointerEvent | MouseEvent): Point => {
    const m = svg.current!.getScreenCTM()!.inverse()
    const p = new DOMPoint(e.clientX, e.clientY).matrixTransform(m)
    return [Math.round(p.x), Math.round(p.y)]
  }
  const size = (s: ScrapSet, id: string) => {
    const scrap = s.scraps.find((x) => x.id === id)
    return scrap ? `${len(scrap.width_in)} × ${len(scrap.height_in)}` : ''
  }
  const run = async (change: () => Promise<void>) => {
    try {
      await change()
    } catch (e) {
      setError(toApiError(e))
    }
  }

  const save = () =>
    run(async () => {
      if (!editing) return
      const scrap = found.find((s) => s.id === editing.id)!
      const before = scrap.source!.polygon as Point[]
      const next = await editScrap(set, editing.id, { polygon: editing.points })
      onChange(next)
      setEditing(null)
      setDone({
        text: `Saved the outline of ${scrap.name}: it is now ${size(next, scrap.id)}.`,
        undo: () => editScrap(next, scrap.id, { polygon: before }),
      })
    })

  const remove = () =>
    run(async () => {
      if (!editing) return
      const scrap = found.find((s) => s.id === editing.id)!
      const outline = scrap.source!.polygon as Point[]
      onChange(await deleteScrap(set.id, editing.id))
      setEditing(null)
      setDone({
        text: `Deleted ${scrap.name}.`,
        undo: async () => (await addOutline(set.id, photo.id, outline, scrap.name)).set,
      })
    })

  const add = () =>
    run(async () => {
      if (!adding || adding.length < 3) return
      const r = await addOutline(set.id, photo.id, adding)
      onChange(r.set)
      setAdding(null)
      const id = r.added[0]
      const name = r.set.scraps.find((x) => x.id === id)?.name ?? 'the scrap'
      setDone({ text: `Added ${name}: ${size(r.set, id)}.`, undo: () => deleteScrap(set.id, id) })
    })

  // the scale the quilter can check (measure the square on screen) and correct: every scrap of the photo is
  // measured again at it
  const rescale = (ppi: number | null) =>
    run(async () => {
      const before = photo.pixels_per_inch
      const next = await setPhotoScale(set, photo.id, ppi)
      onChange(next)
      const now = next.photos.find((p) => p.id === photo.id)?.pixels_per_inch ?? before
      setScale(String(now))
      setDone({
        text: `The photo's scale is now ${now.toFixed(1)} pixels per inch; its ${found.length} scraps were measured again.`,
        undo: () => setPhotoScale(next, photo.id, photo.calibration === 'given' ? before : null),
      })
    })
  const how =
    photo.calibration === 'given'
      ? `set by you (the ${photo.found_calibration === 'corners' ? 'marked corners' : 'square'} gave ${(
          photo.found_pixels_per_inch ?? photo.pixels_per_inch
        ).toFixed(1)})`
      : photo.calibration === 'corners'
        ? 'found from the corners you marked'
        : `found from the ${photo.target_in?.[0] ?? 1}-inch square`

  const undo = () =>
    run(async () => {
      if (!done) return
      onChange(await done.undo())
      setDone(null)
    })

  const label = `${photo.name}: ${found.length} scraps found, ${photo.pixels_per_inch.toFixed(0)} pixels per inch`
  return (
    <figure className="photo-overlay" data-photo={photo.id}>
      <ErrorBanner error={error} onDismiss={() => setError(null)} />
      <svg
        ref={svg}
        viewBox={`0 0 ${photo.width_px} ${photo.height_px}`}
        role="img"
        aria-label={label}
        className={adding ? 'adding' : undefined}
        onPointerMove={(e) => {
          if (editing && dragging !== null) {
            const points = editing.points.slice()
            points[dragging] = toPhoto(e)
            setEditing({ ...editing, points })
          }
        }}
        onPointerUp={() => setDragging(null)}
        onClick={(e) => adding && setAdding([...adding, toPhoto(e)])}
      >
        <image href={photoUrl(set.id, photo.id)} width={photo.width_px} height={photo.height_px} />
        <polygon
          points={photo.square.map((p) => p.join(',')).join(' ')}
          fill="none"
          stroke="#00b4ff"
          strokeWidth={stroke}
        >
          <title>1-inch calibration square</title>
        </polygon>
        {photo.uncertain.map(([x, y, w, h], k) => (
          <rect
            key={`u${k}`}
            className="uncertain-region"
            x={x}
            y={y}
            width={w}
            height={h}
            fill="rgba(255,140,0,0.12)"
            stroke="#ff8c00"
            strokeDasharray={`${stroke * 3} ${stroke * 2}`}
            strokeWidth={stroke}
            pointerEvents="none"
          >
            <title>Extraction was unsure here: if a scrap lies here, add it by its corners</title>
          </rect>
        ))}
        {found.map((s) => (
          <g key={s.id} data-scrap={s.id}>
            <polygon
              className="scrap-outline"
              points={(editing?.id === s.id ? editing.points : s.source!.polygon).map((p) => p.join(',')).join(' ')}
              fill="rgba(0,0,0,0.01)"
              stroke={editing?.id === s.id ? '#ffd000' : (s.source?.confidence ?? 1) < 0.9 ? '#ff8c00' : '#3ddc84'}
              strokeWidth={stroke}
              style={{ cursor: adding ? 'crosshair' : 'pointer' }}
              onClick={() =>
                !adding && editing?.id !== s.id && setEditing({ id: s.id, points: s.source!.polygon as Point[] })
              }
            >
              <title>
                {(s.source?.confidence ?? 1) < 0.9
                  ? `${s.name}: faint against the background (${Math.round((s.source?.confidence ?? 0) * 100)}% of it stands out): check its outline`
                  : `${s.name}: click to correct its outline`}
              </title>
            </polygon>
            <rect
              className="scrap-rect"
              x={s.source!.rect_px[0]}
              y={s.source!.rect_px[1]}
              width={s.source!.rect_px[2]}
              height={s.source!.rect_px[3]}
              fill="none"
              stroke="#ffffff"
              strokeDasharray={`${stroke * 4} ${stroke * 2}`}
              strokeWidth={stroke}
              pointerEvents="none"
            />
            <text
              x={s.source!.rect_px[0] + stroke * 4}
              y={s.source!.rect_px[1] + stroke * 12}
              fontSize={stroke * 10}
              fill="#ffffff"
              stroke="#000000"
              strokeWidth={stroke / 3}
              pointerEvents="none"
            >
              {`${len(s.width_in)} × ${len(s.height_in)}`}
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
        ))}
        {adding && adding.length > 0 && (
          <g className="new-outline" pointerEvents="none">
            <polygon
              points={adding.map((p) => p.join(',')).join(' ')}
              fill="rgba(255,208,0,0.15)"
              stroke="#ffd000"
              strokeWidth={stroke}
            />
            {adding.map((p, k) => (
              <circle key={k} className="new-corner" cx={p[0]} cy={p[1]} r={stroke * 4} fill="#ffd000" stroke="#000" />
            ))}
          </g>
        )}
      </svg>
      {photo.uncertain.length > 0 && (
        <div className="photo-warning" role="alert">
          <p>
            Extraction was unsure about {photo.uncertain.length === 1 ? 'one part' : `${photo.uncertain.length} parts`}{' '}
            of this photo (orange): a scrap there may be faint against the background. If one is, add it with “Add a
            scrap” and click its corners.
          </p>
          {(photo.warnings ?? []).length > 0 && (
            <ul className="photo-warnings">
              {photo.warnings!.map((w) => (
                <li key={w}>{w}</li>
              ))}
            </ul>
          )}
        </div>
      )}
      <div className="calibration" aria-label="Calibration">
        <p className="calibration-readout">
          Scale: <strong>{photo.pixels_per_inch.toFixed(1)} pixels per inch</strong>, {how}.
          {photo.rectified && ' The photo was taken at a tilt: it is shown straightened by the square\'s corners.'}{' '}
          Check it: the blue square should measure {photo.target_in?.[0] ?? 1} in on a ruler held to the screen at
          the same scale as a scrap you know.
        </p>
        <label>
          Photo scale{' '}
          <input type="number" min={1} max={2000} step={0.1} aria-label="Photo scale (pixels per inch)" value={scale}
            onChange={(e) => setScale(e.target.value)} />{' '}
          px/in
        </label>{' '}
        <button type="button" disabled={!(Number(scale) >= 1 && Number(scale) <= 2000) || Number(scale) === photo.pixels_per_inch}
          onClick={() => void rescale(Number(scale))}>
          Set the scale
        </button>{' '}
        {photo.calibration === 'given' && (
          <button type="button" className="secondary" onClick={() => void rescale(null)}>
            Use the found scale
          </button>
        )}
      </div>
      {done && (
        <p className="outline-done" role="status">
          {done.text}{' '}
          <button type="button" className="secondary" onClick={() => void undo()}>
            Undo
          </button>
        </p>
      )}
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
      {adding ? (
        <div className="outline-actions">
          <button type="button" disabled={adding.length < 3} onClick={() => void add()}>
            Save scrap
          </button>{' '}
          <button type="button" disabled={adding.length === 0} onClick={() => setAdding(adding.slice(0, -1))}>
            Remove last corner
          </button>{' '}
          <button type="button" onClick={() => setAdding(null)}>
            Cancel
          </button>{' '}
          <span>
            Click the missed scrap's corners in order around it ({adding.length} so far; at least 3), then save.
          </span>
        </div>
      ) : (
        !editing && (
          <div className="outline-actions">
            <button
              type="button"
              className="secondary"
              onClick={() => {
                setDone(null)
                setAdding([])
              }}
            >
              Add a scrap the photo missed
            </button>
          </div>
        )
      )}
      <figcaption>
        {photo.name}: {found.length} scraps found at {photo.pixels_per_inch.toFixed(1)} pixels per inch. Green:
        outline (click to correct it; orange: a faint one to check); dashed white: the rectangle that will be cut;
        blue: the calibration square.
      </figcaption>
    </figure>
  )
}
