import { errorText } from '@/common/api-client'
import type { SettleRequest } from '../model/settle'
import { type Comparison, type Design, type Rule, type RuleEntry, type RuleGroup, deleteRule, groupByName } from '../api/lca'
import { useRuleDraft } from '../hooks/use-rule-draft'

const groupText = (g: RuleGroup) =>
  g.name === g.ids[0] ? (g.pooled ? `${g.name} (pool of ${g.pieces} passives)` : g.name) : `${g.name} (${g.ids.join(', ')})`

function RuleSide({
  side,
  groups,
  picked,
  setPicked,
  highlight,
  listRef,
}: {
  side: 'A' | 'B'
  groups: RuleGroup[]
  picked: Record<string, number>
  setPicked: (p: Record<string, number>) => void
  highlight?: string
  listRef?: React.Ref<HTMLFieldSetElement>
}) {
  return (
    <fieldset className="rule-side" ref={listRef}>
      <legend>Parts of {side}</legend>
      <ul>
        {groups.map((g) => (
          <li key={g.name} className={highlight === g.name ? 'settling' : undefined}>
            <label>
              <input
                type="checkbox"
                // (a pool keeps its plain name as its label: "B: NonICs")
                aria-label={`${side}: ${g.name === g.ids[0] ? g.name : `${g.name} (${g.ids.join(', ')})`}`}
                checked={(picked[g.name] ?? 0) > 0}
                // a grouped line takes the whole group: a rule over "(J3, J4)" that silently covered one part misled
                onChange={(e) => setPicked({ ...picked, [g.name]: e.target.checked ? g.ids.length : 0 })}
              />{' '}
              {groupText(g)} <span className="muted">({g.cls}{g.ids.length > 1 ? ` × ${g.ids.length}` : ''})</span>
            </label>
            {g.ids.length > 1 && (picked[g.name] ?? 0) > 0 && (
              <span className="rule-quantity">
                take{' '}
                <select
                  aria-label={`quantity of ${g.name} (${side})`}
                  value={picked[g.name]}
                  onChange={(e) => setPicked({ ...picked, [g.name]: Number(e.target.value) })}
                >
                  {g.ids.map((_, k) => (
                    <option key={k} value={k + 1}>
                      {k + 1 === g.ids.length ? `all ${k + 1}` : k + 1}
                    </option>
                  ))}
                </select>{' '}
                of {g.ids.length}
              </span>
            )}
          </li>
        ))}
      </ul>
    </fieldset>
  )
}

/**
 * Screen 3: build a rule by ticking parts with quantities and a comparator; the rule table with whether the last
 * result's proof used each rule and, if not, why. The parts offered are the result's rule targets (what
 * cancellation left, pools included); a verdict's "settle this" ticks its part here.
 */
export function RulesPanel({
  comparison,
  designA,
  designB,
  onChange,
  settle,
}: {
  comparison: Comparison
  designA: Design
  designB: Design
  onChange: (c: Comparison) => void
  settle?: SettleRequest | null
}) {
  const targets = comparison.result?.rule_targets
  const groupsA = groupByName(targets ? targets.a : designA.lci)
  const groupsB = groupByName(targets ? targets.b : designB.lci)
  const draft = useRuleDraft(comparison, groupsA, groupsB, onChange, settle)
  const { pa, setPa, pb, setPb, op, setOp, note, setNote, editingId, error, setError, settling, saving, submit, edit } = draft
  const { section, sideA, sideB } = draft.refs
  // the parts each rule took, and whether the proof used it, as the last comparison bound them
  const bound = new Map((comparison.result?.rules ?? []).map((r) => [r.id, r]))
  const sideText = (entries: RuleEntry[], ids: string[] | undefined) => {
    let k = 0
    return entries
      .map((e) => {
        if (e.part) {
          k += 1
          return e.part
        }
        const q = e.quantity ?? 1
        const taken = ids?.slice(k, k + q)
        k += q
        return `${q} × ${e.name}${taken?.length ? ` (${taken.join(', ')})` : ''}`
      })
      .join(' + ')
  }
  return (
    <section className="card rules" aria-labelledby="rules-title" ref={section}>
      <h2 id="rules-title">Rules</h2>
      <p className="muted">
        Tick parts of A and of B that you know how to compare (for example a big connector against two small ones, or a
        pool of passives against a part), choose the comparator, and add the rule. Press Update to run the comparison
        with your rules.
      </p>
      {settling && (
        <p className="notice" role="status" data-testid="rule-settling">
          {settling.side}'s {settling.part} is ticked: tick the parts of {settling.against} it is compared with, check
          the comparator, say why, and add the rule.
        </p>
      )}
      <fieldset className="rule-builder" disabled={saving} aria-busy={saving}>
        <RuleSide
          side="A"
          groups={groupsA}
          picked={pa}
          setPicked={setPa}
          highlight={settling?.side === 'A' ? settling.group : undefined}
          listRef={sideA}
        />
        <div className="rule-op">
          <label>
            A{' '}
            <select aria-label="Comparator" value={op} onChange={(e) => setOp(e.target.value as Rule['op'])}>
              <option value=">=">≥</option>
              <option value="<=">≤</option>
              <option value="=">=</option>
            </select>{' '}
            B
          </label>
          <label>
            Why <input aria-label="Rule note" value={note} onChange={(e) => setNote(e.target.value)} />
          </label>
          <button type="button" onClick={() => void submit()}>
            {saving ? 'Saving the rule…' : editingId ? `Save rule ${editingId}` : 'Add rule'}
          </button>
          {error && (
            <p role="alert" className="upload-error">
              {error}
            </p>
          )}
        </div>
        <RuleSide
          side="B"
          groups={groupsB}
          picked={pb}
          setPicked={setPb}
          highlight={settling?.side === 'B' ? settling.group : undefined}
          listRef={sideB}
        />
      </fieldset>
      <div className="table-wide">
        <table className="rule-table" aria-label="Rule table">
          <tbody>
            {comparison.rules.map((r) => {
              const state = bound.get(r.id)
              return (
                <tr key={r.id} data-rule={r.id}>
                  <td>{r.id}</td>
                  <td>
                    {sideText(r.a, state?.a)} {r.op === '>=' ? '≥' : r.op === '<=' ? '≤' : '='} {sideText(r.b, state?.b)}
                    {r.note && <span className="muted"> — {r.note}</span>}
                  </td>
                  <td className={`rule-state ${state ? (state.used ? 'used' : 'unused') : ''}`} data-testid={`rule-state-${r.id}`}>
                    {!state
                      ? 'not run yet: press Update'
                      : state.used
                        ? 'used by the proof'
                        : `not used (${state.status})${state.reason ? `: ${state.reason}` : ''}`}
                  </td>
                  <td>
                    <button type="button" className="secondary" aria-label={`Edit rule ${r.id}`} onClick={() => edit(r)}>
                      Edit
                    </button>{' '}
                    <button
                      type="button"
                      className="secondary"
                      aria-label={`Delete rule ${r.id}`}
                      onClick={() =>
                        void deleteRule(comparison.id, r.id)
                          .then(onChange)
                          .catch((e: unknown) => setError(errorText(e)))
                      }
                    >
                      Delete
                    </button>
                  </td>
                </tr>
              )
            })}
            {!comparison.rules.length && (
              <tr>
                <td>No rules yet.</td>
              </tr>
            )}
          </tbody>
        </table>
      </div>
    </section>
  )
}

