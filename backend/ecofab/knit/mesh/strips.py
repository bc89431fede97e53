"""Rows and columns of a quad layout (dual strips) and the helix check on them (seed 4.1.5).

A strip is the run of quads crossed going straight through opposite edges; each quad lies on two strips, one per
direction. A row that runs into itself — a quad whose neighbour across a side edge is on the same strip — is a
helix: after going round, the row continues as the next row up, which a machine cannot knit (it has no last
stitch of the round). Each helix is reported with the strip's polyline (quad centres, cm).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Strip", "quad_helices", "strips"]


@dataclass
class Strip:
    """A strip of quads (a row or a column of the grid), closed when it comes back to its first quad."""

    id: int
    quads: list[int]
    closed: bool
    polyline_cm: list[list[float]]

    def suggestion(self, grid_cm: float) -> str:
        return (f"this row runs into itself ({len(self.quads)} quads before it closes): add a seam across it and "
                f"knit that part flat, or try another grid size (now {grid_cm:g} cm) or a direction stroke so "
                "that rows close on themselves")


def _edge_map(Q: np.ndarray) -> dict[tuple[int, int], list[tuple[int, int]]]:
    out: dict[tuple[int, int], list[tuple[int, int]]] = {}
    for q, quad in enumerate(Q):
        for k in range(4):
            a, b = int(quad[k]), int(quad[(k + 1) % 4])
            out.setdefault((min(a, b), max(a, b)), []).append((q, k))
    return out


def _across(Q: np.ndarray, emap: dict[tuple[int, int], list[tuple[int, int]]], q: int,
            k: int) -> tuple[int, int] | None:
    a, b = int(Q[q][k]), int(Q[q][(k + 1) % 4])
    for other in emap[(min(a, b), max(a, b))]:
        if other[0] != q:
            return other
    return None


def strips(V: np.ndarray, Q: np.ndarray) -> tuple[list[Strip], dict[tuple[int, int], int]]:
    """Every strip of the quad mesh, and (quad, axis) → strip id (axis 0: through edges 0 and 2)."""
    emap = _edge_map(Q)
    owner: dict[tuple[int, int], int] = {}
    out: list[Strip] = []
    for q0 in range(len(Q)):
        for axis in (0, 1):
            if (q0, axis) in owner:
                continue
            sid = len(out)
            owner[(q0, axis)] = sid
            forward, closed = [q0], False
            q, entry = q0, axis
            for _ in range(4 * len(Q)):
                nxt = _across(Q, emap, q, (entry + 2) % 4)
                if nxt is None:
                    break
                q, entry = nxt
                if (q, entry % 2) in owner:
                    closed = owner[(q, entry % 2)] == sid and q == q0
                    break
                owner[(q, entry % 2)] = sid
                forward.append(q)
            backward = []
            if not closed:
                q, entry = q0, (axis + 2) % 4
                for _ in range(4 * len(Q)):
                    nxt = _across(Q, emap, q, (entry + 2) % 4)
                    if nxt is None or (nxt[0], nxt[1] % 2) in owner:
                        break
                    q, entry = nxt
                    owner[(q, entry % 2)] = sid
                    backward.append(q)
            quads = backward[::-1] + forward
            centres = V[Q[quads]].mean(axis=1).round(4).tolist()
            out.append(Strip(sid, quads, closed, centres))
    return out, owner


def quad_helices(V: np.ndarray, Q: np.ndarray) -> list[Strip]:
    """Strips that run into themselves (see the module docstring). ``V``: ``(n, 3)`` quad vertices, ``Q``:
    ``(q, 4)`` quads."""
    all_strips, owner = strips(V, Q)
    emap = _edge_map(Q)
    # a valence-2 vertex (a +½ singularity, the end of a line seam) folds strips back on themselves: see
    # _line_seams
    valence = np.zeros(int(Q.max()) + 1 if len(Q) else 0, dtype=int)
    for (a, b) in emap:
        valence[a] += 1
        valence[b] += 1
    sewn = _line_seams(Q, emap, valence)
    spiral = set()
    for (q, axis), sid in owner.items():
        for k in ((axis + 1) % 4, (axis + 3) % 4):  # the side edges of q along this strip
            a, b = int(Q[q][k]), int(Q[q][(k + 1) % 4])
            if valence[a] == 2 or valence[b] == 2 or (min(a, b), max(a, b)) in sewn:
                continue
            nb = _across(Q, emap, q, k)
            if nb is None:
                continue
            d, g = nb
            if owner.get((d, (g + 1) % 2)) == sid:  # the neighbour's strip parallel to this one
                spiral.add(sid)
    return [all_strips[s] for s in sorted(spiral)]


def _line_seams(Q: np.ndarray, emap: dict[tuple[int, int], list[tuple[int, int]]],
                valence: np.ndarray) -> set[tuple[int, int]]:
    """Quad edges on the straight lines through the valence-2 vertices (a C1's +½ singularities): between two of
    them lies the line seam, where the row round it is grafted to itself; beyond each, the line a column folds
    back round the seam's end on. Strips lie side by side across these lines by construction: no spiral (which
    way the wales run there is the labelling's business)."""
    edges_at: dict[int, set[int]] = {}
    for a, b in emap:
        edges_at.setdefault(a, set()).add(b)
        edges_at.setdefault(b, set()).add(a)
    out: set[tuple[int, int]] = set()
    for start in np.flatnonzero(valence == 2):
        for first in edges_at.get(int(start), ()):
            path, u, v = [(int(start), first)], int(start), first
            while valence[v] == 4:
                beside = {w for q, _ in emap[(min(u, v), max(u, v))] for w in Q[q] if w != v}
                ahead = edges_at[v] - beside - {u}
                if len(ahead) != 1:
                    break
                u, v = v, int(next(iter(ahead)))
                path.append((u, v))
            out.update((min(a, b), max(a, b)) for a, b in path)
    return out
