"""Strip options: the mixed-integer program of seed section 5.4.3, enumerated with no-good cuts.

All lengths are inches. A scrap has two edges; choosing edge ``e`` of scrap ``f`` lays it along the strip
with finished length ℓ_e = (that side − 2·sa) and finished thickness τ_e = (other side − 2·sa). An option is
a set of chosen edges, at most one per scrap, whose finished lengths reach the target: L ≤ Σℓ ≤ L + THRESH.
The strip is cut to its thinnest piece, so its finished thickness is t = min τ over the chosen edges.

Differences from the published code, on purpose (see ``shared/reference/scrappack.md``):
the W matrix compares *thicknesses* (the published rows compared lengths, forcing the thinnest piece to
also be the shortest), aggregated to one row per edge; big-M is the thickness range, not 1e6; and the
objective is the exact linear form Σ ℓ_e τ_e x_e − L·t of the paper's Σ ℓ_e (τ_e − t) x_e + (S − L)·t.
"""

from __future__ import annotations

import heapq
import itertools
import math
import time
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
import pulp

from .constants import (
    DEFAULT_MAX_OPTIONS,
    DEFAULT_TIME_BUDGET_S,
    LENGTH_EPS_IN,
    LENGTH_THRESHOLD_IN,
    MIN_LEFTOVER_IN,
    SEAM_ALLOWANCE_IN,
)
from .model import Piece, Scrap, StripOption

# PuLP 3.3 announces its 4.0 API on every variable; the pinned 3.3 API is what this module uses
warnings.filterwarnings("ignore", category=DeprecationWarning, module=r"pulp(\..*)?")

__all__ = ["Edge", "OptionRequest", "OptionResult", "edges_of", "option_waste", "solver", "strip_options"]


@dataclass(frozen=True)
class Edge:
    scrap_id: str
    rotated: bool  # False: the scrap's width runs along the strip
    along_full: float
    across_full: float
    sa: float

    @property
    def length(self) -> float:
        """Finished length along the strip, inches."""
        return self.along_full - 2 * self.sa

    @property
    def thickness(self) -> float:
        """Finished thickness across the strip, inches."""
        return self.across_full - 2 * self.sa

    @property
    def name(self) -> str:
        return f"{self.scrap_id}_{'h' if self.rotated else 'w'}"


@dataclass(frozen=True)
class OptionRequest:
    """What a strip must satisfy. Thickness bounds are finished inches; counts are pieces."""

    target_in: float
    seam_allowance_in: float = SEAM_ALLOWANCE_IN
    threshold_in: float = LENGTH_THRESHOLD_IN
    thickness_min_in: float | None = None
    thickness_max_in: float | None = None
    fabric_count_min: int | None = None
    fabric_count_max: int | None = None
    required_scrap_ids: tuple[str, ...] = ()
    max_options: int = DEFAULT_MAX_OPTIONS
    time_budget_s: float = DEFAULT_TIME_BUDGET_S


@dataclass
class OptionResult:
    options: list[StripOption]
    found: int
    budget_exhausted: bool
    seconds: float
    solver: str
    notes: list[str] = field(default_factory=list)


def edges_of(scraps: Iterable[Scrap], sa: float) -> list[Edge]:
    """Both edges of every scrap (one for a directional print), dropping edges with no finished size."""
    out = []
    for s in scraps:
        for rotated in (False, True):
            if rotated and (s.directional or abs(s.width_in - s.height_in) < LENGTH_EPS_IN):
                continue
            along, across = (s.height_in, s.width_in) if rotated else (s.width_in, s.height_in)
            e = Edge(s.id, rotated, along, across, sa)
            if e.length > LENGTH_EPS_IN and e.thickness > LENGTH_EPS_IN:
                out.append(e)
    return out


#: options whose objectives differ by less than this (in²) are equally good; solves stop there
OBJECTIVE_TOLERANCE_IN2 = 0.01


