"""The annotated part library: each part's primitives at their base frames, mass and centre of mass.

Shipped as ``data/parts.json`` (see data/README.md for its source). User-defined parts use the same JSON shape.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from .primitives import Primitive, make_primitive
from .transforms import frame

__all__ = ["PARAMETRIC_PARTS", "PART_GROUPS", "LibraryError", "PartSpec", "load_library", "param_turnbuckle",
           "part_from_dict", "part_group", "resolve_part"]

DATA = Path(__file__).with_name("data") / "parts.json"


class LibraryError(ValueError):
    """A part description that cannot be used (missing fields, unknown primitive types)."""


@dataclass(frozen=True)
class PartSpec:
    """A kind of part: its primitives (by name, base frame set), mesh volume (mm³), weight (g) and COM (mm)."""

    name: str
    primitives: dict[str, Primitive]
    mass: float  # the mesh volume, mm³ (the published library's "mass")
    com: tuple[float, float, float]
    attach_length: float
    pairwise_ranges: dict[tuple[str, str], tuple[float, float]] = field(default_factory=dict)
    #: weight in grams (data/masses.json: solid parts by volume × density, hollow objects by a typical weight)
    mass_g: float = 0.0
    mass_basis: str = ""
    #: a user part's own display mesh: vertices (n, 3) mm and faces (m, 3), in the part frame (None: drawn from
    #: the library's shipped mesh, or from its primitives)
    own_mesh: tuple[np.ndarray, np.ndarray] | None = field(default=None, compare=False, repr=False)

    def primitive(self, name: str) -> Primitive:
        if name not in self.primitives:
            raise KeyError(f"{self.name} has no primitive {name!r}; it has {', '.join(self.primitives)}")
        return self.primitives[name]


def part_from_dict(d: Mapping[str, Any]) -> PartSpec:
    """A part from its JSON description (the library's own shape, data/parts.json).

    Parameters
    ----------
    d : mapping
        ``name``, ``prims`` (each with ``var``, ``type``, ``params``, ``pos`` mm, ``rot`` degrees), and optionally
        ``mass_mm3``, ``com`` (mm), ``attach_length`` (mm), ``density`` (g/cm³), ``mass_g``, ``mesh``,
        ``pairwise_ranges``.

    Returns
    -------
    PartSpec
        Mass and centre of mass default to the display mesh's, the weight to the volume at the density.

    Raises
    ------
    LibraryError
        What is missing or wrong, naming the part.
    """
    try:
        name = str(d["name"])
        prims = {}
        for p in d["prims"]:
            prims[p["var"]] = make_primitive(p["type"], p["params"], name=p["var"], base=frame(p["pos"], p["rot"]),
                                             is_open=p.get("is_open"), is_open_for_connect=p.get("is_open_for_connect"),
                                             ranges=p.get("ranges"), phi_ranges=p.get("phi_ranges"))
    except (KeyError, TypeError) as exc:
        raise LibraryError(f"part description is missing {exc}") from None
    except ValueError as exc:  # a PrimitiveError, or shape parameters that are not JSON
        raise LibraryError(f"part {d.get('name', '?')}: {exc}") from None
    names = list(prims)
    ranges: dict[tuple[str, str], tuple[float, float]] = {}
    # the published tables key pairs by global primitive ids; within a part they come in declaration order
    pairs = [(names[i], names[j]) for i in range(len(names)) for j in range(i + 1, len(names))]
    for (a, b), value in zip(pairs, (d.get("pairwise_ranges") or {}).values(), strict=False):
        ranges[(a, b)] = (float(value[0]), float(value[1]))
    if not prims:
        raise LibraryError(f"part {name} has no primitives: list at least one under \"prims\"")
    try:
        density = float(d.get("density", 1.0))  # g/cm³
        given = None if d.get("mass_g") is None else float(d["mass_g"])
    except (TypeError, ValueError):
        raise LibraryError(f"part {name}: density (g/cm³) and mass_g (grams) are numbers") from None
    if "mass_mm3" in d:
        mass = float(d["mass_mm3"])
        com = tuple(float(v) for v in d.get("com", (0.0, 0.0, 0.0)))
    else:  # a user part without a recorded volume: its display mesh's
        from .display_mesh import mass_properties

        mass, com = mass_properties(prims, 1.0)
        com = tuple(float(v) for v in d.get("com", com))
    known = _masses().get(name)
    if given is not None:
        grams, basis = given, "given"
    elif known is not None:
        grams, basis = float(known["grams"]), str(known["basis"])
    else:
        grams, basis = mass * density / 1000.0, f"volume at {density:g} g/cm³"
    if not (grams >= 0 and grams < 1e9):
        raise LibraryError(f"part {name}: mass_g must be a weight in grams (0 or more), not {grams!r}")
    own = None if d.get("mesh") is None else own_mesh_from_dict(name, d["mesh"])
    return PartSpec(name, prims, mass, com, float(d.get("attach_length", 0.0)), ranges,  # type: ignore[arg-type]
                    grams, basis, own)


def own_mesh_from_dict(name: str, mesh: Any) -> tuple[np.ndarray, np.ndarray]:
    """A user part's ``"mesh": {"vertices": [[x, y, z], …] (mm), "faces": [[i, j, k], …]}``, checked: finite
    coordinates, indices in range, at most MAX_OWN_MESH_VERTICES / MAX_OWN_MESH_FACES (POST
    /api/hacks/object-meshes makes one from a mesh file)."""
    from .limits import MAX_OWN_MESH_FACES, MAX_OWN_MESH_VERTICES

    if not isinstance(mesh, dict) or not isinstance(mesh.get("vertices"), list) or not isinstance(mesh.get("faces"),
                                                                                                list):
        raise LibraryError(f"part {name}: mesh is {{\"vertices\": [[x, y, z], …], \"faces\": [[i, j, k], …]}}")
    nv, nf = len(mesh["vertices"]), len(mesh["faces"])
    if nv > MAX_OWN_MESH_VERTICES or nf > MAX_OWN_MESH_FACES:
        raise LibraryError(f"part {name}: its mesh has {nv} vertices and {nf} faces; at most "
                           f"{MAX_OWN_MESH_VERTICES} and {MAX_OWN_MESH_FACES} (POST /api/hacks/object-meshes "
                           "simplifies a mesh file to that)")
    try:
        v = np.asarray(mesh["vertices"], dtype=np.float64).reshape(nv, 3)
        f = np.asarray(mesh["faces"], dtype=np.int64).reshape(nf, 3)
    except (TypeError, ValueError, OverflowError):
        raise LibraryError(f"part {name}: mesh vertices are [x, y, z] numbers (mm) and faces [i, j, k] "
                           "vertex indices") from None
    if nf == 0 or not np.isfinite(v).all() or np.abs(v).max(initial=0.0) > 1e5:
        raise LibraryError(f"part {name}: its mesh needs faces and finite coordinates within 100 m (mm)")
    if f.min() < 0 or f.max() >= nv:
        raise LibraryError(f"part {name}: a mesh face names vertex {int(f.max() if f.max() >= nv else f.min())}; "
                           f"vertices are numbered 0–{nv - 1}")
    return v, f


@lru_cache(maxsize=1)
def _masses() -> dict[str, dict[str, Any]]:
    return json.loads(DATA.with_name("masses.json").read_text())["parts"]


@lru_cache(maxsize=1)
def _raw() -> list[dict[str, Any]]:
    return json.loads(DATA.read_text())


@lru_cache(maxsize=1)
def _shipped() -> dict[str, PartSpec]:
    return {d["name"]: part_from_dict(d) for d in _raw()}


def load_library(user_parts: Sequence[Mapping[str, Any]] | None = None) -> dict[str, PartSpec]:
    """Every shipped part by class name (Hanger, DoubleHook, …), plus the user's own parts.

    Parameters
    ----------
    user_parts : sequence of mapping or None
        JSON descriptions in the library's shape (:func:`part_from_dict`).

    Returns
    -------
    dict of str to PartSpec

    Raises
    ------
    LibraryError
        A user part whose name a program cannot call or that a shipped part has, or that is not a valid part.
    """
    lib = dict(_shipped())
    for i, d in enumerate(user_parts or []):
        name = d.get("name") if isinstance(d, dict) else None
        if not isinstance(name, str) or not name.isidentifier():
            raise LibraryError(f"user part {i + 1}: \"name\" must be a name a program can call (letters, digits, _)")
        if name in lib or name in PARAMETRIC_PARTS:
            raise LibraryError(f"user part {name}: the library already has a part of that name; choose another")
        lib[name] = part_from_dict(d)
    return lib


def param_turnbuckle(extended_length: float) -> PartSpec:
    """An M4 turnbuckle opened to ``extended_length``: a hook at each end, the second one can tilt.

    Geometry from the published parametric part (reference fabhacks.md, "Parametric parts"): hooks of arc radius
    5.75 mm, arc 220°, wire 1.5 mm at (±2, ±(43.5 + e/2), 0) turned [175, 90, 0] and [−5, 90, 0]. Mass and centre
    of mass as recorded for the generated mesh (1 700 mm³, at the middle); the hook-to-hook distance range is the
    recorded one shifted with the extension (81.9 + e … 95.5 + e mm).

    Parameters
    ----------
    extended_length : float
        mm, 0–80.

    Returns
    -------
    PartSpec

    Raises
    ------
    LibraryError
        Outside 0–80 mm.
    """
    e = float(extended_length)
    if not 0.0 <= e <= 80.0:
        raise LibraryError(f"ParamTurnbuckle: extended_length {e:g} mm is outside 0–80 mm (an M4 turnbuckle)")
    half = 43.5 + e / 2
    hook = {"arc_radius": 5.75, "arc_angle": 220, "thickness": 1.5}
    return part_from_dict({
        # steel, 7.85 g/cm³ (data/masses.json)
        "name": "ParamTurnbuckle", "mass_mm3": 1699.8, "mass_g": round(1699.8 * 7.85 / 1000, 1),
        "com": [0.0, 0.0, 0.0], "attach_length": half + 8.0,
        "prims": [
            {"var": "hook1", "type": "Hook", "params": hook, "pos": [2.0, half, 0.0], "rot": [175.0, 90.0, 0.0],
             "is_open": True, "is_open_for_connect": True, "ranges": [0, 220]},
            {"var": "hook2", "type": "HookFlex", "params": hook, "pos": [-2.0, -half, 0.0], "rot": [-5.0, 90.0, 0.0],
             "is_open": True, "is_open_for_connect": True, "ranges": [0, 220], "phi_ranges": [45, 135]}],
        "pairwise_ranges": {"hook1-hook2": [81.9 + e, 95.5 + e]}})


#: parts built from parameters: FabHaL ``ParamTurnbuckle({"extended_length": 25})``; name → (builder, defaults)
PARAMETRIC_PARTS: dict[str, tuple[Any, dict[str, float]]] = {
    "ParamTurnbuckle": (param_turnbuckle, {"extended_length": 40.0}),
}


def resolve_part(library: dict[str, PartSpec], kind: str, params: dict[str, Any] | None = None) -> PartSpec:
    """The spec of a part as a program names it: a library part, or a parametric part with its parameters.

    Parameters
    ----------
    library : dict of str to PartSpec
    kind : str
        The class a program calls ("DoubleHook", "ParamTurnbuckle").
    params : dict or None
        A parametric part's parameters (mm).

    Returns
    -------
    PartSpec

    Raises
    ------
    LibraryError
        An unknown part or parameter, or a parameter that is not a number.
    """
    if kind in PARAMETRIC_PARTS:
        build, defaults = PARAMETRIC_PARTS[kind]
        given = dict(params or {})
        unknown = set(given) - set(defaults)
        if unknown:
            raise LibraryError(f"{kind} has no parameter {', '.join(sorted(unknown))}; it takes "
                               f"{', '.join(defaults)}")
        values = {**defaults, **given}
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values.values()):
            raise LibraryError(f"{kind}: parameters are numbers (mm)")
        return build(**values)
    if kind not in library:
        raise LibraryError(f"{kind!r} is not a part of the library")
    return library[kind]


#: how the library is browsed: each shipped part in one group. Environments are what a hack starts from (a room,
#: a car's seats, a closet); targets are the things a hack holds. Assigned by hand from each object's use in
#: the published gallery (seed 4.2.5, Table A.5), not guessed from names.
PART_GROUPS: dict[str, tuple[str, ...]] = {
    "hooks": ("CeilingHook", "DoubleHook", "DoubleHookMedium", "FabricHanger", "Hanger", "HookEyeConnector",
              "HookEyeLeft", "HookEyeLeftS", "HookEyeRight", "Tack", "Turnbuckle", "WallHook"),
    "rods": ("BroomRod", "FlagRod", "LongTensionRod", "ShowerCurtainRod"),
    "rings": ("CurtainRing", "HulaHoop", "ObstacleRingL", "ObstacleRingM", "RingL", "RingLink", "RingM", "RingS",
              "RingXS", "SodaCanTab"),
    "clips": ("BinderClip", "ClothesClip", "PlasticClip"),
    "baskets": ("Basket", "BasketBase", "BasketHandle", "HandleBasket", "OpenHandleBasket", "RoundHandleBasket",
                "TwoholeBasket"),
    "environments": ("BackSeats", "BirdFeederEnv", "CarSeat", "ClosetRods", "ReadingRoom", "SmallBirdFeederEnv",
                     "TowelHangingEnv"),
    "targets": ("BirdFeeder", "Board", "Cable", "ClipLight", "DiaperCaddy", "Mug", "PaperTowelRoll", "Pen", "Phone",
                "SoapBottle", "Toothbrush"),
}
_GROUP_OF = {name: group for group, names in PART_GROUPS.items() for name in names}


def part_group(name: str) -> str:
    """The library group of a part by name.

    Parameters
    ----------
    name : str

    Returns
    -------
    str
        Hooks, rods, rings, clips, baskets, environments, targets; parametric turnbuckles are hooks, user parts
        "my objects".
    """
    if name.startswith("ParamTurnbuckle"):
        return "hooks"
    return _GROUP_OF.get(name, "my objects")
