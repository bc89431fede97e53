import type { ReactNode } from 'react'
import { TOOLS, type ToolId } from './tools'
import './styles.css'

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
      <main>{children}</main>
      <footer className="site-footer">
        <a href="/api/docs">API documentation</a>
      </footer>
    </>
  )
}