def solver(time_limit_s: float) -> pulp.LpSolver:
    """HiGHS (in-process, via highspy) when it is installed, else PuLP's bundled CBC."""
    # presolve costs more than it saves on these small knapsacks (measured: solves take half the time without)
    highs = pulp.HiGHS(msg=False, timeLimit=max(0.05, time_limit_s), gapAbs=OBJECTIVE_TOLERANCE_IN2, presolve="off")
    if highs.available():
        return highs
    return pulp.PULP_CBC_CMD(msg=False, timeLimit=max(1, int(time_limit_s + 0.999)), gapAbs=OBJECTIVE_TOLERANCE_IN2)


def build_model(edges: Sequence[Edge], req: OptionRequest) -> tuple[pulp.LpProblem, dict[str, pulp.LpVariable],
                                                                     pulp.LpVariable]:
    """The MIP of section 5.4.3; returns (problem, x variables by edge name, thickness variable)."""
    L, thresh = req.target_in, req.threshold_in
    taus = [e.thickness for e in edges]
    t_lo, t_hi = min(taus), max(taus)
    big_m = (t_hi - t_lo) + 1.0  # tight: no thickness differs from another by more than the range
    prob = pulp.LpProblem("strip_option", pulp.LpMinimize)
    x = {e.name: pulp.LpVariable(f"x_{e.name}", cat="Binary") for e in edges}
    m = {e.name: pulp.LpVariable(f"m_{e.name}", cat="Binary") for e in edges}
    t = pulp.LpVariable("thickness", lowBound=t_lo, upBound=t_hi)

    # wasted-area objective, linear form: Σ ℓ τ x − L t
    prob += pulp.lpSum(e.length * e.thickness * x[e.name] for e in edges) - L * t, "wasted_area"

    by_scrap: dict[str, list[Edge]] = {}
    for e in edges:
        by_scrap.setdefault(e.scrap_id, []).append(e)
    for sid, es in by_scrap.items():
        if len(es) > 1:
            prob += pulp.lpSum(x[e.name] for e in es) <= 1, f"same_fabric_{sid}"
    total = pulp.lpSum(e.length * x[e.name] for e in edges)
    prob += total >= L, "target_length_min"
    prob += total <= L + thresh, "target_length_max"

    prob += pulp.lpSum(m.values()) == 1, "one_minimum_edge"
    # the thickness is that of the minimum edge; with one m set this equality is exact, and it gives the
    # LP relaxation the strength the big-M rows alone lack (about 10x faster solves on 60 edges)
    prob += t == pulp.lpSum(e.thickness * m[e.name] for e in edges), "thickness_of_minimum"
    for e in edges:
        prob += m[e.name] <= x[e.name], f"minimum_is_selected_{e.name}"
        prob += t >= e.thickness - big_m * (1 - m[e.name]), f"thickness_lower_{e.name}"
        prob += t <= e.thickness + big_m * (1 - m[e.name]), f"thickness_upper_{e.name}"
        prob += t <= e.thickness + big_m * (1 - x[e.name]), f"thickness_at_most_{e.name}"
    # W matrix over thicknesses: W_ij = [τ_i <= τ_j]; the minimum edge i admits no selected j with W_ij = 0
    for i, j in itertools.permutations(edges, 2):
        if i.scrap_id != j.scrap_id and i.thickness > j.thickness + LENGTH_EPS_IN:
            prob += m[i.name] + x[j.name] <= 1, f"w_matrix_{i.name}_{j.name}"

    if req.thickness_min_in is not None:
        prob += t >= req.thickness_min_in, "thickness_filter_min"
    if req.thickness_max_in is not None:
        prob += t <= req.thickness_max_in, "thickness_filter_max"
    count = pulp.lpSum(x.values())
    if req.fabric_count_min is not None:
        prob += count >= req.fabric_count_min, "fabric_count_min"
    if req.fabric_count_max is not None:
        prob += count <= req.fabric_count_max, "fabric_count_max"
    for sid in req.required_scrap_ids:
        prob += pulp.lpSum(x[e.name] for e in by_scrap.get(sid, [])) == 1, f"required_{sid}"
    return prob, x, t


