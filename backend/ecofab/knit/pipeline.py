"""The knit tool's two pipelines as plain functions, which the services, the CLI and the job tasks all call
(with :func:`composition` and :func:`cross_field`, the first stages on their own, for the checks and the field):

* :func:`layout` — a surface and its annotations (the rules document) to a quad :class:`Layout`: the composition
  checked, the cross field, the integer-grid map at ``grid_cm``, the quads with the helix check, the patches;
* :func:`pattern` — a layout, its labels, a gauge and a yarn to a :class:`Pattern`: the labelling completed (Z3),
  the stitch graph, the hand instructions and a knitout program per part (run on the virtual machine).

Plain Python on numpy and dataclasses: no web framework, no storage. Every input the pipeline cannot use is an
:class:`InputError` naming the input at fault (``rules``, ``seams``, ``labels``, ``gauge`` …), which the services
turn into a 422 and the job tasks into a failed job; ``progress(fraction, message)`` is told each stage.

A :class:`Layout` is stored as ``.npz`` bytes (:func:`layout_to_npz`): its arrays as they are, and a small JSON
header with the rest (the map's notes, the helices, the patches' sides).
"""

from __future__ import annotations

import io
import json
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from .defaults import DEFAULT_METRES_PER_100G
from .layout.labelling import (
    LabelError,
    Labelling,
    LabellingTooComplex,
    LabelResult,
    LabelsRequest,
    check_labelling,
    complete_labelling,
    parse_labelling,
)
from .layout.patch_grid import GridError, PatchLayout, patch_layout
from .pattern.hand_pattern import HandPattern, hand_pattern
from .pattern.knitout import KnitoutProgram, knitout_programs
from .pattern.machine_check import ProgramCheck, check_program
from .pattern.materials import yarn_estimate
from .pattern.stitches import Gauge, GaugeError, KnitPattern, StitchError, knit_pattern, parse_gauge
from .schemas import DocumentRejected, read_annotations, read_labels
from .tolerances import CONSTRAINT_RESIDUAL
from .views import SingularityView

if TYPE_CHECKING:
    from .layout.coarse_layout import CoarseKnitMesh
    from .mesh.annotations import Annotations
    from .mesh.cross_field import CrossField
    from .mesh.rules import RulePlacement, Singularity
    from .mesh.surface import Surface

# the meshing stages' modules (trimesh, libigl, scipy: seconds to import) are imported by the functions that mesh,
# so a pattern made from a stored layout — the pattern job, ``ecofab knit label`` and ``pattern`` — never loads them

__all__ = ["LAYOUT_FORMAT", "Composition", "Field", "InputError", "Layout", "Pattern", "Progress",
           "checked_composition", "composition", "cross_field", "directions", "labelled", "layout",
           "layout_from_document", "layout_from_npz", "layout_to_npz", "mirrored", "pattern", "pattern_inputs",
           "stitch_graph"]

#: ``progress(fraction 0..1, message)``: what the job system's progress reporting takes (and a CLI may print)
Progress = Callable[[float, str], None]
#: the version of the stored layout file (its header says it); a reader refuses a newer one rather than guess
LAYOUT_FORMAT = 1


def _quiet(fraction: float, message: str) -> None:
    return None


class InputError(ValueError):
    """An input the pipeline cannot use. ``input``: which one (``rules``, ``seams``, ``strokes``, ``symmetry``,
    ``grid_cm``, ``mesh``, ``layout``, ``labels``, ``gauge``); ``problems``: each thing wrong with it (by default
    the message); ``extra``: what else locates it (``rule``: the index of a bad rule)."""

    def __init__(self, input: str, message: str, problems: list[str] | None = None,  # noqa: A002 — its name
                 **extra: Any) -> None:
        super().__init__(message)
        self.input, self.problems, self.extra = input, problems or [message], extra


def _refused(input: str, exc: Exception, **extra: Any) -> InputError:  # noqa: A002
    return InputError(input, str(exc), **extra)


if TYPE_CHECKING:
    from typing import TypeAlias

    #: a rules document as the pipeline takes it: typed, or a JSON document (a rules file, a test's) read here first
    AnnotationsInput: TypeAlias = Annotations | Mapping[str, Any]
    #: the labels of a layout: typed, a JSON labels document (read here first), or none
    LabelsInput: TypeAlias = LabelsRequest | Mapping[str, Any] | None


