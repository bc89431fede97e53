import { useQuery } from '@tanstack/react-query'
import { request } from './api-client'
import { queryKeys } from './query-keys'

/** The server's OpenAPI document, fetched once per page: the bounds and defaults its schemas publish, so a page
 * checks and starts its fields as the server does without copies of the numbers. */
export function useOpenApi() {
  return useQuery({ queryKey: queryKeys.openapi(), queryFn: () => request<unknown>('/api/openapi.json'), staleTime: Infinity })
}