def option_waste(pieces: Sequence[Piece], target_in: float, sa: float,
                 min_leftover_in: float = MIN_LEFTOVER_IN) -> tuple[float, list[tuple[str, float, float]]]:
    """True waste of a strip, in², and the leftovers it returns: ``[(scrap id, width, height)]``.

    Each piece is cut to the thinnest piece's full width; the cut-off goes back to the inventory when
    both its sides are at least ``min_leftover_in``, else it is waste. The overhang past the target is
    trimmed off the last piece by the same rule.
    """
    s_min = min(p.across_in for p in pieces)
    length = sum(p.along_in - 2 * sa for p in pieces)
    waste, leftovers = 0.0, []
    for p in pieces:
        trim = p.across_in - s_min
        if trim <= LENGTH_EPS_IN:
            continue
        if trim >= min_leftover_in - LENGTH_EPS_IN and p.along_in >= min_leftover_in - LENGTH_EPS_IN:
            leftovers.append((p.scrap_id, p.along_in, trim))
        else:
            waste += trim * p.along_in
    overhang = length - target_in
    if overhang > LENGTH_EPS_IN:
        if overhang >= min_leftover_in - LENGTH_EPS_IN and s_min >= min_leftover_in - LENGTH_EPS_IN:
            leftovers.append((pieces[-1].scrap_id, overhang, s_min))
        else:
            waste += overhang * s_min
    return waste, leftovers


def _option(chosen: Sequence[Edge], req: OptionRequest, objective: float) -> StripOption | None:
    # sew the longest piece last: the overhang is trimmed from it, and it must be able to give it
    order = sorted(chosen, key=lambda e: (e.length, e.scrap_id))
    pieces = tuple(Piece(e.scrap_id, e.along_full, e.across_full, e.rotated) for e in order)
    length = sum(e.length for e in chosen)
    if length - req.target_in > order[-1].length + LENGTH_EPS_IN:
        return None  # a piece could be dropped and the strip would still reach; never worth sewing
    waste, _ = option_waste(pieces, req.target_in, req.seam_allowance_in)
    return StripOption(pieces=pieces, thickness_in=round(min(e.thickness for e in chosen), 6),
                       length_in=round(length, 6), target_in=req.target_in, wasted_in2=round(waste, 6),
                       objective=round(objective, 6))


def _sub_model(i: int, edges: Sequence[Edge],
               req: OptionRequest) -> tuple[pulp.LpProblem, dict[str, pulp.LpVariable]] | None:
    """The MIP of :func:`build_model` with ``m_i = 1``: edge ``i`` is the thinnest, so t = τ_i.

    Fixing m turns the big-M rows into bounds: edges thinner than τ_i (the W matrix's zeros) and the
    other edge of scrap i drop out, and the thickness filter decides whether branch i exists at all.
    Ties in thickness go to the lower index, so every solution of the full MIP is in exactly one branch.
    """
    e_i = edges[i]
    tau = e_i.thickness
    if req.thickness_min_in is not None and tau < req.thickness_min_in - LENGTH_EPS_IN:
        return None
    if req.thickness_max_in is not None and tau > req.thickness_max_in + LENGTH_EPS_IN:
        return None
    cand = [e for j, e in enumerate(edges) if e.scrap_id != e_i.scrap_id
            and (e.thickness > tau + LENGTH_EPS_IN or (abs(e.thickness - tau) <= LENGTH_EPS_IN and j > i))]
    L = req.target_in
    prob = pulp.LpProblem(f"strip_option_min_{e_i.name}", pulp.LpMinimize)
    x = {e.name: pulp.LpVariable(f"x_{e.name}", cat="Binary") for e in cand}
    prob += (pulp.lpSum(e.length * e.thickness * x[e.name] for e in cand)
             + e_i.length * e_i.thickness - L * tau), "wasted_area"
    total = pulp.lpSum(e.length * x[e.name] for e in cand) + e_i.length
    prob += total >= L, "target_length_min"
    prob += total <= L + req.threshold_in, "target_length_max"
    for sid, group in itertools.groupby(cand, key=lambda e: e.scrap_id):
        group = list(group)
        if len(group) > 1:
            prob += pulp.lpSum(x[e.name] for e in group) <= 1, f"same_fabric_{sid}"
    count = pulp.lpSum(x.values()) + 1
    if req.fabric_count_min is not None:
        prob += count >= req.fabric_count_min, "fabric_count_min"
    if req.fabric_count_max is not None:
        prob += count <= req.fabric_count_max, "fabric_count_max"
    for sid in req.required_scrap_ids:
        if sid == e_i.scrap_id:
            continue
        names = [e.name for e in cand if e.scrap_id == sid]
        if not names:
            return None
        prob += pulp.lpSum(x[n] for n in names) == 1, f"required_{sid}"
    return prob, x


