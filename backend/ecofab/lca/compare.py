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
from .heuristics import TOLERANCE, Cancelled, Conflict, Edge, Pool, cancel_identical, heuristic_edges, heuristic_pools
from .inventory import LciPart, PartialLci

__all__ = ["ComparisonResult", "DirectionResult", "RuleError", "compare", "normalise_rules", "solve_direction"]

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

    def to_dict(self) -> dict[str, Any]:
        def direction(d: DirectionResult | None) -> dict[str, Any] | None:
            if d is None:
                return None
            return {"x": d.x, "covered": d.covered, "unmatched_y": d.unmatched_y, "unmatched_x": d.unmatched_x,
                    "chosen_edges": d.chosen_edges, "cf_x": d.cf_x, "cf_y": d.cf_y,
                    "cf_sums_kg": [round(d.cf_sums[0], 4), round(d.cf_sums[1], 4)], "proven": d.proven,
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
                "seconds": round(self.seconds, 4), "solver": self.solver, "rules": self.rules}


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
    """Bind each rule's entries to concrete parts. An entry is ``{"part": id}`` or ``{"name": …, "quantity": n}``
    (the first n parts of that name not taken by an earlier rule). Raises :class:`RuleError` naming the rule."""
    gone_a = {c.a: c for c in cancelled}
    gone_b = {c.b: c for c in cancelled}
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


def solve_direction(xs: list[LciPart], ys: list[LciPart], links: list[tuple[str, list[str], list[str], str]],
                    x_name: str, solver: str = "auto", pools: Sequence[Pool] = ()) -> DirectionResult:
    """The program for "X's footprint ≥ Y's". ``links``: (label, X parts used, Y parts covered, reason).

    ``pools``: parts whose sums compare (:class:`heuristics.Pool`): z_j puts X's part j into pool p, w_i
    covers Y's part i from it, Σ m_j z_j ≥ Σ m_i w_i; a part given to a pool is used like one an edge uses."""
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
    for var, (_, used, covered, _) in zip(h, links, strict=True):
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
    prob += (pulp.lpSum(lo[i] * v for i, v in cx.items()) >= pulp.lpSum(hi[i] * v for i, v in cy.items()),
             "footprint_sum")
    status = prob.solve(_solver(solver))
    if pulp.LpStatus[status] != "Optimal":  # y = h = c = 0 is always feasible, so this is a solver failure
        raise RuntimeError(f"the comparison program ended {pulp.LpStatus[status]}")
    on = [k for k, v in enumerate(h) if (v.value() or 0) > 0.5]
    covered = [pid for pid, v in y.items() if (v.value() or 0) > 0.5]
    cf_x = [pid for pid, v in cx.items() if (v.value() or 0) > 0.5]
    cf_y = [pid for pid, v in cy.items() if (v.value() or 0) > 0.5]
    chosen = [{"label": links[k][0], "x": links[k][1], "y": links[k][2], "reason": links[k][3]} for k in on]
    for pool, z, w in pool_vars:
        zx = [pid for pid, v in z.items() if (v.value() or 0) > 0.5]
        wy = [pid for pid, v in w.items() if (v.value() or 0) > 0.5]
        if wy:
            chosen.append({"label": pool.name, "x": zx, "y": wy, "reason": pool.reason(zx, wy, x_name)})
    used_x = {pid for link in chosen for pid in link["x"]}
    return DirectionResult(
        x=x_name, covered=covered, unmatched_y=[p.id for p in ys if p.id not in set(covered)],
        unmatched_x=[p.id for p in xs if p.id not in used_x and p.id not in set(cf_x)], chosen_edges=chosen,
        cf_x=cf_x, cf_y=cf_y, cf_sums=(sum(lo[i] for i in cf_x), sum(hi[i] for i in cf_y)),
        proven=len(covered) == len(ys), seconds=time.perf_counter() - started,
        variables=len(prob.variables()), constraints=len(prob.constraints))


def _links(edges: list[Edge], rules: list[dict[str, Any]], x: str) -> list[tuple[str, list[str], list[str], str]]:
    """Edges and rules usable to show that side ``x`` ("a" or "b") is the larger."""
    want = +1 if x == "a" else -1
    out = []
    for e in edges:
        if e.direction == want:
            out += [(e.heuristic, [e.a if x == "a" else e.b], [e.b if x == "a" else e.a], e.reason)]
    for r in rules:
        if r["op"] == "=" or (r["op"] == ">=" and x == "a") or (r["op"] == "<=" and x == "b"):
            used, covered = (r["a"], r["b"]) if x == "a" else (r["b"], r["a"])
            out.append((f"user rule {r['id']}", used, covered, r.get("note") or f"{r['id']}: {r['op']}"))
    return out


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
    elif part.cf is not None:
        settle.append(f"{x_side}'s free parts with a footprint total too little: it needs {part.cf[2]:.4f} kg CO2e "
                      f"(its high end), or a rule pairing it with a larger part of {x_side}.")
    if not settle:
        settle.append(f"A rule comparing it with parts of {x_side} ({part.cls}).")
    if not lines:
        lines.append(f"No heuristic compares it with a free part of {x_side}.")
    return {"part": part.id, "name": part.name, "cls": part.cls, "why": lines, "what_would_settle_it": settle}


def compare(lci_a: PartialLci, lci_b: PartialLci, rules: list[dict[str, Any]] | None = None, *,
            claim: str = "both", tolerance: float = TOLERANCE, solver: str = "auto") -> ComparisonResult:
    """Compare two partial LCIs. ``claim``: "A>B", "B>A" or "both" (decide)."""
    if claim not in ("A>B", "B>A", "both"):
        raise ValueError("claim must be A>B, B>A or both")
    started = time.perf_counter()
    left_a, left_b, cancelled = cancel_identical(lci_a.parts, lci_b.parts, tolerance)
    edges, conflicts = heuristic_edges(left_a, left_b, tolerance)
    pools = heuristic_pools(left_a, left_b)
    bound = normalise_rules(rules or [], left_a, left_b, cancelled)
    ab = ba = None
    if claim in ("A>B", "both"):
        ab = solve_direction(left_a, left_b, _links(edges, bound, "a"), "A", solver, pools)
    if claim in ("B>A", "both"):
        ba = solve_direction(left_b, left_a, _links(edges, bound, "b"), "B", solver, pools)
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
    return ComparisonResult(verdict=verdict, sentence=sentence, claim=claim, a_over_b=ab, b_over_a=ba,
                            cancelled=cancelled, edges=edges, conflicts=conflicts, explanations=explanations,
                            coverage_b=cov_b, coverage_a=cov_a, seconds=time.perf_counter() - started,
                            solver=_solver(solver).name, rules=bound)
