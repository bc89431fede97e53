"""What FabHacks' use cases return: typed views (``schemas.py`` declares and serialises them; the nested JSON
documents are typed in ``documents.py``). Lengths mm, angles degrees, masses g; 4×4 frames as nested lists."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from ..views import View
from .documents import (
    BindingValue,
    ConnectionDoc,
    EnvironmentDoc,
    MeshDoc,
    PlacedRefDoc,
    PrimitiveDoc,
    ProgramPartDoc,
    UserPartDoc,
    VariantDoc,
)
from .fabhal import AssemblyProgram, Diagnostic, Severity
from .library import PartSpec, part_group
from .primitives import Primitive
from .solve import SolveResult

__all__ = ["GalleryView", "HackDesignSummaryView", "HackDesignView", "ObjectMeshView", "PartView", "ProgramCheckView",
           "SearchView", "SolveView"]


@dataclass(frozen=True)
class GalleryView:
    """A program of the published gallery (seed Table A.5), or a program family for search with suggested
    values for its free parameters."""

    name: str
    title: str
    description: str
    program: str
    #: a family's free parameters and the values worth trying (empty for a plain program)
    parameters: dict[str, list[BindingValue]] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True)
class ObjectMeshView:
    """A mesh file of the user's own object made a display mesh: what a part description's ``mesh`` carries."""

    #: (n, 3) mm, in the file's own axes (where its primitives were tagged)
    vertices: list[list[float]]
    #: (m, 3) vertex indices, m ≤ limits.MAX_OWN_MESH_FACES
    faces: list[list[int]]
    #: the triangles the file had before it was simplified
    faces_read: int
    #: the bounding box's size, mm
    size_mm: list[float]

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def primitive_doc(p: Primitive) -> PrimitiveDoc:
    """A library part's primitive as the library lists it: kind, shape (mm), base frame (4×4), connection DoFs."""
    return {"type": p.kind_name, "name": p.name, "shape": dict(p.shape), "is_open": p.is_open,
            "is_open_for_connect": p.is_open_for_connect, "base": p.base.tolist(),
            "dofs": [{"name": d.name, "lo": d.lo, "hi": d.hi, "default": d.default, "kind": d.kind,
                      "spacing": d.spacing} for d in p.dofs()]}


@dataclass(frozen=True)
class PartView:
    """A library part: its primitives (type, shape, base frame, connection DoFs), mass and centre of mass."""

    name: str
    #: where the library lists it: hooks, rods, rings, clips, baskets, environments, targets, my objects
    group: str
    #: the real object's mesh is shipped (else it is drawn from its primitives)
    has_mesh: bool
    mass_mm3: float
    mass_g: float
    mass_basis: str
    com_mm: list[float]
    attach_length_mm: float
    primitives: list[PrimitiveDoc]
    #: its display mesh, for one part asked for by name
    mesh: MeshDoc | None = None

    @classmethod
    def of(cls, spec: PartSpec, has_mesh: bool, mesh: MeshDoc | None = None) -> PartView:
        return cls(name=spec.name, group=part_group(spec.name), has_mesh=has_mesh, mass_mm3=spec.mass,
                   mass_g=spec.mass_g, mass_basis=spec.mass_basis,
                   com_mm=list(spec.com), attach_length_mm=spec.attach_length,
                   primitives=[primitive_doc(p) for p in spec.primitives.values()], mesh=mesh)

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        if out["mesh"] is None:
            del out["mesh"]
        return out


@dataclass
class ProgramCheckView:
    """A parsed, pre-checked program: its parts, environments and connections, and what is wrong with it."""

    ok: bool
    assembly: str
    parts: list[ProgramPartDoc]
    environments: list[EnvironmentDoc]
    starts: list[PlacedRefDoc]
    connections: list[ConnectionDoc]
    end: PlacedRefDoc | None
    diagnostics: list[Diagnostic]
    #: parameters and loops, when the program is well formed
    dofs: int | None = None
    loops: int | None = None

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        for name in ("dofs", "loops"):
            if out[name] is None:
                del out[name]
        return out

    @classmethod
    def of(cls, program: AssemblyProgram) -> ProgramCheckView:
        """A program's JSON form and its diagnostics (the caller adds the kinematic checks')."""
        form = program.to_dict()  # the JSON form fabhal's reader checked
        return cls(ok=program.ok, assembly=form["assembly"], parts=form["parts"], environments=form["environments"],
                   starts=form["starts"], connections=form["connections"], end=form["end"],
                   diagnostics=list(program.diagnostics))

    def first_error(self) -> Diagnostic | None:
        return next((d for d in self.diagnostics if d.severity is Severity.ERROR), None)


@dataclass(frozen=True)
class SolveView:
    """The ``solve`` job's result: the verdict, each part's world frame and weight, every connection's force."""

    dofs: int
    loops: int
    result: SolveResult
    #: what the solver tried, one line per start or refit
    history: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {"dofs": self.dofs, "loops": self.loops, **self.result.to_dict(), "history": self.history}


@dataclass(frozen=True)
class SearchView:
    """The ``search`` job's result: every variant, solved ones first, best first."""

    variants: list[VariantDoc]
    count: int
    solved: int
    seconds: float

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True)
class HackDesignView(View):
    """A saved FabHacks design: its program, how many of each part the user owns, the user's own parts."""

    id: str
    version: int
    name: str
    program: str
    owned: dict[str, int]
    parts: list[UserPartDoc]
    created_at: str | None
    updated_at: str | None


@dataclass(frozen=True)
class HackDesignSummaryView(View):
    id: str
    name: str
    version: int
    updated_at: str | None
