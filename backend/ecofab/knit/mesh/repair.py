"""Repair of messy meshes (scans): non-manifold edges, vertices where pieces touch, inconsistent winding, small
loose pieces and holes, done by MeshFix (M. Attene, through ``pymeshfix``), and said in words.

MeshFix is written for scans of closed objects: left alone it closes every boundary. A garment is open on
purpose (a hat's brim, a sleeve's ends), so here it fills only the holes that are small against the surface, and
those the repair itself opened (where it cut a non-manifold edge apart); every other opening is capped for the
fill and uncapped after it, and the notes say which holes were filled and which were kept.

Arrays in, arrays out: V is (n, 3) float in centimetres, F is (m, 3) int, counter-clockwise seen from outside.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..tolerances import NORM_FLOOR, SAME_VERTEX
from .surface import MeshError, Surface, _with_topology

__all__ = ["MIN_KEPT_AREA_FRACTION", "SMALL_HOLE_AREA_FRACTION", "Defects", "defects", "holes_to_fill",
           "repair_mesh"]

#: a hole is filled when the disc its rim would bound (perimeter² / 4π) is under this share of the surface's area:
#: the Stanford bunny's largest scan hole is 1.7 %, the leg openings of the pants fixture 8 %, a sleeve's end 12 %,
#: a hat's brim 50 %
SMALL_HOLE_AREA_FRACTION = 0.05
#: a repair that keeps less than this share of the surface's area is refused: it threw away part of what the user
#: meant (a fin of three faces on one edge becomes one face; two sleeves touching at a point become one)
MIN_KEPT_AREA_FRACTION = 0.9
#: a rim the repair opened (cut apart at a non-manifold edge) is one of which fewer than this share of the edges
#: were boundary edges of the upload; it is filled whatever its size, as the upload had surface there
OPENED_BY_REPAIR = 0.5
#: a scan's spikes and folds: interior vertices where the surface turns by more than this (angle defect, radians).
#: The cross field turns by the defect over a vertex's few edges and cannot tell a turn of more than π/4 across one
#: edge from its opposite: past this it has singularities nobody asked for (the bunny's folds: up to 230°). A
#: cube's corner is exactly π/2 and is kept; so is the bunny's pointed ear tip (60°), which π/4 smoothed 5 mm away
SPIKE_DEFECT = np.pi / 2
#: how far apart (share of the mean edge length) the two sides of a split vertex are moved: well above the 1e-6 cm
#: to which stored meshes are rounded, well below anything a stitch sees
SEPARATE = 1e-3
#: smoothing rounds at most (each: 5 Laplacian steps on the spikes' two-ring)
SPIKE_ROUNDS = 10


@dataclass(frozen=True)
class Defects:
    """What makes a mesh unusable as a surface, counted before it is repaired.

    Attributes
    ----------
    non_manifold_edges : int
        Edges with more than two faces.
    pinched_vertices : int
        Vertices, not on a non-manifold edge, whose faces make more than one fan (two openings or two sheets
        touching at one point).
    misoriented_edges : int
        Edges whose two faces traverse them the same way (the faces disagree about which side is out).
    """

    non_manifold_edges: int
    pinched_vertices: int
    misoriented_edges: int

    def __bool__(self) -> bool:
        return bool(self.non_manifold_edges or self.pinched_vertices or self.misoriented_edges)


def _area(V: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Per-face area (m,), cm²."""
    return 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)