def annotations_in(doc: AnnotationsInput) -> Annotations:
    """A rules document as the core's typed :class:`~.mesh.annotations.Annotations` (a JSON one read with the
    schema: one of the wrong shape is an :class:`InputError` naming the entry, ``where`` its path)."""
    if not isinstance(doc, Mapping):
        return doc
    try:
        return read_annotations(doc)
    except DocumentRejected as exc:
        raise InputError(exc.input, str(exc), exc.problems, where=list(exc.where)) from None


def placements_of(doc: AnnotationsInput) -> tuple[list[RulePlacement], float | None]:
    """The rule placements and the grid size (cm) of a rules document (:func:`.mesh.rules.parse_rules` of it
    read); :class:`~.mesh.rules.RuleError` for one of the wrong shape or meaning, naming the entry."""
    from .mesh.rules import RuleError, parse_rules

    try:
        return parse_rules(annotations_in(doc))
    except InputError as exc:
        where = exc.extra.get("where") or []
        raise RuleError(str(exc), where[1] if len(where) > 1 and where[0] == "rules" else None) from None


def labelling_of(doc: LabelsInput, layout: PatchLayout) -> Labelling:
    """A labels document read and checked against ``layout`` (:func:`.layout.labelling.parse_labelling`);
    :class:`~.layout.labelling.LabelError` for one of the wrong shape or one that does not fit, naming the entry."""
    try:
        request = labels_in(doc)
    except InputError as exc:
        raise LabelError(str(exc), tuple(exc.extra.get("where") or ())) from None
    return parse_labelling(request, layout)


def labels_in(doc: LabelsInput) -> LabelsRequest:
    """The labels as the core's typed :class:`~.layout.labelling.LabelsRequest` (see :func:`annotations_in`)."""
    if isinstance(doc, LabelsRequest):
        return doc
    try:
        return read_labels(doc)
    except DocumentRejected as exc:
        raise InputError("labels", str(exc), exc.problems, where=list(exc.where)) from None


# --- layout ------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Composition:
    """A rules document checked on a surface: the rules with their mirror images, the surface cut at the seams,
    the placements and the grid size the document gives, the problems (in knitter's terms) and — when there are
    none — the singularities placed."""

    rules: Annotations
    surface: Surface
    placements: list[RulePlacement]
    grid_cm: float | None
    problems: list[str]
    singularities: list[Singularity]


def mirrored(surface: Surface, annotations: AnnotationsInput) -> Annotations:
    """The annotations with their symmetry plane applied (every annotation mirrored); a plane the mesh does not
    have is refused, naming the point without a mirror image."""
    from .mesh.symmetry import SymmetryError, with_symmetry

    try:
        return with_symmetry(surface, annotations_in(annotations))
    except SymmetryError as exc:
        raise _refused("symmetry", exc) from None


def composition(surface: Surface, annotations: AnnotationsInput) -> Composition:
    """Check ``annotations`` on ``surface``: the index sum against χ, placement, seams, symmetry. A document that
    cannot be read is an :class:`InputError`; one that reads but does not add up lists its ``problems``."""
    from .mesh.rules import RuleError, check_composition, parse_rules, place_singularities
    from .mesh.seams import SeamError, apply_seams

    rules = mirrored(surface, annotations)
    try:
        placements, grid = parse_rules(rules)
    except RuleError as exc:
        raise _refused("rules", exc, rule=exc.rule) from None
    try:
        cut = apply_seams(surface, rules)
    except SeamError as exc:
        raise _refused("seams", exc) from None
    problems = check_composition(cut, placements)
    singular: list[Singularity] = []
    if not problems:
        try:
            singular = place_singularities(cut, placements)
        except RuleError as exc:
            problems.append(str(exc))
    return Composition(rules, cut, placements, grid, problems, singular)


def checked_composition(surface: Surface, annotations: AnnotationsInput) -> Composition:
    """:func:`composition`, refused (``rules``) when it does not add up."""
    comp = composition(surface, annotations)
    if comp.problems:
        raise InputError("rules", comp.problems[0], comp.problems)
    return comp


def directions(surface: Surface, rules: Annotations
               ) -> tuple[dict[str, list[tuple[np.ndarray, np.ndarray]]], np.ndarray, bool]:
    """The field's stroke arguments (soft strokes with the feature lines as soft strokes along them, and hard
    strokes), the feature lines' edges, and whether the user drew strokes (they, not the map, then set the turn)."""
    from .mesh.seams import SeamError, feature_lines, parse_strokes

    try:
        soft, hard = parse_strokes(surface, rules)
        feature_edges, along = feature_lines(surface, rules)
    except SeamError as exc:
        raise _refused("strokes", exc) from None
    return {"strokes": soft + along, "hard_strokes": hard}, feature_edges, bool(soft or hard)


