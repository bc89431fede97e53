/** The row under a tool that keeps its design: its name, Save (a new version each time), the person's saved
 * designs to open one, and what the last save or open said. */
export function SavedDesignRow({ className, name, onName, onSave, canSave, designs, onOpen, status }: {
  className: string
  name: string
  onName: (name: string) => void
  onSave: () => void
  canSave: boolean
  designs: { id: string; name: string; version: number }[]
  onOpen: (id: string) => void
  status: { ok: boolean; text: string } | null
}) {
  return (
    <div className={className}>
      <input aria-label="Design name" value={name} onChange={(e) => onName(e.target.value)} />
      <button type="button" onClick={onSave} disabled={!canSave}>Save</button>
      <select aria-label="My designs" value="" onChange={(e) => e.target.value && onOpen(e.target.value)}>
        <option value="">My designs…</option>
        {designs.map((d) => <option key={d.id} value={d.id}>{d.name} (v{d.version})</option>)}
      </select>
      {status && <span className={status.ok ? 'saved' : 'refusal'} role="status">{status.text}</span>}
    </div>
  )
}
