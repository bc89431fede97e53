import type { ProgramCheck } from '../api/hacks'

type Connection = ProgramCheck['connections'][number]
/** What the tree needs of a connection: its two ends and whether it closes a loop. */
type TreeEdge = Pick<Connection, 'a' | 'b' | 'closes_cycle'>

/** What the tree needs of a program's check: its parts, environments, starts and connections. */
export interface TreeInput<C extends TreeEdge> {
  parts: Pick<ProgramCheck['parts'][number], 'id'>[]
  environments: ProgramCheck['environments']
  starts: Pick<ProgramCheck['starts'][number], 'ref'>[]
  connections: C[]
}

export interface TreeNode<C extends TreeEdge = Connection> {
  id: string
  via: C | null // the connection that joined it to its parent
  loop: C[] // connections back to parts already in the tree (they close loops)
  children: TreeNode<C>[]
}

export const connectionText = (c: Pick<Connection, 'a' | 'b'>) => `${c.a} ↔ ${c.b}`

/** The assembly as a tree from where it starts: each part under the part it hangs from, loops marked. */
export function connectionTree<C extends TreeEdge>(check: TreeInput<C>): TreeNode<C>[] {
  const owner = (ref: string) => {
    const [head, prim] = ref.split('.')
    const env = check.environments.find((e) => e.id === head)
    if (!env) return head
    const members = Object.entries(env.members)
    return (members.find(([m]) => m === prim) ?? members[0])?.[1] ?? head
  }
  const edges = check.connections.map((c) => ({ a: owner(c.a), b: owner(c.b), c }))
  const roots = check.starts.map((s) => owner(s.ref))
  const seen = new Set<string>()
  const grow = (id: string, via: C | null): TreeNode<C> => {
    seen.add(id)
    const node: TreeNode<C> = { id, via, loop: [], children: [] }
    for (const e of edges) {
      const other = e.a === id ? e.b : e.b === id ? e.a : null
      if (!other) continue
      if (seen.has(other)) {
        if (e.c.closes_cycle && !node.loop.includes(e.c)) node.loop.push(e.c)
        continue
      }
      node.children.push(grow(other, e.c))
    }
    return node
  }
  const out = roots.filter((r) => !seen.has(r)).map((r) => grow(r, null))
  for (const p of check.parts) if (!seen.has(p.id)) out.push(grow(p.id, null)) // not connected yet
  return out
}

export function ConnectionTree({
  check,
  selected,
  onSelect,
  onDelete,
  onOptions,
}: {
  check: ProgramCheck
  selected: string | null
  onSelect: (id: string) => void
  onDelete: (id: string) => void
  onOptions: (line: number, opts: { flip: boolean; fixed: boolean }) => void
}) {
  const options = (c: Connection) =>
    c.line ? (
      <span className="conn-options">
        <label>
          <input type="checkbox" checked={c.alignment === 'flip'} aria-label={`flip ${connectionText(c)}`}
            onChange={(e) => onOptions(c.line!, { flip: e.target.checked, fixed: c.is_fixed })} />
          flip
        </label>
        <label>
          <input type="checkbox" checked={c.is_fixed} aria-label={`fixed joint ${connectionText(c)}`}
            onChange={(e) => onOptions(c.line!, { flip: c.alignment === 'flip', fixed: e.target.checked })} />
          fixed
        </label>
      </span>
    ) : null
  const typeOf = new Map(check.parts.map((p) => [p.id, p.type ?? p.primitive ?? '']))
  const render = (n: TreeNode) => (
    <li key={n.id}>
      <button type="button" className={`tree-node${selected === n.id ? ' selected' : ''}`} onClick={() => onSelect(n.id)}>
        {n.id} <span className="muted">{typeOf.get(n.id)}</span>
      </button>
      {n.via && (
        <span className="muted tree-via">
          {' '}by {connectionText(n.via)} {options(n.via)}
        </span>
      )}
      {n.loop.map((l) => (
        <span key={connectionText(l)} className="tree-loop" title="this connection closes a loop">
          {' '}⟲ {connectionText(l)} {options(l)}
        </span>
      ))}
      {selected === n.id && !check.starts.some((s) => s.ref.split('.')[0] === n.id) && (
        <button type="button" className="link danger" onClick={() => onDelete(n.id)}>
          Delete {n.id}
        </button>
      )}
      {n.children.length > 0 && <ul>{n.children.map(render)}</ul>}
    </li>
  )
  return (
    <div className="connection-tree" role="group" aria-label="Connections">
      <h3>Connections</h3>
      <ul>{connectionTree(check).map(render)}</ul>
    </div>
  )
}
