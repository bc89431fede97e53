import { describe, expect, it } from 'vitest'
import { connectionText, connectionTree } from './connection-tree'

// a rod holding a hanger by two hooks (a loop), a double hook below, and a part not connected yet
const check = {
  parts: [{ id: 'rod', primitive: 'Rod' }, { id: 'PART_hanger', type: 'Hanger' }, { id: 'PART_dh', type: 'DoubleHook' },
    { id: 'PART_loose', type: 'RingXS' }],
  environments: [{ id: 'ENV_start', members: { rod: 'rod' } }],
  starts: [{ ref: 'ENV_start.rod' }],
  connections: [
    { a: 'PART_hanger.hook1', b: 'ENV_start.rod', closes_cycle: false },
    { a: 'PART_hanger.hook2', b: 'ENV_start.rod', closes_cycle: true },
    { a: 'PART_dh.hook1', b: 'PART_hanger.rod', closes_cycle: false },
  ],
}

describe('the connection tree', () => {
  it('hangs each part under the one it connects to and marks the loop', () => {
    const [root, loose] = connectionTree(check)
    expect(root.id).toBe('rod')
    expect(root.children.map((c) => c.id)).toEqual(['PART_hanger'])
    const hanger = root.children[0]
    expect(connectionText(hanger.via!)).toBe('PART_hanger.hook1 ↔ ENV_start.rod')
    expect(hanger.loop.map(connectionText)).toEqual(['PART_hanger.hook2 ↔ ENV_start.rod'])
    expect(hanger.children.map((c) => c.id)).toEqual(['PART_dh'])
    expect(loose).toMatchObject({ id: 'PART_loose', via: null, children: [] })
  })
})
