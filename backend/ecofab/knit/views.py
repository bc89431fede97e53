"""What the knit tool's use cases return: typed views, one per resource or job result, each field typed down to
its leaves (``schemas.py`` declares and serialises them; ``View.to_dict`` is their JSON). The cores return their
own objects; the ``of`` constructors here say them as the resources do. Lengths in cm; vertex arrays as nested
lists ``(n, 3)``, faces ``(m, 3)``, quads ``(q, 4)``.

The two documents a saved design keeps as they were sent (the rules document and the labels) are typed as JSON
documents (``RulesDocument``, ``LabelsDocument``): every key optional, as the schemas say.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, TypedDict

from ..views import View

if TYPE_CHECKING:
    import numpy as np

    from .layout.labelling import Labelling, LabelResult
    from .layout.patch_grid import PatchGrid, Side
    from .mesh.rules import Singularity
    from .pattern.hand_pattern import HandPattern
    from .pattern.knitout import KnitoutProgram
    from .pattern.machine_check import ProgramCheck
    from .pattern.materials import Materials
    from .pattern.stitches import Run

__all__ = ["DesignView", "FieldView", "FixtureMeshView", "GridMapView", "KnitDesignSummaryView", "KnitDesignView",
           "LabelsDocument", "LayoutMadeView", "LayoutView", "MeshGeometryView", "MeshView", "PatternView",
           "RulesCheckView", "RulesDocument", "TemplateLayoutView", "VocabularyView"]


# --- the JSON documents kept as sent --------------------------------------------------------------------------

class RulePlacementDocument(TypedDict, total=False):
    rule: str
    at: list[float]
    spread_cm: float
    axis: list[float] | None


class StrokeDocument(TypedDict, total=False):
    points: list[list[float]]
    direction: str
    hard: bool


class LineDocument(TypedDict, total=False):
    points: list[list[float]]
    closed: bool
    seam: bool


class SymmetryDocument(TypedDict):
    point: list[float]
    normal: list[float]


class RulesDocument(TypedDict, total=False):
    """A rules document (``schemas.AnnotationsSchema``) as JSON."""

    grid_cm: float | None
    rules: list[RulePlacementDocument]
    strokes: list[StrokeDocument]
    seams: list[LineDocument]
    features: list[LineDocument]
    symmetry: SymmetryDocument | None


class PatchLabelDocument(TypedDict, total=False):
    patch: int
    orientation: str | None
    shaping: str | None
    lean: str | None
    texture: str | None


class SeamLabelDocument(TypedDict):
    side: int
    seam: bool


class LabelsDocument(TypedDict, total=False):
    """A labels document (``schemas.LabelsSchema``) as JSON."""

    patches: list[PatchLabelDocument]
    seams: list[SeamLabelDocument]
    equal_counts: list[list[int]]
    textures: dict[str, list[str]]


# --- meshes ---------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class BoundingBoxView(View):
    min: list[float]
    max: list[float]
    size: list[float]


@dataclass(frozen=True)
class MeshView(View):
    """A stored mesh: its id and name and the clean-up's summary (counts, χ, genus, boundaries, box, notes)."""

    id: str
    name: str
    vertices: int
    faces: int
    euler_characteristic: int
    genus: int
    boundaries: int
    bounding_box_cm: BoundingBoxView
    mean_edge_cm: float
    #: what the clean-up did
    notes: list[str]

    @classmethod
    def of(cls, id: str, name: str, summary: Mapping[str, Any]) -> MeshView:  # noqa: A002 — the resource's name
        """From the summary a mesh is stored with (``Surface.summary()``)."""
        box = summary["bounding_box_cm"]
        return cls(id=id, name=name, vertices=int(summary["vertices"]), faces=int(summary["faces"]),
                   euler_characteristic=int(summary["euler_characteristic"]), genus=int(summary["genus"]),
                   boundaries=int(summary["boundaries"]),
                   bounding_box_cm=BoundingBoxView(list(box["min"]), list(box["max"]), list(box["size"])),
                   mean_edge_cm=float(summary["mean_edge_cm"]), notes=list(summary["notes"]))


@dataclass(frozen=True)
class MeshGeometryView(View):
    """A stored mesh's triangles for drawing: vertices (n, 3) cm, triangles (m, 3) vertex indices."""

    id: str
    vertices: list[list[float]]
    triangles: list[list[int]]


@dataclass(frozen=True)
class FixtureMeshView(View):
    """A generated fixture stored as a mesh, with the composition it is meant for (a rules document)."""

    mesh: MeshView
    annotations: RulesDocument


