"""Strip options: the mixed-integer program of seed section 5.4.3, and the enumeration of its best solutions.

All lengths are inches. A scrap has two edges; choosing edge ``e`` of scrap ``f`` lays it along the strip
with finished length ℓ_e = (that side − 2·sa) and finished thickness τ_e = (other side − 2·sa). An option is
a set of chosen edges, at most one per scrap, whose finished lengths reach the target: L ≤ Σℓ ≤ L + THRESH.
The strip is cut to its thinnest piece, so its finished thickness is t = min τ over the chosen edges.

Differences from the published code, on purpose (see ``shared/reference/scrappack.md``):
the W matrix compares *thicknesses* (the published rows compared lengths, forcing the thinnest piece to
also be the shortest); big-M is the thickness range, not 1e6; the objective is the exact linear form
Σ ℓ_e τ_e x_e − L·t of the paper's Σ ℓ_e (τ_e − t) x_e + (S − L)·t; and each solution found is excluded from
the rest of the search, as a no-good cut would exclude it, but by splitting its part of the solution space
into sub-parts with fixed variables (Lawler–Murty), which keeps every MIP as easy as the first and makes
the options the true best k rather than the first k found.
"""

from __future__ import annotations

import heapq
import itertools
import math
import time
import warnings
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import pulp

from .. import mip
from .constants import (
    DEFAULT_MAX_OPTIONS,
    DEFAULT_TIME_BUDGET_S,
    LENGTH_THRESHOLD_IN,
    MAX_THRESHOLD_IN,
    MIN_LEFTOVER_IN,
    SEAM_ALLOWANCE_IN,
)
from .model import Piece, Scrap, StripOption
from .tolerances import BOUND_SLACK_IN2, LENGTH_EPS_IN, LENGTH_TIE_IN, ON_GRID_EPS
from .units import fine_in, fraction_in

# PuLP 3.3 announces its 4.0 API on every variable; the pinned 3.3 API is what this module uses
warnings.filterwarnings("ignore", category=DeprecationWarning, module=r"pulp(\..*)?")

__all__ = ["Edge", "NearMiss", "NoOptionAdvice", "OptionRequest", "OptionResult", "edges_of", "near_misses",
           "option_waste", "solver", "strip_options"]


@dataclass(frozen=True)
class Edge:
    """One way a scrap can go into a strip: which side runs along it, full and finished sizes (inches)."""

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
    #: a work budget: at most this many MIP solves (a count, the same on every machine: what tests and benchmarks
    #: give, with a generous time budget, so their results do not depend on how busy the machine is). Parts the
    #: knapsack solves exactly (grid lengths, no count or required-scrap filter) need no MIP and are not counted:
    #: their work is bounded by the options asked for
    max_solves: int | None = None


@dataclass
class OptionResult:
    """What a strip search found: the options best first, whether the budget ran out, and advice when none fits."""

    options: list[StripOption]
    found: int
    budget_exhausted: bool
    seconds: float
    solver: str
    notes: list[str] = field(default_factory=list)
    #: when no strip fits: the nearest misses in numbers and the trim allowance that would give options
    advice: NoOptionAdvice | None = None


@dataclass(frozen=True)
class NearMiss:
    """Scraps sewn end to end that come nearest to the side from below or above (finished inches)."""

    scrap_ids: tuple[str, ...]
    length_in: float
    by_in: float  # how far short of the side, or how far over it


@dataclass(frozen=True)
class NoOptionAdvice:
    """Why no strip fits a side by length alone, and the change that gives one."""

    target_in: float
    threshold_in: float
    short: NearMiss | None  # the longest strip that stays short of the side
    over: NearMiss | None  # the shortest strip past the side plus the trim allowance
    #: the trim allowance (to the 1/8 inch, up to MAX_THRESHOLD_IN) that lets ``over`` be trimmed to the side
    suggested_threshold_in: float | None
    message: str


