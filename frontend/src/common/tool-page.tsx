import type { ReactNode } from 'react'
import { DemoJobPanel } from './demo-job-panel'
import { ErrorBanner } from './error-banner'
import { ErrorBoundary } from './error-boundary'
import { Layout } from './layout'
import { type ToolId, toolById } from './tools'
import { UploadWidget } from './upload-widget'
import { useHealth } from './use-health'

interface ToolHealth {
  tool: string
  status: string
  job_kinds: string[]
}

/** A tool's page: its name, one line of what it does, and the tool itself (inside its own error boundary: a
 * bug in one tool's page leaves the header and a way to try again). The developer panel (service status,
 * the demo job, an upload check) appears only when the server runs in developer mode (ECOFAB_DEBUG=1) and the
 * address asks for it (``?debug``), never on the page a user opens. */
export function ToolPage({ tool, children }: { tool: ToolId; children: ReactNode }) {
  const info = toolById(tool)!
  const { data } = useHealth<{ debug?: boolean }>('/api/health')
  const asked = typeof window !== 'undefined' && new URLSearchParams(window.location.search).has('debug')
  return (
    <Layout current={tool}>
      <h1>{info.name}</h1>
      <p className="tagline">{info.tagline}</p>
      <ErrorBoundary name={info.name}>{children}</ErrorBoundary>
      {asked && data?.debug && <DeveloperPanel tool={tool} />}
    </Layout>
  )
}

function DeveloperPanel({ tool }: { tool: ToolId }) {
  const info = toolById(tool)!
  const { data, error } = useHealth<ToolHealth>(`/api/${tool}/health`)
  return (
    <>
      <section className="card" aria-label="Tool status">
        <h2>Developer: service status</h2>
        <ErrorBanner error={error} />
        {data ? (
          <p role="status">
            The {info.name} service is {data.status === 'ok' ? 'up' : data.status}. Job kinds: {data.job_kinds.join(', ') || 'none'}.
          </p>
        ) : (
          !error && <p>Checking the service…</p>
        )}
      </section>
      <DemoJobPanel tool={tool} />
      <section className="card" aria-label="File upload check">
        <h2>Developer: upload check</h2>
        <UploadWidget label="Drop a file to store it (images, meshes, boards, CSV)" />
      </section>
    </>
  )
}