@dataclass(frozen=True)
class RuleEntryView(View):
    code: str
    title: str
    makes: str
    kind: str
    singularities: list[str]
    index_sum: str


@dataclass(frozen=True)
class FixtureEntryView(View):
    name: str
    title: str


@dataclass(frozen=True)
class VocabularyView(View):
    """What the knit page offers: the composition rules (knitter's names, singularities), the textures (charts,
    right-side view), the generated fixtures."""

    rules: list[RuleEntryView]
    textures: dict[str, list[str]]
    fixtures: list[FixtureEntryView]


# --- compositions, fields and layouts -------------------------------------------------------------------------

@dataclass(frozen=True)
class SingularityView(View):
    """A singularity the composition placed: its vertex, index (±1/4 …) and the rule that placed it."""

    vertex: int
    index: float
    index_fraction: str
    position_cm: list[float]
    rule: int | None

    @classmethod
    def of(cls, s: Singularity, V: np.ndarray) -> SingularityView:
        """A core singularity on vertices ``V`` (n, 3) cm."""
        return cls(vertex=s.vertex, index=float(s.index), index_fraction=str(s.index),
                   position_cm=V[s.vertex].round(4).tolist(), rule=s.rule)

    @classmethod
    def read(cls, d: Mapping[str, Any]) -> SingularityView:
        """From a stored layout's singularity (as :meth:`of` made it)."""
        return cls(vertex=int(d["vertex"]), index=float(d["index"]), index_fraction=str(d["index_fraction"]),
                   position_cm=list(d["position_cm"]), rule=d.get("rule"))


@dataclass(frozen=True)
class FoundSingularityView(View):
    vertex: int
    index: float
    position_cm: list[float]


@dataclass(frozen=True)
class RulesCheckView(View):
    ok: bool
    #: in knitter's terms ("add 2 more contractions")
    problems: list[str]
    grid_cm: float | None
    euler_characteristic: int
    singularities: list[SingularityView]


@dataclass(frozen=True)
class FieldView(View):
    """Stage 1: the cross field with the composition's singularities, and its directions per face."""

    euler_characteristic: int
    genus: int
    boundaries: int
    singularities: list[SingularityView]
    #: the field's index sum per vertex equals the composition's
    exact: bool
    #: libigl's count of mismatches modulo 4 as a second opinion (it cannot see whole turns)
    libigl_agrees: bool
    found: list[FoundSingularityView]
    residual: float
    faces: int
    vertices: list[list[float]]
    triangles: list[list[int]]
    #: unit course and wale directions per triangle, (m, 3) each
    course: list[list[float]]
    wale: list[list[float]]
    seconds: float


@dataclass(frozen=True)
class SeamTransitionView(View):
    quarter_turns: int
    #: integer (u, v)
    translation: list[int]


@dataclass(frozen=True)
class HelixView(View):
    quads: int
    closed: bool
    polyline_cm: list[list[float]]
    #: what to change (a seam, a rule)
    suggestion: str


@dataclass(frozen=True)
class IrregularVertexView(View):
    vertex: int
    valence: int
    position_cm: list[float]


@dataclass(frozen=True)
class QuadMeshView(View):
    vertices: list[list[float]]
    quads: list[list[int]]
    euler_characteristic: int
    irregular: list[IrregularVertexView]
    boundary_vertices: int
    notes: list[str]
    #: per quad vertex: [triangle, u, v] on the map (the triangle an integer)
    on_triangle: list[list[float]]


@dataclass(frozen=True)
class PatchSideView(View):
    vertices: list[int]
    quads_along: int
    kind: str
    closed: bool


@dataclass(frozen=True)
class CoarsePatchView(View):
    id: int
    quads: list[int]
    sides: list[PatchSideView]
    #: course and wale, unit
    directions: list[list[float]]
    area_cm2: float


@dataclass(frozen=True)
class CoarseMeshView(View):
    patches: list[CoarsePatchView]
    separatrices: list[list[int]]
    #: [a, b] pairs of patches that share a side
    patch_graph: list[list[int]]
    singularities: list[SingularityView]
    euler_characteristic: int


@dataclass(frozen=True)
class StageSecondsView(View):
    prepare: float
    field: float
    grid_map: float
    quads: float


