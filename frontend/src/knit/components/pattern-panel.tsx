import { useState } from 'react'
import { errorText } from '@/common/api-client'
import { JobProgress } from '@/common/job-progress'
import type { useJob } from '@/common/use-job'
import { type Materials, type PatternResult, type SizeView, chartUrl, knitoutUrl, pdfUrl, schematicUrl } from '../api/knit'
import type { Bounds } from '../model/limits'
import { serverFieldError } from '../model/limits'
import { ChartView } from './chart-view'

/** Gauge and yarn, the pattern generated as a job, and what comes out: the materials, the schematic, a chart per
 * part, the hand instructions (text and PDF), a knitout program per part with its machine badges. */
export function PatternPanel({ job, gauge, onGauge, metres, onMetres, metresProblem, metresBounds, sizes, onSizes,
  sizesProblem, onGenerate }: {
  job: ReturnType<typeof useJob<PatternResult>>
  gauge: string
  onGauge: (g: string) => void
  /** as typed */
  metres: string
  onMetres: (m: string) => void
  /** what is wrong with it, in the field's words (null: a valid number) */
  metresProblem: string | null
  metresBounds: Bounds
  /** graded sizes as typed ("50, 54, 58"), empty for the shape's own size */
  sizes: string
  onSizes: (s: string) => void
  sizesProblem: string | null
  onGenerate: () => void
}) {
  const result = job.result
  const id = job.job?.status === 'succeeded' ? job.job.id : null
  const fieldErrors = job.error?.problem.errors
  const gaugeError = serverFieldError(fieldErrors, 'gauge')
  const metresError = metresProblem ?? serverFieldError(fieldErrors, 'metres_per_100g')
  const sizesError = sizesProblem ?? serverFieldError(fieldErrors, 'sizes')
  const shownError = job.error && !gaugeError && !serverFieldError(fieldErrors, 'metres_per_100g') &&
    !serverFieldError(fieldErrors, 'sizes')
  // what a knitter gathers before casting on (the one yarn estimate for the chosen yarn, its weight class, the
  // needle for the gauge from the Craft Yarn Council table), as the text and the PDF say it
  const materials: Materials | undefined = result?.hand.materials
  const graded = result?.sizes ?? []
  // each graded size's materials (hand.sizes, smallest first): the text's "44 (53, 60) m"
  const bySize = ((result?.hand.sizes ?? []) as { name?: unknown; materials?: Materials }[])
    .filter((x): x is { name: string; materials: Materials } => typeof x.name === 'string' && !!x.materials)
  return (
    <div className="pattern" role="group" aria-label="Pattern">
      <h2>Pattern</h2>
      <div className="knit-toolbar">
        <label className="field inline">
          gauge (stitches × rows per 10 cm)
          <input aria-label="Gauge" value={gauge} onChange={(e) => onGauge(e.target.value)}
            aria-invalid={gaugeError !== null} aria-describedby="gauge-error" />
        </label>
        <label className="field inline">
          yarn (m per 100 g)
          <input aria-label="Metres per 100 g" type="number" min={metresBounds.min} max={metresBounds.max} value={metres}
            aria-invalid={metresError !== null} aria-describedby="metres-error" onChange={(e) => onMetres(e.target.value)} />
        </label>
        <label className="field inline">
          sizes: cm around the widest part, for a pattern in several sizes (optional)
          <input aria-label="Sizes (cm around)" value={sizes} placeholder="e.g. 50, 54, 58" inputMode="decimal"
            aria-invalid={sizesError !== null} aria-describedby="sizes-error" onChange={(e) => onSizes(e.target.value)} />
        </label>
        <button type="button" onClick={onGenerate} disabled={metresProblem !== null || sizesProblem !== null}>Generate the pattern</button>
      </div>
      <p id="sizes-error" className="field-error" role="alert" data-testid="sizes-error">
        {sizesProblem ?? (sizesError ? `The sizes: ${sizesError}` : '')}
      </p>
      <p id="gauge-error" className="field-error" role="alert">{gaugeError ? `The gauge: ${gaugeError}` : ''}</p>
      <p id="metres-error" className="field-error" role="alert">
        {metresProblem ?? (metresError ? `The yarn’s metres per 100 g: ${metresError}` : '')}
      </p>
      <JobProgress job={job.job} onCancel={() => void job.cancel()} />
      {shownError && <p className="refusal" role="alert">{errorText(job.error)}</p>}
      {result && id && (
        <div className="pattern-result" data-testid="pattern-result">
          <p>
            {graded.length > 0
              ? <><strong>{graded.length} sizes</strong>: {graded[0].name} ({graded.slice(1).map((g) => g.name).join(', ')}), in {result.runs.length} part{result.runs.length > 1 ? 's' : ''} at {result.gauge}</>
              : <><strong>{result.stitches.toLocaleString()} stitches</strong> in {result.runs.length} part{result.runs.length > 1 ? 's' : ''} at {result.gauge}</>}
            {/* the yarn is said once, in the materials, as the text says it */}
            {materials ? '.' : <>; yarn: about <strong>{Math.round(result.yarn.metres)} m</strong> ({result.yarn.grams.toLocaleString()} g).</>}{' '}
            <span className={result.validated ? 'badge ok' : 'badge bad'} data-testid="machine-badge">
              {result.validated ? '✓ every program ran on the virtual knitting machine' : '✗ the virtual machine refused a program'}
            </span>{' '}
            <span className={result.checked ? 'badge ok' : 'badge bad'} data-testid="graph-badge"
              title="our own simulation of the machine: every stitch knit through the loops the pattern says, floats and loops within the machine's limits">
              {result.checked ? '✓ every stitch as the pattern says' : '✗ a program differs from the pattern'}
            </span>
          </p>
          {materials && <MaterialsList sizes={bySize.length > 1 ? bySize : [{ name: '', materials }]} />}
          {graded.length > 0 && <SizesTable sizes={graded} />}
          {graded.length > 0
            ? graded.map((g, i) => <Schematic key={g.name} src={schematicUrl(id, i)} caption={`Schematic, size ${g.name}`} />)
            : <Schematic src={schematicUrl(id)} caption="Schematic" />}
          <p>
            <a href={pdfUrl(id)} download>Download the instructions (PDF)</a>
          </p>
          <ul className="runs">
            {result.runs.map((r) => (
              <li key={r.id}>
                <h3>Part {r.part} · {r.closed ? 'in the round' : 'flat'} · {r.rows} {r.closed ? 'rounds' : 'rows'}, {r.first_count} → {r.last_count} sts
                  {graded.length > 0 ? ' · the chart of the shape at its own size' : ''}</h3>
                <ChartView src={chartUrl(id, r.id)} title={`Chart of part ${r.part}`} />
              </li>
            ))}
          </ul>
          <details>
            <summary>Hand instructions</summary>
            <pre className="hand" data-testid="hand-text">{result.hand.text}</pre>
          </details>
          <h3>Machine knitting</h3>
          <ul className="programs" aria-label="Machine programs">
            {result.knitout.map((k) => (
              <li key={k.run} data-testid="program">
                <a href={knitoutUrl(id, k.run)} download>knitout of part{k.runs.length > 1 ? 's' : ''} {k.runs.map((r) => r + 1).join(', ')}</a>{' '}
                <span className={k.validated ? 'badge ok' : 'badge bad'}>{k.validated ? '✓ virtual machine' : `✗ ${k.error ?? 'not run on the virtual machine'}`}</span>{' '}
                <span className={k.machine_check.ok ? 'badge ok' : 'badge bad'}>{k.machine_check.ok ? '✓ stitch graph' : `✗ ${k.machine_check.errors[0] ?? k.machine_check.summary}`}</span>
                <span className="muted"> {k.machine_check.passes} passes, longest float {k.machine_check.longest_float} needles</span>
                {k.notes.length > 0 && <span className="muted"> · {k.notes.join('; ')}</span>}
              </li>
            ))}
          </ul>
          {result.machine_seams.length > 0 && (
            <p className="muted">
              Sew by hand where a machine part continues another: {result.machine_seams.map((s) => `part ${s.run + 1} onto ${s.continues.map((c) => c + 1).join(', ')}`).join('; ')}.
            </p>
          )}
        </div>
      )}
    </div>
  )
}

