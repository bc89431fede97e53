import { ErrorBanner } from '@/common/error-banner'
import { Layout } from '@/common/layout'
import { mount } from '@/common/mount'
import { TOOLS } from '@/common/tools'
import { useHealth } from '@/common/use-health'

interface Health {
  status: string
  version: string
  workers: number
}

function Hub() {
  const { data, error } = useHealth<Health>('/api/health', 10000)
  return (
    <Layout>
      <h1>Make things with less waste</h1>
      <p className="tagline">Four design tools from published research, in one place.</p>
      <div className="tool-grid">
        {TOOLS.map((t) => (
          <a key={t.id} href={`/${t.id}/`} aria-label={t.name}>
            <article className="card">
              <h2>{t.name}</h2>
              <p>{t.tagline}</p>
            </article>
          </a>
        ))}
      </div>
      <ErrorBanner error={error} />
      {data && (
        <p role="status" className="tagline">
          ecofab {data.version}: service {data.status}, {data.workers} worker{data.workers === 1 ? '' : 's'} ready.
        </p>
      )}
    </Layout>
  )
}

mount(<Hub />)
