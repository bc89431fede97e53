import { errorText, toApiError } from '@/common/api-client'
import { useEffect, useState } from 'react'
import type { ApiError } from '@/common/api-client'
import { ErrorBanner } from '@/common/error-banner'
import { FileDrop } from '@/common/file-drop'
import {
  type ScrapSet,
  type SetSummary,
  type Units,
  displayUnits,
  setDisplayUnits,
  createSet,
  deleteScrap,
  editScrap,
  getSet,
  len,
  listSets,
  rgbCss,
  scrapImageUrl,
  uploadCsv,
  uploadImage,
  uploadPhoto,
} from '../api/sets'
import { BinsScreen } from './bins-screen'
import { DesignScreen } from './design-screen'
import { PhotoOverlay } from './photo-overlay'

const CURRENT_SET = 'ecofab.scraps.set'

type Tab = 'scraps' | 'bins' | 'design'
const TABS: [Tab, string][] = [
  ['scraps', '1. Scraps'],
  ['bins', '2. Bins'],
  ['design', '3. Design & instructions'],
]
const tabFromHash = (): Tab => {
  const h = window.location.hash.slice(1)
  return h === 'bins' || h === 'design' ? h : 'scraps'
}

interface Upload {
  key: string
  name: string
  fraction: number
  error?: string
}