#: resolution of the bounding DP (lengths off this grid get a rounding slack, so it stays a bound)
_DP_UNITS_PER_IN = 100


def _branch_bound(i: int, edges: Sequence[Edge], req: OptionRequest) -> float:
    """A lower bound on branch ``i``'s objective, nearly tight: a subset-sum DP at 1/100 in.

    With t = τ_i fixed the objective reads Σ_j ℓ_j (τ_j − τ_i) x_j + τ_i (S − L), S the strip length: a
    multiple-choice knapsack covering the missing length with at most one edge per scrap. Lengths are
    rounded to 1/100 in; when they are not already on that grid the window is widened by the largest
    rounding error a strip can carry, and the overhang is charged only beyond it. So the DP relaxes the
    branch and bounds it from below (exactly tight on grid data such as 100 px/in images).
    ``inf`` when the branch is empty or cannot reach the target.
    """
    e_i = edges[i]
    tau = e_i.thickness
    if req.thickness_min_in is not None and tau < req.thickness_min_in - LENGTH_EPS_IN:
        return math.inf
    if req.thickness_max_in is not None and tau > req.thickness_max_in + LENGTH_EPS_IN:
        return math.inf
    k = _DP_UNITS_PER_IN
    off_grid = any(abs(e.length * k - round(e.length * k)) > 1e-6 for e in edges)
    shortest = min(e.length for e in edges)
    slack = math.ceil(0.5 * ((req.target_in + req.threshold_in) / shortest + 1)) if off_grid else 0
    need = req.target_in - e_i.length
    lo = math.floor(need * k + 1e-6) - slack
    hi = math.ceil((need + req.threshold_in) * k - 1e-6) + slack
    if hi < 0:
        return math.inf
    if lo <= 0:  # edge i reaches the side alone: adding pieces only lengthens the overhang
        return tau * max(0.0, -need - slack / k)
    best = np.full(hi + 1, np.inf)
    best[0] = 0.0
    groups: dict[str, list[Edge]] = {}
    for j, e in enumerate(edges):
        if e.scrap_id != e_i.scrap_id and (e.thickness > tau + LENGTH_EPS_IN
                                           or (abs(e.thickness - tau) <= LENGTH_EPS_IN and j > i)):
            groups.setdefault(e.scrap_id, []).append(e)
    for group in groups.values():
        new = best.copy()
        for e in group:
            d = max(1, round(e.length * k))
            if d <= hi:
                np.minimum(new[d:], best[: hi + 1 - d] + e.length * (e.thickness - tau), out=new[d:])
        best = new
    units = np.arange(max(lo, 0), hi + 1)
    overhang = np.maximum(0.0, units / k - need - slack / k)
    reach = best[max(lo, 0):] + tau * overhang
    return float(reach.min()) if np.isfinite(reach).any() else math.inf


