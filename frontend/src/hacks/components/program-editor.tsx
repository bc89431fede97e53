import type { Diagnostic } from '../api/hacks'

/** The FabHaL text, kept in step with the scene: edits are checked as you type; each problem is marked at its
 * line (and column) in the gutter and listed in the engine's words. */
export function ProgramEditor({
  text,
  diagnostics,
  onChange,
}: {
  text: string
  diagnostics: Diagnostic[]
  onChange: (text: string) => void
}) {
  const lines = text.split('\n')
  const bad = new Map(diagnostics.filter((d) => d.line).map((d) => [d.line!, d]))
  return (
    <div className="program-editor">
      <div className="editor-body">
        <ol className="gutter" aria-hidden="true">
          {lines.map((_, i) => (
            <li key={i} className={bad.has(i + 1) ? `gutter-${bad.get(i + 1)!.severity}` : ''}>
              {i + 1}
            </li>
          ))}
        </ol>
        <textarea aria-label="FabHaL program" spellCheck={false} value={text} rows={Math.max(8, lines.length + 1)}
          onChange={(e) => onChange(e.target.value)} />
      </div>
      {diagnostics.length > 0 && (
        <ul className="diagnostics" aria-label="Problems">
          {diagnostics.map((d, i) => (
            <li key={i} className={`diag-${d.severity}`}>
              {d.line ? `line ${d.line}${d.col ? `, column ${d.col}` : ''}: ` : ''}
              {d.message}
            </li>
          ))}
        </ul>
      )}
    </div>
  )
}
