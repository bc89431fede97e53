import type { ReactNode } from 'react'
import { DemoJobPanel } from './demo-job-panel'
import { ErrorBanner } from './error-banner'
import { Layout } from './layout'
import { type ToolId, toolById } from './tools'
import { UploadWidget } from './upload-widget'
import { useHealth } from './use-health'

interface ToolHealth {
  tool: string
  status: string
  job_kinds: string[]
}

/** The page of a tool whose app has not fully landed: what it does, its health, what has landed of its
 * app (``children``), and the job check. */
export function ToolPlaceholder({ tool, children }: { tool: ToolId; children?: ReactNode }) {
  const info = toolById(tool)!
  const { data, error } = useHealth<ToolHealth>(`/api/${tool}/health`)
  return (
    <Layout current={tool}>
      <h1>{info.name}</h1>
      <p className="tagline">{info.tagline}</p>
      <p>{info.description}</p>
      <section className="card" aria-label="Tool status">
        <h2>Status</h2>
        <ErrorBanner error={error} />
        {data ? (
          <p role="status">
            The {info.name} service is {data.status === 'ok' ? 'up' : data.status}. Job kinds: {data.job_kinds.join(', ') || 'none'}.
          </p>
        ) : (
          !error && <p>Checking the service…</p>
        )}
      </section>
      {children}
      <DemoJobPanel tool={tool} />
      <section className="card" aria-label="File upload check">
        <h2>Upload check</h2>
        <UploadWidget label="Drop a file to store it (images, meshes, boards, CSV)" />
      </section>
    </Layout>
  )
}
