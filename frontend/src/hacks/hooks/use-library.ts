import { useQuery } from '@tanstack/react-query'
import { useCallback, useMemo, useState } from 'react'
import { errorText } from '@/common/api-client'
import { queryKeys } from '@/common/query-keys'
import { type Part, type UserPart, checkUserParts, getConnectivity, listGallery, listParts } from '../api/hacks'
import type { OwnMesh } from '../components/thumbnails'

/** The kind of primitive a type is a variant of: HookFlex → Hook, RodCtl → Rod (backend primitives._VARIANTS). */
export const baseKind = (type: string) => type.replace(/(Flex|Ctl)$/, '')

/**
 * The parts to build with: the library, the gallery of programs, which primitive kinds connect (Table 4.2), and
 * the person's own parts (a JSON file, or an object tagged on the page), each checked by the server before it is
 * kept; and how many of each part the person owns.
 */
export function useLibrary() {
  const parts = useQuery({ queryKey: queryKeys.reference('hacks', 'parts'), queryFn: listParts, staleTime: Infinity })
  const gallery = useQuery({ queryKey: queryKeys.reference('hacks', 'gallery'), queryFn: listGallery, staleTime: Infinity })
  const connectivity = useQuery({ queryKey: queryKeys.reference('hacks', 'connectivity'), queryFn: getConnectivity, staleTime: Infinity })
  const [owned, setOwned] = useState<Record<string, number>>({})
  const [userParts, setUserPartsRaw] = useState<UserPart[]>([])
  const [userPartViews, setUserPartViews] = useState<Part[]>([])

  const ownMeshes = useMemo(
    () => Object.fromEntries(userParts.filter((p) => p.mesh).map((p) => [p.name as string, p.mesh as OwnMesh])),
    [userParts],
  )
  const allParts = useMemo(() => [...(parts.data ?? []), ...userPartViews], [parts.data, userPartViews])
  const byClass = useMemo(() => new Map(allParts.map((p) => [p.name, p])), [allParts])
  const connectable = useMemo(
    () => new Set((connectivity.data?.pairs ?? []).map((p) => [...p].sort().join('|'))),
    [connectivity.data],
  )
  // a primitive's type names its variant too (HookFlex, RodCtl): Table 4.2 is about the base kind
  const connects = useCallback(
    (a: string, b: string) => connectable.has([baseKind(a), baseKind(b)].sort().join('|')),
    [connectable],
  )

  /** The person's parts replaced by ``next`` once the server has checked them (it throws what it refused). */
  const setUserParts = async (next: UserPart[]) => {
    setUserPartViews(next.length ? await checkUserParts(next) : [])
    setUserPartsRaw(next)
  }
  /** Parts from a JSON file (one part or a list), replacing any of the same name; the refusal in words, or null. */
  const addUserPartsFile = async (file: File): Promise<string | null> => {
    try {
      let parsed: unknown
      try {
        parsed = JSON.parse(await file.text())
      } catch (e) {
        throw new Error(`${file.name} is not JSON (${e instanceof Error ? e.message : String(e)})`)
      }
      const list = (Array.isArray(parsed) ? parsed : [parsed]) as UserPart[]
      await setUserParts([...userParts.filter((p) => !list.some((q) => q.name === p.name)), ...list])
      return null
    } catch (e) {
      return `${file.name} refused: ${errorText(e)}`
    }
  }
  /** A tagged object kept as a part (replacing one of its name); what the server refused, or null. */
  const addTagged = async (part: UserPart): Promise<string | null> => {
    try {
      await setUserParts([...userParts.filter((p) => p.name !== part.name), part])
      return null
    } catch (e) {
      return errorText(e)
    }
  }
  const setOwnedCount = (part: string, n: number | null) =>
    setOwned((o) => {
      const next = { ...o }
      if (n === null) delete next[part]
      else next[part] = n
      return next
    })

  return {
    parts, gallery, allParts, byClass, connects, ownMeshes, owned, setOwned, setOwnedCount, userParts, setUserParts,
    addUserPartsFile, addTagged,
  }
}

export type Library = ReturnType<typeof useLibrary>