def strip_options(scraps: Sequence[Scrap], req: OptionRequest) -> OptionResult:
    """Up to ``req.max_options`` distinct options within ``req.time_budget_s``, best objective first.

    The MIP is solved branch by branch on which edge sets the thickness (:func:`_sub_model`), best first:
    a branch is solved only when its lower bound (:func:`_branch_bound`) could beat the best solution in
    hand; each branch's best remaining solution waits in a heap, and a taken one is cut off its branch by
    a no-good cut. So the options come out as the true top-k of the MIP objective when the budget allows.
    """
    started = time.monotonic()
    deadline = started + req.time_budget_s
    edges = edges_of(scraps, req.seam_allowance_in)
    if not edges or req.target_in <= 0:
        return OptionResult([], 0, False, 0.0, "none", ["no scrap has a usable finished size"])
    reach = sum(max(e.length for e in es) for _, es in itertools.groupby(edges, key=lambda e: e.scrap_id))
    if reach < req.target_in - LENGTH_EPS_IN:
        return OptionResult([], 0, False, time.monotonic() - started, "none",
                            [f"all scraps together reach {reach:.2f} in, short of the {req.target_in:.2f} in side"])
    by_name = {e.name: e for e in edges}
    name = solver(1.0).name
    branches: dict[int, tuple[pulp.LpProblem, dict[str, pulp.LpVariable]] | None] = {}
    ticket = itertools.count()
    # one best-first heap over two kinds of entry, both keyed by objective value:
    #   (value, 0, _, i, edges)  a solved option of branch i, ready to hand out
    #   (value, 1, _, i, None)   branch i still to (re)solve; its next solution is worth at least value
    # so a branch is solved only when its bound could beat every option in hand: exact top-k, fewest solves
    heap: list[tuple[float, int, int, int, list[Edge] | None]] = []
    for i in range(len(edges)):
        bound = _branch_bound(i, edges, req)
        if bound < math.inf:
            heap.append((bound, 1, next(ticket), i, None))
    heapq.heapify(heap)
    options: list[StripOption] = []
    found, budget_exhausted = 0, False

    def hand_out(chosen: list[Edge], value: float) -> None:
        nonlocal found
        found += 1
        option = _option(chosen, req, value)
        if option is not None:
            options.append(option)

    while heap and len(options) < req.max_options:
        value, kind, _, i, chosen = heapq.heappop(heap)
        if kind == 0:
            hand_out(chosen, value)
            prob, x = branches[i]
            picked = {e.name for e in chosen[1:]}
            # no-good cut: the branch's next solution differs in at least one edge
            prob += (pulp.lpSum(1 - x[n] for n in picked) + pulp.lpSum(v for n, v in x.items() if n not in picked)
                     >= 1, f"no_good_{next(ticket)}")
            heapq.heappush(heap, (value, 1, next(ticket), i, None))
            continue
        if time.monotonic() > deadline:
            budget_exhausted = True
            break
        if i not in branches:
            branches[i] = _sub_model(i, edges, req)
        if branches[i] is None:
            continue
        prob, x = branches[i]
        status = prob.solve(solver(deadline - time.monotonic()))
        if pulp.LpStatus[status] != "Optimal":
            if time.monotonic() > deadline:
                budget_exhausted = True
                break
            continue
        picked_edges = [edges[i]] + [by_name[n] for n, v in x.items() if (v.value() or 0) > 0.5]
        heapq.heappush(heap, (round(pulp.value(prob.objective), 9), 0, next(ticket), i, picked_edges))
    # after the budget, options already solved are still handed out, best first
    while budget_exhausted and heap and len(options) < req.max_options:
        value, kind, _, i, chosen = heapq.heappop(heap)
        if kind == 0:
            hand_out(chosen, value)
    notes = []
    if found > len(options):
        notes.append(f"{found - len(options)} solution(s) left out: a piece in them was not needed to reach the side")
    return OptionResult(options, found, budget_exhausted, time.monotonic() - started, name, notes)
