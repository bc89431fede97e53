import { useCallback, useEffect, useRef, useState } from 'react'
import { type ApiError, request, toApiError } from '@/common/api-client'
import { ErrorBanner } from '@/common/error-banner'
import { JobProgress } from '@/common/job-progress'
import { RetryBanner } from '@/common/retry-banner'
import { useJob } from '@/common/use-job'
import { type ScrapSet, displayUnits, len } from '../api/sets'
import {
  type AutoRunResult,
  type DesignLimits,
  type OptionFilters,
  type RailFenceLengths,
  type Session,
  type OptionsResult,
  type SessionSummary,
  type Strategy,
  type StripOption,
  TARGET_PRESETS,
  clearTarget,
  createSession,
  defaultFilters,
  listSessions,
  placeOption,
  putTarget,
  putSessionBins,
  putTrimAllowance,
  flatBins,
  sameBins,
  redo,
  requestAuto,
  requestOptions,
  requestRailFenceLengths,
  undo,
} from '../api/sessions'
import { useDesignLimits } from '../hooks/use-limits'
import { useSession } from '../hooks/use-session'
import { InstructionsPanel } from './instructions-panel'
import { MetricsPanel } from './metrics-panel'
import { OptionEditor } from './option-editor'
import { OptionFilterControls, OptionList } from './option-list'
import { PatchworkCanvas, scrapLookup } from './patchwork-canvas'

const STRATEGY_NAMES: Record<Strategy, string> = {
  'log-cabin': 'Log Cabin',
  'courthouse-steps': 'Courthouse Steps',
  'rail-fence': 'Rail Fence',
}
const sessionKey = (setId: string) => `ecofab.scraps.session.${setId}`
/** What options depend on: the patchwork and the inventory, not the target size. */
const designKey = (s: Session) =>
  `${s.id}|${s.step}|${s.bbox.join(',')}|${s.inventory.map((x) => x.id).join(',')}`

/** A number of inches in the design form, labelled in words and named for assistive technology. */
function InchesField(props: {
  label: string
  name: string
  min: number
  max: number
  step: number
  value: number
  onChange: (v: number) => void
  title?: string
}) {
  // the field reads in the page's unit; the design keeps inches (a cm value to the hundredth: 0.75 cm)
  const cm = displayUnits() === 'cm'
  const k = cm ? 2.54 : 1
  return (
    <label>
      {props.label}{' '}
      <input type="number" min={Math.round(props.min * k * 100) / 100} max={Math.round(props.max * k * 100) / 100}
        step={cm ? 0.05 : props.step} aria-label={cm ? props.name.replace('(inches)', '(cm)') : props.name}
        title={props.title}
        value={Math.round(props.value * k * 100) / 100} onChange={(e) => props.onChange(Number(e.target.value) / k)} />{' '}
      {cm ? 'cm' : 'in'}
    </label>
  )
}

/** Screen 3 (with 4 and 5): choose a block, build it strip by strip, see the target, get instructions. */
export function DesignScreen({ set }: { set: ScrapSet }) {
  const limits = useDesignLimits()
  if (limits.data) return <DesignForm set={set} limits={limits.data} />
  return (
    <section className="card design" aria-labelledby="design-title">
      <h2 id="design-title">Design a block</h2>
      {limits.error ? (
        <ErrorBanner error={toApiError(limits.error)} onDismiss={() => void limits.refetch()} />
      ) : (
        <p className="muted">Loading…</p>
      )}
    </section>
  )
}

