import { toApiError } from '@/common/api-client'
import { ErrorBanner } from '@/common/error-banner'
import { JobProgress } from '@/common/job-progress'
import { type ScrapSet, displayUnits, len } from '../api/sets'
import type { DesignLimits, Strategy } from '../api/sessions'
import { useBlockSettings } from '../hooks/use-block-settings'
import { useDesignSessions } from '../hooks/use-design-sessions'
import { useDesignLimits } from '../hooks/use-limits'
import { Workbench } from './workbench'

const STRATEGY_NAMES: Record<Strategy, string> = {
  'log-cabin': 'Log Cabin',
  'courthouse-steps': 'Courthouse Steps',
  'rail-fence': 'Rail Fence',
}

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
  const block = useBlockSettings(set, limits)
  const { strategy, setStrategy, startLength, setStartLength, allowances, setAllowances, lengths } = block
  const designs = useDesignSessions(set)
  const { sessions, sessionId, open, startError, setStartError } = designs
  const start = () => designs.start(strategy, startLength, allowances, block.units)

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
              onFocus={designs.refresh}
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
          onStep={designs.stepped}
        />
      )}
    </section>
  )
}

