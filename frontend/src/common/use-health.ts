import { useEffect, useState } from 'react'
import { ApiError, api, toApiError } from './api-client'

/** GET a health endpoint once on mount (and again every `everyMs`, if given). */
export function useHealth<T>(path: string, everyMs?: number) {
  const [data, setData] = useState<T | null>(null)
  const [error, setError] = useState<ApiError | null>(null)
  useEffect(() => {
    let live = true
    const load = () =>
      api
        .get<T>(path)
        .then((d) => live && (setData(d), setError(null)))
        .catch((e: unknown) => live && setError(toApiError(e)))
    load()
    const timer = everyMs ? setInterval(load, everyMs) : undefined
    return () => {
      live = false
      if (timer) clearInterval(timer)
    }
  }, [path, everyMs])
  return { data, error }
}