@dataclass(frozen=True)
class GridMapView(View):
    """Stages 1–3 and the helix check: the integer-grid map, its quad mesh and its patch layout."""

    euler_characteristic: int
    grid_cm: float
    warnings: list[str]
    singularities: list[SingularityView]
    seams: int
    seam_transitions: list[SeamTransitionView]
    flipped_triangles: int
    integer_error: float
    rounding: str
    #: where the map folds over (triangle centres, cm): the region to fix (move a rule, change the grid)
    fold_overs_cm: list[list[float]]
    solves: int
    map_notes: list[str]
    helices: list[HelixView]
    #: per cut-mesh corner: (c, 2) grid coordinates, the cut triangles and each cut vertex's original vertex
    uv: list[list[float]]
    cut_faces: list[list[int]]
    cut_to_vertex: list[int]
    vertices: list[list[float]]
    #: the triangles the map and ``on_triangle`` refer to (the upload's, cut at seams, refined where needed)
    triangles: list[list[int]]
    quad_mesh: QuadMeshView
    coarse_mesh: CoarseMeshView
    stage_seconds: StageSecondsView
    seconds: float


@dataclass(frozen=True)
class LayoutView(GridMapView):
    """A stored layout: the grid map's answer (``GridMapView``) with its id and the mesh it was made from."""

    id: str = ""
    mesh_id: str | None = None


@dataclass(frozen=True)
class LayoutMadeView(View):
    """What a layout job leaves as its result: the id of the layout it stored, and a summary of it."""

    layout_id: str
    grid_cm: float
    quads: int
    patches: int
    #: the quads' χ
    euler_characteristic: int
    surface_euler_characteristic: int
    irregular_vertices: int
    helices: int
    flipped_triangles: int
    warnings: list[str]
    seconds: float

    @classmethod
    def of(cls, layout_id: str, summary: Mapping[str, Any]) -> LayoutMadeView:
        """From the summary a layout is stored with (``Layout.summary()``)."""
        return cls(layout_id=layout_id, grid_cm=float(summary["grid_cm"]), quads=int(summary["quads"]),
                   patches=int(summary["patches"]), euler_characteristic=int(summary["euler_characteristic"]),
                   surface_euler_characteristic=int(summary["surface_euler_characteristic"]),
                   irregular_vertices=int(summary["irregular_vertices"]), helices=int(summary["helices"]),
                   flipped_triangles=int(summary["flipped_triangles"]), warnings=list(summary["warnings"]),
                   seconds=float(summary["seconds"]))


@dataclass(frozen=True)
class TemplateIrregularView(View):
    vertex: int
    valence: int


@dataclass(frozen=True)
class TemplateLayoutView(View):
    """A parametric template meshed with one quad layout: shared quads, each variation's vertex positions."""

    variations: int
    grid_cm: float
    quads: list[list[int]]
    euler_characteristic: int
    irregular: list[TemplateIrregularView]
    #: (variations, n, 3)
    positions_cm: list[list[list[float]]]
    helices: int
    seconds: float


# --- labelling ------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class PatchLabelView(View):
    patch: int
    orientation: str | None
    shaping: str | None
    lean: str | None
    texture: str | None


@dataclass(frozen=True)
class SeamLabelView(View):
    side: int
    seam: bool


@dataclass(frozen=True)
class LabelsView(View):
    """A labelling as the answers say it: the label kinds by name (``N``, ``short-rows``, ``left``)."""

    patches: list[PatchLabelView]
    seams: list[SeamLabelView]
    equal_counts: list[list[int]]
    textures: dict[str, list[str]]

    @classmethod
    def of(cls, lab: Labelling) -> LabelsView:
        return cls(
            patches=[PatchLabelView(p, None if x.orientation is None else x.orientation.name,
                                    None if x.shaping is None else x.shaping.label,
                                    None if x.lean is None else x.lean.label, x.texture)
                     for p, x in sorted(lab.patches.items())],
            seams=[SeamLabelView(s, v) for s, v in sorted(lab.seams.items())],
            equal_counts=[list(p) for p in lab.equal_counts],
            textures={k: list(v) for k, v in lab.textures.items()})


@dataclass(frozen=True)
class StartRowView(View):
    patch: int
    row: int


@dataclass(frozen=True)
class LabelResultView(View):
    """Knittable or not; the complete labelling, seams, pieces and start rows, or the explanation of why not."""

    knittable: bool
    labels: LabelsView | None
    #: side ids sewn
    seams: list[int]
    #: patch ids per piece
    pieces: list[list[int]]
    start_rows: list[StartRowView]
    #: why not, when not
    explanation: list[str]
    patches_named: list[int]
    seconds: float
    shaping_notes: list[str]

    @classmethod
    def of(cls, r: LabelResult) -> LabelResultView:
        return cls(knittable=r.sat, labels=LabelsView.of(r.labelling) if r.labelling else None, seams=r.seams,
                   pieces=r.pieces, start_rows=[StartRowView(p, row) for p, row in sorted(r.start_rows.items())],
                   explanation=r.explanation, patches_named=r.patches_named, seconds=round(r.seconds, 4),
                   shaping_notes=r.shaping_notes)


