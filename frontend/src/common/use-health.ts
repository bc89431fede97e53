import { useQuery } from '@tanstack/react-query'
import { api, toApiError } from './api-client'

/** GET a health endpoint (and again every `everyMs`, if given), as server state shared by the page. */
export function useHealth<T>(path: string, everyMs?: number) {
  const query = useQuery({
    queryKey: ['health', path],
    queryFn: () => api.get<T>(path),
    refetchInterval: everyMs,
  })
  return { data: query.data ?? null, error: query.error ? toApiError(query.error) : null }
}
