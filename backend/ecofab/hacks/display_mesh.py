"""Display meshes of primitives and parts, generated from their shape parameters (trimesh; no OpenSCAD), and
the glTF scene of a solved assembly.

A part is drawn as the union of its primitives at their base frames: a rod is a cylinder along its z axis, a
hook a swept wire arc and a ring a torus in their y–z plane (the connector formulas put the wire at
(0, −R·sinθ, −R·cosθ)), a tube an annulus, clips, edges and surfaces boxes, a hemisphere a half sphere.
These stand in for the scanned meshes of the published library, which are not shipped; they are the right
size and in the right place, which is what a user checks a hack against. Millimetres.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import trimesh

from .primitives import Primitive

__all__ = ["mass_properties", "mesh_arrays", "part_mesh", "primitive_mesh", "scene_glb"]

#: segments around a wire or a cylinder, and per 360° along an arc
_AROUND, _ALONG = 12, 48


def _swept_arc(radius: float, wire: float, start_deg: float, end_deg: float) -> trimesh.Trimesh:
    """A wire of radius ``wire`` along an arc of ``radius`` in the y–z plane, angles from −z towards −y (mm).

    A full turn is a closed torus; a partial arc gets flat end caps, so every mesh is watertight (its volume is
    the wire's).
    """
    full = abs(end_deg - start_deg) >= 360 - 1e-9
    n = max(4, int(math.ceil(_ALONG * abs(end_deg - start_deg) / 360)))
    th = np.radians(np.linspace(start_deg, end_deg, n, endpoint=not full))
    ph = np.linspace(0, 2 * np.pi, _AROUND, endpoint=False)
    centre = np.stack([np.zeros_like(th), -radius * np.sin(th), -radius * np.cos(th)], axis=1)
    outward = centre / max(radius, 1e-9)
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
    """The primitive's display mesh in its own (base) frame, mm."""
    s, t = prim.shape, prim.type
    if t == "Rod":
        return trimesh.creation.cylinder(radius=s["radius"], height=max(s["length"], 1e-3), sections=_AROUND * 2)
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
    """A part's display mesh in the part frame: its primitives (``PartSpec.primitives``) at their base frames."""
    meshes = []
    for prim in primitives.values():
        m = primitive_mesh(prim)
        m.apply_transform(prim.base)
        meshes.append(m)
    return trimesh.util.concatenate(meshes)  # type: ignore[return-value]


def mass_properties(primitives: dict[str, Primitive], density: float = 1.0) -> tuple[float, tuple[float, float, float]]:
    """Mass (mm³ × density: the library's unit) and centre of mass (mm, part frame) of the display mesh, for
    a user part that gives neither."""
    mesh = part_mesh(primitives)
    volume = float(sum(abs(m.volume) for m in mesh.split(only_watertight=False))) or float(abs(mesh.volume))
    com = tuple(float(v) for v in mesh.center_mass) if mesh.is_volume else tuple(float(v) for v in mesh.centroid)
    return volume * density, com  # type: ignore[return-value]


def mesh_arrays(mesh: trimesh.Trimesh) -> dict[str, Any]:
    """JSON arrays for a viewer: vertices (n, 3) mm rounded to 0.01, faces (m, 3) indices."""
    return {"vertices": np.round(mesh.vertices, 2).tolist(), "faces": mesh.faces.astype(int).tolist()}


def scene_glb(placed: list[tuple[str, trimesh.Trimesh, np.ndarray]]) -> bytes:
    """A binary glTF of meshes at world poses (name, mesh in its own frame, 4×4 pose); glTF is in metres with
    y up, so the scene is scaled from mm and turned from our z-up frames."""
    scene = trimesh.Scene()
    to_gltf = np.diag([1e-3, 1e-3, 1e-3, 1.0]) @ trimesh.transformations.rotation_matrix(-np.pi / 2, [1, 0, 0])
    for name, mesh, pose in placed:
        scene.add_geometry(mesh, node_name=name, geom_name=name, transform=to_gltf @ pose)
    return scene.export(file_type="glb")
