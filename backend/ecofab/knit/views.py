"""What the knit tool's use cases return: typed views, one per resource or job result (``schemas.py`` declares
and serialises them). Lengths in cm; vertex arrays as nested lists ``(n, 3)``, faces ``(m, 3)``, quads ``(q, 4)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..views import View

__all__ = ["DesignView", "FieldView", "GridMapView", "LayoutMadeView", "LayoutView", "MeshView", "PatternView",
           "RulesCheckView", "TemplateLayoutView"]


@dataclass(frozen=True)
class MeshView(View):
    """A stored mesh: its id and name and the clean-up's summary (counts, χ, genus, boundaries, box, notes)."""

    id: str
    name: str
    summary: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        return {"id": self.id, "name": self.name, **self.summary}


@dataclass(frozen=True)
class RulesCheckView(View):
    ok: bool
    #: in knitter's terms ("add 2 more contractions")
    problems: list[str]
    grid_cm: float | None
    euler_characteristic: int
    singularities: list[dict[str, Any]]


@dataclass(frozen=True)
class FieldView(View):
    """Stage 1: the cross field with the composition's singularities, and its directions per face."""

    euler_characteristic: int
    genus: int
    boundaries: int
    singularities: list[dict[str, Any]]
    #: the field's index sum per vertex equals the composition's
    exact: bool
    #: libigl's count of mismatches modulo 4 as a second opinion (it cannot see whole turns)
    libigl_agrees: bool
    found: list[dict[str, Any]]
    residual: float
    faces: int
    vertices: list[list[float]]
    triangles: list[list[int]]
    #: unit course and wale directions per triangle, (m, 3) each
    course: list[list[float]]
    wale: list[list[float]]
    seconds: float


@dataclass(frozen=True)
class GridMapView(View):
    """Stages 1–3 and the helix check: the integer-grid map, its quad mesh and its patch layout."""

    euler_characteristic: int
    grid_cm: float
    warnings: list[str]
    singularities: list[dict[str, Any]]
    seams: int
    seam_transitions: list[dict[str, Any]]
    flipped_triangles: int
    integer_error: float
    rounding: str
    #: where the map folds over (triangle centres, cm): the region to fix (move a rule, change the grid)
    fold_overs_cm: list[list[float]]
    solves: int
    map_notes: list[str]
    helices: list[dict[str, Any]]
    #: per cut-mesh corner: (c, 2) grid coordinates, the cut triangles and each cut vertex's original vertex
    uv: list[list[float]]
    cut_faces: list[list[int]]
    cut_to_vertex: list[int]
    vertices: list[list[float]]
    #: the triangles the map and ``on_triangle`` refer to (the upload's, cut at seams, refined where needed)
    triangles: list[list[int]]
    quad_mesh: dict[str, Any]
    coarse_mesh: dict[str, Any]
    stage_seconds: dict[str, float]
    seconds: float


@dataclass(frozen=True)
class LayoutView(View):
    """A stored layout: its id, the mesh it was made from, and the grid map's answer (``GridMapView``)."""

    id: str
    mesh_id: str | None
    grid: GridMapView

    def to_dict(self) -> dict[str, Any]:
        return {"id": self.id, "mesh_id": self.mesh_id, **self.grid.to_dict()}


@dataclass(frozen=True)
class LayoutMadeView(View):
    """What a layout job leaves as its result: the id of the layout it stored, and a summary of it."""

    layout_id: str
    summary: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        return {"layout_id": self.layout_id, **self.summary}


@dataclass(frozen=True)
class TemplateLayoutView(View):
    """A parametric template meshed with one quad layout: shared quads, each variation's vertex positions."""

    variations: int
    grid_cm: float
    quads: list[list[int]]
    euler_characteristic: int
    irregular: list[dict[str, Any]]
    #: (variations, n, 3)
    positions_cm: list[list[list[float]]]
    helices: int
    seconds: float


@dataclass(frozen=True)
class DesignView(View):
    """A labelling checked (and completed) on a layout: the solver's answer, and the layout's sides and patches
    the labels refer to."""

    #: knittable, the completed labels, seams, pieces, start rows, or the explanation of why not
    result: dict[str, Any]
    sides: list[dict[str, Any]]
    patches: list[dict[str, Any]]


@dataclass(frozen=True)
class PatternView(View):
    """A generated pattern (the ``knit.pattern`` job's result)."""

    labels: dict[str, Any]
    gauge: str
    stitches: int
    runs: list[dict[str, Any]]
    #: ``{"text", "sections"}``: the hand instructions
    hand: dict[str, Any]
    #: one program per piece (or per run where its joins cannot be knit on the machine): its knitout text, the
    #: runs it knits, what the virtual machine said and what our own check said
    knitout: list[dict[str, Any]]
    #: every program passed the virtual machine (strict)
    validated: bool
    #: every program passed our own check (the stitch graph is the pattern's, floats and loops within the limits)
    checked: bool
    #: runs the machine casts on although they continue another: sewn instead
    machine_seams: list[dict[str, Any]]
    yarn: dict[str, Any]
    notes: list[str]
    seconds: float
    #: graded sizes (empty for one size): name, factor, measurement, yarn
    sizes: list[dict[str, Any]] = field(default_factory=list)


@dataclass(frozen=True)
class MeshGeometryView(View):
    """A stored mesh's triangles for drawing: vertices (n, 3) cm, triangles (m, 3) vertex indices."""

    id: str
    vertices: list[list[float]]
    triangles: list[list[int]]


@dataclass(frozen=True)
class FixtureMeshView(View):
    """A generated fixture stored as a mesh, with the composition it is meant for (a rules document)."""

    mesh: dict[str, Any]
    annotations: dict[str, Any]


@dataclass(frozen=True)
class VocabularyView(View):
    """What the knit page offers: the composition rules (knitter's names, singularities), the textures (charts,
    right-side view), the generated fixtures."""

    rules: list[dict[str, Any]]
    textures: dict[str, list[str]]
    fixtures: list[dict[str, str]]


@dataclass(frozen=True)
class KnitDesignView(View):
    """A saved knit design: the mesh, the composition (rules document), the layout made from it, the labels and
    the pattern settings."""

    id: str
    version: int
    name: str
    mesh_id: str | None
    annotations: dict[str, Any]
    layout_id: str | None
    labels: dict[str, Any]
    gauge: str
    metres_per_100g: float
    created_at: str | None
    updated_at: str | None


@dataclass(frozen=True)
class KnitDesignSummaryView(View):
    id: str
    name: str
    version: int
    updated_at: str | None
