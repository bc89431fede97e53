import type { ReactNode } from 'react'
import { TOOLS, type ToolId } from './tools'
import { SignedIn } from './auth'
import { useHealth } from './use-health'
import './styles.css'

/** Which mode the server runs in, said where every page ends (issue 23): who else can use what is stored. */
function ModeNote() {
  const { data } = useHealth<{ mode?: string; allowed_hosts?: string[] }>('/api/health')
  if (!data?.mode) return null
  return (
    <span className="mode-note" data-testid="server-mode">
      {data.mode === 'local'
        ? `Local mode: one user on this computer, no sign-in; served only as ${(data.allowed_hosts ?? []).join(', ')}.`
        : 'Accounts mode: each user sees only their own designs.'}
    </span>
  )
}

/** Page frame shared by the hub and every tool: a header linking all tools, and the page. */
export function Layout({ current, children }: { current?: ToolId; children: ReactNode }) {
  return (
    <>
      <header className="site-header">
        <a className="brand" href="/">
          ecofab
        </a>
        <nav aria-label="Tools">
          {TOOLS.map((t) => (
            <a key={t.id} href={`/${t.id}/`} aria-current={current === t.id ? 'page' : undefined}>
              {t.name}
            </a>
          ))}
        </nav>
      </header>
      <main>
        <SignedIn>{children}</SignedIn>
      </main>
      <footer className="site-footer">
        <a href="/api/docs">API documentation</a> <ModeNote />
      </footer>
    </>
  )
}