/** Screen 1: scrap sets, photo / image / CSV uploads with a progress bar each, and the scrap library. */
export function ScrapsScreen() {
  const [sets, setSets] = useState<SetSummary[]>([])
  const [current, setCurrent] = useState<ScrapSet | null>(null)
  const [error, setError] = useState<ApiError | null>(null)
  const [uploads, setUploads] = useState<Upload[]>([])
  const [newName, setNewName] = useState('My scraps')
  const [ppi, setPpi] = useState(100)

  const open = (id: string) =>
    getSet(id)
      .then((s) => {
        setCurrent(s)
        localStorage.setItem(CURRENT_SET, s.id)
      })
      .catch((e: unknown) => setError(toApiError(e)))

  useEffect(() => {
    listSets()
      .then((all) => {
        setSets(all)
        const remembered = localStorage.getItem(CURRENT_SET)
        if (remembered && all.some((s) => s.id === remembered)) void open(remembered)
      })
      .catch((e: unknown) => setError(toApiError(e)))
  }, [])

  const create = async () => {
    try {
      const s = await createSet(newName.trim() || 'My scraps')
      setSets((all) => [{ id: s.id, name: s.name, scraps: 0, updated_at: '' }, ...all])
      setCurrent(s)
      localStorage.setItem(CURRENT_SET, s.id)
    } catch (e) {
      setError(toApiError(e))
    }
  }

  const send = (files: File[], kind: 'photo' | 'image' | 'csv') => {
    if (!current) return
    files.forEach((file, n) => {
      const key = `${Date.now()}-${n}-${file.name}`
      setUploads((u) => [{ key, name: file.name, fraction: 0 }, ...u])
      const patch = (p: Partial<Upload>) => setUploads((u) => u.map((x) => (x.key === key ? { ...x, ...p } : x)))
      const progress = (fraction: number) => patch({ fraction })
      const request =
        kind === 'photo'
          ? uploadPhoto(current.id, file, progress).then((r) => r.set)
          : kind === 'csv'
            ? uploadCsv(current.id, file, progress).then((r) => r.set)
            : uploadImage(current.id, file, ppi, progress).then((r) => r.set)
      request
        .then((s) => {
          patch({ fraction: 1 })
          // uploads finish in any order: keep the newest version of the set
          setCurrent((cur) => (cur && cur.id === s.id && cur.version > s.version ? cur : s))
        })
        .catch((e: unknown) => patch({ error: errorText(e) }))
    })
  }

  const markDirectional = async (scrapId: string, directional: boolean) => {
    if (!current) return
    try {
      setCurrent(await editScrap(current, scrapId, { directional }))
    } catch (e) {
      setError(toApiError(e))
    }
  }

  const remove = async (scrapId: string) => {
    if (!current) return
    try {
      setCurrent(await deleteScrap(current.id, scrapId))
    } catch (e) {
      setError(toApiError(e))
    }
  }

  const [tab, setTab] = useState<Tab>(() => tabFromHash())
  useEffect(() => {
    const onHash = () => setTab(tabFromHash())
    window.addEventListener('hashchange', onHash)
    return () => window.removeEventListener('hashchange', onHash)
  }, [])
  const go = (t: Tab) => {
    window.location.hash = t
    setTab(t)
  }
  // inches or centimetres everywhere on the page (sizes, forms, instructions, PDF); kept in this browser
  const [units, setUnits] = useState<Units>(displayUnits)
  const chooseUnits = (u: Units) => {
    setDisplayUnits(u)
    setUnits(u)
  }

  return (
    <>
      <section className="card" aria-label="Scrap set">
        <ErrorBanner error={error} onDismiss={() => setError(null)} />
        <div className="set-picker">
          <label>
            Scrap set{' '}
            <select value={current?.id ?? ''} onChange={(e) => e.target.value && void open(e.target.value)}>
              <option value="">— choose —</option>
              {sets.map((s) => (
                <option key={s.id} value={s.id}>
                  {s.name}
                </option>
              ))}
            </select>
          </label>{' '}
          <label>
            New set name <input value={newName} onChange={(e) => setNewName(e.target.value)} />
          </label>{' '}
          <button type="button" onClick={() => void create()}>
            Create set
          </button>{' '}
          <span className="units-toggle" role="group" aria-label="Units">
            {(['in', 'cm'] as const).map((u) => (
              <button key={u} type="button" className={units === u ? 'tab active' : 'tab'} aria-pressed={units === u}
                onClick={() => chooseUnits(u)}>
                {u === 'in' ? 'inches' : 'cm'}
              </button>
            ))}
          </span>
        </div>
      </section>
      {current && (
        <nav className="tabs" role="tablist" aria-label="Steps">
          {TABS.map(([id, label]) => (
            <button
              key={id}
              type="button"
              role="tab"
              id={`tab-${id}`}
              aria-selected={tab === id}
              aria-controls={`panel-${id}`}
              className={tab === id ? 'tab active' : 'tab'}
              disabled={id === 'design' && current.count === 0}
              onClick={() => go(id)}
            >
              {label}
            </button>
          ))}
        </nav>
      )}
      {current && tab === 'scraps' && (
        <section className="card" aria-labelledby="scraps-title" role="tabpanel" id="panel-scraps">
          <h2 id="scraps-title">Your scraps</h2>
          <div className="upload-row">
            <FileDrop accept=".jpg,.jpeg,.png" multiple onFiles={(files) => send(files, 'photo')}>
              Photos of scraps (a 1-inch paper square in the top-left corner)
            </FileDrop>
            <FileDrop accept=".png,.jpg,.jpeg" multiple onFiles={(files) => send(files, 'image')}>
              Cropped scrap images
            </FileDrop>
            <label>
              at pixels per inch{' '}
              <input type="number" min={1} max={2000} value={ppi} onChange={(e) => setPpi(Number(e.target.value))} />
            </label>
            <FileDrop accept=".csv" onFiles={(files) => send(files, 'csv')}>
              Sizes measured by hand (CSV: name, width_in, height_in, colour)
            </FileDrop>
          </div>
          <ul className="upload-rows" aria-label="Uploads">
            {uploads.map((u) => (
              <li key={u.key}>
                <span>{u.name}</span>
                {u.error ? (
                  <span role="alert" className="upload-error">
                    {u.error}
                  </span>
                ) : (
                  <progress aria-label={`Upload of ${u.name}`} max={1} value={u.fraction} />
                )}
              </li>
            ))}
          </ul>
          {/* from the set itself, newest first: a photo and its outlines reopen after a reload */}
          {[...current.photos].reverse().map((p) => (
            <PhotoOverlay key={p.id} set={current} photo={p} onChange={setCurrent} />
          ))}
          <h3>Library</h3>
          <p aria-live="polite" className="library-summary">
            {current.count} scraps, {current.total_area_in2.toFixed(1)} in² in all
          </p>
          <ul className="library" aria-label="Scrap library">
            {current.scraps.map((s) => (
              <li key={s.id} className="scrap-card">
                {s.image ? (
                  <img src={scrapImageUrl(current.id, s.id)} alt={s.name} width={72} height={72} />
                ) : (
                  <span className="swatch" style={{ background: rgbCss(s.dominant_rgb) }} aria-hidden="true" />
                )}
                <span className="scrap-name">{s.name}</span>
                <span className="scrap-size">
                  {len(s.width_in)} × {len(s.height_in)}
                </span>
                <label className="directional">
                  <input
                    type="checkbox"
                    checked={s.directional}
                    onChange={(e) => void markDirectional(s.id, e.target.checked)}
                  />{' '}
                  directional print
                </label>
                <button type="button" aria-label={`Delete ${s.name}`} onClick={() => void remove(s.id)}>
                  Delete
                </button>
              </li>
            ))}
          </ul>
          {current.count > 0 && (
            <button type="button" onClick={() => go('bins')}>
              Next: sort into bins
            </button>
          )}
        </section>
      )}
      {current && tab === 'bins' && (
        <div role="tabpanel" id="panel-bins" aria-labelledby="tab-bins">
          <BinsScreen key={current.id} set={current} onChange={setCurrent} />
          <button type="button" disabled={current.count === 0} onClick={() => go('design')}>
            Next: design a block
          </button>
        </div>
      )}
      {current && tab === 'design' && current.count > 0 && (
        <div role="tabpanel" id="panel-design" aria-labelledby="tab-design">
          <DesignScreen key={`design-${current.id}`} set={current} />
        </div>
      )}
    </>
  )
}