/** Every graded size with its numbers: what the text gives in parentheses ("CO 110 (120, 132) sts"). */
function SizesTable({ sizes }: { sizes: SizeView[] }) {
  return (
    <table className="sizes-table" data-testid="sizes-table">
      <caption>Sizes</caption>
      <thead>
        <tr><th scope="col">size</th><th scope="col">widest part</th><th scope="col">stitches</th><th scope="col">yarn</th></tr>
      </thead>
      <tbody>
        {sizes.map((g) => (
          <tr key={g.name}>
            <th scope="row">{g.name}</th>
            <td>{g.largest_circumference_cm.toFixed(1)} cm around</td>
            <td>{g.stitches.toLocaleString()}</td>
            <td>about {Math.round(g.yarn.metres).toLocaleString()} m ({tenths(g.yarn.grams)} g)</td>
          </tr>
        ))}
      </tbody>
    </table>
  )
}

/** The materials as a pattern gives them: one size, or every size's numbers as "44 (53, 60)" (smallest first). */
function MaterialsList({ sizes }: { sizes: { name: string; materials: Materials }[] }) {
  const m = sizes[0].materials
  const each = (f: (x: Materials) => number) => {
    const [first, ...rest] = sizes.map((s) => tenths(f(s.materials)))
    return rest.length ? `${first} (${rest.join(', ')})` : first
  }
  return (
    <section className="materials" aria-label="Materials" data-testid="materials">
      <h3>Materials{sizes.length > 1 ? ` for sizes ${sizes[0].name} (${sizes.slice(1).map((s) => s.name).join(', ')})` : ''}</h3>
      <dl>
        <dt>Yarn</dt>
        <dd>{m.weight_class}, yarn weight {m.weight_number}: about {each((x) => Math.round(x.metres))} m / {each((x) => Math.round(x.yards))} yd
          = {each((x) => x.grams)} g of a yarn of {m.metres_per_100g.toLocaleString()} m per 100 g</dd>
        <dt>Needles</dt>
        <dd>{m.needle_mm.toLocaleString()} mm (US {m.needle_us}), or the size that gives the gauge</dd>
        {m.notions.length > 0 && <><dt>Notions</dt><dd>{m.notions.join(', ')}</dd></>}
      </dl>
    </section>
  )
}

/** The pieces drawn flat with their measurements (the server's SVG), zoomable like a chart; nothing when the server
 * has none. */
function Schematic({ src, caption }: { src: string; caption: string }) {
  const [missing, setMissing] = useState(false)
  if (missing) return null
  return (
    <section className="schematic" data-testid="schematic" aria-label={caption}>
      <h3>{caption}: each piece flat, its measurements in cm and in</h3>
      <ChartView src={src} title={`${caption}: the pieces with their measurements`} start={1.5} from="top-left"
        onMissing={() => setMissing(true)} />
    </section>
  )
}

/** A number to a tenth, as the text gives grams ("35.2 g"). */
const tenths = (v: number) => (Math.round(v * 10) / 10).toLocaleString()
