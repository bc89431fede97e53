import { useQuery } from '@tanstack/react-query'
import { getLimits } from '../api/sessions'

/** The defaults and limits of a design as the ScrapPack core defines them (constants of the server: asked once),
 * so the forms offer exactly what the server takes. */
export function useDesignLimits() {
  return useQuery({ queryKey: ['scraps', 'limits'], queryFn: getLimits, staleTime: Infinity })
}
