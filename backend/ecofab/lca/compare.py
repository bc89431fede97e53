"""The comparison integer program (seed eqs. 3.1–3.4), user rules, the verdict and its explanations.

To show that design X has the larger footprint than Y: binary y_i per part of Y (covered), h_e per usable
heuristic edge or user rule, c per part with a carbon footprint. Maximise Σ y_i (3.1) subject to
y_i ≤ Σ h (edges covering i) + c_y_i (3.2), Σ h (edges using j) ≤ 1 − c_x_j (3.3) and
Σ w_x c_x ≥ Σ w_y c_y (3.4). The weights are conservative: X's footprints at their low ends, Y's at their
high ends, so a proof holds over the factors' whole uncertainty. A small penalty on every used edge and
footprint makes the solution the most economical one (and deterministic). "B > A" is the same program
with the designs swapped, never a flipped inequality (the published code's B_MORE bug).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import pulp

from .. import mip
from .cuts import where_to_cut
from .heuristics import (
    HEURISTICS,
    MAX_TOLERANCE,
    TOLERANCE,
    Cancelled,
    Conflict,
    Edge,
    Pool,
    cancel_identical,
    heuristic_edges,
    heuristic_pools,
)
from .inventory import LciPart, PartialLci

__all__ = ["RULE_STATUSES", "ComparisonResult", "DirectionResult", "RuleError", "compare", "normalise_rules",
           "solve_direction"]

RULE_OPS = (">=", "<=", "=")
#: rules a comparison may have (each is a constraint of the model; a case study has a handful)
MAX_RULES = 200


class RuleError(ValueError):
    """A user rule that names parts the designs do not have, or is otherwise unusable."""


@dataclass
class DirectionResult:
    """One direction: "X has the larger footprint than Y"."""

    x: str  # "A" or "B"
    covered: list[str]
    unmatched_y: list[str]
    unmatched_x: list[str]
    chosen_edges: list[dict[str, Any]]
    cf_x: list[str]
    cf_y: list[str]
    cf_sums: tuple[float, float]
    proven: bool
    seconds: float
    variables: int
    constraints: int


@dataclass
class ComparisonResult:
    """A comparison's outcome: the verdict, each direction's proof, the cancelled pairs, edges and conflicts, and the
    explanations of what is open.
    """

    verdict: str  # "A>B", "B>A", "equal", "undecided"
    sentence: str
    claim: str
    a_over_b: DirectionResult | None
    b_over_a: DirectionResult | None
    cancelled: list[Cancelled]
    edges: list[Edge]
    conflicts: list[Conflict]
    explanations: dict[str, list[dict[str, Any]]]
    #: share of B covered when A > B is asked (None: that direction was not computed, as with ``claim="B>A"``)
    coverage_b: float | None
    #: share of A covered when B > A is asked (None when not computed)
    coverage_a: float | None
    seconds: float
    solver: str
    rules: list[dict[str, Any]] = field(default_factory=list)
    tolerance: float = TOLERANCE
    counts: dict[str, Any] = field(default_factory=dict)
    parts: dict[str, list[dict[str, Any]]] = field(default_factory=dict)
    rule_targets: dict[str, list[dict[str, Any]]] = field(default_factory=dict)
    heuristics: list[dict[str, str]] = field(default_factory=list)
    #: the parts dominating each footprint and the larger design's swaps (:mod:`cuts`); None without a database
    where_to_cut: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        def direction(d: DirectionResult | None) -> dict[str, Any] | None:
            if d is None:
                return None
            return {"x": d.x, "covered": d.covered, "unmatched_y": d.unmatched_y, "unmatched_x": d.unmatched_x,
                    "chosen_edges": d.chosen_edges, "cf_x": d.cf_x, "cf_y": d.cf_y,
                    "cf_sums_kg": [round(d.cf_sums[0], 6), round(d.cf_sums[1], 6)], "proven": d.proven,
                    "seconds": round(d.seconds, 4), "variables": d.variables, "constraints": d.constraints}
        main = self.a_over_b if self.verdict != "B>A" else self.b_over_a
        return {"verdict": self.verdict, "sentence": self.sentence, "claim": self.claim,
                "a_over_b": direction(self.a_over_b), "b_over_a": direction(self.b_over_a),
                "cancelled": [c.to_dict() for c in self.cancelled], "edges": [e.to_dict() for e in self.edges],
                "conflicts": [c.to_dict() for c in self.conflicts], "explanations": self.explanations,
                "coverage_b": None if self.coverage_b is None else round(self.coverage_b, 4),
                "coverage_a": None if self.coverage_a is None else round(self.coverage_a, 4),
                "unmatched_a": (main.unmatched_x if main and main.x == "A" else main.unmatched_y if main else []),
                "unmatched_b": (main.unmatched_y if main and main.x == "A" else main.unmatched_x if main else []),
                "seconds": round(self.seconds, 4), "solver": self.solver, "rules": self.rules,
                "tolerance": self.tolerance, "counts": self.counts, "parts": self.parts,
                "rule_targets": self.rule_targets, "heuristics": self.heuristics, "where_to_cut": self.where_to_cut}


def _solver(name: str) -> pulp.LpSolver:
    if name in ("auto", "highs"):
        highs = mip.highs(msg=False)  # the process's HiGHS thread count (ecofab.mip says why)
        if highs.available():
            return highs
        if name == "highs":
            raise RuntimeError("HiGHS is not installed (pip install highspy); use solver 'cbc'")
    return pulp.PULP_CBC_CMD(msg=False)


def normalise_rules(rules: list[dict[str, Any]], parts_a: list[LciPart], parts_b: list[LciPart],
                    cancelled: list[Cancelled]) -> list[dict[str, Any]]:
    """Bind each rule's entries to concrete parts.

    An entry is ``{"part": id}`` or ``{"name": …, "quantity": n}`` (the first n parts of that name not taken by an
    earlier rule).

    Parameters
    ----------
    rules : list of dict
        The user's rules.
    parts_a, parts_b : list of LciPart
        What cancellation left.
    cancelled : list of Cancelled
        The cancelled pairs (a rule naming one of their parts says so).

    Returns
    -------
    list of dict
        Each rule with its entries as part ids.

    Raises
    ------
    RuleError
        Naming the rule and the entry that binds to nothing.
    """
    # (a NonICs part cancelled in part stays, with what is left of it: a rule may take that)
    gone_a = {c.a: c for c in cancelled if not any(p.id == c.a for p in parts_a)}
    gone_b = {c.b: c for c in cancelled if not any(p.id == c.b for p in parts_b)}
    out: list[Any] = []
    taken: dict[str, set[str]] = {"a": set(), "b": set()}
    for k, rule in enumerate(rules):
        rid = str(rule.get("id") or f"rule {k + 1}")
        op = rule.get("op", ">=")
        if op not in RULE_OPS:
            raise RuleError(f"{rid}: the comparator must be one of {', '.join(RULE_OPS)}, not {op!r}")
        bound: dict[str, list[str]] = {}
        for side, parts, gone in (("a", parts_a, gone_a), ("b", parts_b, gone_b)):
            ids: list[str] = []
            for entry in rule.get(side) or []:
                if "part" in entry:
                    pid = str(entry["part"])
                    if pid in gone:
                        c = gone[pid]
                        raise RuleError(f"{rid}: {pid} of design {side.upper()} was already cancelled against "
                                        f"{c.b if side == 'a' else c.a} ({c.heuristic}); leave it out")
                    if not any(p.id == pid for p in parts):
                        raise RuleError(f"{rid}: design {side.upper()} has no part {pid!r}")
                    ids.append(pid)
                else:
                    name, qty = str(entry.get("name", "")), int(entry.get("quantity", 1))
                    free = [p.id for p in parts if p.name == name and p.id not in taken[side] and p.id not in ids]
                    if qty < 1 or len(free) < qty:
                        raise RuleError(f"{rid}: design {side.upper()} has {len(free)} free part(s) named {name!r}, "
                                        f"the rule needs {qty}")
                    ids += free[:qty]
            if not ids:
                raise RuleError(f"{rid}: pick at least one part of design {side.upper()}")
            if len(set(ids)) != len(ids):
                raise RuleError(f"{rid}: a part appears twice on side {side.upper()}")
            bound[side] = ids
        taken["a"].update(bound["a"])
        taken["b"].update(bound["b"])
        out.append({"id": rid, "op": op, "a": bound["a"], "b": bound["b"], "note": str(rule.get("note", ""))})
    return out


#: (label, X parts used, Y parts covered, reason[, balance kg CO2e paid into the footprint sum when used])
Link = tuple[Any, ...]


def _balance(link: Link) -> float:
    return float(link[4]) if len(link) > 4 else 0.0


def solve_direction(xs: list[LciPart], ys: list[LciPart], links: list[Link],
                    x_name: str, solver: str = "auto", pools: Sequence[Pool] = ()) -> DirectionResult:
    """The integer program for "X's footprint ≥ Y's" (seed eqs. 3.1–3.4), solved.

    A link's balance (kg CO2e, a lower bound on the X parts' footprint minus the Y parts') joins the footprint sum
    (3.4) when its link is used. ``pools``: z_j puts X's part j into pool p, w_i covers Y's part i from it,
    Σ m_j z_j ≥ Σ m_i w_i; a part given to a pool is used like one an edge uses.

    Parameters
    ----------
    xs, ys : list of LciPart
        The two sides' parts.
    links : list of Link
        (label, X parts used, Y parts covered, reason[, balance]).
    x_name : str
        "A" or "B".
    solver : str
        "auto" (HiGHS) or "cbc".
    pools : sequence of Pool
        Parts whose sums compare (:class:`heuristics.Pool`).

    Returns
    -------
    DirectionResult
        What was covered, the links chosen, the footprint sums (kg CO2e), whether it is proven, the model's size and
        the seconds taken.
    """
    started = time.perf_counter()
    prob = pulp.LpProblem("deltalca", pulp.LpMaximize)
    y = {p.id: pulp.LpVariable(f"y_{k}", cat="Binary") for k, p in enumerate(ys)}
    h = [pulp.LpVariable(f"h_{k}", cat="Binary") for k in range(len(links))]
    cx = {p.id: pulp.LpVariable(f"cx_{k}", cat="Binary") for k, p in enumerate(xs) if p.cf}
    cy = {p.id: pulp.LpVariable(f"cy_{k}", cat="Binary") for k, p in enumerate(ys) if p.cf}
    # every penalised variable together costs less than one covered part
    eps = 1.0 / (2 * (len(h) + len(cx) + len(cy) + sum(len(p.a) + len(p.b) for p in pools) + 1))
    prob += pulp.lpSum(y.values()) - eps * (pulp.lpSum(h) + pulp.lpSum(cx.values()) + pulp.lpSum(cy.values()))
    covers: dict[str, list[pulp.LpVariable]] = {p.id: [] for p in ys}
    uses: dict[str, list[pulp.LpVariable]] = {p.id: [] for p in xs}
    for var, (_, used, covered, *_) in zip(h, links, strict=True):
        for pid in covered:
            covers[pid].append(var)
        for pid in used:
            uses[pid].append(var)
    x_ids, y_ids = set(uses), set(covers)
    pool_vars = []
    for k, pool in enumerate(pools):
        mx, my = (pool.a, pool.b) if x_name == "A" else (pool.b, pool.a)
        z = {pid: pulp.LpVariable(f"z_{k}_{j}", cat="Binary") for j, pid in enumerate(mx) if pid in x_ids}
        w = {pid: pulp.LpVariable(f"w_{k}_{i}", cat="Binary") for i, pid in enumerate(my) if pid in y_ids}
        if not z or not w:
            continue
        prob += pulp.lpSum(mx[i] * v for i, v in z.items()) >= pulp.lpSum(my[i] * v for i, v in w.items()), f"pool_{k}"
        for pid, v in z.items():
            uses[pid].append(v)
        for pid, v in w.items():
            covers[pid].append(v)
        pool_vars.append((pool, z, w))
        # penalised like edges: a part of Y already covered by an edge is not also drawn from the pool
        prob.objective -= eps * (pulp.lpSum(z.values()) + pulp.lpSum(w.values()))
    for pid, var in y.items():
        prob += var <= pulp.lpSum(covers[pid]) + (cy[pid] if pid in cy else 0), f"covered_{var.name}"
    for k, p in enumerate(xs):
        if uses[p.id]:
            prob += pulp.lpSum(uses[p.id]) <= 1 - (cx[p.id] if p.id in cx else 0), f"used_once_{k}"
    lo = {p.id: p.cf[0] for p in xs if p.cf}
    hi = {p.id: p.cf[2] for p in ys if p.cf}
    # an edge with a balance pays its surplus into the sum (or its deficit out of it) when it is used
    prob += (pulp.lpSum(lo[i] * v for i, v in cx.items())
             + pulp.lpSum(_balance(link) * var for var, link in zip(h, links, strict=True) if _balance(link))
             >= pulp.lpSum(hi[i] * v for i, v in cy.items()), "footprint_sum")
    status = prob.solve(_solver(solver))
    if pulp.LpStatus[status] != "Optimal":  # y = h = c = 0 is always feasible, so this is a solver failure
        raise RuntimeError(f"the comparison program ended {pulp.LpStatus[status]}")
    on = [k for k, v in enumerate(h) if (v.value() or 0) > 0.5]
    covered = [pid for pid, v in y.items() if (v.value() or 0) > 0.5]
    cf_x = [pid for pid, v in cx.items() if (v.value() or 0) > 0.5]
    cf_y = [pid for pid, v in cy.items() if (v.value() or 0) > 0.5]
    chosen = [{"label": links[k][0], "x": links[k][1], "y": links[k][2], "reason": links[k][3],
               "balance_kg": round(_balance(links[k]), 6)} for k in on]
    balance = sum(_balance(links[k]) for k in on)
    for pool, z, w in pool_vars:
        zx = [pid for pid, v in z.items() if (v.value() or 0) > 0.5]
        wy = [pid for pid, v in w.items() if (v.value() or 0) > 0.5]
        if wy:
            chosen.append({"label": pool.name, "x": zx, "y": wy, "reason": pool.reason(zx, wy, x_name),
                           "balance_kg": 0.0})
    used_x = {pid for link in chosen for pid in link["x"]}
    return DirectionResult(
        x=x_name, covered=covered, unmatched_y=[p.id for p in ys if p.id not in set(covered)],
        unmatched_x=[p.id for p in xs if p.id not in used_x and p.id not in set(cf_x)], chosen_edges=chosen,
        cf_x=cf_x, cf_y=cf_y, cf_sums=(sum(lo[i] for i in cf_x) + balance, sum(hi[i] for i in cf_y)),
        proven=len(covered) == len(ys), seconds=time.perf_counter() - started,
        variables=len(prob.variables()), constraints=len(prob.constraints))


RULE_STATUSES = ("used", "already matched", "outside tolerance", "contradicts a heuristic", "parts used elsewhere",
                 "other direction", "not asked")


def _dominated(xs: list[str], ys: list[str], larger: dict[str, set[str]]) -> bool:
    """Is every part of ``xs`` matched to a distinct part of ``ys`` that a heuristic finds larger (``larger[x]``:
    the ys larger than x)? Then Σ ys > Σ xs, whatever else: a rule "xs ≥ ys" contradicts the heuristics. Returns
    one of the edges (for the reason), or None. A tiny bipartite matching (augmenting paths)."""
    match: dict[str, str] = {}

    def augment(x: str, seen: set[str]) -> bool:
        for y in larger.get(x, ()):
            if y in ys and y not in seen:
                seen.add(y)
                if y not in match or augment(match[y], seen):
                    match[y] = x
                    return True
        return False

    return bool(xs) and all(augment(x, set()) for x in xs)


def _links(edges: list[Edge], rules: list[dict[str, Any]], x: str
           ) -> tuple[list[Link], dict[str, tuple[str, str]]]:
    """Edges and rules usable to show that side ``x`` ("a" or "b") is the larger, and the rules refused for this
    direction: id → (status, sentence). A rule is refused when the heuristics find its smaller side larger
    (every part of its larger side has a distinct larger partner among its other side's): "contradicts a heuristic"
    for ≥ / ≤, "outside tolerance" for =, which then holds only the other way."""
    want = +1 if x == "a" else -1
    out: list[Link] = []
    for e in edges:
        if e.direction == want:
            out.append((e.heuristic, [e.a if x == "a" else e.b], [e.b if x == "a" else e.a], e.reason, e.balance_kg))
    # "y larger than x" claims usable against a rule: edges of the other direction that hold on their own
    against: dict[str, set[str]] = {}
    reasons: dict[tuple[str, str], str] = {}
    for e in edges:
        if e.direction == -want and e.balance_kg >= 0 and e.heuristic != "pooled passives":
            px, py = (e.a, e.b) if x == "a" else (e.b, e.a)
            against.setdefault(px, set()).add(py)
            reasons[(px, py)] = e.reason
    refused: dict[str, tuple[str, str]] = {}
    for r in rules:
        if not (r["op"] == "=" or (r["op"] == ">=" and x == "a") or (r["op"] == "<=" and x == "b")):
            refused[r["id"]] = ("other direction", f"'{r['op']}' says {'B' if x == 'a' else 'A'} is the larger, "
                                                   f"so it is no evidence that {x.upper()} is")
            continue
        used, covered = (r["a"], r["b"]) if x == "a" else (r["b"], r["a"])
        if _dominated(used, covered, against):
            why = "; ".join(reasons[(px, py)] for px in used for py in covered if (px, py) in reasons)
            if r["op"] == "=":
                refused[r["id"]] = ("outside tolerance", f"'=' holds only within the tolerance, and {why}: "
                                                         f"it is kept only for the other direction")
            else:
                refused[r["id"]] = ("contradicts a heuristic", f"{why}; the rule is left out")
            continue
        out.append((f"user rule {r['id']}", used, covered, r.get("note") or f"{r['id']}: {r['op']}"))
    return out, refused


def _rule_state(rule: dict[str, Any], d: DirectionResult | None, refused: dict[str, tuple[str, str]],
                x: str) -> dict[str, Any]:
    """Whether direction ``d``'s proof used ``rule``, and if not, why."""
    if d is None:
        return {"used": False, "status": "not asked", "reason": "this direction was not asked (the claim)"}
    if rule["id"] in refused:
        status, reason = refused[rule["id"]]
        return {"used": False, "status": status, "reason": reason[0].upper() + reason[1:] + "."}
    label = f"user rule {rule['id']}"
    if any(link["label"] == label for link in d.chosen_edges):
        return {"used": True, "status": "used", "reason": None}
    y_side = "B" if x == "a" else "A"
    x_side = x.upper()
    ys = rule["b"] if x == "a" else rule["a"]
    xs = rule["a"] if x == "a" else rule["b"]
    by = {p: link["label"] for link in d.chosen_edges for p in link["y"]}
    if all(p in set(d.covered) for p in ys):
        how = ", ".join(f"{y_side}'s {p} by {by.get(p, 'the footprint sum')}" for p in ys)
        return {"used": False, "status": "already matched",
                "reason": f"Its parts are covered without it ({how})."}
    busy = {p: link["label"] for link in d.chosen_edges for p in link["x"]} | {p: "the footprint sum" for p in d.cf_x}
    taken = [p for p in xs if p in busy]
    if taken:
        return {"used": False, "status": "parts used elsewhere",
                "reason": "; ".join(f"{x_side}'s {p} is used by {busy[p]}" for p in taken)
                          + ", which covers more parts."}
    return {"used": False, "status": "already matched", "reason": "The proof is as large without it."}


_ATTR_NAMES = {"die_area_mm2": "die area", "node_nm": "process node", "area_mm2": "board area",
               "body size": "body size"}


def _size(p: LciPart) -> float | None:
    """The size the heuristics compare a part by: an IC's die, another part's body."""
    return p.attrs.get("die_area_mm2") if p.cls == "ic" else p.body_area_mm2


def _explain(pid: str, side: str, ys: list[LciPart], xs: list[LciPart], edges: list[Edge],
             conflicts: list[Conflict], result: DirectionResult, tol: float = TOLERANCE) -> dict[str, Any]:
    """Why part ``pid`` of the smaller side is not covered, and what would settle it, as plain sentences that
    name the design of every reference ("B's J8 … A's J8")."""
    part = next(p for p in ys if p.id == pid)
    me, x_side = (f"B's {pid}", "A") if side == "b" else (f"A's {pid}", "B")
    lines, settle = [], []
    mine = [e for e in edges if (e.b if side == "b" else e.a) == pid]
    want = +1 if side == "b" else -1
    usable = [e for e in mine if e.direction == want]
    busy = {p for link in result.chosen_edges for p in link["x"]} | set(result.cf_x)
    for e in usable:
        other = e.a if side == "b" else e.b
        if other in busy:
            lines.append(f"{x_side}'s {other} would cover it ({e.reason}), but {x_side}'s {other} is already used "
                         "for another part.")
    for e in mine:
        if e.direction != want:
            other = e.a if side == "b" else e.b
            lines.append(f"It is the larger part against {x_side}'s {other}: {e.reason}.")
    for c in conflicts:
        if (c.b if side == "b" else c.a) == pid:
            other = c.a if side == "b" else c.b
            lines.append(f"Against {x_side}'s {other} the heuristics disagree ("
                         + "; ".join(f"{e.heuristic}: {e.reason}" for e in c.edges) + "), so neither counts.")
    mine_size = _size(part)
    if mine_size is not None:
        sizes = {p.id: v for p in xs if p.id not in busy and p.cls == part.cls and (v := _size(p)) is not None}
        close = [(oid, v) for oid, v in sizes.items() if abs(v - mine_size) <= tol * max(v, mine_size)]
        for other_id, v in close[:3]:
            what = "die" if part.cls == "ic" else "body"
            lines.append(f"{x_side}'s {other_id} ({what} {v:.2f} mm²) and {me} ({mine_size:.2f} mm²) are within "
                         f"the {tol:.0%} tolerance of each other, so neither counts as the larger.")
    missing = list(part.missing)
    if part.kind == "component" and part.cls == "ic" and part.cf is None:
        missing = [k for k in ("die_area_mm2", "node_nm") if part.attrs.get(k) is None]
    if missing:
        names = [_ATTR_NAMES.get(k, k) for k in missing]
        lines.append(f"Its {' and '.join(names)} {'is' if len(names) == 1 else 'are'} not known.")
    if part.kind == "component" and part.cls == "ic":
        free_x = [p for p in xs if p.cls == "ic" and p.id not in busy]
        dies = [p.attrs["die_area_mm2"] for p in free_x if p.attrs.get("die_area_mm2") is not None]
        if dies and "die_area_mm2" in missing:
            settle.append(f"A die area below {max(dies) / (1 + tol):.2f} mm² (then {x_side}'s free IC with a "
                          f"{max(dies):.2f} mm² die covers it).")
        elif dies and part.attrs.get("die_area_mm2") is not None:
            settle.append(f"Its die is {part.attrs['die_area_mm2']:.2f} mm² and no free IC of {x_side} has one more "
                          f"than {tol:.0%} larger: a rule comparing it with a larger part of {x_side}, or known nodes.")
        if "node_nm" in missing:
            settle.append("Its process node (with the die area it gives a carbon footprint).")
        if part.estimate and part.cf is not None:
            lines.append(f"Its footprint is only estimated ({part.cf[0]:.4g}–{part.cf[2]:.4g} kg CO2e, bounded by its "
                         "package and pins).")
    if part.cf is not None and not settle:
        free = sum(p.cf[0] for p in xs if p.cf and p.id not in busy)
        settle.append(f"{x_side}'s free parts with a footprint total {free:.4g} kg CO2e at their low ends, too little "
                      f"with what the proof spends: it needs {part.cf[2]:.4g} kg CO2e (its high end); or a rule "
                      f"pairing it with a larger part of {x_side}.")
    if not settle:
        settle.append(f"A rule comparing it with parts of {x_side} ({part.cls}).")
    if not lines:
        lines.append(f"No heuristic compares it with a free part of {x_side}.")
    return {"part": part.id, "name": part.name, "cls": part.cls, "why": lines, "what_would_settle_it": settle,
            "settle": _settle_actions(part, side, x_side.lower(), missing)}


def _settle_actions(part: LciPart, side: str, other: str, missing: list[str]) -> list[dict[str, Any]]:
    """What the page's "settle this" opens for an unmatched part: the part editor with the values that would give
    it a footprint or a heuristic (a design's own component only: a module's chips and NonICs are not parts of the
    design), and always the rule editor with the part ticked (NonICs too: a pool is a part a rule may name)."""
    out: list[dict[str, Any]] = []
    editable = part.kind == "component" and "." not in part.id and part.cls != "module rest"
    if editable:
        fields = [k for k in missing if k in ("die_area_mm2", "node_nm")] if part.cls == "ic" else []
        out.append({"action": "values", "side": side, "part": part.id, "fields": fields + ["carbon_kg"],
                    "pooled": False})
    elif part.kind == "board" and part.id == "Board" and "area_mm2" in missing:
        # the design's own board: PATCH designs/<id> (DesignEdit) takes a BOM's size
        out.append({"action": "values", "side": side, "part": part.id,
                    "fields": ["board_width_mm", "board_height_mm", "layers"], "pooled": False})
    out.append({"action": "rule", "side": side, "part": part.id, "fields": [], "pooled": part.kind == "nonics",
                "against": other})
    return out


def _side_counts(lci: PartialLci, left: list[LciPart], cancelled: list[Cancelled], side: str,
                 covered: int | None, other: str) -> dict[str, Any]:
    """How a design's inventory becomes the parts the coverage counts, in numbers and one sentence ("47 parts in
    the inventory: 26 passives pooled as NonICs, … 24 in the comparison; 1 cancelled as identical, 23 left")."""
    modules = sorted({p.id.rsplit(".", 1)[0] for p in lci.parts if p.cls == "module rest" and "." in p.id})
    in_module = {p.id for p in lci.parts for m in modules if p.id.startswith(m + ".")}
    nonics = next((p for p in lci.parts if p.kind == "nonics"), None)
    passives = nonics.quantity if nonics else 0
    others = sum(1 for p in lci.parts if p.kind == "component" and p.id not in in_module)
    inventory = passives + others + len(modules)
    mine = [c for c in cancelled if (c.a if side == "a" else c.b) != "NonICs"]
    pieces = sum(int(c.reason.split(" ", 1)[0]) for c in cancelled if c.heuristic == "same-size passives")
    n, n_left = len(lci.parts), len(left)
    bits = [f"{passives} passives pooled as one NonICs part" if passives else "",
            "the bare board as one part",
            f"{len(modules)} module{'s' if len(modules) != 1 else ''} ({', '.join(modules)}) as "
            f"{len(in_module)} parts" if modules else ""]
    sentence = (f"{side.upper()}: {inventory} parts in the inventory — {', '.join(b for b in bits if b)} — "
                f"make {n} parts in the comparison; {n - n_left} cancelled as identical with {other}'s parts"
                + (f" (and {pieces} passives piece by piece inside NonICs)" if pieces else "")
                + f", {n_left} left")
    if covered is not None:
        sentence += f", {covered} of them covered"
    return {"inventory": inventory, "passives": passives, "modules": modules, "parts": n,
            "cancelled": n - n_left, "cancelled_pairs": len(mine), "passives_cancelled": pieces, "left": n_left,
            "covered": covered, "sentence": sentence + "."}


def _part_rows(lci: PartialLci, side: str, left: list[LciPart], cancelled: list[Cancelled],
               direction: DirectionResult | None, larger: bool) -> list[dict[str, Any]]:
    """One row per part of the comparison (the PDF's and the page's per-part table): what it is, its footprint
    interval and where that comes from, and what the main direction did with it."""
    left_ids = {p.id for p in left}
    gone = {(c.a if side == "a" else c.b): c for c in cancelled}
    used: dict[str, str] = {}
    if direction is not None:
        for link in direction.chosen_edges:
            for pid in link["x" if larger else "y"]:
                used[pid] = link["label"]
        for pid in (direction.cf_x if larger else direction.cf_y):
            used[pid] = "footprint sum"
    rows = []
    for p in lci.parts:
        if p.id not in left_ids and p.id in gone:
            status, by = "cancelled", f"{gone[p.id].heuristic}: {gone[p.id].reason}"
        elif p.id in used:
            status, by = ("used" if larger else "covered"), used[p.id]
        elif direction is None:
            status, by = "not compared", ""
        else:
            status, by = ("not needed" if larger else "unmatched"), ""
        rows.append({"part": p.id, "name": p.name, "cls": p.cls, "kind": p.kind, "quantity": p.quantity,
                     "cf_kg": [round(v, 6) for v in p.cf] if p.cf else None, "estimate": p.estimate,
                     "source": p.derivation or ("; ".join(f"missing {m}" for m in p.missing) or "heuristics only"),
                     "status": status, "by": by})
    return rows


def compare(lci_a: PartialLci, lci_b: PartialLci, rules: list[dict[str, Any]] | None = None, *,
            claim: str = "both", tolerance: float = TOLERANCE, solver: str = "auto",
            db: dict[str, Any] | None = None) -> ComparisonResult:
    """Compare two partial LCIs: which design has the larger footprint, proven by integer programs.

    Parameters
    ----------
    lci_a, lci_b : PartialLci
        The two designs' parts.
    rules : list of dict or None
        The user's rules (``{"a": [...], "b": [...], "op", "note"}``).
    claim : {"A>B", "B>A", "both"}
        The claim to test; "both" decides.
    tolerance : float
        The relative size difference below which two parts count as the same size (default
        :data:`heuristics.TOLERANCE`).
    solver : str
        The MIP solver ("auto": HiGHS).
    db : dict or None
        The factor database, for where to cut (:mod:`cuts`).

    Returns
    -------
    ComparisonResult
        The verdict, each direction's proof, the explanations of what is open, and where to cut.
    """
    if claim not in ("A>B", "B>A", "both"):
        raise ValueError("claim must be A>B, B>A or both")
    if not 0 <= tolerance <= MAX_TOLERANCE:
        raise ValueError(f"the tolerance must be between 0 and {MAX_TOLERANCE:g}")
    started = time.perf_counter()
    left_a, left_b, cancelled = cancel_identical(lci_a.parts, lci_b.parts, tolerance)
    edges, conflicts = heuristic_edges(left_a, left_b, tolerance)
    pools = heuristic_pools(left_a, left_b)
    bound = normalise_rules(rules or [], left_a, left_b, cancelled)
    ab = ba = None
    links_ab, refused_ab = _links(edges, bound, "a")
    links_ba, refused_ba = _links(edges, bound, "b")
    if claim in ("A>B", "both"):
        ab = solve_direction(left_a, left_b, links_ab, "A", solver, pools)
    if claim in ("B>A", "both"):
        ba = solve_direction(left_b, left_a, links_ba, "B", solver, pools)
    na, nb = len(lci_a.parts), len(lci_b.parts)
    cancelled_a = na - len(left_a)
    cancelled_b = nb - len(left_b)
    # a direction not asked for has no coverage (0.0 read as "nothing covered", which was not computed)
    cov_b = None if ab is None else (cancelled_b + len(ab.covered)) / nb if nb else 0.0
    cov_a = None if ba is None else (cancelled_a + len(ba.covered)) / na if na else 0.0
    if ab and ab.proven and ba and ba.proven:
        verdict = "equal"
        sentence = "A and B have the same footprint as far as the heuristics and rules tell: each covers the other."
    elif ab and ab.proven:
        verdict = "A>B"
        sentence = f"A has the larger footprint — all {nb} parts of B are covered."
    elif ba and ba.proven:
        verdict = "B>A"
        sentence = f"B has the larger footprint — all {na} parts of A are covered."
    else:
        verdict = "undecided"
        bits = []
        if ab:
            bits.append(f"A > B covers {cancelled_b + len(ab.covered)} of B's {nb} parts")
        if ba:
            bits.append(f"B > A covers {cancelled_a + len(ba.covered)} of A's {na} parts")
        sentence = "Undecided: " + "; ".join(bits) + ". Give the missing attributes or add rules for the rest."
    explanations: dict[str, list[dict[str, Any]]] = {"a_over_b": [], "b_over_a": []}
    if ab:
        explanations["a_over_b"] = [_explain(pid, "b", left_b, left_a, edges, conflicts, ab, tolerance)
                                    for pid in ab.unmatched_y]
    if ba:
        explanations["b_over_a"] = [_explain(pid, "a", left_a, left_b, edges, conflicts, ba, tolerance)
                                    for pid in ba.unmatched_y]
    # the direction the verdict rests on (or, undecided, each one asked)
    mains = {"A>B": ["a_over_b"], "B>A": ["b_over_a"], "equal": ["a_over_b", "b_over_a"]}.get(
        verdict, [k for k, d in (("a_over_b", ab), ("b_over_a", ba)) if d])
    out_rules = []
    for r in bound:
        states = {"a_over_b": _rule_state(r, ab, refused_ab, "a"), "b_over_a": _rule_state(r, ba, refused_ba, "b")}
        chosen = next((states[k] for k in mains if states[k]["used"]), None)
        if chosen is None:  # the reason of the first direction it could have served
            chosen = next((states[k] for k in mains if states[k]["status"] not in ("other direction", "not asked")),
                          states[mains[0]] if mains else states["a_over_b"])
        out_rules.append({**r, "used": chosen["used"], "status": chosen["status"], "reason": chosen["reason"],
                          "directions": states})
    main = ab if verdict != "B>A" else ba
    if main is None:
        main = ba
    a_larger = main is not None and main.x == "A"
    counts = {"a": _side_counts(lci_a, left_a, cancelled, "a",
                                None if ba is None else len(ba.covered), "B"),
              "b": _side_counts(lci_b, left_b, cancelled, "b",
                                None if ab is None else len(ab.covered), "A")}
    parts = {"a": _part_rows(lci_a, "a", left_a, cancelled, main, a_larger),
             "b": _part_rows(lci_b, "b", left_b, cancelled, main, not a_larger)}
    targets = {side: [{"part": p.id, "name": p.name, "cls": p.cls, "kind": p.kind, "quantity": p.quantity,
                       "pooled": p.kind == "nonics"} for p in left]
               for side, left in (("a", left_a), ("b", left_b))}
    used_names = sorted({link["label"] for d in (ab, ba) if d for link in d.chosen_edges
                         if not link["label"].startswith("user rule")} | {c.heuristic for c in cancelled})
    heuristics = [{"name": n, "source": HEURISTICS["header pins"] if n.startswith("header pins")
                   else HEURISTICS.get(n, "")} for n in used_names]
    return ComparisonResult(verdict=verdict, sentence=sentence, claim=claim, a_over_b=ab, b_over_a=ba,
                            cancelled=cancelled, edges=edges, conflicts=conflicts, explanations=explanations,
                            coverage_b=cov_b, coverage_a=cov_a, seconds=time.perf_counter() - started,
                            solver=_solver(solver).name, rules=out_rules, tolerance=tolerance, counts=counts,
                            parts=parts, rule_targets=targets, heuristics=heuristics,
                            where_to_cut=None if db is None else where_to_cut(lci_a, lci_b, db))