function DesignForm({ set, limits }: { set: ScrapSet; limits: DesignLimits }) {
  const [sessions, setSessions] = useState<SessionSummary[]>([])
  const [sessionId, setSessionId] = useState<string | null>(null)
  const [strategy, setStrategy] = useState<Strategy>('log-cabin')
  const [startLength, setStartLength] = useState(limits.default_start_length_in)
  // the quilter's own allowances, from the server's defaults (1/4 in seams, 1 in a strip may run over)
  const units = displayUnits()
  // a seam allowance in the page's unit system: 1/4 in, or 0.75 cm (the server's metric default)
  const seamDefault = units === 'cm' ? limits.metric_seam_allowance_in : limits.default_seam_allowance_in
  const [allowances, setAllowances] = useState({
    seam_allowance_in: seamDefault,
    threshold_in: limits.default_threshold_in,
  })
  useEffect(() => {
    // the unit switched: a seam allowance still at the other system's default takes this one's
    setAllowances((a) =>
      a.seam_allowance_in === limits.default_seam_allowance_in || a.seam_allowance_in === limits.metric_seam_allowance_in
        ? { ...a, seam_allowance_in: seamDefault }
        : a,
    )
  }, [seamDefault, limits.default_seam_allowance_in, limits.metric_seam_allowance_in])
  const [startError, setStartError] = useState<ApiError | null>(null)
  // Rail Fence: the start lengths tried on this set; the form starts from the best (a fixed 8 in left some sets'
  // blocks unfinished)
  const lengths = useJob<RailFenceLengths>()
  const surveyed = useRef<string | null>(null)
  const surveyKey = `${set.id}|${set.version}|${allowances.seam_allowance_in}|${allowances.threshold_in}`
  useEffect(() => {
    if (strategy !== 'rail-fence' || surveyed.current === surveyKey || !set.scraps.length) return
    surveyed.current = surveyKey
    void lengths.start(() => requestRailFenceLengths(set.id, allowances))
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [strategy, surveyKey])
  const best = lengths.job?.status === 'succeeded' ? lengths.result?.best_in : undefined
  useEffect(() => {
    if (best !== undefined) setStartLength(best)
  }, [best])

  useEffect(() => {
    listSessions(set.id)
      .then((all) => {
        setSessions(all)
        const remembered = localStorage.getItem(sessionKey(set.id))
        // another browser has no memory of this design: open the set's most recent one
        const pick = all.find((s) => s.id === remembered) ?? all[0]
        if (pick) setSessionId(pick.id)
      })
      .catch((e: unknown) => setStartError(toApiError(e)))
  }, [set.id])

  const open = (id: string) => {
    localStorage.setItem(sessionKey(set.id), id)
    setSessionId(id)
  }

  const start = async () => {
    setStartError(null)
    try {
      const s = await createSession(set.id, strategy, startLength, allowances, units)
      setSessions((all) => [{ id: s.id, strategy, step: 0, updated_at: '', version: s.version }, ...all])
      open(s.id)
    } catch (e) {
      setStartError(toApiError(e))
    }
  }

  return (
    <section className="card design" aria-labelledby="design-title">
      <h2 id="design-title">Design a block</h2>
      <ErrorBanner error={startError} onDismiss={() => setStartError(null)} />
      <div className="set-picker">
        <label>
          Block{' '}
          <select aria-label="Block strategy" value={strategy} onChange={(e) => setStrategy(e.target.value as Strategy)}>
            {Object.entries(STRATEGY_NAMES).map(([k, v]) => (
              <option key={k} value={k}>
                {v}
              </option>
            ))}
          </select>
        </label>
        {strategy === 'rail-fence' && (
          <InchesField label="start length" name="Rail Fence start length (inches)" min={limits.min_start_length_in}
            max={limits.max_start_length_in} step={0.5}
            value={startLength} onChange={setStartLength} />
        )}
        {strategy === 'rail-fence' && lengths.job && lengths.job.status !== 'succeeded' && (
          <JobProgress job={lengths.job} onCancel={lengths.cancel} />
        )}
        {strategy === 'rail-fence' && lengths.job?.status === 'succeeded' && lengths.result && (
          <ul className="rail-lengths" aria-label="Rail Fence start lengths tried">
            {lengths.result.tries.map((t) => (
              <li key={t.start_length_in}>
                <button type="button" className="link" aria-pressed={t.start_length_in === startLength}
                  onClick={() => setStartLength(t.start_length_in)}>
                  {len(t.start_length_in)}
                </button>{' '}
                {t.complete ? 'a whole block' : `${t.strips} of ${limits.rail_fence_strips} strips`}, {t.reused_pct.toFixed(1)}% reused
                {t.start_length_in === lengths.result!.best_in && <strong> · best</strong>}
              </li>
            ))}
          </ul>
        )}
        <ErrorBanner error={lengths.error} onDismiss={lengths.clearError} />
        <InchesField label="seam allowance" name="Seam allowance (inches)" min={0} max={limits.max_seam_allowance_in}
          step={0.125}
          value={allowances.seam_allowance_in} onChange={(v) => setAllowances((a) => ({ ...a, seam_allowance_in: v }))} />
        <InchesField label="trim allowance" name="Trim allowance (inches)" min={0} max={limits.max_threshold_in}
          step={0.125}
          title="how much longer than its side a strip may be before it is trimmed"
          value={allowances.threshold_in} onChange={(v) => setAllowances((a) => ({ ...a, threshold_in: v }))} />
        <button type="button" onClick={() => void start()}>
          Start a new design
        </button>
        {sessions.length > 0 && (
          <label>
            or open{' '}
            <select
              aria-label="Open a design"
              value={sessionId ?? ''}
              // step counts change as the user works: refresh them when the list is opened
              onFocus={() => void listSessions(set.id).then(setSessions).catch(() => {})}
              onChange={(e) => e.target.value && open(e.target.value)}
            >
              {sessions.map((s) => (
                <option key={s.id} value={s.id}>
                  {STRATEGY_NAMES[s.strategy]} · {s.step} strips {s.updated_at ? `· ${s.updated_at.slice(0, 16).replace('T', ' ')}` : ''}
                </option>
              ))}
            </select>
          </label>
        )}
      </div>
      {sessionId && (
        <Workbench
          key={sessionId}
          sessionId={sessionId}
          set={set}
          limits={limits}
          // the "open a design" list names each design's strips: keep this one's count current as it changes
          onStep={(id, step) => setSessions((all) => all.map((x) => (x.id === id && x.step !== step ? { ...x, step } : x)))}
        />
      )}
    </section>
  )
}

function Workbench({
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
  const options = useJob<OptionsResult>()
  const auto = useJob<AutoRunResult>()
  const [filters, setFilters] = useState<OptionFilters>(defaultFilters)
  const [hovered, setHovered] = useState<StripOption | null>(null)
  const [chosen, setChosen] = useState<StripOption | null>(null)
  const [timing, setTiming] = useState<{ asked: number; first?: number; all?: number } | null>(null)
  const [customTarget, setCustomTarget] = useState({ width_in: 16, height_in: 16 })
  const askedFor = useRef<string | null>(null)

  const runningJob = useRef<string | null>(null)
  runningJob.current = options.job && !['succeeded', 'failed', 'cancelled'].includes(options.job.status) ? options.job.id : null
  const ask = useCallback(
    (key: string, f: OptionFilters) => {
      // a search for a design state or filters no longer wanted only takes CPU from the new one
      if (runningJob.current) void request(`/api/jobs/${runningJob.current}`, { method: 'DELETE' }).catch(() => {})
      askedFor.current = key
      setChosen(null)
      setHovered(null)
      setTiming({ asked: performance.now() })
      void options.start(() => requestOptions(sessionId, f))
    },
    // eslint-disable-next-line react-hooks/exhaustive-deps
    [sessionId, options.start],
  )

  // fresh options for every new state of the patchwork (after a place, undo or redo; not a new target)
  const key = session ? designKey(session) : ''
  useEffect(() => {
    if (session && !session.finished && askedFor.current !== key) ask(key, filters)
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [key, session?.finished])

  const result = options.result
  const partial = (options.job?.partial as { options?: StripOption[] } | null | undefined)?.options
  const stale = result !== undefined && askedFor.current !== key
  const shown: StripOption[] = stale ? [] : (result?.options ?? partial ?? [])

  useEffect(() => {
    if (!timing) return
    const now = performance.now()
    if (shown.length && timing.first === undefined) setTiming((t) => t && { ...t, first: now - t.asked })
    if (result && timing.all === undefined) setTiming((t) => t && { ...t, all: now - t.asked })
  }, [shown.length, result, timing])

  // an automatic run changes the session on the server: load it when the run ends
  useEffect(() => {
    if (auto.job?.status === 'succeeded' || auto.job?.status === 'failed') void reload()
  }, [auto.job?.status, reload])

  // Ctrl+Z / Ctrl+Shift+Z (or Ctrl+Y), unless typing in a field
  useEffect(() => {
    const onKey = (e: KeyboardEvent) => {
      const el = e.target as HTMLElement
      if (el && ['INPUT', 'SELECT', 'TEXTAREA'].includes(el.tagName)) return
      if (!(e.ctrlKey || e.metaKey)) return
      const key = e.key.toLowerCase()
      if (key === 'z' && !e.shiftKey) {
        e.preventDefault()
        void act('undo the last strip', (s) => undo(s))
      } else if ((key === 'z' && e.shiftKey) || key === 'y') {
        e.preventDefault()
        void act('redo the strip', (s) => redo(s))
      }
    }
    window.addEventListener('keydown', onKey)
    return () => window.removeEventListener('keydown', onKey)
  }, [act])

  if (!session) return <ErrorBanner error={error} />
  const lookup = scrapLookup(session)
  const sa = session.settings.seam_allowance_in
  const running = options.job && !['succeeded', 'failed', 'cancelled'].includes(options.job.status)
  const previewed = hovered ?? chosen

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
          <fieldset className="target-controls">
            <legend>Target size</legend>
            <select
              aria-label="Target preset"
              value={session.target?.label ?? ''}
              onChange={(e) => {
                const preset = TARGET_PRESETS.find((t) => t.label === e.target.value)
                if (preset) void act('set the target size', (s) => putTarget(s, preset))
                else if (!e.target.value) void act('clear the target size', (s) => clearTarget(s))
              }}
            >
              <option value="">no target</option>
              {TARGET_PRESETS.map((t) => (
                <option key={t.label} value={t.label}>
                  {t.label} ({len(t.width_in)} × {len(t.height_in)})
                </option>
              ))}
              {session.target && !TARGET_PRESETS.some((t) => t.label === session.target!.label) && (
                <option value={session.target.label}>{session.target.label}</option>
              )}
            </select>{' '}
            <label>
              or{' '}
              <input
                type="number"
                min={1}
                max={limits.max_target_in}
                aria-label="Target width (inches)"
                value={customTarget.width_in}
                onChange={(e) => setCustomTarget((c) => ({ ...c, width_in: Number(e.target.value) }))}
              />
            </label>{' '}
            ×{' '}
            <input
              type="number"
              min={1}
              max={limits.max_target_in}
              aria-label="Target height (inches)"
              value={customTarget.height_in}
              onChange={(e) => setCustomTarget((c) => ({ ...c, height_in: Number(e.target.value) }))}
            />{' '}
            in{' '}
            <button
              type="button"
              className="secondary"
              onClick={() => void act('set the target size', (s) => putTarget(s, { label: 'Custom', ...customTarget }))}
            >
              Set target
            </button>
          </fieldset>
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
                {timing?.first !== undefined && ` · first in ${(timing.first / 1000).toFixed(2)} s`}
                {timing?.all !== undefined && result && ` · all in ${(timing.all / 1000).toFixed(2)} s`}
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
