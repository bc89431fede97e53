import { useCallback, useEffect } from 'react'
import { ErrorBanner } from '@/common/error-banner'
import { JobProgress } from '@/common/job-progress'
import { RetryBanner } from '@/common/retry-banner'
import { useJob } from '@/common/use-job'
import { type ScrapSet, len } from '../api/sets'
import {
  type AutoRunResult,
  type DesignLimits,
  flatBins,
  placeOption,
  putSessionBins,
  putTrimAllowance,
  redo,
  requestAuto,
  sameBins,
  undo,
} from '../api/sessions'
import { designKey, useOptionSearch } from '../hooks/use-option-search'
import { useSession } from '../hooks/use-session'
import { useUndoKeys } from '../hooks/use-undo-keys'
import { InstructionsPanel } from './instructions-panel'
import { MetricsPanel } from './metrics-panel'
import { OptionEditor } from './option-editor'
import { OptionFilterControls, OptionList } from './option-list'
import { PatchworkCanvas, scrapLookup } from './patchwork-canvas'
import { TargetControls } from './target-controls'

/** Screens 4 and 5: one design's patchwork built strip by strip (options searched as a job, one chosen, edited
 * and sewn on; undo, redo, auto-complete), its target size, metrics and instructions. */
export function Workbench({
  sessionId,
  set,
  limits,
  onStep,
}: {
  sessionId: string
  set: ScrapSet
  limits: DesignLimits
  onStep: (id: string, step: number) => void
}) {
  const { session, busy, act, reload, failed, dismissFailed, error, setError, notice, clearNotice } =
    useSession(sessionId)
  const step = session?.step
  useEffect(() => {
    if (step !== undefined) onStep(sessionId, step)
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [sessionId, step])
  const search = useOptionSearch(sessionId)
  const { options, filters, setFilters, setHovered, chosen, setChosen, running, ask } = search
  const auto = useJob<AutoRunResult>()

  // fresh options for every new state of the patchwork (after a place, undo or redo; not a new target)
  const key = session ? designKey(session) : ''
  useEffect(() => {
    if (session && !session.finished && search.askedFor.current !== key) ask(key, filters)
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [key, session?.finished])
  const { result, stale, shown } = search.shownFor(key)

  // an automatic run changes the session on the server: load it when the run ends
  useEffect(() => {
    if (auto.job?.status === 'succeeded' || auto.job?.status === 'failed') void reload()
  }, [auto.job?.status, reload])

  useUndoKeys(
    useCallback(() => void act('undo the last strip', (s) => undo(s)), [act]),
    useCallback(() => void act('redo the strip', (s) => redo(s)), [act]),
  )

  if (!session) return <ErrorBanner error={error} />
  const lookup = scrapLookup(session)
  const sa = session.settings.seam_allowance_in
  const previewed = search.hovered ?? chosen

  return (
    <div className="workbench">
      <RetryBanner failed={failed} onDismiss={dismissFailed} />
      <ErrorBanner error={error} onDismiss={() => setError(null)} />
      {notice && (
        <div role="status" className="notice">
          {notice}{' '}
          <button type="button" className="secondary" onClick={clearNotice}>
            OK
          </button>
        </div>
      )}
      {!sameBins(flatBins(set.bins, set.meta_bins), session.bins) && (
        // a design copies the set's bins when it starts: re-binning the set later reaches it only when asked
        <div role="status" className="notice" aria-label="The set's bins changed">
          The set&apos;s bins changed since this design took them.{' '}
          <button
            type="button"
            onClick={() =>
              void act("use the set's bins", (s) => putSessionBins(s, { from_set: true })).then((s) => {
                if (!s) return
                const kept = { ...filters, bins: filters.bins.filter((b) => b in s.bins) }
                setFilters(kept)
                ask(designKey(s), kept)
              })
            }
          >
            Use the set&apos;s bins
          </button>
        </div>
      )}
      <div className="toolbar" role="toolbar" aria-label="Design actions">
        <button
          type="button"
          aria-keyshortcuts="Control+Z"
          disabled={!session.can_undo}
          onClick={() => void act('undo the last strip', (s) => undo(s))}
        >
          Undo
        </button>
        <button
          type="button"
          aria-keyshortcuts="Control+Shift+Z"
          disabled={!session.can_redo}
          onClick={() => void act('redo the strip', (s) => redo(s))}
        >
          Redo
        </button>
        <button
          type="button"
          disabled={session.finished || !!(auto.job && !['succeeded', 'failed', 'cancelled'].includes(auto.job.status))}
          onClick={() => void auto.start(() => requestAuto(session.id))}
          title={session.target ? `stops once the block is as large as the ${session.target.label}` : undefined}
        >
          Auto-complete (least waste)
        </button>
        {session.target && <span className="muted"> up to the {session.target.label}</span>}
        <span className="busy" aria-live="polite">
          {busy ? 'Saving…' : `Saved · step ${session.step}`}
        </span>
      </div>
      <JobProgress job={auto.job} onCancel={auto.cancel} />
      {auto.job?.status === 'succeeded' && auto.result?.stopped_because && (
        <p className="muted" data-testid="auto-stopped">
          Auto-complete stopped: {auto.result.stopped_because}.
        </p>
      )}
      <ErrorBanner error={auto.error} onDismiss={auto.clearError} />
      <div className="design-grid">
        <div className="design-left">
          <PatchworkCanvas session={session} setId={set.id} preview={previewed} />
          <TargetControls session={session} maxIn={limits.max_target_in} act={act} />
          <MetricsPanel session={session} setId={set.id} lookup={lookup} />
        </div>
        <div className="design-right">
          {session.finished ? (
            <p role="status" className="good">
              The block is complete{session.note ? ` (${session.note})` : ''}. Download the instructions below.
            </p>
          ) : (
            <>
              <OptionFilterControls filters={filters} onChange={setFilters} session={session} lookup={lookup} />
              <button type="button" onClick={() => ask(key, filters)} disabled={!!running}>
                Find strips
              </button>
              <p className="option-status" aria-live="polite" data-testid="option-status">
                {(running || options.submitting) && `Searching… ${shown.length} option${shown.length === 1 ? '' : 's'} so far`}
                {result && !stale &&
                  `${result.options.length} option${result.options.length === 1 ? '' : 's'} for the ${session.next_side?.side} side`}
                {result && !stale && result.options.length === 0 && !result.advice &&
                  ` — ${result.notes.join(' ') || 'no strip fits this side'}`}
              </p>
              <p className="muted allowances" data-testid="allowances">
                Seam allowance {len(sa)} · trim allowance {len(session.settings.threshold_in)}
              </p>
              {result && !stale && result.options.length === 0 && result.advice && (
                <div className="notice no-option" role="status" aria-label="Why no strip fits">
                  <p>{result.advice.message}</p>
                  {result.advice.suggested_threshold_in != null && (
                    <button
                      type="button"
                      onClick={() => {
                        const allow = result.advice!.suggested_threshold_in!
                        void act('change the trim allowance', (s) => putTrimAllowance(s, allow)).then(
                          (s) => s && ask(key, filters),
                        )
                      }}
                    >
                      Allow {len(result.advice.suggested_threshold_in)} to trim and search again
                    </button>
                  )}
                </div>
              )}
              <ErrorBanner error={options.error} onDismiss={options.clearError} />
              {options.job?.status === 'failed' && (
                <p role="alert" className="upload-error">
                  {options.job.error?.message}
                </p>
              )}
              {chosen && (
                <OptionEditor
                  session={session}
                  option={chosen}
                  lookup={lookup}
                  setId={set.id}
                  bins={filters.bins}
                  onChange={setChosen}
                  onPreview={setHovered}
                  busy={busy}
                  onPlace={(o) =>
                    void act('sew the strip on', (s) =>
                      placeOption(
                        s,
                        o,
                        o.pieces.map((p) => p.scrap_id),
                      ),
                    )
                  }
                />
              )}
              <OptionList
                options={shown}
                lookup={lookup}
                setId={set.id}
                sa={sa}
                selectedKey={chosen?.key ?? null}
                onHover={setHovered}
                onSelect={setChosen}
              />
            </>
          )}
        </div>
      </div>
      <InstructionsPanel session={session} />
    </div>
  )
}
