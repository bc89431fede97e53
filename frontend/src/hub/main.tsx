import { ErrorBanner } from '@/common/error-banner'
import { Layout } from '@/common/layout'
import { mount } from '@/common/mount'
import { TOOLS, type ToolId } from '@/common/tools'
import { useHealth } from '@/common/use-health'

interface Health {
  status: string
  version: string
  workers: number
}

/** What a newcomer brings to each tool, in the formats its upload accepts (the backend's lca, knit and scraps
 *  upload types: .brd / .kicad_pcb / .csv, .obj / .stl / .ply / .off, .jpg / .png). */
const NEEDS: Record<ToolId, string> = {
  lca: 'Two PCB designs as EAGLE .brd or KiCad .kicad_pcb files, or a BOM .csv with the board size.',
  knit: 'A 3D mesh (OBJ or STL; PLY and OFF work too), or one of the shapes offered.',
  hacks: 'Nothing: start from the gallery of published fixtures.',
  scraps: 'A photo (JPEG or PNG) of scraps on a table with a 1-inch or larger paper square beside them.',
}

function Hub() {
  const { data, error } = useHealth<Health>('/api/health', 10000)
  return (
    <Layout>
      <h1>Make things with less waste</h1>
      <p className="tagline">Four design tools from published research, in one place.</p>
      <ul className="tool-grid">
        {TOOLS.map((t) => (
          <li key={t.id} className="card tool-card">
            <h2>
              <a href={`/${t.id}/`}>{t.name}</a>
            </h2>
            <p>{t.tagline}</p>
            <p className="tool-needs" data-testid="tool-needs">
              <span className="tool-needs-label">You bring: </span>
              {NEEDS[t.id]}
            </p>
          </li>
        ))}
      </ul>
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
