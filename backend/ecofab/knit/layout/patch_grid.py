"""Each patch of a coarse layout as the grid a knitter works on: quad coordinates (i, j) in the patch's own frame,
the patch's sides (runs of border edges facing one way and one neighbour), and which grid axis wraps round (a tube
patch). The labelling model (``labelling.py``) and the stitch generation (``stitches.py``) both read this.

A patch's frame: every quad edge gets a side label S, E, N or W (0..3) — the quad's edges in the order of its
vertices are S, E, N, W for the first quad of the patch and are carried across edges to the rest (a patch holds no
irregular vertex, so the frame is consistent). Moving across an S edge steps j − 1, E: i + 1, N: j + 1, W: i − 1.
An *orientation* of a patch is the side its rows progress towards (its "up"): rows are the lines of quads across
that axis, the first row on the opposite side. Lengths in cm (the layout's units).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

import numpy as np

__all__ = ["GridError", "ORIENTATIONS", "Orientation", "PatchGrid", "PatchLayout", "Side", "patch_layout"]

#: side labels of a patch's own frame, and the orientations (the side rows progress towards)


class Orientation(IntEnum):
    """A side of a patch's own grid, the way its rows progress (a label): south, east, north, west, counter-clockwise
    from the first row's side; integers 0–3 so that turning is arithmetic modulo 4."""

    S = 0
    E = 1
    N = 2
    W = 3


#: the orientations' names, as the labels document and the answers say them (index = value)
ORIENTATIONS = tuple(o.name for o in Orientation)
_STEP = {0: (0, -1), 1: (1, 0), 2: (0, 1), 3: (-1, 0)}


class GridError(ValueError):
    """A layout whose patches are not quad grids (an irregular vertex inside a patch, a patch wrapping both ways)."""


@dataclass
class PatchGrid:
    """One patch: ``quads`` (k,) quad ids, ``ij`` (k, 2) their coordinates, ``rot`` (k,) how each quad's edge 0
    maps to the frame (edge e of quad q has side label ``(e + rot) % 4``); ``periodic``: the axes that wrap
    ("i", "j"), with their period in quads."""

    id: int
    quads: np.ndarray
    ij: np.ndarray
    rot: np.ndarray
    periodic: dict[str, int] = field(default_factory=dict)

    def rows(self, orientation: int) -> np.ndarray:
        """``(k,)`` the row of each quad (0 = first row) when rows progress towards side ``orientation``."""
        i, j = self.ij[:, 0], self.ij[:, 1]
        return {2: j - j.min(), 0: j.max() - j, 1: i - i.min(), 3: i.max() - i}[orientation]

    def columns(self, orientation: int) -> np.ndarray:
        """``(k,)`` each quad's place along its row, counted from the row's right end seen from the front as
        knitting goes (right to left: the knitter's direction on the right side)."""
        i, j = self.ij[:, 0], self.ij[:, 1]
        return {2: i.max() - i, 0: i - i.min(), 1: j - j.min(), 3: j.max() - j}[orientation]

    def height(self, orientation: int) -> int:
        """Rows of quads along ``orientation``."""
        return int(self.rows(orientation).max()) + 1

    def wraps_along_wale(self, orientation: int) -> bool:
        """Whether rows progressing towards ``orientation`` would come back to the first (the wale axis wraps)."""
        return ("j" if orientation in (0, 2) else "i") in self.periodic

    def courses_closed(self, orientation: int) -> bool:
        """Whether each row is a closed round (the course axis wraps: a tube knit in the round)."""
        return ("i" if orientation in (0, 2) else "j") in self.periodic


@dataclass
class Side:
    """A run of border edges of ``patch`` with one side label facing one neighbour (``other``: a patch id, or None
    on the mesh boundary). ``edges``: ``[(quad, local edge, quad of the other patch or -1, its local edge)]``;
    an interior side appears once per patch, ``twin`` is the other's id for the same edges."""

    id: int
    patch: int
    label: int
    other: int | None
    edges: list[tuple[int, int, int, int]]
    length_cm: float
    twin: int | None = None


@dataclass
class PatchLayout:
    """The patch grids and sides of one coarse layout; ``V`` (n, 3) cm and ``Q`` (q, 4) the quad mesh."""

    V: np.ndarray
    Q: np.ndarray
    grids: list[PatchGrid]
    sides: list[Side]
    owner: np.ndarray  # (q,) patch of each quad

    def edge_length(self, q: int, e: int) -> float:
        a, b = self.Q[q][e], self.Q[q][(e + 1) % 4]
        return float(np.linalg.norm(self.V[a] - self.V[b]))

    def label_of(self, q: int, e: int) -> int:
        g = self.grids[int(self.owner[q])]
        k = int(np.searchsorted(g.quads, q))
        return int((e + g.rot[k]) % 4)

    def interior_pairs(self) -> list[tuple[Side, Side]]:
        """Each interior side once, with its twin."""
        return [(s, self.sides[s.twin]) for s in self.sides if s.twin is not None and s.id < s.twin]


def _edge_map(Q: np.ndarray) -> dict[tuple[int, int], tuple[int, int]]:
    """Directed edge (a, b) → (quad, local edge)."""
    out = {}
    for q, quad in enumerate(Q):
        for e in range(4):
            out[(int(quad[e]), int(quad[(e + 1) % 4]))] = (q, e)
    return out


