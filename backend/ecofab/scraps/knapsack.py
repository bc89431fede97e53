"""The multiple-choice knapsack under every strip option, compiled (numba).

With a strip's thickness fixed, choosing its other pieces is a multiple-choice knapsack: at most one edge of each
scrap, their lengths summed into a window, least cost. The search of :mod:`.strip_options` solves one per part of
its solution space (a few hundred per request), so the loop over scraps and lengths runs compiled: the same
dynamic programme in numpy spent most of its time in per-scrap Python overhead (2 ms a solve on 80 scraps).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def least_cost_cover(units: np.ndarray, costs: np.ndarray, group_starts: np.ndarray, start: int, hi: int,
                     overhang_cost: np.ndarray, trace: bool) -> tuple[float, np.ndarray]:
    """Least ``Σ costs[j] + overhang_cost[u − start]`` over choices of at most one edge per group whose lengths
    sum to ``u`` units, ``start ≤ u ≤ hi``.

    Parameters
    ----------
    units : (E,) int64
        Each edge's length in grid units (≥ 1).
    costs : (E,) float64
        Each edge's cost (in² of waste).
    group_starts : (G + 1,) int64
        Edges ``group_starts[g] : group_starts[g + 1]`` belong to group (scrap) g.
    start, hi : int
        The window of sums, in units.
    overhang_cost : (hi − start + 1,) float64
        Cost of ending at each sum of the window.
    trace : bool
        Also return the chosen edges.

    Returns
    -------
    value : float
        The least cost, ``inf`` if no choice reaches the window.
    chosen : (G,) int64
        With ``trace``, the edge index chosen in each group (−1: none); else empty.
    """
    n_groups = group_starts.shape[0] - 1
    best = np.full(hi + 1, np.inf)
    best[0] = 0.0
    pick = np.full((n_groups if trace else 0, hi + 1), -1, dtype=np.int8)  # a scrap has at most two edges
    top = 0  # the longest sum reached so far: nothing beyond it is finite yet
    new = best.copy()
    for g in range(n_groups):
        new[:] = best
        reach = top
        for j in range(group_starts[g], group_starts[g + 1]):
            d = units[j]
            if d > hi:
                continue
            c = costs[j]
            last = min(hi, top + d)
            for u in range(d, last + 1):
                v = best[u - d] + c
                if v < new[u]:
                    new[u] = v
                    if trace:
                        pick[g, u] = j - group_starts[g]
            reach = max(reach, last)
        top = reach
        best[:] = new
    value = np.inf
    at = -1
    for u in range(start, hi + 1):
        v = best[u] + overhang_cost[u - start]
        if v < value:
            value = v
            at = u
    chosen = np.full(n_groups if trace else 0, -1, dtype=np.int64)
    if trace and at >= 0:
        u = at
        for g in range(n_groups - 1, -1, -1):
            j = pick[g, u]
            if j >= 0:
                chosen[g] = group_starts[g] + j
                u -= units[group_starts[g] + j]
    return value, chosen


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernel once: ``make setup`` runs this, so the first strip search of
    a fresh checkout does not wait seconds for the compiler."""
    units = np.array([2, 3], dtype=np.int64)
    costs = np.array([0.5, 0.25])
    least_cost_cover(units, costs, np.array([0, 1, 2], dtype=np.int64), 4, 6, np.zeros(3), True)


if __name__ == "__main__":
    warm_up()
