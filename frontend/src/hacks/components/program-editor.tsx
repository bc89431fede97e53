import { useEffect, useRef } from 'react'
import type { Diagnostic } from '../api/hacks'

/** A place in the program to show: its line (1-based) and column; ``seq`` changes on every request, so asking for
 * the same line twice scrolls to it twice. */
export interface ShowAt {
  line: number
  col?: number | null
  seq: number
}

/** The FabHaL text, kept in step with the scene: edits are checked as you type; each problem is marked at its
 * line (and column) in the gutter and listed in the engine's words, and a click on a problem puts the cursor there.
 * The text scrolls inside its box and the line numbers scroll with it (one scroll position for both), so "line 22,
 * column 18" is where the gutter says. */
export function ProgramEditor({
  text,
  diagnostics,
  onChange,
  showAt,
}: {
  text: string
  diagnostics: Diagnostic[]
  onChange: (text: string) => void
  showAt?: ShowAt | null
}) {
  const lines = text.split('\n')
  const bad = new Map(diagnostics.filter((d) => d.line).map((d) => [d.line!, d]))
  const area = useRef<HTMLTextAreaElement>(null)
  const gutter = useRef<HTMLOListElement>(null)
  const follow = () => {
    if (area.current && gutter.current) gutter.current.scrollTop = area.current.scrollTop
  }

  const goTo = (line: number, col?: number | null) => {
    const ta = area.current
    if (!ta) return
    const start = lines.slice(0, line - 1).reduce((n, l) => n + l.length + 1, 0)
    const at = start + Math.max(0, Math.min((col ?? 1) - 1, (lines[line - 1] ?? '').length))
    ta.focus()
    ta.setSelectionRange(at, col ? at : start + (lines[line - 1] ?? '').length)
    // the line a third of the way down the box, whatever the browser's own caret scrolling did
    const style = getComputedStyle(ta)
    const lineHeight = parseFloat(style.lineHeight) || 18
    ta.scrollTop = Math.max(0, (line - 1) * lineHeight - ta.clientHeight / 3)
    // and the column in view across (the text does not wrap): a monospace character's width times the column
    const ctx = document.createElement('canvas').getContext('2d')
    if (ctx) ctx.font = `${style.fontSize} ${style.fontFamily}`
    const charWidth = ctx?.measureText('0').width || 8
    ta.scrollLeft = Math.max(0, (col ?? 1) * charWidth - ta.clientWidth / 2)
    follow()
  }

  useEffect(() => {
    if (showAt) goTo(showAt.line, showAt.col)
  }, [showAt]) // eslint-disable-line react-hooks/exhaustive-deps

  return (
    <div className="program-editor">
      <div className="editor-body" style={{ height: `min(45vh, ${Math.max(8, lines.length + 1) * 1.5 + 1.4}em)` }}>
        <ol className="gutter" aria-hidden="true" ref={gutter}>
          {lines.map((_, i) => (
            <li key={i} className={bad.has(i + 1) ? `gutter-${bad.get(i + 1)!.severity}` : ''}>
              {i + 1}
            </li>
          ))}
        </ol>
        <textarea ref={area} aria-label="FabHaL program" spellCheck={false} value={text} wrap="off"
          onChange={(e) => onChange(e.target.value)} onScroll={follow} />
      </div>
      {diagnostics.length > 0 && (
        <ul className="diagnostics" aria-label="Problems">
          {diagnostics.map((d, i) => (
            <li key={i} className={`diag-${d.severity}`}>
              {d.line ? (
                <button type="button" className="link" onClick={() => goTo(d.line!, d.col)}>
                  line {d.line}
                  {d.col ? `, column ${d.col}` : ''}
                </button>
              ) : null}
              {d.line ? ': ' : ''}
              {d.message}
            </li>
          ))}
        </ul>
      )}
    </div>
  )
}