@dataclass(frozen=True)
class Field:
    """Stage 1: the cross field of a composition on the surface it was solved on (cut at the seams, refined for
    the grid and around the singularities as the layout will be) and the singularities placed there."""

    surface: Surface
    singularities: list[Singularity]
    field: CrossField


def cross_field(surface: Surface, annotations: AnnotationsInput) -> Field:
    """The cross field with exactly the composition's singularities, bent by its strokes and feature lines, on
    the surface the layout will use (refined for the annotations' ``grid_cm`` when they give one)."""
    from .mesh.cross_field import FieldError, trivial_connection_field
    from .mesh.rules import RuleError, fine_fan_vertices, place_singularities
    from .mesh.surface import refined_for_grid, split_faces_around

    comp = checked_composition(surface, annotations)
    surface = comp.surface
    if comp.grid_cm:  # refined as the grid map will be, so the field drawn is the one the layout uses
        surface = refined_for_grid([surface], comp.grid_cm)[0]
    try:
        singular = place_singularities(surface, comp.placements)
    except RuleError as exc:
        raise _refused("rules", exc, rule=exc.rule) from None
    surface = split_faces_around(surface, fine_fan_vertices(singular))
    strokes, _, _ = directions(surface, comp.rules)
    try:
        return Field(surface, singular, trivial_connection_field(surface, singular, **strokes))
    except FieldError as exc:
        raise _refused("mesh", exc) from None


def _empty(*shape: int, dtype: type = float) -> np.ndarray:
    return np.zeros(shape, dtype=dtype)


