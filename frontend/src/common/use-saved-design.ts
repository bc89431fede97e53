import { useQuery, useQueryClient } from '@tanstack/react-query'
import { useCallback, useEffect, useRef, useState } from 'react'
import { errorText } from './api-client'
import { type ToolKey, queryKeys } from './query-keys'

/** What every saved design answers with: its id and the version the next save must name. */
export interface Versioned {
  id: string
  version: number
}

export interface SavedDesignApi<TSummary, TDesign extends Versioned, TBody> {
  list: () => Promise<TSummary[]>
  get: (id: string) => Promise<TDesign>
  create: (body: TBody) => Promise<TDesign>
  /** a save of the version the page holds: the server refuses (409) when another tab saved since */
  save: (id: string, version: number, body: TBody) => Promise<TDesign>
}

/** The ``?design=`` parameter of the address: the design a reload (or another browser) opens. */
export function designInAddress(): string | null {
  return typeof window === 'undefined' ? null : new URLSearchParams(window.location.search).get('design')
}

function setDesignInAddress(id: string) {
  const url = new URL(window.location.href)
  url.searchParams.set('design', id)
  window.history.replaceState(null, '', url)
}

/**
 * A tool's saved design: the list of the person's designs (a query), the one this page edits (its id and
 * version), a save that creates it or saves the version held (and says which version it is now), and an open
 * that fetches one and hands it to the page (``onOpen``). Both put the design's id in the address, and the design
 * the address names is opened once when the page loads.
 */
export function useSavedDesign<TSummary, TDesign extends Versioned, TBody>(
  tool: ToolKey,
  api: SavedDesignApi<TSummary, TDesign, TBody>,
  onOpen: (design: TDesign) => void | Promise<void>,
) {
  const queryClient = useQueryClient()
  const designs = useQuery({ queryKey: queryKeys.designs(tool), queryFn: api.list })
  const [saved, setSaved] = useState<Versioned | null>(null)
  const [status, setStatus] = useState<{ ok: boolean; text: string } | null>(null)
  // the latest onOpen without re-running the address effect when the page's callback changes identity
  const opener = useRef(onOpen)
  opener.current = onOpen
  const apiRef = useRef(api)
  apiRef.current = api

  const save = useCallback(async (body: TBody) => {
    try {
      const d = saved ? await apiRef.current.save(saved.id, saved.version, body) : await apiRef.current.create(body)
      setSaved({ id: d.id, version: d.version })
      setStatus({ ok: true, text: `Saved (version ${d.version})` })
      queryClient.setQueryData(queryKeys.design(tool, d.id), d)
      setDesignInAddress(d.id)
      void queryClient.invalidateQueries({ queryKey: queryKeys.designs(tool), exact: true })
      return d
    } catch (e) {
      setStatus({ ok: false, text: errorText(e) })
      return null
    }
  }, [saved, queryClient, tool])

  const open = useCallback(async (id: string) => {
    try {
      const d = await queryClient.fetchQuery({ queryKey: queryKeys.design(tool, id), queryFn: () => apiRef.current.get(id), staleTime: 0 })
      setSaved({ id: d.id, version: d.version })
      setDesignInAddress(d.id)
      await opener.current(d)
      return d
    } catch (e) {
      setStatus({ ok: false, text: errorText(e) })
      return null
    }
  }, [queryClient, tool])

  const opened = useRef(false)
  useEffect(() => {
    const id = designInAddress()
    if (id && !opened.current) {
      opened.current = true
      void open(id)
    }
  }, [open])

  return { designs, saved, status, save, open }
}
