"""Display meshes of primitives and parts, generated from their shape parameters (trimesh; no OpenSCAD), and
the glTF scene of a solved assembly.

A part is drawn as the union of its primitives at their base frames: a rod is a cylinder along its z axis, a
hook a swept wire arc and a ring a torus in their y–z plane (the connector formulas put the wire at
(0, −R·sinθ, −R·cosθ)), a tube an annulus, clips, edges and surfaces boxes, a hemisphere a half sphere.
These stand in for the scanned meshes of the published library, which are not shipped; they are the right
size and in the right place, which is what a user checks a hack against. Millimetres.
"""

from __future__ import annotations

import functools
import io
import math
from pathlib import Path

import numpy as np
import trimesh

from .documents import MeshDoc
from .primitives import Primitive
from .tolerances import ARC_FULL_CIRCLE_EPS_DEG, MIN_CYLINDER_MM, NONZERO_DIVISOR

#: glTF is in metres, the library in millimetres
M_PER_MM = 1e-3

__all__ = ["ObjectMeshError", "display_mesh", "has_shipped_mesh", "mass_properties", "mesh_arrays", "part_mesh",
           "primitive_mesh", "scene_glb", "shipped_mesh", "simplified_object_mesh"]

#: the published parts' own meshes, decimated (ecofab.hacks.build_meshes; merlinyx/fabhacks, MIT)
SHIPPED_MESHES = Path(__file__).with_name("data") / "display_meshes.npz"


@functools.cache
def _shipped_arrays() -> dict[str, np.ndarray]:
    with np.load(SHIPPED_MESHES) as z:
        return {k: z[k] for k in z.files}


def has_shipped_mesh(part: str) -> bool:
    """Whether the real object's mesh of a library part is shipped.

    Parameters
    ----------
    part : str
        A library part's name.

    Returns
    -------
    bool
    """
    return f"{part}.vertices" in _shipped_arrays()


def shipped_mesh(part: str) -> trimesh.Trimesh | None:
    """The real object's mesh of a library part.

    Parameters
    ----------
    part : str
        A library part's name.

    Returns
    -------
    trimesh.Trimesh or None
        The mesh in mm, part frame; None for parts without one (user parts, parametric parts).
    """
    arrays = _shipped_arrays()
    if f"{part}.vertices" not in arrays:
        return None
    return trimesh.Trimesh(arrays[f"{part}.vertices"].astype(np.float64), arrays[f"{part}.faces"].astype(np.int64),
                           process=False)


def display_mesh(part: str | None, primitives: dict[str, Primitive],
                 own: tuple[np.ndarray, np.ndarray] | None = None) -> trimesh.Trimesh:
    """What a part looks like.

    A user part's own mesh, else the real object's mesh where the library ships one, else its primitives.

    Parameters
    ----------
    part : str or None
        The library part's name (None: none shipped).
    primitives : dict of str to Primitive
        Its primitives at their base frames (``PartSpec.primitives``).
    own : tuple of ((n, 3) float ndarray, (m, 3) int ndarray) or None
        A user part's own mesh (``PartSpec.own_mesh``): vertices, mm, and faces.

    Returns
    -------
    trimesh.Trimesh
        In mm, part frame.
    """
    if own is not None:
        return trimesh.Trimesh(own[0], own[1], process=False)
    mesh = shipped_mesh(part) if part else None
    return mesh if mesh is not None else part_mesh(primitives)


class ObjectMeshError(ValueError):
    """A mesh file that cannot be one of the user's own objects (unreadable, empty, too large)."""


