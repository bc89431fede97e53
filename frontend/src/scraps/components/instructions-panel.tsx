import { ApiError, networkProblem, problemFrom, toApiError } from '@/common/api-client'
import { useState } from 'react'
import { ErrorBanner } from '@/common/error-banner'
import { displayUnits, len } from '../api/sets'
import { type Instructions, type Session, getInstructions, instructionsPdfUrl, stepPngUrl } from '../api/sessions'

/** Screen 5: the sewing steps in the app (same text as the PDF) and the PDF download. */
export function InstructionsPanel({ session }: { session: Session }) {
  const [data, setData] = useState<{ version: number; steps: Instructions } | null>(null)
  const [error, setError] = useState<ApiError | null>(null)
  const [loading, setLoading] = useState(false)
  const load = async () => {
    setLoading(true)
    setError(null)
    try {
      setData({ version: session.version, steps: await getInstructions(session.id, displayUnits()) })
    } catch (e) {
      setError(toApiError(e))
    } finally {
      setLoading(false)
    }
  }
  // the PDF is built on the server (a few seconds for a big design, then kept per version): a button that says it is
  // being prepared and saves the file when it arrives, where a plain link gave no sign of life for the whole build
  const [preparing, setPreparing] = useState(false)
  const download = async () => {
    setPreparing(true)
    setError(null)
    try {
      let res: Response
      try {
        res = await fetch(instructionsPdfUrl(session.id, displayUnits()))
      } catch (e) {
        throw new ApiError(networkProblem(e))
      }
      if (!res.ok) throw new ApiError(await problemFrom(res))
      const url = URL.createObjectURL(await res.blob())
      const a = document.createElement('a')
      a.href = url
      a.download = 'patchwork-instructions.pdf'
      document.body.appendChild(a)
      a.click()
      a.remove()
      setTimeout(() => URL.revokeObjectURL(url), 60_000)
    } catch (e) {
      setError(toApiError(e))
    } finally {
      setPreparing(false)
    }
  }
  const outdated = data && data.version !== session.version
  return (
    <section className="instructions" aria-labelledby="instructions-title">
      <h3 id="instructions-title">Instructions</h3>
      <button type="button" onClick={() => void load()} disabled={loading || session.step === 0}>
        {data ? 'Refresh the preview' : 'Preview the instructions'}
      </button>{' '}
      <button type="button" onClick={() => void download()} disabled={preparing || session.step === 0}
        aria-busy={preparing}>
        {preparing ? 'Preparing the PDF…' : 'Download PDF'}
      </button>
      {session.step === 0 && <p>Sew at least one strip to get instructions.</p>}
      {outdated && <p className="notice">The design changed since this preview; refresh it.</p>}
      <ErrorBanner error={error} onDismiss={() => setError(null)} />
      {data && (
        <div className="instruction-steps" aria-label="Instruction preview">
          {data.steps.summary.map((line) => (
            <p key={line}>{line}</p>
          ))}
          <h4>Pieces to cut</h4>
          <table className="supplies">
            <thead>
              <tr>
                <th>piece</th>
                <th>fabric</th>
                <th>cut size</th>
                <th>used in</th>
              </tr>
            </thead>
            <tbody>
              {data.steps.supplies.map((r, k) => (
                <tr key={`${r.scrap_id}-${k}`}>
                  <td>{r.label}</td>
                  <td>{r.name}</td>
                  <td>{r.cut_size}</td>
                  <td>{r.used_in}</td>
                </tr>
              ))}
            </tbody>
          </table>
          <ol className="steps">
            {data.steps.steps.map((s) => (
              <li key={s.step} className="instruction-step">
                <h4>{s.title}</h4>
                {s.lines.map((line) => (
                  <p key={line}>{line}</p>
                ))}
                <img
                  src={stepPngUrl(session.id, s.step, data.version)}
                  alt={`The patchwork after step ${s.step + 1}, ${len(s.size_after[0])} × ${len(s.size_after[1])}`}
                  loading="lazy"
                />
              </li>
            ))}
          </ol>
          {data.steps.finished.map((line) => (
            <p key={line}>
              <strong>{line}</strong>
            </p>
          ))}
        </div>
      )}
    </section>
  )
}
