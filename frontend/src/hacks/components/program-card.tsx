import { errorText, toApiError } from '@/common/api-client'
import { ErrorBanner } from '@/common/error-banner'
import type { ReactNode } from 'react'
import { type GalleryEntry, sceneUrl } from '../api/hacks'
import type { Interaction } from '../hooks/use-interaction'
import type { Program } from '../hooks/use-program'
import type { useSolve } from '../hooks/use-solve'
import { removePart, setConnectionOptions } from '../model/program'
import { verdictWords } from '../model/verdict'
import { ConnectionTree } from './connection-tree'
import { FrameFields } from './frame-fields'
import { ProgramEditor } from './program-editor'
import { SearchPanel } from './search-panel'

/** The program: the saved design's row, the text with its diagnostics, the Start and Target fields (and the
 * answer for this target), the connection tree, what the design uses beyond what is owned, the program search
 * of a gallery family, and the downloads. */
export function ProgramCard({ program, solving, ui, owned, familyEntry, savedRow }: {
  program: Program
  solving: ReturnType<typeof useSolve>
  ui: Interaction
  owned: Record<string, number>
  familyEntry: GalleryEntry | null
  savedRow: ReactNode
}) {
  const { text, check, edit } = program
  const { result, solve, current } = solving
  const usedParts = check ? check.parts.map((p) => p.type ?? p.primitive ?? p.id) : []
  const usedCount = count(usedParts.map((p) => p.split('(')[0]))
  const overOwned = Object.entries(usedCount).filter(([k, n]) => owned[k] !== undefined && n > owned[k])
  return (
    <section className="card hacks-program" aria-label="Program">
      <h2>Program</h2>
      {savedRow}
      <ErrorBanner error={program.checkError ? toApiError(program.checkError) : null} />
      <ProgramEditor text={text} diagnostics={program.diagnostics} onChange={edit} showAt={ui.showAt} />
      {check?.starts[0]?.frame && (
        <FrameFields key={`start ${JSON.stringify(check.starts[0].frame)}`} label="Start" placed={check.starts[0]}
          onChange={(line, pos, rot) => program.moveFrame('Start', line, pos, rot)} />
      )}
      {check?.end?.frame && (
        <FrameFields key={`end ${JSON.stringify(check.end.frame)}`} label="Target" placed={check.end}
          onChange={(line, pos, rot) => program.moveFrame('Target', line, pos, rot)} />
      )}
      {program.frameProblem && (
        <p className="refusal" role="alert">
          {program.frameProblem}
        </p>
      )}
      {check?.end?.frame && (
        // the answer beside the fields too: on a phone the verdict above the scene is a screen away from here
        <p className="frame-verdict muted" role="status" aria-label="Answer for this target">
          {result && current
            ? `${verdictWords(result.verdict)}: at rest ${result.target_error_mm.toFixed(1)} mm / ` +
              `${result.target_error_deg.toFixed(1)}° from this target`
            : solve.job?.status === 'failed'
              ? 'The solve failed: see above the scene.'
              : 'Solving for this target…'}
        </p>
      )}
      {check && (
        <ConnectionTree
          check={check}
          selected={ui.selectedPart}
          onSelect={ui.setSelectedPart}
          onDelete={(id) => {
            ui.setSelectedPart(null)
            edit(removePart(text, id))
          }}
          onOptions={(line, opts) => {
            try {
              edit(setConnectionOptions(text, line, opts))
            } catch (e) {
              program.setRefusal(errorText(e))
            }
          }}
        />
      )}
      {overOwned.length > 0 && (
        <p className="refusal" role="status">
          You own fewer than this design uses: {overOwned.map(([k, n]) => `${n} × ${k} (you own ${owned[k]})`).join(', ')}
        </p>
      )}
      {familyEntry && (
        <SearchPanel entry={familyEntry} search={solving.search} owned={owned} previewing={program.preview}
          onPreview={program.setPreview}
          onSearch={(p) => solving.runSearch(p, owned)} />
      )}
      <div className="hacks-exports">
        {result && solving.jobId && (
          <a href={sceneUrl(solving.jobId)} download>
            Download the scene (glTF)
          </a>
        )}
        {text && (
          <a href={`data:text/plain;charset=utf-8,${encodeURIComponent(text)}`} download="hack.fabhal">
            Download the program
          </a>
        )}
      </div>
      {usedParts.length > 0 && (
        <p className="hacks-used">
          Parts used: {Object.entries(count(usedParts)).map(([k, n]) => `${n} × ${k}`).join(', ')}
        </p>
      )}
    </section>
  )
}

function count(xs: string[]): Record<string, number> {
  const out: Record<string, number> = {}
  for (const x of xs) out[x] = (out[x] ?? 0) + 1
  return out
}