@dataclass(frozen=True)
class LayoutSideView(View):
    id: int
    patch: int
    #: S, E, N or W: the side of the patch's grid it is
    facing: str
    #: the patch across; None: the edge
    other: int | None
    #: the same edges seen from there
    twin: int | None
    quads_along: int
    length_cm: float

    @classmethod
    def of(cls, s: Side) -> LayoutSideView:
        from .layout.patch_grid import Orientation

        return cls(id=s.id, patch=s.patch, facing=Orientation(s.label).name, other=s.other, twin=s.twin,
                   quads_along=len(s.edges), length_cm=round(s.length_cm, 3))


@dataclass(frozen=True)
class PatchSummaryView(View):
    id: int
    quads: int
    tube: bool

    @classmethod
    def of(cls, g: PatchGrid) -> PatchSummaryView:
        return cls(id=g.id, quads=len(g.quads), tube=bool(g.periodic))


@dataclass(frozen=True)
class DesignView(View):
    """A labelling checked (and completed) on a layout: the solver's answer, and the layout's sides and patches
    the labels refer to."""

    result: LabelResultView
    sides: list[LayoutSideView]
    patches: list[PatchSummaryView]


# --- patterns -------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class RunStartView(View):
    patch: int
    cast_on: bool
    from_runs: list[int]


@dataclass(frozen=True)
class RunView(View):
    """A part (a run of rows): its patches, rows and counts."""

    id: int
    #: as the text, PDF and page say it (id + 1)
    part: int
    piece: int
    patches: list[int]
    closed: bool
    levels: list[int]
    starts: list[RunStartView]
    rows: int
    short_rows: int
    first_count: int
    last_count: int
    #: stitches per full row
    counts: list[int]
    height_cm: float

    @classmethod
    def of(cls, r: Run) -> RunView:
        full = r.full_rows
        return cls(id=r.id, part=r.id + 1, piece=r.piece, patches=r.patches, closed=r.closed, levels=list(r.levels),
                   starts=[RunStartView(p, src is None, src or []) for p, src in r.starts.items()],
                   rows=len(r.rows), short_rows=sum(x.short is not None for x in r.rows),
                   first_count=full[0].count, last_count=full[-1].count, counts=[x.count for x in full],
                   height_cm=round(r.height_cm, 2))


@dataclass(frozen=True)
class HandSectionView(View):
    heading: str
    lines: list[str]
    kind: str


@dataclass(frozen=True)
class YarnPieceView(View):
    #: numbered from 1, as in the text
    piece: int
    stitches: int
    metres: float
    grams: float


@dataclass(frozen=True)
class MaterialsView(View):
    """What a knitter gathers (``materials.Materials``): the one yarn estimate, the needle for the gauge."""

    weight_class: str
    weight_number: int
    metres: float
    grams: float
    metres_per_100g: float
    needle_mm: float
    needle_us: str
    notions: list[str]
    pieces: list[YarnPieceView]
    #: rounded up
    yards: int

    @classmethod
    def of(cls, m: Materials) -> MaterialsView:
        return cls(weight_class=m.weight_class, weight_number=m.weight_number, metres=m.metres, grams=m.grams,
                   metres_per_100g=m.metres_per_100g, needle_mm=m.needle_mm, needle_us=m.needle_us,
                   notions=list(m.notions), pieces=[YarnPieceView(**p) for p in m.pieces], yards=m.yards)


@dataclass(frozen=True)
class SizeMaterialsView(View):
    name: str
    materials: MaterialsView


@dataclass(frozen=True)
class HandPartView(View):
    """One part as data, numbered from 1 as in the text."""

    part: int
    piece: int
    patches: list[int]
    closed: bool
    #: its instructions, row by row as the text says them
    rows: list[str]
    first_count: int
    last_count: int
    #: the markers between its patches, in right-side order
    markers: list[str]


