"""The geometric quick reject (seed 4.2.4; reference §7.5): whether a loop can close at all.

Each loop edge closes a cycle through the kinematic tree. Walking the cycle, every part contributes a segment
between the two connectors it uses on the cycle, with a length interval: the library's precomputed
[min, max] distance between two of its primitives, [0, attach length] when it enters and leaves by the same
primitive, and for a fixed environment the distance its connectors can span (from the positions at their
parameter bounds). A polygon with those sides exists only if no side is longer than the sum of the others;
with one variable per side, that is a small linear feasibility problem (HiGHS via SciPy). The published check
skipped the cycle's first and last parts and counted environment spans one way only, and so rejected the
working paper-towel holder; here every part of the cycle is counted.
"""

from __future__ import annotations

import numpy as np

from .kinematics import Kinematics
from .tolerances import REACH_SLACK_MM

__all__ = ["quick_reject", "target_out_of_reach"]


def _tree_path(k: Kinematics, part: str) -> list[tuple[str, str | None, str | None]]:
    """From ``part`` up to its fixed root: (part, primitive it hangs by, primitive of the parent it hangs from)."""
    parent_edge = {e.second[0]: e for e in k.edges if not e.loop}
    out: list[tuple[str, str | None, str | None]] = []
    cur = part
    while cur in parent_edge:
        e = parent_edge[cur]
        out.append((cur, e.second[1], e.first[1]))
        cur = e.first[0]
    out.append((cur, None, None))
    return out


def _span(k: Kinematics, part: str, a: str, b: str) -> tuple[float, float]:
    node = k.nodes[part]
    if node.fixed:  # fixed: how far apart its connectors can be, over their parameter ranges
        def points(name: str) -> list[np.ndarray]:
            prim = node.prims[name]
            dofs = prim.dofs()
            out = []
            for q in (np.array([d.lo for d in dofs]), np.array([d.hi for d in dofs]), prim.default_params()):
                c, _ = prim.connector(q)
                out.append((node.pose @ prim.base @ c)[:3, 3])
            return out
        pa, pb = points(a), points(b)
        dists = [float(np.linalg.norm(p - r)) for p in pa for r in pb]
        if a == b:
            return 0.0, max(dists)
        # the primitives' own extent (a hook's arc, a rod's length) widens the sampled distances
        reach = sum(k_ for k_ in (node.prims[a].critical_dim or 0.0, node.prims[b].critical_dim or 0.0))
        return max(0.0, min(dists) - reach), max(dists) + reach
    if a == b or node.spec is None:
        return 0.0, float(node.spec.attach_length if node.spec else 0.0)
    ranges = node.spec.pairwise_ranges
    lo_hi = ranges.get((a, b)) or ranges.get((b, a))
    if lo_hi is None:
        return 0.0, float(node.spec.attach_length * 2)
    return lo_hi


def quick_reject(k: Kinematics) -> list[str]:
    """The loops of an assembly that cannot close, by the triangle inequality (seed 4.2.4).

    Parameters
    ----------
    k : Kinematics
        The assembly.

    Returns
    -------
    list of str
        One message per loop that cannot close, naming its program line; empty when every loop may close.
    """
    problems = []
    for e in k.edges:
        if not e.loop:
            continue
        pa, pb = _tree_path(k, e.first[0]), _tree_path(k, e.second[0])
        ancestors_b = {p for p, _, _ in pb}
        if not ancestors_b & {p for p, _, _ in pa}:
            # the two sides hang from different fixed parts (two rods on two walls): the cycle closes through
            # the ground, a side as long as the distance between the two fixed connectors
            problems += _through_ground(k, e, pa, pb)
            continue
        # climb from the first part to the common ancestor, then down to the second part
        up = []
        for step in pa:
            up.append(step)
            if step[0] in ancestors_b:
                break
        common = up[-1][0]
        down = []
        for step in pb:
            down.append(step)  # down to and with the common ancestor: the primitive it is held by counts
            if step[0] == common:
                break
        # the primitive each part uses to enter and leave the cycle
        uses: dict[str, list[str]] = {}
        uses.setdefault(e.first[0], []).append(e.first[1])
        uses.setdefault(e.second[0], []).append(e.second[1])
        for path in (up, down):
            for idx, (part, own, _) in enumerate(path):
                if idx == len(path) - 1:
                    continue  # the common ancestor: its own link to its parent is not on the cycle
                if own is not None:
                    uses.setdefault(part, []).append(own)
            for (_, _, parent_prim), (parent, _, _) in zip(path, path[1:], strict=False):
                if parent_prim is not None:
                    uses.setdefault(parent, []).append(parent_prim)
        sides = []
        for part, prims in uses.items():
            a, b = (prims + prims)[:2]
            lo, hi = _span(k, part, a, b)
            sides.append((part, lo - REACH_SLACK_MM, hi + REACH_SLACK_MM))
        n = len(sides)
        if n < 2:
            continue
        # d_i − Σ_{j≠i} d_j ≤ 0 for every i, d_i within its interval
        a_ub = np.ones((n, n)) * -1.0
        np.fill_diagonal(a_ub, 1.0)
        from scipy.optimize import linprog  # lazily: SciPy's optimize costs start-up

        res = linprog(np.ones(n), A_ub=a_ub, b_ub=np.zeros(n), bounds=[(max(lo, 0.0), hi) for _, lo, hi in sides],
                      method="highs")
        if res.status != 0:
            detail = ", ".join(f"{p} {max(lo, 0):.0f}–{hi:.0f} mm" for p, lo, hi in sides)
            problems.append(f"line {e.line}: connect({e.first[0]}.{e.first[1]}, {e.second[0]}.{e.second[1]}) "
                            f"cannot close: no side lengths fit ({detail})")
    return problems