@dataclass
class Layout:
    """A surface meshed into quads and patches. Arrays: the triangle mesh the map is on (``vertices`` (n, 3) cm,
    ``triangles`` (m, 3)), the map (``uv`` (c, 2) grid units per cut corner, ``cut_faces`` (m, 3),
    ``cut_to_vertex`` (c,)), where it folds over (``fold_overs_cm`` (k, 3)), the quads (``quad_vertices`` (p, 3)
    cm, ``quads`` (q, 4), ``on_triangle`` (p, 3): triangle, u, v), the irregular vertices with their valences and
    each quad's patch (``patch_of_quad`` (q,)). The rest is small: the coarse mesh's patches (their sides and
    directions), the map's figures and notes, the helices, the warnings.

    A layout read from a document without the map (the CLI's ``.layout.json``) has empty map arrays: the pattern
    needs only the quads and the patches."""

    grid_cm: float
    #: the surface's χ (the quads' is ``quad_euler_characteristic``)
    euler_characteristic: int
    quad_vertices: np.ndarray
    quads: np.ndarray
    patch_of_quad: np.ndarray
    #: the coarse mesh less its patches' quads (in ``patch_of_quad``): patches (id, sides, directions, area),
    #: separatrices, patch_graph, singularities, euler_characteristic
    coarse: dict[str, Any]
    quad_euler_characteristic: int
    irregular: np.ndarray = field(default_factory=lambda: _empty(0, dtype=int))
    irregular_valence: np.ndarray = field(default_factory=lambda: _empty(0, dtype=int))
    on_triangle: np.ndarray = field(default_factory=lambda: _empty(0, 3))
    boundary_vertices: int = 0
    quad_notes: list[str] = field(default_factory=list)
    vertices: np.ndarray = field(default_factory=lambda: _empty(0, 3))
    triangles: np.ndarray = field(default_factory=lambda: _empty(0, 3, dtype=int))
    uv: np.ndarray = field(default_factory=lambda: _empty(0, 2))
    cut_faces: np.ndarray = field(default_factory=lambda: _empty(0, 3, dtype=int))
    cut_to_vertex: np.ndarray = field(default_factory=lambda: _empty(0, dtype=int))
    fold_overs_cm: np.ndarray = field(default_factory=lambda: _empty(0, 3))
    singularities: list[dict[str, Any]] = field(default_factory=list)
    seams: int = 0
    seam_transitions: list[dict[str, Any]] = field(default_factory=list)
    flipped_triangles: int = 0
    integer_error: float = 0.0
    rounding: str = ""
    solves: int = 0
    map_notes: list[str] = field(default_factory=list)
    helices: list[dict[str, Any]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    stage_seconds: dict[str, float] = field(default_factory=dict)
    seconds: float = 0.0

    def quad_mesh(self) -> dict[str, Any]:
        """The quads as the grid result serves them (lists)."""
        return {"vertices": self.quad_vertices.tolist(), "quads": self.quads.tolist(),
                "euler_characteristic": self.quad_euler_characteristic,
                "irregular": [{"vertex": int(v), "valence": int(k), "position_cm": self.quad_vertices[v].tolist()}
                              for v, k in zip(self.irregular, self.irregular_valence, strict=True)],
                "boundary_vertices": self.boundary_vertices, "notes": list(self.quad_notes),
                "on_triangle": [[int(f), float(u), float(v)] for f, u, v in self.on_triangle]}

    def coarse_mesh(self) -> dict[str, Any]:
        """The coarse mesh as the grid result serves it: each patch with the ids of its quads."""
        members = {int(p["id"]): np.flatnonzero(self.patch_of_quad == p["id"]).tolist()
                   for p in self.coarse["patches"]}
        return {**self.coarse, "patches": [{**p, "quads": members[int(p["id"])]} for p in self.coarse["patches"]]}

    @cached_property
    def patches(self) -> PatchLayout:
        """The patch grids and sides the labels refer to and the stitches are laid out on (:mod:`patch_grid`)."""
        try:
            return patch_layout({"vertices": self.quad_vertices, "quads": self.quads},
                                {"patches": [{"id": int(p["id"]),
                                              "quads": np.flatnonzero(self.patch_of_quad == p["id"])}
                                             for p in self.coarse["patches"]]})
        except (GridError, KeyError, TypeError, ValueError) as exc:
            raise InputError("layout", f"the layout's patches are not quad grids: {exc}") from None

    def summary(self) -> dict[str, Any]:
        """What a list of layouts, a job's result and the CLI say about it."""
        return {"grid_cm": self.grid_cm, "quads": len(self.quads), "patches": len(self.coarse["patches"]),
                "euler_characteristic": self.quad_euler_characteristic,
                "surface_euler_characteristic": self.euler_characteristic, "irregular_vertices": len(self.irregular),
                "helices": len(self.helices), "flipped_triangles": self.flipped_triangles,
                "warnings": list(self.warnings), "seconds": self.seconds}


def layout(surface: Surface, annotations: AnnotationsInput, grid_cm: float | None = None,
           progress: Progress | None = None) -> Layout:
    """Stages 1–3 and the helix check: the composition checked, the cross field with its singularities, the
    seamless integer-grid map at ``grid_cm`` (or the annotations' ``grid_cm``) with its seams, fold-overs and
    helices, the quads extracted from it and their patches. ``progress(fraction, message)`` per stage."""
    from .layout.coarse_layout import coarse_layout
    from .mesh.cross_field import FieldError, trivial_connection_field
    from .mesh.grid_map import GridMapError
    from .mesh.helix_repair import helix_free_layout
    from .mesh.rules import RuleError, fine_fan_vertices, place_singularities
    from .mesh.surface import refined_for_grid, split_faces_around

    report = progress or _quiet
    t0 = time.perf_counter()
    report(0.02, "checking the composition")
    comp = checked_composition(surface, annotations)
    h = grid_cm or comp.grid_cm
    if not h:
        raise InputError("grid_cm", "give the quad size: grid_cm (cm per stitch-grid unit)", ["missing"])
    surface = refined_for_grid([comp.surface], h)[0]
    try:
        singular = place_singularities(surface, comp.placements)
    except RuleError as exc:
        raise _refused("rules", exc, rule=exc.rule) from None
    surface = split_faces_around(surface, fine_fan_vertices(singular))
    t1 = time.perf_counter()
    try:
        report(0.1, f"cross field with {len(singular)} singularities")
        strokes, feature_edges, drawn = directions(surface, comp.rules)
        cross = trivial_connection_field(surface, singular, **strokes)
        t2 = time.perf_counter()
        report(0.3, f"integer-grid map at {h:g} cm")
        gm, qm, helices = helix_free_layout(surface, cross, singular, h, repair=not strokes["hard_strokes"],
                                            progress=report, feature_edges=feature_edges, turn_free=not drawn)
    except (FieldError, GridMapError) as exc:
        raise _refused("mesh", exc) from None
    report(0.95, f"patch layout of {len(qm.quads)} quads, {len(helices)} helices")
    singularities = [SingularityView.of(s, surface.V).to_dict() for s in singular]
    coarse = _coarse_document(coarse_layout(qm, singularities))
    t4 = time.perf_counter()
    patch_of_quad = -np.ones(len(qm.quads), dtype=int)
    for p in coarse["patches"]:
        patch_of_quad[np.asarray(p["quads"], dtype=int)] = p["id"]
    translations = sorted({(s.rotation, int(round(s.translation[0])), int(round(s.translation[1]))) for s in gm.seams})
    warnings = []
    if gm.flipped:
        warnings.append(f"the map folds over at {gm.flipped} triangles (marked on the shape): the quads have holes "
                        "there; move the rules nearby apart, or try a smaller grid")
    if qm.euler_characteristic != surface.euler_characteristic:
        warnings.append(f"the quad mesh has χ {qm.euler_characteristic}, the surface {surface.euler_characteristic}: "
                        "it has holes (see the fold-overs)")
    if gm.integer_error > CONSTRAINT_RESIDUAL:
        warnings.append(f"some seams or iso-lines could not all be made whole stitches (off by up to "
                        f"{gm.integer_error:.2f}): feature lines or rules too close together for the grid; move "
                        "them apart or try a smaller grid")
    if strokes["hard_strokes"]:
        warnings.append("hard strokes fix the direction under them and can make rows spiral: "
                        + (f"{len(helices)} helices found; soften a stroke or add a seam" if helices else
                           "no helix found"))
    # rounded once, here, as the layout is served and stored: what the pattern is made from is what was shown
    return Layout(
        grid_cm=h, euler_characteristic=surface.euler_characteristic,
        quad_vertices=qm.vertices.round(4), quads=np.asarray(qm.quads, dtype=int), patch_of_quad=patch_of_quad,
        coarse={k: coarse[k] for k in ("separatrices", "patch_graph", "singularities", "euler_characteristic")}
        | {"patches": [{k: v for k, v in p.items() if k != "quads"} for p in coarse["patches"]]},
        quad_euler_characteristic=qm.euler_characteristic,
        irregular=np.asarray(qm.irregular, dtype=int), irregular_valence=np.asarray(qm.valence, int)[qm.irregular],
        on_triangle=np.array([[f, round(u, 6), round(v, 6)] for f, u, v in qm.anchors], float).reshape(-1, 3),
        boundary_vertices=int(qm.boundary_vertices.sum()), quad_notes=list(qm.notes),
        vertices=surface.V.round(4), triangles=np.asarray(surface.F, dtype=int), uv=gm.uv.round(5),
        cut_faces=np.asarray(gm.cut_faces, dtype=int), cut_to_vertex=np.asarray(gm.to_original, dtype=int),
        fold_overs_cm=surface.V[surface.F[gm.flipped_faces]].mean(axis=1).round(4).reshape(-1, 3),
        singularities=singularities, seams=len(gm.seams),
        seam_transitions=[{"quarter_turns": r, "translation": [tu, tv]} for r, tu, tv in translations],
        flipped_triangles=gm.flipped, integer_error=gm.integer_error, rounding=gm.rounding, solves=gm.solves,
        map_notes=list(gm.notes),
        helices=[{"quads": len(x.quads), "closed": x.closed, "polyline_cm": x.polyline_cm,
                  "suggestion": x.suggestion(h)} for x in helices],
        warnings=warnings,
        # grid_map: the last map's solve; quads: extraction, helix check and repair, patches
        stage_seconds={"prepare": round(t1 - t0, 4), "field": round(t2 - t1, 4), "grid_map": round(gm.seconds, 4),
                       "quads": round(t4 - t2 - gm.seconds, 4)},
        seconds=round(time.perf_counter() - t0, 4))


def _coarse_document(c: CoarseKnitMesh) -> dict[str, Any]:
    """The coarse mesh as the stored layout keeps it (and the grid result serves it)."""
    return {"patches": [{"id": p.id, "quads": p.quads, "sides": p.sides, "directions": p.directions,
                         "area_cm2": round(p.area_cm2, 4)} for p in c.patches],
            "separatrices": c.separatrices, "singularities": c.singularities,
            "euler_characteristic": c.euler_characteristic, "patch_graph": sorted(c.patch_graph())}


# --- the stored file ---------------------------------------------------------------------------------------

_ARRAYS = ("quad_vertices", "quads", "patch_of_quad", "irregular", "irregular_valence", "on_triangle", "vertices",
           "triangles", "uv", "cut_faces", "cut_to_vertex", "fold_overs_cm")
_HEADER = ("grid_cm", "euler_characteristic", "coarse", "quad_euler_characteristic", "boundary_vertices",
           "quad_notes", "singularities", "seams", "seam_transitions", "flipped_triangles", "integer_error",
           "rounding", "solves", "map_notes", "helices", "warnings", "stage_seconds", "seconds")


def layout_to_npz(lay: Layout) -> bytes:
    """The layout as ``.npz`` bytes: each array under its name, the rest as JSON in ``header``."""
    header = {"format": LAYOUT_FORMAT, **{k: getattr(lay, k) for k in _HEADER}}
    buf = io.BytesIO()
    np.savez_compressed(buf, header=np.frombuffer(json.dumps(header).encode(), dtype=np.uint8),
                        **{k: getattr(lay, k) for k in _ARRAYS})
    return buf.getvalue()


def layout_from_npz(data: bytes) -> Layout:
    """A layout from :func:`layout_to_npz`'s bytes (no pickled objects are read)."""
    with np.load(io.BytesIO(data), allow_pickle=False) as z:
        header = json.loads(z["header"].tobytes())
        if header.pop("format", None) != LAYOUT_FORMAT:
            raise InputError("layout", "the stored layout is of another format; mesh the shape again")
        return Layout(**header, **{k: z[k] for k in _ARRAYS})


def layout_from_document(doc: Any) -> Layout:
    """A layout from a grid result's JSON (a layout job's result before layouts were stored as files) or the
    ``.layout.json`` ``ecofab knit layout`` writes (only the quads and the coarse mesh: no map)."""
    if not isinstance(doc, dict) or not isinstance(doc.get("quad_mesh"), dict) or \
            not isinstance(doc.get("coarse_mesh"), dict):
        raise InputError("layout", "the layout needs quad_mesh and coarse_mesh (the result of a knit layout job, "
                                   "or the .layout.json ecofab knit layout writes)", ["not a layout"])
    try:
        qm, cm = doc["quad_mesh"], doc["coarse_mesh"]
        V = np.asarray(qm["vertices"], dtype=float).reshape(-1, 3)
        Q = np.asarray(qm["quads"], dtype=int).reshape(-1, 4)
        patch_of_quad = -np.ones(len(Q), dtype=int)
        for p in cm["patches"]:
            patch_of_quad[np.asarray(p["quads"], dtype=int)] = int(p["id"])
        irregular = qm.get("irregular") or doc.get("irregular_vertices") or []
        taken = ("quad_mesh", "coarse_mesh", "vertices", "triangles", "uv", "cut_faces", "cut_to_vertex",
                 "fold_overs_cm", "euler_characteristic", "surface_euler_characteristic", "grid_cm",
                 "boundary_vertices")
        return Layout(
            grid_cm=float(doc.get("grid_cm") or 0.0),
            # the CLI's file names the surface's χ apart; a grid result's own χ is the surface's
            euler_characteristic=int(doc["surface_euler_characteristic"] if "surface_euler_characteristic" in doc
                                     else doc.get("euler_characteristic", 0)),
            quad_vertices=V, quads=Q, patch_of_quad=patch_of_quad,
            coarse={"separatrices": cm.get("separatrices", []), "patch_graph": cm.get("patch_graph", []),
                    "singularities": cm.get("singularities", []),
                    "euler_characteristic": cm.get("euler_characteristic", 0),
                    "patches": [{k: v for k, v in p.items() if k != "quads"} for p in cm["patches"]]},
            quad_euler_characteristic=int(qm.get("euler_characteristic", doc.get("euler_characteristic", 0))),
            irregular=np.asarray([x["vertex"] for x in irregular], dtype=int),
            irregular_valence=np.asarray([x["valence"] for x in irregular], dtype=int),
            on_triangle=np.asarray(qm.get("on_triangle") or [], dtype=float).reshape(-1, 3),
            boundary_vertices=int(qm.get("boundary_vertices", 0)), quad_notes=list(qm.get("notes", [])),
            vertices=np.asarray(doc.get("vertices") or [], dtype=float).reshape(-1, 3),
            triangles=np.asarray(doc.get("triangles") or [], dtype=int).reshape(-1, 3),
            uv=np.asarray(doc.get("uv") or [], dtype=float).reshape(-1, 2),
            cut_faces=np.asarray(doc.get("cut_faces") or [], dtype=int).reshape(-1, 3),
            cut_to_vertex=np.asarray(doc.get("cut_to_vertex") or [], dtype=int),
            fold_overs_cm=np.asarray(doc.get("fold_overs_cm") or [], dtype=float).reshape(-1, 3),
            **{k: doc[k] for k in _HEADER if k in doc and k not in taken and k != "coarse"})
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        raise InputError("layout", f"the layout's patches are not quad grids: {exc}") from None


# --- pattern -----------------------------------------------------------------------------------------------

@dataclass
class Pattern:
    """A generated pattern: the completed labelling's stitch graph (``knit``), the hand instructions, one knitout
    program per piece (each run on the virtual machine when asked, and always by our own stitch-graph check), the
    joins the machine leaves to sewing and the yarn."""

    gauge: str
    knit: KnitPattern
    hand: HandPattern
    programs: list[KnitoutProgram]
    #: every program passed the virtual machine (never when it was not asked)
    validated: bool
    #: our own check of each program (the stitch graph, floats, loops; always run: milliseconds)
    checks: list[ProgramCheck]
    #: the runs that continue a run of another program: sewn to it by hand
    machine_seams: list[dict[str, Any]]
    yarn: dict[str, Any]
    seconds: float
    #: graded: each size's name, factor, measurement and yarn (the hand pattern gives every size's numbers)
    sizes: list[dict[str, Any]] = field(default_factory=list)
    #: graded: each size's stitch graph, in the order of ``sizes`` (smallest first); empty for one size
    size_patterns: list[KnitPattern] = field(default_factory=list)
    #: the layout's quads ``(vertices (p, 3) cm, quads (q, 4))``, for the PDF's picture of the shape
    surface: tuple[np.ndarray, np.ndarray] | None = None
    #: per quad of ``surface``, the part (run id) that knits it (the picture colours the parts)
    face_part: list[int] | None = None

    def chart_svg(self, run: int) -> str:
        from .pattern.charts import chart_svg

        return chart_svg(self.knit, run)

    def pdf(self) -> bytes:
        """The pattern as a PDF: the picture of the shape, every size's schematic and charts, the text."""
        from .pattern.pattern_pdf import pattern_pdf

        kps = self.size_patterns
        # a graded pattern's text is written from its first size's stitch graph: the PDF reads its seam letters
        # off that one (pattern_pdf matches ``kp`` among ``sizes`` by identity)
        return pattern_pdf(kps[0] if kps else self.knit, self.hand, sizes=kps or None,
                           size_names=[s["name"] for s in self.sizes] or None, surface=self.surface,
                           face_part=self.face_part)

    def documents(self) -> dict[str, tuple[bytes, str]]:
        """What a person downloads, by name (the names :mod:`document_services` and :mod:`pattern_services` look
        for before making one again): ``chart-<run>.svg`` per part, ``schematic.svg`` (the shape at its own size),
        ``instructions.pdf``; graded, each size's ``schematic-<k>.svg`` and ``size-<k>-chart-<run>.svg`` (``k``
        from 0, smallest first)."""
        from .pattern.charts import chart_svg
        from .pattern.schematic import schematic_svg

        svg = "image/svg+xml"
        out = {f"chart-{r}.svg": (self.chart_svg(r).encode(), svg) for r in range(len(self.knit.runs))}
        out["schematic.svg"] = (schematic_svg(self.knit).encode(), svg)
        for k, (kp, size) in enumerate(zip(self.size_patterns, self.sizes, strict=True)):
            out[f"schematic-{k}.svg"] = (schematic_svg(kp, size_name=size["name"]).encode(), svg)
            for r in range(len(kp.runs)):
                out[f"size-{k}-chart-{r}.svg"] = (chart_svg(kp, r).encode(), svg)
        if not self.size_patterns:  # one size: size 0 is the shape at its own size
            out["schematic-0.svg"] = out["schematic.svg"]
        out["instructions.pdf"] = (self.pdf(), "application/pdf")
        return out


def pattern_inputs(lay: Layout, labels: LabelsInput, gauge: str) -> tuple[Labelling, Gauge]:
    """The labels read against the layout's patches and the gauge read: what a pattern request can be refused
    for at once (milliseconds; no solver)."""
    try:
        parsed = parse_labelling(labels_in(labels), lay.patches)
    except LabelError as exc:
        raise InputError("labels", f"labels: {exc}", [str(exc)], where=["labels", *exc.where]) from None
    try:
        return parsed, parse_gauge(gauge)
    except GaugeError as exc:
        raise _refused("gauge", exc) from None


def labelled(lay: Layout, labels: LabelsInput, complete: bool = True) -> LabelResult:
    """The labels checked on the layout (Z3, within its work budget) and, with ``complete``, finished with the
    fewest seams; knittable or not (``sat``), with the explanation."""
    try:
        parsed = parse_labelling(labels_in(labels), lay.patches)
    except LabelError as exc:
        raise InputError("labels", f"labels: {exc}", [str(exc)], where=["labels", *exc.where]) from None
    try:
        return complete_labelling(lay.patches, parsed) if complete else check_labelling(lay.patches, parsed)
    except LabellingTooComplex as exc:
        raise _refused("labels", exc) from None


def stitch_graph(lay: Layout, labels: LabelsInput, gauge: str) -> KnitPattern:
    """The stitch graph of the layout with its labels completed, at ``gauge`` ("22x30"); refused when the
    labelling is not knittable (with the explanation) or the shaping is too steep for the gauge."""
    _, g = pattern_inputs(lay, labels, gauge)
    result = labelled(lay, labels, complete=True)
    if not result.sat:
        raise InputError("labels", "the labelling is not knittable: " + "; ".join(result.explanation),
                         result.explanation)
    try:
        return knit_pattern(lay.patches, result, g)
    except StitchError as exc:
        raise _refused("gauge", exc) from None


def graded_hand_pattern(lay: Layout, kp: KnitPattern, sizes_cm: list[float], yarn: float
                        ) -> tuple[HandPattern, list[dict[str, Any]], list[KnitPattern]]:
    """The hand pattern of every size (``grading``: the shape scaled so its largest circumference is each size's,
    the labelling the same), each size's figures (name, factor, measurement, yarn) and each size's stitch graph,
    smallest first."""
    from .pattern.grading import GradingError, graded_patterns, largest_circumference_cm, size_name
    from .pattern.hand_pattern import hand_pattern_sizes

    order = sorted(sizes_cm)  # a graded pattern lists its sizes from the smallest
    try:
        kps = graded_patterns(lay.patches, kp.labels, kp.gauge, order)
    except (GradingError, StitchError) as exc:
        raise _refused("sizes", exc) from None
    own = largest_circumference_cm(kp)
    names = [size_name(cm) for cm in order]
    hand = hand_pattern_sizes(kps, names, metres_per_100g=yarn)
    figures = [{"name": n, "measurement_cm": cm, "factor": round(cm / own, 4),
                "largest_circumference_cm": round(largest_circumference_cm(k), 1), "stitches": k.stitches,
                "yarn": yarn_estimate(k, yarn)} for n, cm, k in zip(names, order, kps, strict=True)]
    return hand, figures, kps


def pattern(lay: Layout, labels: LabelsInput, gauge: str,
            yarn: float = DEFAULT_METRES_PER_100G, progress: Progress | None = None,
            validate: bool = True, sizes_cm: list[float] | None = None) -> Pattern:
    """The whole pattern of a labelled layout at ``gauge`` with a yarn of ``yarn`` metres per 100 g: the labelling
    completed, the stitch graph, the hand instructions (graded over ``sizes_cm`` when given: each size's largest
    circumference), a knitout program per part — each run on the virtual knitting machine when ``validate`` —, the
    joins the machine leaves to sewing and the yarn needed. The machine programs, ``chart_svg`` and yarn are of the
    shape at its own size; a graded pattern's materials give each size's yarn, and its PDF and
    :meth:`Pattern.documents` every size's schematic and charts."""
    from .pattern.pattern_pdf import face_parts  # reportlab with it: only once a pattern is made

    report = progress or _quiet
    t0 = time.perf_counter()
    report(0.05, "labelling the layout")
    kp = stitch_graph(lay, labels, gauge)
    report(0.2, f"{kp.stitches} stitches in {len(kp.runs)} parts; writing the instructions")
    sizes: list[dict[str, Any]] = []
    size_patterns: list[KnitPattern] = []
    if sizes_cm:
        hand, sizes, size_patterns = graded_hand_pattern(lay, kp, sizes_cm, yarn)
    else:
        hand = hand_pattern(kp, metres_per_100g=yarn)
    report(0.3, f"running {len(kp.runs)} parts on the virtual knitting machine" if validate
           else f"writing {len(kp.runs)} knitout programs")
    try:
        programs = knitout_programs(kp, validate=validate)
    except StitchError as exc:  # a part wider than the machine's beds, a cable wider than its racking
        raise _refused("gauge", exc) from None
    report(0.9, "checking each program's stitch graph")
    checks = [check_program(p.text, kp.parents, p.stitches) for p in programs]
    program_of = {run: i for i, p in enumerate(programs) for run in p.runs}
    machine_seams = []
    for r in kp.runs:  # a join the machine did not make (its source is knit in another program)
        sewn = sorted({x for src in r.starts.values() if src for x in src if program_of.get(x) != program_of.get(r.id)})
        if sewn:
            machine_seams.append({"run": r.id, "continues": sewn})
    return Pattern(gauge=gauge, knit=kp, hand=hand, programs=programs,
                   validated=bool(validate and programs and all(p.validated for p in programs)), checks=checks,
                   machine_seams=machine_seams, yarn=yarn_estimate(kp, yarn),
                   seconds=round(time.perf_counter() - t0, 3), sizes=sizes, size_patterns=size_patterns,
                   surface=(lay.quad_vertices, lay.quads), face_part=face_parts(kp, lay.patch_of_quad.tolist()))