@dataclass(frozen=True)
class HandView(View):
    """The hand instructions: the text, its sections, the materials, seam letters, parts and abbreviations."""

    text: str
    sections: list[HandSectionView]
    materials: MaterialsView
    #: letter → the seam or marker it names
    seam_letters: dict[str, str]
    #: each part, numbered from 1
    parts: list[HandPartView]
    #: graded: each size's name and materials, smallest first
    sizes: list[SizeMaterialsView]
    #: the abbreviations the text uses
    abbreviations: dict[str, str]

    @classmethod
    def of(cls, h: HandPattern) -> HandView:
        from .pattern.hand_pattern import ABBREVIATIONS, used_abbreviations

        return cls(text=h.text, sections=[HandSectionView(s.heading, s.lines, s.kind) for s in h.sections],
                   materials=MaterialsView.of(h.materials), seam_letters=h.seam_letters,
                   parts=[HandPartView(**pt) for pt in h.parts],
                   sizes=[SizeMaterialsView(name, MaterialsView.of(m)) for name, m in h.sizes],
                   abbreviations={a: ABBREVIATIONS[a] for a in used_abbreviations(h.text)})


@dataclass(frozen=True)
class MachineCheckView(View):
    """Our own check of a program: a simulation of the machine over the stitch graph (``machine_check``)."""

    ok: bool
    summary: str
    errors: list[str]
    loops: int
    passes: int
    #: needles
    longest_float: int
    max_loops_on_needle: int
    stitches_matched: int
    stitches_expected: int | None

    @classmethod
    def of(cls, c: ProgramCheck) -> MachineCheckView:
        return cls(ok=c.ok, summary=c.summary(), errors=c.errors, loops=c.loops, passes=c.passes,
                   longest_float=c.longest_float, max_loops_on_needle=c.max_loops_on_needle,
                   stitches_matched=c.stitches_matched, stitches_expected=c.stitches_expected)


@dataclass(frozen=True)
class KnitoutView(View):
    """One machine program: the parts it knits, what the virtual machine and our own check said, its text."""

    #: the first part (run) it knits
    run: int
    runs: list[int]
    machine_check: MachineCheckView
    lines: int
    validated: bool
    #: what the machine refused
    error: str | None
    loops: int
    seconds: float
    notes: list[str]
    #: the ;!knitout-2 program
    text: str

    @classmethod
    def of(cls, p: KnitoutProgram, c: ProgramCheck) -> KnitoutView:
        return cls(run=p.run, runs=p.runs, machine_check=MachineCheckView.of(c), lines=p.text.count("\n"),
                   validated=p.validated, error=p.error, loops=p.loops, seconds=round(p.seconds, 3),
                   notes=p.notes, text=p.text)


@dataclass(frozen=True)
class MachineSeamView(View):
    run: int
    continues: list[int]


@dataclass(frozen=True)
class YarnView(View):
    """The yarn estimate (``materials.yarn_estimate``): the same numbers as the text's and the PDF's."""

    pieces: list[YarnPieceView]
    stitches: int
    metres: float
    #: of the chosen yarn
    grams: float
    loop_length_cm: float
    metres_per_100g: float
    assumption: str

    @classmethod
    def of(cls, y: Mapping[str, Any]) -> YarnView:
        return cls(pieces=[YarnPieceView(**p) for p in y["pieces"]], stitches=y["stitches"], metres=y["metres"],
                   grams=y["grams"], loop_length_cm=y["loop_length_cm"], metres_per_100g=y["metres_per_100g"],
                   assumption=y["assumption"])


@dataclass(frozen=True)
class SizeView(View):
    """One graded size: the shape scaled by ``factor`` so its largest circumference is the size's."""

    name: str
    measurement_cm: float
    factor: float
    largest_circumference_cm: float
    stitches: int
    yarn: YarnView


@dataclass(frozen=True)
class PatternView(View):
    """A generated pattern (the ``knit.pattern`` job's result)."""

    #: the completed labelling the pattern is made from
    labels: LabelResultView
    gauge: str
    stitches: int
    runs: list[RunView]
    hand: HandView
    #: one program per piece (or per run where its joins cannot be knit on the machine)
    knitout: list[KnitoutView]
    #: every program passed the virtual machine (strict)
    validated: bool
    #: every program passed our own check (the stitch graph is the pattern's, floats and loops within the limits)
    checked: bool
    #: runs the machine casts on although they continue another: sewn instead
    machine_seams: list[MachineSeamView]
    yarn: YarnView
    notes: list[str]
    seconds: float
    #: graded sizes (empty for one size): name, factor, measurement, yarn
    sizes: list[SizeView] = field(default_factory=list)


# --- saved designs --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class KnitDesignView(View):
    """A saved knit design: the mesh, the composition (rules document), the layout made from it, the labels and
    the pattern settings."""

    id: str
    version: int
    name: str
    mesh_id: str | None
    annotations: RulesDocument
    layout_id: str | None
    labels: LabelsDocument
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
