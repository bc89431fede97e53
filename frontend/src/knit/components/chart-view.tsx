import { useState } from 'react'

/** Zoom steps of a chart, in multiples of its own size (the server draws a stitch 8 px wide and its legend in text
 * as tall): the page opens it at 2× — a stitch 16 px, the legend and the numbers as large as the page's text. */
const STEPS = [0.5, 1, 1.5, 2, 3, 4, 6]
const START = 3

/**
 * A part's chart, large enough to read, in a box that scrolls (with the keyboard too) and zooms in steps; "fit"
 * shows it whole, and the SVG opens on its own at full size.
 */
export function ChartView({ src, title }: { src: string; title: string }) {
  const [natural, setNatural] = useState<{ w: number; h: number } | null>(null)
  const [step, setStep] = useState<number | 'fit'>(START)
  const [broken, setBroken] = useState(false)
  if (broken) return <p className="muted">The chart could not be loaded.</p>
  const scale = step === 'fit' ? null : STEPS[step]
  const style = natural && scale !== null ? { width: natural.w * scale, height: natural.h * scale, maxWidth: 'none' } : { width: '100%' }
  const at = step === 'fit' ? -1 : step
  return (
    <figure className="chart-view">
      <div className="knit-toolbar chart-zoom" role="group" aria-label={`Zoom of the ${title.toLowerCase()}`}>
        <button type="button" aria-label={`Zoom out of the ${title.toLowerCase()}`} disabled={at === 0}
          onClick={() => setStep(at < 0 ? START - 1 : Math.max(0, at - 1))}>−</button>
        <span className="muted" data-testid="chart-zoom">{scale === null ? 'whole chart' : `${Math.round(scale * 100)} %`}</span>
        <button type="button" aria-label={`Zoom into the ${title.toLowerCase()}`} disabled={at === STEPS.length - 1}
          onClick={() => setStep(at < 0 ? START : Math.min(STEPS.length - 1, at + 1))}>+</button>
        <button type="button" onClick={() => setStep('fit')} aria-pressed={step === 'fit'}>Whole chart</button>
        <a href={src} target="_blank" rel="noreferrer">open on its own</a>
      </div>
      {/* a scrolling region the keyboard can reach: arrows move about a large chart */}
      <div className="chart-scroll" tabIndex={0} role="region" aria-label={`${title}, scrolls`}>
        <img src={src} alt={title} className="chart" style={style} draggable={false}
          onLoad={(e) => setNatural({ w: e.currentTarget.naturalWidth, h: e.currentTarget.naturalHeight })}
          onError={() => setBroken(true)} />
      </div>
    </figure>
  )
}