def simplified_object_mesh(data: bytes, file_type: str, mm_per_unit: float,
                           max_faces: int | None = None) -> tuple[np.ndarray, np.ndarray, int]:
    """An uploaded mesh of the user's own object as a display mesh of at most ``max_faces`` triangles.

    Parameters
    ----------
    data : the file's bytes (OBJ, STL or PLY)
    file_type : ``"obj"``, ``"stl"`` or ``"ply"``
    mm_per_unit : what one unit of the file is in millimetres (a mesh file carries no unit)
    max_faces : default ``limits.MAX_OWN_MESH_FACES``

    Returns
    -------
    vertices : (n, 3) float, mm, the file's own axes (the frame its primitives are tagged in)
    faces : (m, 3) int, m ≤ max_faces
    faces_read : the triangles the file had
    """
    from .limits import MAX_OWN_MESH_FACES, OWN_MESH_READ_FACES

    max_faces = MAX_OWN_MESH_FACES if max_faces is None else max_faces
    try:
        mesh = trimesh.load(io.BytesIO(data), file_type=file_type, force="mesh", process=False)
    except Exception as exc:  # noqa: BLE001 — trimesh's readers raise anything from a malformed file
        raise ObjectMeshError(f"it could not be read as {file_type.upper()}: {str(exc)[:160]}") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ObjectMeshError("it has no triangles")
    faces_read = len(mesh.faces)
    if faces_read > OWN_MESH_READ_FACES:
        raise ObjectMeshError(f"it has {faces_read} triangles; at most {OWN_MESH_READ_FACES} are read")
    v = np.asarray(mesh.vertices, dtype=np.float64) * mm_per_unit
    if not np.isfinite(v).all() or np.abs(v).max() > 1e5:
        raise ObjectMeshError("its coordinates are not finite or lie beyond 100 m; check the unit")
    # only now merged (an STL repeats each corner per face), once the coordinates are known to be sane
    merged = trimesh.Trimesh(v, np.asarray(mesh.faces, dtype=np.int64), process=True)
    v, f = np.asarray(merged.vertices, dtype=np.float64), np.asarray(merged.faces, dtype=np.int64)
    if len(f) == 0:
        raise ObjectMeshError("it has no triangles with three distinct corners")
    if len(f) > max_faces:
        # quadric edge collapse (fast-simplification, the same as the shipped meshes were decimated with)
        import fast_simplification

        v, f = fast_simplification.simplify(v.astype(np.float32), f.astype(np.int32),
                                            target_reduction=1.0 - max_faces / len(f))
        v, f = np.asarray(v, dtype=np.float64), np.asarray(f, dtype=np.int64)
        if len(f) > max_faces:  # the collapse stops a little short now and then: drop the smallest faces
            area = np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)
            f = f[np.sort(np.argsort(-area)[:max_faces])]
    used = np.unique(f)  # vertices no face uses are left out, and the faces renumbered
    remap = np.full(len(v), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    return np.round(v[used], 2), remap[f], faces_read

#: segments around a wire or a cylinder, and per 360° along an arc
_AROUND, _ALONG = 12, 48


def _swept_arc(radius: float, wire: float, start_deg: float, end_deg: float) -> trimesh.Trimesh:
    """A wire of radius ``wire`` along an arc of ``radius`` in the y–z plane, angles from −z towards −y (mm).

    A full turn is a closed torus; a partial arc gets flat end caps, so every mesh is watertight (its volume is
    the wire's).
    """
    full = abs(end_deg - start_deg) >= 360 - ARC_FULL_CIRCLE_EPS_DEG
    n = max(4, int(math.ceil(_ALONG * abs(end_deg - start_deg) / 360)))
    th = np.radians(np.linspace(start_deg, end_deg, n, endpoint=not full))
    ph = np.linspace(0, 2 * np.pi, _AROUND, endpoint=False)
    centre = np.stack([np.zeros_like(th), -radius * np.sin(th), -radius * np.cos(th)], axis=1)
    outward = centre / max(radius, NONZERO_DIVISOR)
    x_axis = np.array([1.0, 0.0, 0.0])
    ring = (np.cos(ph)[None, :, None] * outward[:, None, :] + np.sin(ph)[None, :, None] * x_axis)
    verts = (centre[:, None, :] + wire * ring).reshape(-1, 3)
    rows = n if full else n - 1
    faces = []
    for i in range(rows):
        i2 = (i + 1) % n
        for j in range(_AROUND):
            j2 = (j + 1) % _AROUND
            a, b, c, d = i * _AROUND + j, i * _AROUND + j2, i2 * _AROUND + j2, i2 * _AROUND + j
            faces += [(a, b, c), (a, c, d)]
    verts_list = [verts]
    if not full:  # caps: a fan around each end centre
        base = len(verts)
        verts_list.append(centre[[0, -1]])
        for end, centre_idx, flip in ((0, base, True), (n - 1, base + 1, False)):
            for j in range(_AROUND):
                a, b = end * _AROUND + j, end * _AROUND + (j + 1) % _AROUND
                faces.append((centre_idx, b, a) if flip else (centre_idx, a, b))
    mesh = trimesh.Trimesh(np.vstack(verts_list), np.array(faces), process=True)
    if mesh.volume < 0:
        mesh.invert()
    return mesh


def primitive_mesh(prim: Primitive) -> trimesh.Trimesh:
    """The display mesh of one primitive, generated from its shape parameters.

    Parameters
    ----------
    prim : Primitive

    Returns
    -------
    trimesh.Trimesh
        In mm, in the primitive's own (base) frame.
    """
    s, t = prim.shape, prim.type
    if t == "Rod":
        return trimesh.creation.cylinder(radius=s["radius"], height=max(s["length"], MIN_CYLINDER_MM),
                                         sections=_AROUND * 2)
    if t == "Hook":
        lo, hi = prim.ranges or (0.0, s["arc_angle"])
        return _swept_arc(s["arc_radius"], s["thickness"], lo, max(hi, lo + 1.0))
    if t == "Ring":
        return _swept_arc(s["arc_radius"], s["thickness"], 0.0, 360.0)
    if t == "Tube":
        r_in = s["inner_radius"]
        return trimesh.creation.annulus(r_min=r_in, r_max=r_in + max(s["thickness"], 0.5), height=s["length"],
                                        sections=_AROUND * 2)
    if t == "Clip":
        return trimesh.creation.box([s["width"], s["dist"] + 2 * max(s["thickness"], 0.5), s["height"]])
    if t == "Edge":
        return trimesh.creation.box([s["length"], s["width"], max(s["height"], 0.5)])
    if t == "Surface":
        box = trimesh.creation.box([s["length"], s["width"], 1.0])
        box.apply_translation([0, 0, -0.5])  # the connector sits on the top face (z = 0)
        return box
    # the lower half, where connectors sit: a quarter circle from the pole to the rim, and the flat top, revolved
    a = np.linspace(-np.pi / 2, 0, 9)
    profile = np.vstack([[0.0, -s["radius"]], np.stack([s["radius"] * np.cos(a[1:]), s["radius"] * np.sin(a[1:])],
                                                      axis=1), [0.0, 0.0]])
    return trimesh.creation.revolve(profile, sections=_AROUND * 2)


def part_mesh(primitives: dict[str, Primitive]) -> trimesh.Trimesh:
    """A part's display mesh drawn from its primitives.

    Parameters
    ----------
    primitives : dict of str to Primitive
        The part's primitives at their base frames (``PartSpec.primitives``).

    Returns
    -------
    trimesh.Trimesh
        In mm, part frame.
    """
    meshes = []
    for prim in primitives.values():
        m = primitive_mesh(prim)
        m.apply_transform(prim.base)
        meshes.append(m)
    return trimesh.util.concatenate(meshes)  # type: ignore[return-value]


def mass_properties(primitives: dict[str, Primitive], density: float = 1.0) -> tuple[float, tuple[float, float, float]]:
    """Mass and centre of mass of the display mesh drawn from the primitives, for a user part that gives neither.

    Parameters
    ----------
    primitives : dict of str to Primitive
        The part's primitives at their base frames.
    density : float
        Multiplies the volume (1: the library's unit, mm³).

    Returns
    -------
    mass : float
        Volume, mm³, times ``density``.
    com : tuple of 3 float
        Centre of mass, mm, part frame.
    """
    mesh = part_mesh(primitives)
    volume = float(sum(abs(m.volume) for m in mesh.split(only_watertight=False))) or float(abs(mesh.volume))
    com = tuple(float(v) for v in mesh.center_mass) if mesh.is_volume else tuple(float(v) for v in mesh.centroid)
    return volume * density, com  # type: ignore[return-value]


def mesh_arrays(mesh: trimesh.Trimesh) -> MeshDoc:
    """A mesh as JSON arrays for a viewer.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        In mm.

    Returns
    -------
    MeshDoc
        ``vertices`` (n, 3) mm rounded to 0.01, ``faces`` (m, 3) vertex indices.
    """
    return {"vertices": np.round(mesh.vertices, 2).tolist(), "faces": mesh.faces.astype(int).tolist()}


def scene_glb(placed: list[tuple[str, trimesh.Trimesh, np.ndarray]]) -> bytes:
    """A binary glTF of meshes at world poses.

    glTF is in metres with y up, so the scene is scaled from mm and turned from our z-up frames.

    Parameters
    ----------
    placed : list of (str, trimesh.Trimesh, (4, 4) float ndarray)
        Each mesh's name, the mesh in its own frame (mm), and its world pose.

    Returns
    -------
    bytes
        The ``.glb`` file.
    """
    scene = trimesh.Scene()
    to_gltf = np.diag([M_PER_MM, M_PER_MM, M_PER_MM, 1.0]) @ trimesh.transformations.rotation_matrix(-np.pi / 2,
                                                                                                     [1, 0, 0])
    for name, mesh, pose in placed:
        scene.add_geometry(mesh, node_name=name, geom_name=name, transform=to_gltf @ pose)
    return scene.export(file_type="glb")
