import { QueryClient } from '@tanstack/react-query'
import { isApiError } from './api-client'

/** Server state of every app: one client, so a mutation anywhere can invalidate what another part shows. The
 * request layer already retries network errors and 502–504 for safe requests, so queries do not retry again;
 * a problem the server answered (4xx) is shown, never retried. */
export function makeQueryClient(): QueryClient {
  return new QueryClient({
    defaultOptions: {
      queries: {
        retry: (count, error) => !isApiError(error) && count < 1,
        refetchOnWindowFocus: false,
        staleTime: 5_000,
      },
      // design actions go one after another (see useSerialMutation in scraps): a mutation is never repeated
      mutations: { retry: false },
    },
  })
}