def patch_layout(quad_mesh: dict[str, Any], coarse_mesh: dict[str, Any]) -> PatchLayout:
    """The patch grids of a layout (the ``quad_mesh`` and ``coarse_mesh`` of a grid-map result).

    Raises :class:`GridError` when a patch is not a grid (its frame disagrees with itself across an edge)."""
    V = np.asarray(quad_mesh["vertices"], dtype=float)
    Q = np.asarray(quad_mesh["quads"], dtype=int)
    emap = _edge_map(Q)
    owner = -np.ones(len(Q), dtype=int)
    for p in coarse_mesh["patches"]:
        owner[np.asarray(p["quads"], dtype=int)] = p["id"]
    if (owner < 0).any():
        raise GridError("some quads belong to no patch")
    grids = [_grid(int(p["id"]), np.asarray(sorted(p["quads"]), dtype=int), Q, emap, owner)
             for p in coarse_mesh["patches"]]
    layout = PatchLayout(V, Q, grids, [], owner)
    layout.sides = _sides(layout, emap)
    return layout


def _grid(pid: int, quads: np.ndarray, Q: np.ndarray, emap: dict[tuple[int, int], tuple[int, int]],
          owner: np.ndarray) -> PatchGrid:
    index = {int(q): k for k, q in enumerate(quads)}
    ij = np.zeros((len(quads), 2), dtype=int)
    rot = -np.ones(len(quads), dtype=int)
    rot[0] = 0
    periodic: dict[str, int] = {}
    todo = deque([0])
    while todo:
        k = todo.popleft()
        q = int(quads[k])
        for e in range(4):
            a, b = int(Q[q][e]), int(Q[q][(e + 1) % 4])
            nb = emap.get((b, a))
            if nb is None or owner[nb[0]] != pid:
                continue
            label = (e + rot[k]) % 4
            di, dj = _STEP[int(label)]
            kk = index[nb[0]]
            want_rot = (label + 2 - nb[1]) % 4
            want = ij[k] + (di, dj)
            if rot[kk] < 0:
                rot[kk], ij[kk] = want_rot, want
                todo.append(kk)
            elif rot[kk] != want_rot:
                raise GridError(f"patch {pid} is not a quad grid (its frame turns inside it)")
            else:  # reached again: the same place, or a whole period round a tube
                d = want - ij[kk]
                for axis, delta in (("i", d[0]), ("j", d[1])):
                    if delta:
                        periodic[axis] = abs(int(delta))
    if len(periodic) == 2:
        raise GridError(f"patch {pid} wraps round both ways (a torus): it needs a seam inside it")
    # a tube patch: put its coordinates in one period so rows and columns are counted once
    for axis, period in periodic.items():
        c = 0 if axis == "i" else 1
        ij[:, c] = (ij[:, c] - ij[:, c].min()) % period
    return PatchGrid(pid, quads, ij, rot, periodic)


def _sides(layout: PatchLayout, emap: dict[tuple[int, int], tuple[int, int]]) -> list[Side]:
    """Border edges grouped by (patch, label, neighbour) into runs of consecutive edges."""
    Q, owner = layout.Q, layout.owner
    groups: dict[tuple[int, int, int | None], list[tuple[int, int, int, int]]] = {}
    for g in layout.grids:
        for k, q in enumerate(g.quads):
            for e in range(4):
                a, b = int(Q[q][e]), int(Q[q][(e + 1) % 4])
                nb = emap.get((b, a))
                if nb is not None and owner[nb[0]] == g.id:
                    continue
                other = None if nb is None else int(owner[nb[0]])
                label = int((e + g.rot[k]) % 4)
                groups.setdefault((g.id, label, other), []).append((int(q), e, -1 if nb is None else nb[0],
                                                                    -1 if nb is None else nb[1]))
    sides: list[Side] = []
    for (pid, label, other), edges in sorted(groups.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][2] or -1)):
        for run in _runs(edges, Q):
            length = sum(layout.edge_length(q, e) for q, e, _, _ in run)
            sides.append(Side(len(sides), pid, label, other, run, length))
    # twins: the same edges seen from the other patch
    by_edge = {}
    for s in sides:
        for q, e, _, _ in s.edges:
            by_edge[(q, e)] = s.id
    for s in sides:
        if s.other is not None:
            q2, e2 = s.edges[0][2], s.edges[0][3]
            s.twin = by_edge.get((q2, e2))
    return sides


def _runs(edges: list[tuple[int, int, int, int]], Q: np.ndarray) -> list[list[tuple[int, int, int, int]]]:
    """Split edges into chains of consecutive edges (sharing a vertex), each in walking order."""
    start_of = {int(Q[q][e]): (q, e, q2, e2) for q, e, q2, e2 in edges}
    end_of = {int(Q[q][(e + 1) % 4]) for q, e, _, _ in edges}
    runs, used = [], set()
    heads = [v for v in start_of if v not in end_of] or list(start_of)[:1]
    for head in heads + list(start_of):
        if head in used or head not in start_of:
            continue
        run, v = [], head
        while v in start_of and v not in used:
            used.add(v)
            q, e, q2, e2 = start_of[v]
            run.append((q, e, q2, e2))
            v = int(Q[q][(e + 1) % 4])
        if run:
            runs.append(run)
    return runs