def _head(h: np.ndarray) -> np.ndarray:
    """The corner at the head of halfedge ``h`` (3f+i runs from corner 3f+i to corner 3f+(i+1)%3)."""
    return 3 * (h // 3) + (h % 3 + 1) % 3


def defects(V: np.ndarray, F: np.ndarray) -> Defects:
    """Count the topological defects of a triangle soup.

    Parameters
    ----------
    V : (n, 3) float
        Vertex positions, cm.
    F : (m, 3) int
        Triangles, indices into ``V``.

    Returns
    -------
    Defects
        The counts; false when the mesh is an oriented manifold (with or without boundary).
    """
    half = np.stack([F, np.roll(F, -1, axis=1)], axis=2).reshape(-1, 2)  # halfedge 3f+i: F[f,i] → F[f,i+1]
    edges, inverse, counts = np.unique(np.sort(half, axis=1), axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    forward = half[:, 0] < half[:, 1]
    per_way = np.zeros((len(edges), 2), dtype=int)
    np.add.at(per_way, (inverse, (~forward).astype(int)), 1)
    two = counts == 2
    misoriented = int((two & (per_way.max(axis=1) == 2)).sum())
    bad_edge = counts > 2
    # fans: corners (f, v) joined across each two-faced edge at both its ends; a vertex whose corners fall into
    # more than one group is pinched
    n_half = len(half)
    order = np.argsort(inverse, kind="stable")
    first = np.searchsorted(inverse[order], np.arange(len(edges)))
    h1 = order[first[two]]
    h2 = order[first[two] + 1]
    same_dir = half[h1, 0] == half[h2, 0]
    # h1 runs a→b in its face; h2 runs b→a (or a→b if misoriented): pair the corners that sit on the same vertex
    a1, b1 = h1, _head(h1)
    a2 = np.where(same_dir, h2, _head(h2))
    b2 = np.where(same_dir, _head(h2), h2)
    links = coo_matrix((np.ones(2 * len(h1)), (np.r_[a1, b1], np.r_[a2, b2])), shape=(n_half, n_half))
    _, group = connected_components(links, directed=False)
    pairs = np.unique(F.ravel().astype(np.int64) * n_half + group)  # (vertex, fan) as one number
    fans = np.bincount(pairs // n_half, minlength=len(V))
    on_bad_edge = np.zeros(len(V), dtype=bool)
    on_bad_edge[edges[bad_edge].ravel()] = True
    return Defects(int(bad_edge.sum()), int(((fans > 1) & ~on_bad_edge).sum()), misoriented)


def _loop_lengths(surface: Surface) -> np.ndarray:
    """Perimeter (cm) of each boundary loop, (k,)."""
    return np.array([float(np.linalg.norm(surface.V[np.roll(loop, -1)] - surface.V[loop], axis=1).sum())
                     for loop in surface.boundary_loops])


def _is_small(perimeter: np.ndarray, area: float) -> np.ndarray:
    return perimeter**2 / (4 * np.pi) < SMALL_HOLE_AREA_FRACTION * area


def holes_to_fill(surface: Surface) -> list[int]:
    """The boundary loops of a clean surface that are holes, not openings: small against the surface.

    Parameters
    ----------
    surface : Surface
        An edge-manifold, oriented surface.

    Returns
    -------
    list of int
        Indices into ``surface.boundary_loops`` of the loops whose disc (perimeter² / 4π, cm²) is under
        ``SMALL_HOLE_AREA_FRACTION`` of the surface's area.
    """
    if not surface.boundary_loops:
        return []
    small = _is_small(_loop_lengths(surface), float(_area(surface.V, surface.F).sum()))
    return [int(k) for k in np.flatnonzero(small)]


def _count(n: int, one: str, many: str | None = None) -> str:
    return f"{n} {one if n == 1 else (many or one + 's')}"


def _rounded_cm(x: float) -> str:
    return f"{x:.2g}" if x < 1 else f"{x:.1f}"


def repair_mesh(V: np.ndarray, F: np.ndarray, name: str, cause: MeshError | None = None) -> Surface:
    """Repair a mesh with MeshFix and return it as a surface, with notes saying what was changed.

    MeshFix cuts non-manifold edges apart, splits vertices where pieces touch and makes the winding agree on
    loading; then the smaller loose pieces are removed, and the holes that are small (or that the cuts opened)
    are filled, the other openings kept open. A scan that comes out closed is also cleaned of self-intersections
    by MeshFix; spikes the cross field cannot follow are smoothed (trimesh's Laplacian, locally), and the two
    sides of a split vertex moved a hair apart. The winding that most of the upload's faces had is kept.

    Parameters
    ----------
    V : (n, 3) float
        Vertex positions, cm, finite; coincident vertices already merged.
    F : (m, 3) int
        Triangles, none degenerate or repeated.
    name : str
        The file name, for messages.
    cause : MeshError, optional
        Why the mesh could not be used as it is; its message (and where) is what a refusal says.

    Returns
    -------
    Surface
        One edge-manifold, oriented piece; ``notes`` say what was repaired, in words.

    Raises
    ------
    MeshError
        When the repair cannot help: it would keep less than ``MIN_KEPT_AREA_FRACTION`` of the area, or its
        result is still not a surface.
    """
    import pymeshfix  # imported when a mesh needs it: a C++ extension that clean meshes never load

    found = defects(V, F)
    area0 = float(_area(V, F).sum())
    why = str(cause) if cause is not None else f"{name}: the mesh"
    where = cause.where if cause is not None else []
    try:
        tin = pymeshfix.PyTMesh()
        tin.set_quiet(1)
        tin.load_array(np.ascontiguousarray(V, dtype=np.float64), np.ascontiguousarray(F, dtype=np.int32))
        faces_loaded = tin.n_faces
        dropped_pieces = int(tin.remove_smallest_components())
        V1, F1 = (np.asarray(a) for a in tin.return_arrays())
    except Exception as exc:  # noqa: BLE001 - a compiled library: any failure is "repair cannot help"
        raise MeshError(f"{why} (and the automatic repair failed: {exc})", where) from None
    F1 = F1.astype(np.int64)
    kept_area = float(_area(V1, F1).sum()) if len(F1) else 0.0
    if kept_area < MIN_KEPT_AREA_FRACTION * area0:
        raise MeshError(f"{why}. Repairing it automatically would keep only {kept_area / area0:.0%} of the surface "
                        f"(it falls apart into {dropped_pieces + 1} pieces there), so it is refused: fix it in a mesh "
                        "editor", where)
    try:
        opened = _with_topology(V1, F1, name, [])
    except MeshError as exc:
        raise MeshError(f"{why} (the automatic repair left: {exc})", where) from None
    perimeter = _loop_lengths(opened)
    small = _is_small(perimeter, kept_area) if len(perimeter) else np.zeros(0, dtype=bool)
    repair_opened = (_boundary_share(V, F, opened) < OPENED_BY_REPAIR if len(perimeter)
                     else np.zeros(0, dtype=bool))
    fill = small | repair_opened
    keep = [opened.boundary_loops[k] for k in np.flatnonzero(~fill)]
    # a scan that comes out closed (the upload had defects, no opening is kept) is also cleaned of
    # self-intersections and degenerate faces, and MeshFix re-stitches there what the cuts left coincident. Not an
    # open one: its openings' caps would overlap it (a flat sheet's cap is the sheet) and the clean-up removes
    # everything that overlaps. A clean mesh with a small hole only gets the hole filled
    clean = bool(found) and not keep
    try:
        V2, F2 = _fill_and_clean(V1, F1, keep, fill=bool(fill.any()), clean=clean)
    except Exception as exc:  # noqa: BLE001 - as above
        raise MeshError(f"{why} (and the automatic repair failed: {exc})", where) from None
    rebuilt = len(_face_keys(V, V1, F1) - _face_keys(V, V2, F2)) if clean else 0
    V2, smoothed, moved = _smooth_spikes(V2, F2)
    V2 = _separate_coincident(V2, F2)
    F2, turned = _wound_as_upload(V, F, V2, F2)
    notes = _notes(found, faces_loaded, len(F1), dropped_pieces, area0, kept_area, perimeter, fill, repair_opened)
    if rebuilt:
        notes.append(f"rebuilt {_count(rebuilt, 'face')} where the surface crossed itself, folded or had slivers")
    if smoothed:
        notes.append(f"smoothed {_count(smoothed, 'spike')} (points where the surface turned sharper than "
                     f"{np.degrees(SPIKE_DEFECT):.0f}°, which a stitch grid cannot follow; moved by up to "
                     f"{_rounded_cm(moved)} cm)")
    if turned:
        notes.append(f"turned {_count(turned, 'face')} whose winding disagreed with the faces round it")
    try:
        out = _with_topology(V2, F2, name, notes)
    except MeshError as exc:
        raise MeshError(f"{why} (the automatic repair left: {exc})", where) from None
    if len(out.boundary_loops) != len(keep):
        raise MeshError(f"{why} (the automatic repair could not fill its holes and keep its openings)", where)
    if len(np.unique(V2.round(6), axis=0)) < len(V2):
        # stored meshes are read back through the clean-up, which merges coincident vertices: they would make the
        # defect again
        raise MeshError(f"{why} (the automatic repair left parts of the surface touching)", where)
    return out


def _to_upload(V: np.ndarray, V2: np.ndarray, size: float | None = None) -> np.ndarray:
    """For each vertex of ``V2`` (n2, 3) the vertex of ``V`` at the same place, −1 for none. MeshFix renumbers
    vertices, and its clean-up rounds coordinates (by about 1e-7 of the mesh's size): "the same" is within
    1e-6 of the mesh's size (``size``, cm; by default ``V``'s)."""
    from scipy.spatial import cKDTree

    size = size or float(np.ptp(V, axis=0).max()) or 1.0
    dist, index = cKDTree(V).query(V2, distance_upper_bound=SAME_VERTEX * size)
    return np.where(np.isfinite(dist), index, -1).astype(np.int64)


def _boundary_share(V: np.ndarray, F: np.ndarray, surface: Surface) -> np.ndarray:
    """For each boundary loop of ``surface`` (the repaired mesh) the share of its edges that were boundary edges
    (one face) of the upload (V, F), (k,)."""
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    uniq, counts = np.unique(e, axis=0, return_counts=True)
    was = {(int(a), int(b)) for a, b in uniq[counts == 1]}
    old = _to_upload(V, surface.V)
    out = []
    for loop in surface.boundary_loops:
        a, b = old[loop], old[np.roll(loop, -1)]
        out.append(np.mean([(min(x, y), max(x, y)) in was for x, y in zip(a.tolist(), b.tolist(), strict=True)]))
    return np.array(out, dtype=float)


def _fill_and_clean(V: np.ndarray, F: np.ndarray, keep: list[np.ndarray], fill: bool,
                    clean: bool) -> tuple[np.ndarray, np.ndarray]:
    """MeshFix's hole filling (refined, faired patches) and clean-up (self-intersections, degenerate faces) on the
    mesh, with the loops in ``keep`` left open: each is capped by a fan to its centroid first (MeshFix closes every
    boundary it sees) and the cap removed after."""
    import pymeshfix

    if not fill and not clean:
        return V, F
    caps = np.array([V[loop].mean(axis=0) for loop in keep]).reshape(-1, 3)
    cap_faces = []
    for k, loop in enumerate(keep):
        c = len(V) + k
        # the surface's face traverses each boundary edge a → b (interior on the left): the cap's runs b → a
        cap_faces += [(int(b), int(a), c) for a, b in zip(loop, np.roll(loop, -1), strict=True)]
    Vc = np.vstack([V, caps])
    Fc = np.vstack([F, np.array(cap_faces, dtype=np.int64).reshape(-1, 3)])
    tin = pymeshfix.PyTMesh()
    tin.set_quiet(1)
    tin.load_array(np.ascontiguousarray(Vc, dtype=np.float64), np.ascontiguousarray(Fc, dtype=np.int32))
    if fill:
        tin.fill_small_boundaries(nbe=0, refine=True)
    if clean:
        tin.clean(max_iters=10, inner_loops=3)
    V2, F2 = (np.asarray(a) for a in tin.return_arrays())
    F2 = F2.astype(np.int64)
    if len(caps):
        is_cap = _to_upload(caps, V2, size=float(np.ptp(V, axis=0).max())) >= 0
        F2 = F2[~is_cap[F2].any(axis=1)]
    used = np.zeros(len(V2), dtype=bool)
    used[F2.ravel()] = True
    renumber = np.cumsum(used) - 1
    return V2[used], renumber[F2]


def _separate_coincident(V: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Vertices at the same place (the two sides of a vertex or edge that MeshFix split) each moved by
    ``SEPARATE`` of the mean edge length towards the middle of its own faces: stored meshes are read back through
    the clean-up, which merges coincident vertices and would make the defect again. Positions (n, 3), cm."""
    size = float(np.ptp(V, axis=0).max()) or 1.0
    _, group, count = np.unique((V / size).round(9), axis=0, return_inverse=True, return_counts=True)
    twins = np.flatnonzero(count[group.ravel()] > 1)
    if not len(twins):
        return V
    edge = np.linalg.norm(V[F[:, 1]] - V[F[:, 0]], axis=1).mean()
    centre = V[F].mean(axis=1)
    towards = np.zeros_like(V)
    np.add.at(towards, F.ravel(), np.repeat(centre, 3, axis=0))
    towards /= np.maximum(np.bincount(F.ravel(), minlength=len(V)), 1)[:, None]
    out = V.copy()
    d = towards[twins] - V[twins]
    out[twins] += SEPARATE * edge * d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), NORM_FLOOR)
    return out


def _face_keys(V: np.ndarray, V2: np.ndarray, F2: np.ndarray) -> set[tuple[int, ...]]:
    """The faces of (V2, F2) that are faces on vertices of ``V``, as sorted triples of ``V``'s vertex ids."""
    G = _to_upload(V, V2)[F2]
    return {tuple(sorted(g)) for g in G[(G >= 0).all(axis=1)].tolist()}


def _angle_defect(V: np.ndarray, F: np.ndarray) -> np.ndarray:
    """|2π − Σ corner angles| per vertex (n,), radians; the boundary's vertices get 0 (their defect is a rim's
    turn, not a spike)."""
    total = np.zeros(len(V))
    for i in range(3):
        p, q, r = V[F[:, i]], V[F[:, (i + 1) % 3]], V[F[:, (i + 2) % 3]]
        u, w = q - p, r - p
        np.add.at(total, F[:, i], np.arctan2(np.linalg.norm(np.cross(u, w), axis=1), (u * w).sum(axis=1)))
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    uniq, counts = np.unique(e, axis=0, return_counts=True)
    out = np.abs(2 * np.pi - total)
    out[uniq[counts == 1].ravel()] = 0.0
    return out


def _smooth_spikes(V: np.ndarray, F: np.ndarray, rounds: int = SPIKE_ROUNDS) -> tuple[np.ndarray, int, float]:
    """Scan spikes and folds (interior vertices whose angle defect exceeds ``SPIKE_DEFECT``) smoothed away:
    their two-ring relaxed by trimesh's Laplacian filter, every other vertex pinned. Returns the new positions
    (n, 3) cm, how many spikes there were, and the largest move (cm)."""
    import trimesh
    from trimesh.smoothing import filter_laplacian, laplacian_calculation

    first = np.flatnonzero(_angle_defect(V, F) > SPIKE_DEFECT)
    if not len(first):
        return V, 0, 0.0
    out = V.copy()
    for _ in range(rounds):
        spikes = np.flatnonzero(_angle_defect(out, F) > SPIKE_DEFECT)
        if not len(spikes):
            break
        ring = spikes
        for _ in range(2):
            ring = np.unique(F[np.isin(F, ring).any(axis=1)])
        mesh = trimesh.Trimesh(out, F, process=False)
        free = np.zeros(len(V), dtype=bool)
        free[ring] = True
        operator = laplacian_calculation(mesh, pinned_vertices=np.flatnonzero(~free))
        filter_laplacian(mesh, lamb=0.5, iterations=5, volume_constraint=False, laplacian_operator=operator)
        out = np.asarray(mesh.vertices, dtype=float).copy()
    return out, len(first), float(np.linalg.norm(out - V, axis=1).max())


def _cyclic(F: np.ndarray) -> np.ndarray:
    """Each triangle's corners rotated so that the smallest comes first (orientation kept), (m, 3)."""
    k = F.argmin(axis=1)
    return np.stack([F[np.arange(len(F)), (k + i) % 3] for i in range(3)], axis=1)


def _matched(V: np.ndarray, F: np.ndarray, V2: np.ndarray, F2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each repaired face that is an upload face, whether its winding agrees with the upload's: (agree,
    disagree) boolean masks over ``F2``."""
    G = _to_upload(V, V2)[F2]
    known = (G >= 0).all(axis=1)
    upload = {tuple(sorted(f)): tuple(f) for f in _cyclic(F).tolist()}
    agree = np.zeros(len(F2), dtype=bool)
    disagree = np.zeros(len(F2), dtype=bool)
    for f, g in zip(np.flatnonzero(known), _cyclic(G[known]).tolist(), strict=True):
        same = upload.get(tuple(sorted(g)))
        if same is not None:
            agree[f], disagree[f] = same == tuple(g), same != tuple(g)
    return agree, disagree


def _wound_as_upload(V: np.ndarray, F: np.ndarray, V2: np.ndarray, F2: np.ndarray) -> tuple[np.ndarray, int]:
    """``F2`` wound as most of the upload's faces were (MeshFix makes the winding agree, but may pick the other
    side), and how many upload faces it turned."""
    agree, disagree = (int(x.sum()) for x in _matched(V, F, V2, F2))
    return (F2[:, ::-1].copy(), agree) if disagree > agree else (F2, disagree)


def _notes(found: Defects, faces_loaded: int, faces_kept: int, dropped_pieces: int, area0: float, kept_area: float,
           perimeter: np.ndarray, fill: np.ndarray, repair_opened: np.ndarray) -> list[str]:
    """What the repair changed, in words."""
    notes = []
    if found.non_manifold_edges:
        notes.append(f"cut {_count(found.non_manifold_edges, 'non-manifold edge')} (more than two faces on one edge) "
                     "apart")
    if found.pinched_vertices:
        notes.append(f"split {_count(found.pinched_vertices, 'vertex', 'vertices')} where two parts of the surface "
                     "touched at a point")
    if dropped_pieces:
        notes.append(f"removed {_count(dropped_pieces, 'small loose piece')} ({faces_loaded - faces_kept} faces, "
                     f"{(area0 - kept_area) / area0:.1%} of the area)")
    if fill.any():
        filled = perimeter[fill]
        by_repair = int((fill & repair_opened & ~_is_small(perimeter, kept_area)).sum())
        notes.append(f"filled {_count(int(fill.sum()), 'hole')} (the largest "
                     f"{_rounded_cm(float(filled.max()))} cm round"
                     + (f"; {by_repair} of them opened by the repair" if by_repair else "") + ")")
    if (~fill).any():
        kept = np.sort(perimeter[~fill])[::-1]
        notes.append(f"kept {_count(len(kept), 'opening')} open "
                     f"({', '.join(_rounded_cm(float(p)) for p in kept[:4])} cm round): only holes small against "
                     f"the surface (a disc under {SMALL_HOLE_AREA_FRACTION:.0%} of its area) are filled")
    return notes