def _fixed_points(k: Kinematics, part: str, prim_name: str) -> list[np.ndarray]:
    """World positions a fixed part's connector takes at its parameters' bounds and default (mm)."""
    node = k.nodes[part]
    prim = node.prims[prim_name]
    dofs = prim.dofs()
    return [(node.pose @ prim.base @ prim.connector(q)[0])[:3, 3]
            for q in (np.array([d.lo for d in dofs]), np.array([d.hi for d in dofs]), prim.default_params())]


def _extent(k: Kinematics, part: str, prim_name: str) -> float:
    """How far a connector can lie from the sampled positions of ``_fixed_points`` (mm): the positions at the
    parameters' bounds already span a rod's, a tube's or an edge's length; an arc (hook, ring) may be met anywhere
    on it, within its radius; a surface anywhere on it."""
    prim = k.nodes[part].prims[prim_name]
    s = prim.shape
    if prim.type in ("Hook", "Ring"):
        return float(s.get("arc_radius", 0.0)) + float(s.get("thickness", 0.0))
    if prim.type == "Surface":
        return float(np.hypot(s.get("width", 0.0), s.get("length", 0.0)))
    return float(s.get("radius", s.get("thickness", 0.0)))


def _through_ground(k: Kinematics, e: object, pa: list[tuple[str, str | None, str | None]],
                    pb: list[tuple[str, str | None, str | None]]) -> list[str]:
    """A loop between chains from two different fixed parts: the chains together must span the distance between
    the two fixed connectors they hang from. Every moving part spans at most its library span between the two
    primitives it uses; the fixed connectors are no nearer than their sampled positions less their extents."""
    reach = 0.0
    ends: list[tuple[str, str]] = []
    for path, own_end in ((pa, e.first), (pb, e.second)):  # type: ignore[attr-defined]
        towards = own_end[1]
        for part, own, parent_prim in path:
            node = k.nodes[part]
            if node.fixed:
                ends.append((part, towards))
                break
            if own is None:
                return []
            reach += _span(k, part, own, towards)[1]
            towards = parent_prim
    if len(ends) != 2 or any(t is None for _, t in ends):
        return []
    (r1, p1), (r2, p2) = ends
    nearest = min(float(np.linalg.norm(a - b)) for a in _fixed_points(k, r1, p1) for b in _fixed_points(k, r2, p2))
    extent = _extent(k, r1, p1) + _extent(k, r2, p2)
    need = nearest - extent
    if need <= reach + REACH_SLACK_MM:
        return []
    return [f"line {e.line}: connect({e.first[0]}.{e.first[1]}, {e.second[0]}.{e.second[1]}) cannot close: "  # type: ignore[attr-defined]
            f"{r1}.{p1} and {r2}.{p2} are at least {need:.0f} mm apart and the parts between them reach at most "
            f"{reach:.0f} mm ({need - reach:.0f} mm short): add parts or longer ones, or bring the two nearer"]


#: how far beyond the chain's longest possible reach a target must be before the solver stops searching for it: the
#: bound is from the library's precomputed spans, so it is given twice over plus a margin, and only a hopeless
#: target (a typo of a coordinate, metres away) skips the search — a near miss is always searched in full
OUT_OF_REACH_FACTOR = 2.0
OUT_OF_REACH_MARGIN_MM = 100.0


def target_out_of_reach(k: Kinematics) -> str | None:
    """Why no pose can bring the end primitive to the target, or None when it may.

    The end part hangs by a chain of parts from a fixed one; each moving part spans at most its library span
    between the primitive it hangs by and the one the next part (or the target) uses, and the fixed part's
    connector is no nearer the target than its sampled positions less the primitive's own extent. When the target
    is further than ``OUT_OF_REACH_FACTOR`` × the summed spans + ``OUT_OF_REACH_MARGIN_MM``, it is out of reach.

    Parameters
    ----------
    k : Kinematics
        The assembly, with its target.

    Returns
    -------
    str or None
        The distances in mm in words; None when it may be reached, or when there is no target or no bound.
    """
    if k.end is None or k.target is None:
        return None
    end_pid, end_prim = k.end
    path = _tree_path(k, end_pid)
    root, _, _ = path[-1]
    if len(path) < 2 or not k.nodes[root].fixed:
        return None
    reach = 0.0
    for i, (part, own, _) in enumerate(path[:-1]):
        if k.nodes[part].fixed or own is None:
            return None
        towards = end_prim if i == 0 else path[i - 1][2]
        if towards is None:
            return None
        reach += _span(k, part, own, towards)[1]
        if i == 0:  # the target is the end primitive's frame, not its connector: its own extent on top
            reach += k.nodes[part].prims[end_prim].critical_dim or 0.0
    hang_from = path[-2][2]
    if hang_from is None:
        return None
    node = k.nodes[root]
    prim = node.prims[hang_from]
    dofs = prim.dofs()
    wanted = k.target[:3, 3]
    nearest = min(float(np.linalg.norm((node.pose @ prim.base @ prim.connector(q)[0])[:3, 3] - wanted))
                  for q in (np.array([d.lo for d in dofs]), np.array([d.hi for d in dofs]), prim.default_params()))
    need = nearest - (prim.critical_dim or 0.0)
    if need <= OUT_OF_REACH_FACTOR * reach + OUT_OF_REACH_MARGIN_MM:
        return None
    return (f"the target is at least {need:.0f} mm from {root}.{hang_from} and the chain of {len(path) - 1} parts "
            f"reaches at most {reach:.0f} mm")
