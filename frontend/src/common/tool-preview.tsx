import type { ReactNode } from 'react'

/** What a tool whose browser app has not landed offers today: the command line and the REST API, said plainly
 * (not a demo or a placeholder panel). */
export function ToolPreview({ what, commands, api }: { what: ReactNode; commands: string[]; api: string }) {
  return (
    <section className="card" aria-label="Use it today">
      <p>{what}</p>
      <p>The app for this page is being built. Today the tool works from the command line:</p>
      <pre className="commands">{commands.join('\n')}</pre>
      <p>
        and over the REST API under <code>{api}</code> (see <a href="/api/docs">the API documentation</a>).
      </p>
    </section>
  )
}
