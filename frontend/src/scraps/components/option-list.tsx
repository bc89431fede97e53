import { len } from '../api/sets'
import { type InventoryScrap, type OptionFilters, type Session, type StripOption } from '../api/sessions'
import { FabricRect } from './patchwork-canvas'

/**
 * A strip drawn at ``pxPerIn`` (shared by every thumbnail, so their sizes compare): each piece at its
 * finished length along and the strip's finished thickness, the part past the side hatched.
 */
export function StripThumb({
  option,
  lookup,
  setId,
  pxPerIn,
  sa,
}: {
  option: StripOption
  lookup: (id: string) => InventoryScrap | undefined
  setId: string
  pxPerIn: number
  sa: number
}) {
  const t = option.thickness_in
  const total = option.pieces.reduce((a, p) => a + p.along_in - 2 * sa, 0)
  let x = 0
  return (
    <svg
      className="strip-thumb"
      viewBox={`-0.05 -0.05 ${total + 0.1} ${t + 0.1}`}
      width={(total + 0.1) * pxPerIn}
      height={(t + 0.1) * pxPerIn}
      aria-hidden="true"
    >
      {option.pieces.map((p) => {
        const len = p.along_in - 2 * sa
        const at = x
        x += len
        return (
          <FabricRect key={p.scrap_id} x={at} y={0} w={len} h={t} scrap={lookup(p.scrap_id)} setId={setId} rotated={p.rotated} />
        )
      })}
      {total > option.target_in + 1e-6 && (
        <rect
          x={option.target_in}
          y={0}
          width={total - option.target_in}
          height={t}
          fill="rgba(255,255,255,0.6)"
          stroke="#b03a2e"
          strokeWidth={0.04}
          strokeDasharray="0.15 0.1"
        />
      )}
    </svg>
  )
}

export function optionLabel(o: StripOption, k: number): string {
  return `Option ${k + 1}: ${o.fabric_count} fabric${o.fabric_count === 1 ? '' : 's'}, ${len(o.thickness_in)} thick${o.narrow ? ' (narrow)' : ''}, ${o.wasted_in2.toFixed(1)} in² wasted`
}

/** Filter and ranking controls of an options request. */
export function OptionFilterControls({
  filters,
  onChange,
  session,
  lookup,
}: {
  filters: OptionFilters
  onChange: (f: OptionFilters) => void
  session: Session
  lookup: (id: string) => InventoryScrap | undefined
}) {
  const num = (v: string) => (v === '' ? null : Number(v))
  const set = (patch: Partial<OptionFilters>) => onChange({ ...filters, ...patch })
  return (
    <fieldset className="option-filters">
      <legend>Which strips</legend>
      <label>
        Thickness from{' '}
        <input
          type="number"
          step={0.25}
          min={0}
          aria-label="Minimum thickness (inches)"
          value={filters.thickness_min_in ?? ''}
          onChange={(e) => set({ thickness_min_in: num(e.target.value) })}
        />
      </label>{' '}
      <label>
        to{' '}
        <input
          type="number"
          step={0.25}
          min={0}
          aria-label="Maximum thickness (inches)"
          value={filters.thickness_max_in ?? ''}
          onChange={(e) => set({ thickness_max_in: num(e.target.value) })}
        />{' '}
        in
      </label>
      <label>
        Fabrics from{' '}
        <input
          type="number"
          min={1}
          aria-label="Fewest fabrics"
          value={filters.fabric_count_min ?? ''}
          onChange={(e) => set({ fabric_count_min: num(e.target.value) })}
        />
      </label>{' '}
      <label>
        to{' '}
        <input
          type="number"
          min={1}
          aria-label="Most fabrics"
          value={filters.fabric_count_max ?? ''}
          onChange={(e) => set({ fabric_count_max: num(e.target.value) })}
        />
      </label>
      <label>
        From bin{' '}
        <select
          aria-label="Bin or meta-bin"
          value={filters.bins[0] ?? ''}
          onChange={(e) => set({ bins: e.target.value ? [e.target.value] : [] })}
        >
          <option value="">any bin</option>
          {Object.keys(session.bins).map((b) => (
            <option key={b} value={b}>
              {b}
            </option>
          ))}
        </select>
      </label>
      <label>
        Must use{' '}
        <select
          aria-label="Required fabric"
          value={filters.required_scrap_ids[0] ?? ''}
          onChange={(e) => set({ required_scrap_ids: e.target.value ? [e.target.value] : [] })}
        >
          <option value="">no fabric in particular</option>
          {session.inventory.map((s) => (
            <option key={s.id} value={s.id}>
              {lookup(s.id)?.name ?? s.name} ({len(s.width_in)} × {len(s.height_in)})
            </option>
          ))}
        </select>
      </label>
      <label>
        Rank by{' '}
        <select
          aria-label="Rank by"
          value={filters.rank_by}
          onChange={(e) => set({ rank_by: e.target.value as OptionFilters['rank_by'] })}
        >
          <option value="waste">wasted area</option>
          <option value="colour">colour contrast</option>
          <option value="tone">tone contrast</option>
          <option value="brightness">brightness contrast</option>
          <option value="target" disabled={!session.target}>
            {session.target ? `closeness to the ${session.target.label}` : 'closeness to a target size (choose one)'}
          </option>
        </select>
      </label>
      <label>
        <select
          aria-label="Rank direction"
          value={filters.descending ? 'desc' : 'asc'}
          onChange={(e) => set({ descending: e.target.value === 'desc' })}
        >
          <option value="asc">lowest first</option>
          <option value="desc">highest first</option>
        </select>
      </label>
    </fieldset>
  )
}

/** The options found so far, as strip thumbnails at one shared scale; hover or focus previews one. */
export function OptionList({
  options,
  lookup,
  setId,
  sa,
  selectedKey,
  onHover,
  onSelect,
}: {
  options: StripOption[]
  lookup: (id: string) => InventoryScrap | undefined
  setId: string
  sa: number
  selectedKey: string | null
  onHover: (o: StripOption | null) => void
  onSelect: (o: StripOption) => void
}) {
  const longest = Math.max(1, ...options.map((o) => o.pieces.reduce((a, p) => a + p.along_in - 2 * sa, 0)))
  const pxPerIn = Math.min(24, 300 / longest)
  return (
    <ol className="option-list" aria-label="Strip options" onMouseLeave={() => onHover(null)}>
      {options.map((o, k) => (
        <li key={o.key}>
          <button
            type="button"
            className={`option-card${o.key === selectedKey ? ' selected' : ''}`}
            aria-label={optionLabel(o, k)}
            aria-pressed={o.key === selectedKey}
            onMouseEnter={() => onHover(o)}
            onFocus={() => onHover(o)}
            onBlur={() => onHover(null)}
            onClick={() => onSelect(o)}
          >
            <StripThumb option={o} lookup={lookup} setId={setId} pxPerIn={pxPerIn} sa={sa} />
            <span className="option-facts">
              {len(o.thickness_in)} thick · {o.fabric_count} fabric{o.fabric_count === 1 ? '' : 's'} ·{' '}
              {o.wasted_in2.toFixed(1)} in² wasted
              {o.narrow && (
                <span className="narrow-flag" title="thin once sewn: fiddly to sew and press">
                  {' '}
                  · narrow
                </span>
              )}
            </span>
          </button>
        </li>
      ))}
    </ol>
  )
}