def edges_of(scraps: Iterable[Scrap], sa: float) -> list[Edge]:
    """Both edges of every scrap (one for a directional print), dropping edges with no finished size.

    Parameters
    ----------
    scraps : iterable of Scrap
    sa : float
        The seam allowance, inches.

    Returns
    -------
    list of Edge
        Each with its finished length along the strip and finished thickness across it, inches.
    """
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
    """The MIP solver: HiGHS (in-process, via highspy) when it is installed, else PuLP's bundled CBC.

    Parameters
    ----------
    time_limit_s : float
        Seconds one solve may take.

    Returns
    -------
    pulp.LpSolver
    """
    # presolve costs more than it saves on these small knapsacks (measured: solves take half the time without); the
    # thread count is the process's (ecofab.mip: another count than the first solve's makes HiGHS refuse to solve)
    highs = mip.highs(msg=False, timeLimit=max(0.05, time_limit_s), gapAbs=OBJECTIVE_TOLERANCE_IN2, presolve="off")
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
    """The true waste of a strip and the leftovers it returns.

    Each piece is cut to the thinnest piece's full width; the cut-off goes back to the inventory when both its sides
    are at least ``min_leftover_in``, else it is waste. The overhang past the target is trimmed off the last piece by
    the same rule.

    Parameters
    ----------
    pieces : sequence of Piece
        In sewing order; sizes full (seam allowances included), inches.
    target_in : float
        The finished side it is sewn to, inches.
    sa : float
        The seam allowance, inches.
    min_leftover_in : float
        The shortest side a kept cut-off has, inches.

    Returns
    -------
    wasted : float
        in².
    leftovers : list of (str, float, float)
        (scrap id, width, height in inches) of each cut-off kept.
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


def _sub_model(i: int, edges: Sequence[Edge], req: OptionRequest, *, forced: Sequence[Edge] = (),
               free: Sequence[Edge] | None = None, one_more: bool = False,
               ) -> tuple[pulp.LpProblem, dict[str, pulp.LpVariable]] | None:
    """The MIP of :func:`build_model` with ``m_i = 1``: edge ``i`` is the thinnest, so t = τ_i.

    Fixing m turns the big-M rows into bounds: edges thinner than τ_i (the W matrix's zeros) and the
    other edge of scrap i drop out, and the thickness filter decides whether branch i exists at all.
    Ties in thickness go to the lower index, so every solution of the full MIP is in exactly one branch.
    A part of the branch passes its ``forced`` edges (constants here) and the ``free`` ones left to
    choose; ``one_more`` asks for at least one free edge.
    """
    e_i = edges[i]
    tau = e_i.thickness
    if req.thickness_min_in is not None and tau < req.thickness_min_in - LENGTH_EPS_IN:
        return None
    if req.thickness_max_in is not None and tau > req.thickness_max_in + LENGTH_EPS_IN:
        return None
    if free is None:
        free = [e for j, e in enumerate(edges) if e.scrap_id != e_i.scrap_id
                and (e.thickness > tau + LENGTH_EPS_IN or (abs(e.thickness - tau) <= LENGTH_EPS_IN and j > i))]
    fixed = [e_i, *forced]
    L = req.target_in
    prob = pulp.LpProblem(f"strip_option_min_{e_i.name}", pulp.LpMinimize)
    x = {e.name: pulp.LpVariable(f"x_{e.name}", cat="Binary") for e in free}
    prob += (pulp.lpSum(e.length * e.thickness * x[e.name] for e in free)
             + sum(e.length * e.thickness for e in fixed) - L * tau), "wasted_area"
    total = pulp.lpSum(e.length * x[e.name] for e in free) + sum(e.length for e in fixed)
    prob += total >= L, "target_length_min"
    prob += total <= L + req.threshold_in, "target_length_max"
    for sid, same in itertools.groupby(free, key=lambda e: e.scrap_id):
        group = list(same)
        if len(group) > 1:
            prob += pulp.lpSum(x[e.name] for e in group) <= 1, f"same_fabric_{sid}"
    count = pulp.lpSum(x.values()) + len(fixed)
    if req.fabric_count_min is not None:
        prob += count >= req.fabric_count_min, "fabric_count_min"
    if req.fabric_count_max is not None:
        prob += count <= req.fabric_count_max, "fabric_count_max"
    for sid in req.required_scrap_ids:
        if any(e.scrap_id == sid for e in fixed):
            continue
        names = [e.name for e in free if e.scrap_id == sid]
        if not names:
            return None
        prob += pulp.lpSum(x[n] for n in names) == 1, f"required_{sid}"
    if one_more:
        if not x:
            return None
        prob += pulp.lpSum(x.values()) >= 1, "one_more_piece"
    return prob, x


def least_cost_cover(*args: Any) -> tuple[float, np.ndarray]:
    """:func:`.knapsack.least_cost_cover`, imported at first use: numba takes half a second to import, which every
    command and web process importing this module would pay."""
    from .knapsack import least_cost_cover as compiled

    return compiled(*args)


_kernel_ready = False


def _load_kernel() -> None:
    """Import numba and load the compiled kernel (from its cache: ~1 s, seconds on a loaded machine) once per
    process, before a search starts its clock — a first search of a process ran out of its 2 s budget on it."""
    global _kernel_ready
    if not _kernel_ready:
        from .knapsack import warm_up

        warm_up()
        _kernel_ready = True


#: a traced knapsack keeps one byte per scrap and length unit; beyond this many (a huge set and a very long side)
#: each part is a MIP instead
_TRACE_CELLS_MAX = 20_000_000

#: resolution of the bounding DP (lengths off this grid get a rounding slack, so it stays a bound)
_DP_UNITS_PER_IN = 100


@dataclass(frozen=True)
class _Part:
    """A part of branch ``branch``'s solution space: edges forced in, edges forced out, and for the
    "supersets" part, at least one more edge than those forced in."""

    branch: int
    fixed_in: frozenset[str] = frozenset()
    fixed_out: frozenset[str] = frozenset()
    one_more: bool = False


class _Branches:
    """Candidate edges of each branch, the DP bound of a part (exact on grid data, with the solution it
    reaches), and its MIP (the branch model with the part's fixings as variable bounds)."""

    def __init__(self, edges: Sequence[Edge], req: OptionRequest) -> None:
        self.edges, self.req = edges, req
        self.by_name = {e.name: e for e in edges}
        self.index = {e.name: j for j, e in enumerate(edges)}
        k = _DP_UNITS_PER_IN
        off_grid = any(abs(e.length * k - round(e.length * k)) > ON_GRID_EPS for e in edges)
        shortest = min(e.length for e in edges)
        # the most rounding error a strip can carry, in DP units (0 on grid data: the DP is exact)
        self.slack = math.ceil(0.5 * ((req.target_in + req.threshold_in) / shortest + 1)) if off_grid else 0
        #: the DP alone solves a part exactly: lengths on its grid and no count or required-scrap rows (which it
        #: does not model); else each part is a MIP
        n_scraps = len({e.scrap_id for e in edges})
        self.exact = self.slack == 0 and req.fabric_count_min is None and req.fabric_count_max is None \
            and not req.required_scrap_ids \
            and n_scraps * ((req.target_in + req.threshold_in) * k + 1) <= _TRACE_CELLS_MAX
        # per edge, as arrays for the knapsack (edges_of lists a scrap's edges together, so a mask keeps groups)
        self.length = np.array([e.length for e in edges])
        self.thickness = np.array([e.thickness for e in edges])
        self.units = np.maximum(1, np.round(self.length * k)).astype(np.int64)
        ids = [e.scrap_id for e in edges]
        self.scrap = np.unique(ids, return_inverse=True)[1].astype(np.int64)
        self._cands: dict[int, np.ndarray] = {}

    def candidate_mask(self, i: int) -> np.ndarray:
        """Edges that may join branch i's thinnest edge: thicker ones (ties: later ones), of other scraps."""
        if i not in self._cands:
            tau = self.thickness[i]
            later = np.arange(len(self.edges)) > i
            self._cands[i] = (self.scrap != self.scrap[i]) & (
                (self.thickness > tau + LENGTH_EPS_IN) | ((np.abs(self.thickness - tau) <= LENGTH_EPS_IN) & later))
        return self._cands[i]

    def _thickness_allowed(self, tau: float) -> bool:
        req = self.req
        return not ((req.thickness_min_in is not None and tau < req.thickness_min_in - LENGTH_EPS_IN)
                    or (req.thickness_max_in is not None and tau > req.thickness_max_in + LENGTH_EPS_IN))

    def _free_mask(self, part: _Part) -> tuple[np.ndarray, list[Edge]]:
        # sorted: a frozenset's order follows the process's string hashing, and the order of the forced edges
        # (the model's rows, the sums' rounding) picked between equal options: the block changed run to run
        forced = [self.by_name[n] for n in sorted(part.fixed_in)]
        free = self.candidate_mask(part.branch).copy()
        for n in part.fixed_out:
            free[self.index[n]] = False
        for e in forced:
            free &= self.scrap != self.scrap[self.index[e.name]]
        return free, forced

    def cover(self, part: _Part, trace: bool = False) -> tuple[float, list[Edge] | None]:
        """Least objective of the part by the multiple-choice knapsack (:func:`.knapsack.least_cost_cover`) at
        1/200 in, and with ``trace`` every edge of a strip reaching it (the branch's thinnest edge, those forced
        in, those chosen).

        With the thickness t = τ fixed, the MIP's objective is Σ_j ℓ_j (τ_j − τ) x_j + τ (S − L), S the strip
        length: a multiple-choice knapsack (at most one edge per scrap). Off the 1/200-inch grid the window is
        widened by ``slack`` units and the overhang charged only beyond it, so the value relaxes the MIP and
        bounds it from below; on grid data (100 px/in images) it is the part's optimum.
        """
        i = part.branch
        tau = float(self.thickness[i])
        if not self._thickness_allowed(tau):
            return math.inf, None
        free, forced = self._free_mask(part)
        offset = sum(e.length * (e.thickness - tau) for e in forced)
        need = self.req.target_in - self.edges[i].length - sum(e.length for e in forced)
        k, slack = _DP_UNITS_PER_IN, self.slack
        lo = math.floor(need * k + ON_GRID_EPS) - slack
        hi = math.ceil((need + self.req.threshold_in) * k - ON_GRID_EPS) + slack
        strip = [self.edges[i], *forced]
        if lo <= 0 and not part.one_more:  # already long enough: adding pieces only lengthens the overhang
            return (offset + tau * max(0.0, -need - slack / k), strip) if hi >= 0 else (math.inf, None)
        # every edge is at least one unit long, so "at least one edge" is "a sum of at least one unit"
        start = max(lo, 1 if part.one_more else 0)
        if hi < start:
            return math.inf, None
        idx = np.flatnonzero(free)
        groups = self.scrap[idx]
        starts = np.flatnonzero(np.r_[True, groups[1:] != groups[:-1], True]).astype(np.int64)
        costs = self.length[idx] * (self.thickness[idx] - tau)
        overhang = tau * np.maximum(0.0, np.arange(start, hi + 1) / k - need - slack / k)
        value, chosen = least_cost_cover(self.units[idx], costs, starts, start, hi, overhang, trace)
        if not math.isfinite(value):
            return math.inf, None
        return offset + float(value), (strip + [self.edges[idx[j]] for j in chosen if j >= 0] if trace else None)

    def bound(self, part: _Part) -> float:
        """Lower bound of the part's objective (:meth:`cover`)."""
        return self.cover(part)[0]

    def solve_exact(self, part: _Part) -> tuple[float, list[Edge]] | None:
        """The part's optimum and its strip (``exact`` parts only), or None if it has none."""
        value, strip = self.cover(part, trace=True)
        return None if strip is None else (value, strip)

    def model(self, part: _Part, bound: float) -> tuple[pulp.LpProblem, dict[str, pulp.LpVariable]] | None:
        """The part's MIP, for parts the DP does not solve exactly (off-grid lengths, count or required-scrap
        rows)."""
        free_mask, forced = self._free_mask(part)
        free = [self.edges[int(j)] for j in np.flatnonzero(free_mask)]
        if self.slack == 0 and bound < math.inf:
            # the bound is then the part's optimum, and as every term of the objective is ≥ 0, no edge costing
            # more than it alone can be in that optimum: leaving those out makes most solves a few milliseconds
            tau = self.edges[part.branch].thickness
            base = sum(e.length * (e.thickness - tau) for e in forced)
            free = [e for e in free if base + e.length * (e.thickness - tau) <= bound + BOUND_SLACK_IN2]
        return _sub_model(part.branch, self.edges, self.req, forced=forced, free=free, one_more=part.one_more)


def _children(part: _Part, picked: Sequence[str]) -> list[_Part]:
    """Split the part, minus its solution ``picked``, into disjoint parts (Lawler–Murty): for each picked
    edge r, the earlier ones forced in and r forced out; and one part with all of them plus at least one
    more edge. Fixings keep the LP as tight as the original, unlike a no-good row."""
    out, forced = [], set(part.fixed_in)
    for name in picked:
        if name in part.fixed_in:
            continue
        # the parent's "one more edge" still binds only while nothing new is forced in
        still_one_more = part.one_more and not (forced - part.fixed_in)
        out.append(_Part(part.branch, frozenset(forced), part.fixed_out | {name}, still_one_more))
        forced.add(name)
    out.append(_Part(part.branch, frozenset(forced), part.fixed_out, True))
    return out


#: near misses are looked for among strips of at most this many pieces (more pieces: one of them is not needed)
NEAR_MISS_PIECES = 3


def near_misses(edges: Sequence[Edge], target_in: float, threshold_in: float,
                names: dict[str, str] | None = None) -> NoOptionAdvice:
    """The strips nearest to fitting a side when none does.

    The strips of up to NEAR_MISS_PIECES distinct scraps nearest to ``[target_in, target_in + threshold_in]`` by
    finished length: the longest one short of it and the shortest one past it, found by enumeration (a quilter's "no
    option" has few scraps that fit at all), and the trim allowance that admits the one past it.

    Parameters
    ----------
    edges : sequence of Edge
        The usable edges (:func:`edges_of`).
    target_in, threshold_in : float
        The side's finished length and how much longer a strip may be, inches.
    names : dict of str to str or None
        Scrap names by id, for the message.

    Returns
    -------
    NoOptionAdvice
    """
    by_scrap: dict[str, list[float]] = {}
    for e in edges:
        by_scrap.setdefault(e.scrap_id, []).append(e.length)
    ids = sorted(by_scrap)
    # the longest scraps matter most for both misses; enumeration of triples is kept to a few thousand sums
    ids = sorted(ids, key=lambda i: -max(by_scrap[i]))[:40]
    best_short: tuple[float, tuple[str, ...]] | None = None
    best_over: tuple[float, tuple[str, ...]] | None = None
    top = target_in + threshold_in + LENGTH_EPS_IN
    for k in range(1, NEAR_MISS_PIECES + 1):
        for combo in itertools.combinations(ids, k):
            for lengths in itertools.product(*(sorted(set(by_scrap[i])) for i in combo)):
                total = sum(lengths)
                if total < target_in - LENGTH_EPS_IN:
                    if best_short is None or total > best_short[0] + LENGTH_TIE_IN:
                        best_short = (total, combo)
                elif total > top:
                    # a piece that could be dropped with the strip still past the side is never sewn
                    if total - min(lengths) >= target_in - LENGTH_EPS_IN:
                        continue
                    if best_over is None or total < best_over[0] - LENGTH_TIE_IN:
                        best_over = (total, combo)
    name = (names or {}).get
    short = NearMiss(best_short[1], round(best_short[0], 6), round(target_in - best_short[0], 6)) if best_short \
        else None
    over = NearMiss(best_over[1], round(best_over[0], 6), round(best_over[0] - target_in, 6)) if best_over else None
    suggested = None
    if over is not None:
        eighths = math.ceil(over.by_in * 8 - ON_GRID_EPS) / 8
        suggested = eighths if eighths <= MAX_THRESHOLD_IN else None

    def said(m: NearMiss) -> str:
        return " + ".join(name(i) or i for i in m.scrap_ids) + f" ({fine_in(m.length_in, target_in)})"

    parts = [f"No strip fits the {fraction_in(target_in)} side within the {fraction_in(threshold_in)} trim allowance"]
    near = []
    if short is not None:
        near.append(f"{said(short)} is {fine_in(short.by_in, 0)} short")
    if over is not None:  # rounded up to the 1/8 inch, as the trim allowance it needs
        near.append(f"{said(over)} is {fraction_in(math.ceil(over.by_in * 8 - ON_GRID_EPS) / 8)} over")
    message = parts[0] + (": the nearest, " + "; ".join(near) if near else "") + "."
    if suggested is not None:
        message += f" A trim allowance of {fraction_in(suggested)} gives a strip."
    elif over is not None:
        message += " Even the nearest strip past the side is more than 6\" over: choose another block or add scraps."
    else:
        message += " Add longer scraps or choose another block."
    return NoOptionAdvice(target_in, threshold_in, short, over, suggested, message)


def strip_options(scraps: Sequence[Scrap], req: OptionRequest,
                  on_option: Callable[[StripOption], None] | None = None) -> OptionResult:
    """Up to ``req.max_options`` distinct options within ``req.time_budget_s``, best objective first.

    The MIP is split by which edge sets the thickness (branch i: m_i = 1, :func:`_sub_model`), and each branch's
    space is partitioned further after every solution taken from it (:func:`_children`). Parts wait in one
    best-first heap keyed by a lower bound (:meth:`_Branches.bound`); a part is solved with HiGHS only when its
    bound is the least, so the options come out as the true top-k of the MIP objective, each distinct from all
    others, when the budget allows.

    Parameters
    ----------
    scraps : sequence of Scrap
        The pieces available (sizes in inches).
    req : OptionRequest
        The side (target length, trim allowance, seam allowance, inches), the thickness and fabric-count limits,
        the scraps required, and the budget (options, seconds, solves).
    on_option : callable or None
        Called with each option as it is found (best first), so a caller can show the list growing while the
        search goes on.

    Returns
    -------
    OptionResult
        The options, whether the budget ran out, the seconds taken, the solver's name, notes, and when nothing fits
        the advice of :func:`near_misses`.
    """
    _load_kernel()
    started = time.monotonic()
    deadline = started + req.time_budget_s
    edges = edges_of(scraps, req.seam_allowance_in)
    if not edges or req.target_in <= 0:
        return OptionResult([], 0, False, 0.0, "none", ["no scrap has a usable finished size"])
    reach = sum(max(e.length for e in es) for _, es in itertools.groupby(edges, key=lambda e: e.scrap_id))
    if reach < req.target_in - LENGTH_EPS_IN:
        return OptionResult([], 0, False, time.monotonic() - started, "none",
                            [f"all scraps together reach {fine_in(reach, req.target_in)}, short of the "
                             f"{fraction_in(req.target_in)} side"])
    branches = _Branches(edges, req)
    name = solver(1.0).name
    ticket = itertools.count()
    # entries: (value, 0, _, part, edges) a solved option; (value, 1, _, part, None) a part to solve,
    # value a lower bound of everything in it
    heap: list[tuple[float, int, int, _Part, list[Edge] | None]] = []
    budget_exhausted = False
    def push(part: _Part, floor: float = -math.inf) -> None:
        """Queue a part: solved at once when the DP is exact (its bound is its optimum, and its traced choices a
        solution), else with its bound, to be solved as a MIP when it comes first."""
        nonlocal budget_exhausted
        if branches.exact:
            # no MIP here (``max_solves`` counts MIP solves); the work is a knapsack per part, a few hundred per
            # request, and the time budget only a ceiling — past it, no more sub-parts (every branch is solved,
            # so the best option of each thickness is always there)
            if (part.fixed_in or part.fixed_out or part.one_more) and time.monotonic() > deadline:
                budget_exhausted = True
                return
            solved = branches.solve_exact(part)
            if solved is not None:
                heapq.heappush(heap, (round(max(floor, solved[0]), 9), 0, next(ticket), part, solved[1]))
            return
        bound = max(floor, branches.bound(part))
        if bound < math.inf:
            heapq.heappush(heap, (bound, 1, next(ticket), part, None))

    for i in range(len(edges)):
        push(_Part(i))
    options: list[StripOption] = []
    found = 0
    solves = unsolved = 0

    def hand_out(chosen: list[Edge], value: float) -> None:
        nonlocal found
        found += 1
        option = _option(chosen, req, value)
        if option is not None:
            options.append(option)
            if on_option is not None:
                on_option(option)

    while heap and len(options) < req.max_options:
        value, kind, _, part, chosen = heapq.heappop(heap)
        if kind == 0:
            hand_out(chosen, value)  # type: ignore[arg-type]
            for child in _children(part, [e.name for e in chosen[1:]]):  # type: ignore[index]
                push(child, value)
            continue
        if time.monotonic() > deadline or (req.max_solves is not None and solves >= req.max_solves):
            budget_exhausted = True
            break
        sub = branches.model(part, value)
        if sub is None:
            continue
        prob, x = sub
        solves += 1
        status = pulp.LpStatus[prob.solve(solver(deadline - time.monotonic()))]
        if status != "Optimal":
            if time.monotonic() > deadline:
                budget_exhausted = True
                break
            # "Infeasible" is an answer; anything else is the solver not answering (HiGHS refused every solve
            # once: the search then said "no strip fits" with numbers, which was not true)
            unsolved += status != "Infeasible"
            continue
        fixed = [edges[part.branch]] + [branches.by_name[n] for n in sorted(part.fixed_in)]
        picked = fixed + [branches.by_name[n] for n, v in x.items() if (v.value() or 0) > 0.5]
        heapq.heappush(heap, (round(pulp.value(prob.objective), 9), 0, next(ticket), part, picked))
    # after the budget, options already solved are still handed out, best first
    while budget_exhausted and heap and len(options) < req.max_options:
        value, kind, _, part, chosen = heapq.heappop(heap)
        if kind == 0:
            hand_out(chosen, value)  # type: ignore[arg-type]
    notes = []
    if found > len(options):
        notes.append(f"{found - len(options)} solution(s) left out: a piece in them was not needed to reach the side")
    advice = None
    if unsolved:
        notes.append(f"the solver gave no answer for {unsolved} of {solves} strip models, so strips may be missing "
                     "from this list; ask again")
    if not options and not budget_exhausted and not unsolved:
        # the search is complete and nothing fits: say by how much the nearest strips miss, in numbers
        advice = near_misses(edges, req.target_in, req.threshold_in, {s.id: s.name for s in scraps})
        if _filtered(req):
            advice = replace(advice, message=advice.message + " Or widen the filters set for this side.")
        notes.append(advice.message)
    return OptionResult(options, found, budget_exhausted, time.monotonic() - started, name, notes, advice)


def _filtered(req: OptionRequest) -> bool:
    return (req.thickness_min_in is not None or req.thickness_max_in is not None or req.fabric_count_min is not None
            or req.fabric_count_max is not None or bool(req.required_scrap_ids))
