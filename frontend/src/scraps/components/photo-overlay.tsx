import type { PhotoResult } from '../api/sets'
import { inches } from '../api/sets'

/** The photo with what extraction found drawn over it: outlines, inscribed rectangles, the 1-inch square. */
export function PhotoOverlay({ src, result, name }: { src: string; result: PhotoResult; name: string }) {
  const { photo, set, added } = result
  const found = set.scraps.filter((s) => added.includes(s.id))
  const stroke = Math.max(2, photo.width_px / 300)
  return (
    <figure className="photo-overlay">
      <svg
        viewBox={`0 0 ${photo.width_px} ${photo.height_px}`}
        role="img"
        aria-label={`${name}: ${found.length} scraps found, ${photo.pixels_per_inch.toFixed(0)} pixels per inch`}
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
        {found.map((s) => (
          <g key={s.id} data-scrap={s.id}>
            {s.source && (
              <polygon
                className="scrap-outline"
                points={s.source.polygon.map((p) => p.join(',')).join(' ')}
                fill="none"
                stroke="#3ddc84"
                strokeWidth={stroke}
              />
            )}
            {s.source && (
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
              />
            )}
            {s.source && (
              <text
                x={s.source.rect_px[0] + stroke * 4}
                y={s.source.rect_px[1] + stroke * 16}
                fontSize={stroke * 14}
                fill="#ffffff"
                stroke="#000000"
                strokeWidth={stroke / 2}
              >
                {`${inches(s.width_in)} × ${inches(s.height_in)}`}
              </text>
            )}
          </g>
        ))}
      </svg>
      <figcaption>
        {name}: {found.length} scraps found at {photo.pixels_per_inch.toFixed(1)} pixels per inch. Green: outline;
        dashed white: the rectangle that will be cut; blue: the 1-inch square.
      </figcaption>
    </figure>
  )
}
