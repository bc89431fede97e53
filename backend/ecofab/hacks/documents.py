"""The JSON documents FabHacks' core makes and reads, typed: a library part's primitives and display mesh, a
program's JSON form (parts, environments, starts, connections, target, diagnostics), a search's variants and
the user's own parts. ``schemas.py`` declares the same shapes for the REST answers and the OpenAPI document;
these are what the views hold (``views.py``). Lengths mm, angles degrees, masses g.
"""

from __future__ import annotations

from typing import NotRequired, TypedDict

__all__ = ["BindingValue", "ConnectionDoc", "EnvironmentDoc", "MeshDoc", "PlacedRefDoc",
           "PrimitiveDoc", "ProgramPartDoc", "UserMeshDoc", "UserPartDoc", "UserPrimitiveDoc",
           "VariantDoc"]

#: a program family's free name's value: a number (a turnbuckle's extension) or a part class name (a ring size)
BindingValue = float | str


class DofDoc(TypedDict):
    name: str
    lo: float
    hi: float
    default: float
    kind: str
    spacing: bool


class PrimitiveDoc(TypedDict):
    """A primitive of a part as the library lists it: kind, shape (mm), base frame (4×4), connection DoFs."""

    type: str
    name: str
    shape: dict[str, float]
    is_open: bool
    is_open_for_connect: bool
    base: list[list[float]]
    dofs: list[DofDoc]


class MeshDoc(TypedDict):
    """A display mesh as JSON arrays: vertices (n, 3) mm, faces (m, 3) vertex indices."""

    vertices: list[list[float]]
    faces: list[list[int]]


class ProgramPartDoc(TypedDict):
    """A part of the program: a library part (``type``, its class) or a lone primitive (its ``shape``)."""

    id: str
    type: NotRequired[str]
    primitive: NotRequired[str]
    shape: NotRequired[dict[str, float]]


class EnvironmentDoc(TypedDict):
    """A named group of fixed parts (``members``: member name → part id)."""

    id: str
    members: dict[str, str]


class FrameDoc(TypedDict):
    pos: list[float]
    rot: list[float]


class PlacedRefDoc(TypedDict):
    """A start or the target: the primitive or part it names, its world frame, and its program line."""

    ref: str
    frame: FrameDoc | None
    line: int | None
    col: int | None


class ConnectionDoc(TypedDict):
    """A connection of the program: its two ends (part.primitive), alignment, whether fixed, whether it closes a loop,
    and its line.
    """

    a: str
    b: str
    alignment: str
    is_fixed: bool
    closes_cycle: bool
    line: int | None
    col: int | None


class VariantDoc(TypedDict):
    """One variant of a search: its bindings and verdict; the figures only for a variant that was solved."""

    parameters: dict[str, BindingValue]
    success: bool
    message: str
    designed_error_mm: NotRequired[float]
    designed_error_deg: NotRequired[float]
    verdict: NotRequired[str]
    target_error_mm: NotRequired[float]
    target_error_deg: NotRequired[float]
    max_residual_mm: NotRequired[float]
    fell_off: NotRequired[list[str]]
    parts: NotRequired[int]
    dofs: NotRequired[int]
    seconds: NotRequired[float]


class UserPrimitiveDoc(TypedDict):
    """One primitive of a user's part, at its base frame in the part frame."""

    var: str
    type: str
    #: shape parameters, mm (JSON text in the shipped library's file)
    params: dict[str, float] | str
    pos: list[float]
    rot: list[float]
    is_open: NotRequired[bool | None]
    is_open_for_connect: NotRequired[bool | None]
    ranges: NotRequired[list[float] | None]
    phi_ranges: NotRequired[list[float] | None]


class UserMeshDoc(TypedDict):
    """A user part's own display mesh (POST /api/hacks/object-meshes makes one from a mesh file)."""

    vertices: list[list[float]]
    faces: list[list[int]]


class UserPartDoc(TypedDict):
    """A user's own part in the library's JSON shape (data/parts.json)."""

    name: str
    prims: list[UserPrimitiveDoc]
    mass_mm3: NotRequired[float]
    com: NotRequired[list[float]]
    attach_length: NotRequired[float]
    density: NotRequired[float]
    mass_g: NotRequired[float | None]
    mesh: NotRequired[UserMeshDoc | None]
    pairwise_ranges: NotRequired[dict[str, list[float]] | None]
