import { useEffect, useMemo, useRef, useState } from 'react'
import { toApiError } from '@/common/api-client'
import { ErrorBanner } from '@/common/error-banner'
import { FileDrop } from '@/common/file-drop'
import type { Part } from '../api/hacks'
import { type OwnMesh, thumbnail } from './thumbnails'

const GROUPS = ['environments', 'hooks', 'rods', 'rings', 'clips', 'baskets', 'targets', 'my objects'] as const

/** The part library: searchable, grouped; a part's primitives are its connection points. Choosing one that can
 * connect to something in the design arms the scene ("click where it goes"). */
export function LibraryPanel({
  parts,
  error,
  connects,
  sceneTypes,
  hasDesign,
  onAttach,
  onStartFrom,
  onStartFromRod,
  owned,
  onOwned,
  onUserParts,
  onTagOwnObject,
  ownMeshes = {},
}: {
  parts: Part[]
  error: unknown
  connects: (a: string, b: string) => boolean
  sceneTypes: Set<string>
  hasDesign: boolean
  onAttach: (part: Part, prim: string, primType: string) => void
  onStartFrom: (env: Part) => void
  onStartFromRod: (lengthMm: number, radiusMm: number, heightMm: number) => void
  owned: Record<string, number>
  onOwned: (part: string, n: number | null) => void
  onUserParts: (file: File) => void
  onTagOwnObject: () => void
  /** the user's own objects' meshes by part name (their thumbnails are drawn from these) */
  ownMeshes?: Record<string, OwnMesh>
}) {
  const [query, setQuery] = useState('')
  const [rod, setRod] = useState({ length: '500', radius: '10', height: '400' })
  const [chosen, setChosen] = useState<string | null>(null)
  const shown = useMemo(() => {
    const q = query.trim().toLowerCase()
    return parts.filter((p) => !q || p.name.toLowerCase().includes(q) || p.group.includes(q))
  }, [parts, query])
  const part = parts.find((p) => p.name === chosen) ?? null
  return (
    <section className="card hacks-library" aria-label="Library">
      <h2>Library</h2>
      <ErrorBanner error={error ? toApiError(error) : null} />
      <details className="new-design" open={!hasDesign}>
        <summary>New design on a rod</summary>
        <form
          onSubmit={(e) => {
            e.preventDefault()
            onStartFromRod(Number(rod.length), Number(rod.radius), Number(rod.height))
          }}
        >
          {(['length', 'radius', 'height'] as const).map((k) => (
            <label key={k} className="field">
              {k} (mm)
              <input type="number" min={k === 'height' ? 0 : 1} max={5000} step="any" value={rod[k]} aria-label={`rod ${k}`}
                onChange={(e) => setRod({ ...rod, [k]: e.target.value })} />
            </label>
          ))}
          <button type="submit">Start on this rod</button>
        </form>
        <p className="muted">or choose an environment below (a room, a closet, car seats) and start in it.</p>
      </details>
      <FileDrop className="field" accept=".json,application/json" ariaLabel="Add my own parts" onFiles={([f]) => onUserParts(f)}>
        Add my own parts (a JSON file of parts in the library's shape)
      </FileDrop>
      <button type="button" onClick={onTagOwnObject}>
        Tag my own object…
      </button>
      <input type="search" placeholder="Search parts (hook, ring, basket…)" aria-label="Search parts" value={query}
        onChange={(e) => setQuery(e.target.value)} />
      {part && (
        <div className="part-detail" role="group" aria-label={`${part.name} primitives`}>
          <h3>{part.name}</h3>
          <p className="muted">
            {part.mass_g.toFixed(0)} g · {part.primitives.length} connection point{part.primitives.length === 1 ? '' : 's'}
          </p>
          <label className="field owned">
            I own
            <input type="number" min={0} max={1000} step={1} placeholder="any number" aria-label={`How many ${part.name} I own`}
              value={owned[part.name] ?? ''}
              onChange={(e) => onOwned(part.name, e.target.value === '' ? null : Math.max(0, Math.floor(Number(e.target.value))))} />
          </label>
          {(part.group === 'environments' || part.group === 'my objects') && (
            <button type="button" onClick={() => onStartFrom(part)}>
              Start a new design in {part.name}
            </button>
          )}
          {hasDesign && (
            <ul className="prims">
              {part.primitives.map((pr) => {
                const usable = [...sceneTypes].some((t) => connects(pr.type, t))
                return (
                  <li key={pr.name}>
                    <button type="button" disabled={!usable} title={usable ? '' : `nothing in the design takes a ${pr.type}`}
                      onClick={() => onAttach(part, pr.name, pr.type)}>
                      Connect by {pr.name} ({pr.type})
                    </button>
                  </li>
                )
              })}
            </ul>
          )}
        </div>
      )}
      {GROUPS.map((g) => {
        const members = shown.filter((p) => p.group === g)
        if (!members.length) return null
        return (
          <details key={g} open={!!query || g === 'hooks'}>
            <summary>
              {g} ({members.length})
            </summary>
            <ul className="part-grid">
              {members.map((p) => (
                <li key={p.name}>
                  <button type="button" className={`part-tile${chosen === p.name ? ' chosen' : ''}`}
                    aria-label={p.name} onClick={() => setChosen(p.name)}>
                    <Thumb name={p.name} own={ownMeshes[p.name]} />
                    <span>{p.name}</span>
                  </button>
                </li>
              ))}
            </ul>
          </details>
        )
      })}
    </section>
  )
}

function Thumb({ name, own }: { name: string; own?: OwnMesh }) {
  const [src, setSrc] = useState<string | null>(null)
  const el = useRef<HTMLSpanElement>(null)
  useEffect(() => {
    let live = true
    const io = new IntersectionObserver((entries) => {
      if (entries.some((e) => e.isIntersecting)) {
        io.disconnect()
        thumbnail(name, own).then((s) => live && setSrc(s), () => {})
      }
    })
    if (el.current) io.observe(el.current)
    return () => {
      live = false
      io.disconnect()
    }
  }, [name, own])
  return <span ref={el} className="thumb">{src ? <img src={src} alt="" width={48} height={48} /> : null}</span>
}
