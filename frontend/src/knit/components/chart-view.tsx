import { useLayoutEffect, useRef, useState } from 'react'

/** Zoom steps, in multiples of the drawing's own size (the server draws a chart's stitch 10 px wide and its numbers
 * and legend 7 px tall, for print): a chart opens at 2× — numbers and legend as large as the page's small text. */
const STEPS = [0.5, 1, 1.5, 2, 3, 4, 6]

/**
 * A drawing the server makes (a part's chart, a schematic), large enough to read, in a box that scrolls (with the
 * keyboard too) and zooms in steps; "whole" shows it all, and the SVG opens on its own at full size. A chart opens
 * at its bottom right, where its first row and first stitch are (read right to left, from the bottom up).
 */
export function ChartView({ src, title, start = 2, from = 'bottom-right', onMissing }: {
  src: string
  title: string
  /** the zoom it opens at, a multiple of its drawn size (one of STEPS) */
  start?: number
  from?: 'bottom-right' | 'top-left'
  /** the server has no such drawing: the caller may show nothing instead */
  onMissing?: () => void
}) {
  const first = Math.max(0, STEPS.indexOf(start))
  const [natural, setNatural] = useState<{ w: number; h: number } | null>(null)
  const [step, setStep] = useState<number | 'fit'>(first)
  const [broken, setBroken] = useState(false)
  const box = useRef<HTMLDivElement>(null)
  const scale = step === 'fit' ? null : STEPS[step]
  useLayoutEffect(() => {
    const el = box.current
    if (el && natural && from === 'bottom-right') {
      el.scrollLeft = el.scrollWidth
      el.scrollTop = el.scrollHeight
    }
  }, [natural, scale, from])
  if (broken) return onMissing ? null : <p className="muted">The drawing could not be loaded.</p>
  const style = natural && scale !== null ? { width: natural.w * scale, height: natural.h * scale, maxWidth: 'none' } : { width: '100%' }
  const at = step === 'fit' ? -1 : step
  const what = title.charAt(0).toLowerCase() + title.slice(1)
  return (
    <figure className="chart-view">
      <div className="knit-toolbar chart-zoom" role="group" aria-label={`Zoom of the ${what}`}>
        <button type="button" aria-label={`Zoom out of the ${what}`} disabled={at === 0}
          onClick={() => setStep(at < 0 ? Math.max(0, first - 1) : Math.max(0, at - 1))}>−</button>
        <span className="muted" data-testid="chart-zoom">{scale === null ? 'whole' : `${Math.round(scale * 100)} %`}</span>
        <button type="button" aria-label={`Zoom into the ${what}`} disabled={at === STEPS.length - 1}
          onClick={() => setStep(at < 0 ? first : Math.min(STEPS.length - 1, at + 1))}>+</button>
        <button type="button" onClick={() => setStep('fit')} aria-pressed={step === 'fit'}>Whole</button>
        <a href={src} target="_blank" rel="noreferrer">open on its own</a>
      </div>
      {/* a scrolling region the keyboard can reach: arrows move about a large drawing */}
      <div className="chart-scroll" tabIndex={0} role="region" aria-label={`${title}, scrolls`} ref={box}>
        <img src={src} alt={title} className="chart" style={style} draggable={false}
          onLoad={(e) => setNatural({ w: e.currentTarget.naturalWidth, h: e.currentTarget.naturalHeight })}
          onError={() => {
            setBroken(true)
            onMissing?.()
          }} />
      </div>
    </figure>
  )
}
