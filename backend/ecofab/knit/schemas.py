"""The knit tool's resources, each defined once: the REST validation, the job parameters, the OpenAPI document and
(through it) the frontend's TypeScript types come from these schemas. The annotations of a layout (the rules
file's content) are validated in shape here, in meaning by the core (``rules``, ``seams``, ``symmetry``).

Lengths cm; response fields every answer has are ``required``, ``allow_none`` where a value may be absent."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from marshmallow import Schema, ValidationError, fields, validate, validates

from ..fields import StrictBoolean, answer_list
from .defaults import DEFAULT_GAUGE, DEFAULT_METRES_PER_100G
from .pattern.grading_limits import MAX_SIZES, MIN_SIZES, SIZE_CM
from .pattern.sections import SECTION_KINDS

__all__ = ["ANNOTATION_KEYS", "MAX_LINE_POINTS", "AnnotationsSchema", "DesignBody", "DesignResult", "FieldParams",
           "FieldResult", "KnitStrokeSchema",
           "FixtureMeshBody", "FixtureMeshResult", "GridBody", "GridResult", "KnitDesignBody", "KnitDesignSchema",
           "KnitDesignSummary", "KnitDesignUpdate", "KnitLayout", "LayoutJobResult", "LayoutParams", "MeshGeometry",
           "MeshSummary", "PatternParams", "PatternResult", "RulesBody", "RulesCheck", "TemplateBody",
           "TemplateParams", "TemplateResult", "VocabularySchema"]

#: the keys of a rules document that reach the core
ANNOTATION_KEYS = ("grid_cm", "rules", "strokes", "seams", "features", "symmetry")
#: the most points of a drawn line: the core's ``knit.mesh.seams.MAX_SEAM_POINTS`` (not imported: it brings scipy
#: into the web process at start; a test checks the two agree)
MAX_LINE_POINTS = 2000
#: the composition rules' codes: the core's ``knit.mesh.rules.RULES`` (not imported, as above; a test checks them)
RULE_CODES = ("C1", "C2", "C3", "E1", "E2", "E3", "E4", "E5", "E6")
#: the label kinds' names: the core's ``Orientation``, ``Shaping`` and ``Lean`` (``knit.layout``; a test checks them)
ORIENTATION_NAMES = ("S", "E", "N", "W")
SHAPING_NAMES = ("none", "incdec", "short-rows")
LEAN_NAMES = ("even", "left", "right")


def _point(description: str, error: str | None = None, **kwargs: Any) -> fields.List:
    """A point or a direction, ``[x, y, z]`` (cm): three finite numbers."""
    return fields.List(fields.Float(), validate=validate.Length(equal=3, error=error or "give [x, y, z]"),
                       metadata={"description": description}, **kwargs)


def _polyline(description: str) -> fields.List:
    return fields.List(fields.List(fields.Float(), validate=validate.Length(equal=3)), required=True,
                       validate=validate.Length(min=2, max=MAX_LINE_POINTS,
                                                error=f"a list of 2–{MAX_LINE_POINTS} points [x, y, z] in cm"),
                       metadata={"description": description})


class KnitStrokeSchema(Schema):
    """A direction stroke drawn on the surface: its shape checked here, so ``{"points": "abc"}`` is a 422 naming
    the field, not a check that says ok (or a job that fails later)."""

    points = _polyline("[[x, y, z], …] cm, on the surface")
    direction = fields.String(load_default="course", validate=validate.OneOf(("course", "wale")),
                              metadata={"description": "the knitting direction along the stroke"})
    hard = StrictBoolean(load_default=False, metadata={"description": "a constraint, not a preference"})


class RulePlacementSchema(Schema):
    """A composition rule placed on the surface (seed Fig. 4.5)."""

    rule = fields.String(required=True, validate=validate.OneOf(RULE_CODES),
                         metadata={"description": "C1–C3 (contractions, +1), E1–E6 (expansions, −1)"})
    at = _point("cm, a point on (or next to) the surface", required=True)
    spread_cm = fields.Float(validate=validate.Range(min=0, error="a distance ≥ 0 in cm"),
                             metadata={"description": "radius of the ring its singularities sit on (default 0: three "
                                                      "mean edge lengths)"})
    axis = _point("the direction a pair lies along (a patch's sides run along it), along the surface",
                  allow_none=True)


class SeamLineSchema(Schema):
    """A seam drawn on the surface: the mesh is cut there and the pieces sewn."""

    points = _polyline("[[x, y, z], …] cm, on the surface")
    closed = StrictBoolean(metadata={"description": "back to the first point (default false)"})


class FeatureLineSchema(SeamLineSchema):
    """A line the rows or columns follow (a neckline, a colour change)."""

    seam = StrictBoolean(metadata={"description": "cut open too (default false)"})


#: (braces doubled: marshmallow formats its messages)
_SYMMETRY_SHAPE = 'symmetry is {{"point": [x, y, z], "normal": [x, y, z]}} with a non-zero normal (cm)'


class SymmetrySchema(Schema):
    """A symmetry plane: the other half gets every annotation mirrored."""

    point = _point("cm, on the plane", _SYMMETRY_SHAPE, required=True,
                   error_messages={"required": _SYMMETRY_SHAPE})
    normal = _point("the plane's normal (not zero)", _SYMMETRY_SHAPE, required=True,
                    error_messages={"required": _SYMMETRY_SHAPE})


class AnnotationsSchema(Schema):
    """A rules document: what is placed on a surface before it is laid out. Loaded as JSON (a job's parameters
    and a saved design keep it as sent); :func:`annotations_of` makes it the core's typed ``Annotations``."""

    grid_cm = fields.Float(allow_none=True, validate=validate.Range(min=0.01, max=1000),
                           metadata={"description": "quad size, cm"})
    rules = fields.List(fields.Nested(RulePlacementSchema), validate=validate.Length(max=200),
                        metadata={"description": "the composition rules placed"})
    strokes = fields.List(fields.Nested(KnitStrokeSchema), validate=validate.Length(max=50),
                          metadata={"description": "direction strokes"})
    seams = fields.List(fields.Nested(SeamLineSchema), validate=validate.Length(max=50),
                        metadata={"description": "cut and sewn"})
    features = fields.List(fields.Nested(FeatureLineSchema), validate=validate.Length(max=50),
                           metadata={"description": "lines the rows or columns follow"})
    symmetry = fields.Nested(SymmetrySchema, allow_none=True,
                             metadata={"description": "the other half gets every annotation mirrored"})


def _problem_paths(messages: Any, path: tuple[str | int, ...] = ()) -> list[tuple[tuple[str | int, ...], str]]:
    """marshmallow's nested messages as (path, message) pairs, in the document's order."""
    if isinstance(messages, dict):
        return [pair for key, sub in messages.items()
                for pair in _problem_paths(sub, (*path, int(key) if isinstance(key, int) else str(key)))]
    if isinstance(messages, list) and all(isinstance(m, str) for m in messages):
        return [(path, m) for m in messages]
    return [pair for m in (messages if isinstance(messages, list) else [messages])
            for pair in _problem_paths(m, path)]


def said_where(path: tuple[str | int, ...]) -> str:
    """A path in a document as a person reads it: ``("patches", 0, "orientation")`` → ``patches[0].orientation``."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out


class DocumentRejected(ValueError):
    """A rules or labels document of the wrong shape. ``input`` is the document's top-level key at fault
    (``rules``, ``labels`` …), ``problems`` each thing wrong as ``path: message`` and ``where`` the first one's path
    (``("rules", 0, "at")``); ``messages`` marshmallow's, nested as the document is."""

    def __init__(self, input: str, problems: list[str], where: tuple[str | int, ...],  # noqa: A002 — its name
                 messages: Any) -> None:
        super().__init__(problems[0])
        self.input, self.problems, self.where, self.messages = input, problems, where, messages


def _loaded(schema: Schema, doc: Any, what: str, prefix: tuple[str, ...] = ()) -> dict[str, Any]:
    try:
        return schema.load(doc if doc is not None else {})
    except ValidationError as exc:
        pairs = _problem_paths(exc.messages) or [((), str(exc))]
        problems = [f"{said_where((*prefix, *path)) or what}: {m}" for path, m in pairs]
        where = (*prefix, *pairs[0][0])
        raise DocumentRejected(str(where[0]) if where else what, problems, where, exc.messages) from None


def annotations_of(data: Mapping[str, Any]):  # noqa: ANN201 — the core's type, imported when called
    """The core's typed ``Annotations`` of a rules document :class:`AnnotationsSchema` loaded (a request body, a
    job's parameters): the defaults filled in, points as tuples."""
    from .mesh.annotations import Annotations, DrawnLine, Stroke, StrokeDirection, SymmetryPlane
    from .mesh.rules import RulePlacement

    def pt(v: Any) -> tuple[float, float, float]:
        return (float(v[0]), float(v[1]), float(v[2]))

    def line(d: Mapping[str, Any]) -> DrawnLine:
        return DrawnLine(tuple(pt(p) for p in d["points"]), bool(d.get("closed", False)), bool(d.get("seam", False)))

    sym = data.get("symmetry")
    return Annotations(
        grid_cm=data.get("grid_cm"),
        rules=tuple(RulePlacement(r["rule"], pt(r["at"]), float(r.get("spread_cm") or 0.0),
                                  pt(r["axis"]) if r.get("axis") is not None else None)
                    for r in data.get("rules") or ()),
        strokes=tuple(Stroke(tuple(pt(p) for p in s["points"]), StrokeDirection(s.get("direction", "course")),
                             bool(s.get("hard", False))) for s in data.get("strokes") or ()),
        seams=tuple(line(d) for d in data.get("seams") or ()),
        features=tuple(line(d) for d in data.get("features") or ()),
        symmetry=SymmetryPlane(pt(sym["point"]), pt(sym["normal"])) if sym is not None else None)


def read_annotations(doc: Any):  # noqa: ANN201, ANN401 — the core's type, imported when called
    """A rules document from outside (a rules file, a stored layout's, a test's) checked in shape and made typed;
    :class:`DocumentRejected` names the entry at fault (``rules[0].at: …``)."""
    if not isinstance(doc, Mapping):
        raise DocumentRejected("rules", ['a rules document is a JSON object: {"grid_cm": 2.0, "rules": [...]}'], (),
                               {})
    # keys a rules file may carry besides (a title, a comment) are not the core's: left out, as they always were
    kept = {k: v for k, v in doc.items() if k in ANNOTATION_KEYS and v is not None}
    return annotations_of(_loaded(AnnotationsSchema(), kept, "rules"))


# --- job parameters ----------------------------------------------------------------------------------------

class FieldParams(AnnotationsSchema):
    mesh_id = fields.String(required=True, validate=validate.Length(min=1, max=64))


class LayoutParams(AnnotationsSchema):
    mesh_id = fields.String(required=True, validate=validate.Length(min=1, max=64))
    grid_cm = fields.Float(required=True, validate=validate.Range(min=0.01, max=1000),
                           metadata={"description": "quad size, cm"})


class TemplateParams(AnnotationsSchema):
    mesh_ids = fields.List(fields.String(validate=validate.Length(min=1, max=64)), required=True,
                           validate=validate.Length(min=1, max=12),
                           metadata={"description": "the variations: stored meshes with the same triangles"})
    grid_cm = fields.Float(required=True, validate=validate.Range(min=0.01, max=1000),
                           metadata={"description": "quad size, cm"})


class RulesBody(AnnotationsSchema):
    pass


class GridBody(RulesBody):
    pass


class TemplateBody(RulesBody):
    mesh_ids = fields.List(fields.String(), required=True, validate=validate.Length(min=1, max=12),
                           metadata={"description": "the variations: stored meshes with the same triangles"})


# --- responses ---------------------------------------------------------------------------------------------



class BoundingBox(Schema):
    min = fields.List(fields.Float(), required=True)
    max = fields.List(fields.Float(), required=True)
    size = fields.List(fields.Float(), required=True)


class MeshSummary(Schema):
    id = fields.String(required=True)
    name = fields.String(required=True)
    vertices = fields.Integer(required=True)
    faces = fields.Integer(required=True)
    euler_characteristic = fields.Integer(required=True)
    genus = fields.Integer(required=True)
    boundaries = fields.Integer(required=True)
    bounding_box_cm = fields.Nested(BoundingBox, required=True)
    mean_edge_cm = fields.Float(required=True)
    notes = fields.List(fields.String(), required=True, metadata={"description": "what the clean-up did"})


class SingularitySchema(Schema):
    vertex = fields.Integer(required=True)
    index = fields.Float(required=True, metadata={"description": "the field's index there (±1/4: a 3- or 5-valent "
                                                                 "vertex)"})
    index_fraction = fields.String(required=True)
    position_cm = fields.List(fields.Float(), required=True)
    rule = fields.Integer(required=True, allow_none=True, metadata={"description": "the rule that placed it"})


class FoundSingularity(Schema):
    vertex = fields.Integer(required=True)
    index = fields.Float(required=True)
    position_cm = fields.List(fields.Float(), required=True)


class RulesCheck(Schema):
    ok = fields.Boolean(required=True)
    problems = fields.List(fields.String(), required=True, metadata={"description": "in knitter's terms"})
    grid_cm = fields.Float(required=True, allow_none=True)
    euler_characteristic = fields.Integer(required=True)
    singularities = fields.List(fields.Nested(SingularitySchema), required=True)


class FieldResult(Schema):
    """The result of a field job (knit.field)."""

    euler_characteristic = fields.Integer(required=True)
    genus = fields.Integer(required=True)
    boundaries = fields.Integer(required=True)
    singularities = fields.List(fields.Nested(SingularitySchema), required=True,
                                metadata={"description": "prescribed, where the rules put them"})
    found = fields.List(fields.Nested(FoundSingularity), required=True,
                        metadata={"description": "the field's singular vertices and indices"})
    exact = fields.Boolean(required=True,
                           metadata={"description": "found equals prescribed (the field's index at every vertex)"})
    libigl_agrees = fields.Boolean(required=True,
                                   metadata={"description": "libigl's mismatch count finds the same fractional ones"})
    residual = fields.Float(required=True)
    faces = fields.Integer(required=True)
    vertices = answer_list(fields.List(fields.Float()), "(n, 3) cm")
    triangles = fields.List(fields.List(fields.Integer()), required=True)
    course = answer_list(fields.List(fields.Float()), "(m, 3) unit course direction per face")
    wale = answer_list(fields.List(fields.Float()), "(m, 3) unit wale direction per face")
    seconds = fields.Float(required=True)


class SeamTransition(Schema):
    quarter_turns = fields.Integer(required=True)
    translation = answer_list(fields.Integer(), "integer (u, v)")


class HelixSchema(Schema):
    quads = fields.Integer(required=True)
    closed = fields.Boolean(required=True)
    polyline_cm = answer_list(fields.List(fields.Float()), "the spiral row, cm")
    suggestion = fields.String(required=True, metadata={"description": "what to change (a seam, a rule)"})


class IrregularVertex(Schema):
    vertex = fields.Integer(required=True)
    valence = fields.Integer(required=True)
    position_cm = fields.List(fields.Float(), required=True)


class QuadMeshSchema(Schema):
    vertices = answer_list(fields.List(fields.Float()), "(n, 3) cm")
    quads = fields.List(fields.List(fields.Integer()), required=True)
    euler_characteristic = fields.Integer(required=True)
    irregular = fields.List(fields.Nested(IrregularVertex), required=True)
    boundary_vertices = fields.Integer(required=True)
    notes = fields.List(fields.String(), required=True)
    # a triangle index (an integer) and two coordinates: numbers as they are, not all written as floats
    on_triangle = answer_list(fields.List(fields.Raw(metadata={"type": "number"})),
                              "per quad vertex: [triangle, u, v] on the map")


class PatchSide(Schema):
    vertices = answer_list(fields.Integer())
    quads_along = fields.Integer(required=True)
    kind = fields.String(required=True)
    closed = fields.Boolean(required=True)


class PatchSchema(Schema):
    id = fields.Integer(required=True)
    quads = answer_list(fields.Integer())
    sides = fields.List(fields.Nested(PatchSide), required=True)
    directions = answer_list(fields.List(fields.Float()), "course and wale, unit")
    area_cm2 = fields.Float(required=True)


class CoarseMeshSchema(Schema):
    patches = fields.List(fields.Nested(PatchSchema), required=True)
    separatrices = fields.List(fields.List(fields.Integer()), required=True)
    patch_graph = fields.List(fields.List(fields.Integer()), required=True, metadata={"description": "[a, b] pairs"})
    singularities = fields.List(fields.Nested(SingularitySchema), required=True)
    euler_characteristic = fields.Integer(required=True)


class StageSeconds(Schema):
    prepare = fields.Float(required=True)
    field = fields.Float(required=True)
    grid_map = fields.Float(required=True)
    quads = fields.Float(required=True)


class GridResult(Schema):
    """A layout as the grid map made it: the map, its seams, helices, the quads and the patches."""

    euler_characteristic = fields.Integer(required=True)
    grid_cm = fields.Float(required=True)
    warnings = fields.List(fields.String(), required=True,
                           metadata={"description": "fold-overs, holes, spirals from hard strokes"})
    singularities = fields.List(fields.Nested(SingularitySchema), required=True)
    seams = fields.Integer(required=True)
    seam_transitions = fields.List(fields.Nested(SeamTransition), required=True)
    flipped_triangles = fields.Integer(required=True)
    integer_error = fields.Float(required=True)
    rounding = fields.String(required=True)
    fold_overs_cm = answer_list(fields.List(fields.Float()), "where the map folds over")
    solves = fields.Integer(required=True)
    map_notes = fields.List(fields.String(), required=True,
                            metadata={"description": "what the map did: stiffening, turns, loops"})
    helices = fields.List(fields.Nested(HelixSchema), required=True)
    uv = answer_list(fields.List(fields.Float()), "(n_cut, 2) grid units")
    cut_faces = fields.List(fields.List(fields.Integer()), required=True)
    cut_to_vertex = answer_list(fields.Integer())
    vertices = answer_list(fields.List(fields.Float()), "(n, 3) cm: the mesh the map is on")
    triangles = fields.List(fields.List(fields.Integer()), required=True)
    quad_mesh = fields.Nested(QuadMeshSchema, required=True)
    coarse_mesh = fields.Nested(CoarseMeshSchema, required=True)
    stage_seconds = fields.Nested(StageSeconds, required=True)
    seconds = fields.Float(required=True)


class KnitLayout(GridResult):
    """A stored layout (GET /layouts/<id>): the grid result it was made as, with its id and mesh."""

    id = fields.String(required=True)
    mesh_id = fields.String(required=True, allow_none=True, metadata={"description": "the mesh it was made from"})


class LayoutJobResult(Schema):
    """The result of a layout job (knit.layout: POST /layouts, /meshes/<id>/grid): the layout it stored (read it
    with GET /layouts/<layout_id>) and a summary."""

    layout_id = fields.String(required=True)
    grid_cm = fields.Float(required=True)
    quads = fields.Integer(required=True)
    patches = fields.Integer(required=True)
    euler_characteristic = fields.Integer(required=True, metadata={"description": "the quads' χ"})
    surface_euler_characteristic = fields.Integer(required=True)
    irregular_vertices = fields.Integer(required=True)
    helices = fields.Integer(required=True)
    flipped_triangles = fields.Integer(required=True)
    warnings = fields.List(fields.String(), required=True)
    seconds = fields.Float(required=True)


class TemplateIrregular(Schema):
    vertex = fields.Integer(required=True)
    valence = fields.Integer(required=True)


class TemplateResult(Schema):
    """The result of a template job (knit.template)."""

    variations = fields.Integer(required=True)
    grid_cm = fields.Float(required=True)
    quads = fields.List(fields.List(fields.Integer()), required=True,
                        metadata={"description": "shared by every variation"})
    euler_characteristic = fields.Integer(required=True)
    irregular = fields.List(fields.Nested(TemplateIrregular), required=True,
                            metadata={"description": "positions differ per variation: see positions_cm"})
    positions_cm = fields.List(fields.List(fields.List(fields.Float())), required=True,
                               metadata={"description": "per variation, the quad vertices (k, 3)"})
    helices = fields.Integer(required=True)
    seconds = fields.Float(required=True)


# --- labelling and patterns ---------------------------------------------------------------------------------

class PatchLabelSchema(Schema):
    """One patch's labels; each one left out (or null) is for the completion to choose."""

    patch = fields.Integer(required=True, strict=True, metadata={"description": "the patch's id (PatchView.id)"})
    orientation = fields.String(allow_none=True, validate=validate.OneOf(ORIENTATION_NAMES),
                                metadata={"description": "the side of the patch's grid its rows progress towards"})
    shaping = fields.String(allow_none=True, validate=validate.OneOf(SHAPING_NAMES),
                            metadata={"description": "none, increases and decreases, or short rows"})
    lean = fields.String(allow_none=True, validate=validate.OneOf(LEAN_NAMES),
                         metadata={"description": "where increases and decreases go (needs incdec)"})
    texture = fields.String(allow_none=True, validate=validate.Length(min=1, max=40),
                            metadata={"description": "a library texture (Vocabulary.textures) or one of textures"})


class SeamLabelSchema(Schema):
    side = fields.Integer(required=True, strict=True, metadata={"description": "an interior side's id (either of "
                                                                              "the pair)"})
    seam = StrictBoolean(required=True, metadata={"description": "true: enforce a seam; false: forbid one"})


class LabelsSchema(Schema):
    """The labels of a layout, every one optional: per patch, per interior side, equal counts and the user's own
    textures. Loaded as JSON (a job's parameters, a saved design); :func:`labels_of` makes it the core's typed
    ``LabelsRequest``."""

    patches = fields.List(fields.Nested(PatchLabelSchema), metadata={"description": "per patch"})
    seams = fields.List(fields.Nested(SeamLabelSchema), metadata={"description": "per interior side"})
    equal_counts = fields.List(fields.List(fields.Integer(strict=True), validate=validate.Length(equal=2)),
                               metadata={"description": "[side, side] pairs with equal stitch (or row) counts"})
    textures = fields.Dict(keys=fields.String(), values=fields.List(fields.String()),
                           metadata={"description": "name → chart rows (k / p / cable letters, right-side view, "
                                                    "bottom row first)"})


def labels_of(data: Mapping[str, Any] | None):  # noqa: ANN201 — the core's type, imported when called
    """The core's typed ``LabelsRequest`` of a labels document :class:`LabelsSchema` loaded."""
    from .layout.labelling import LabelsRequest, Lean, Orientation, PatchLabelRequest, SeamRequest, Shaping

    data = data or {}

    def kind(enum: Any, names: tuple[str, ...], value: str | None) -> Any:
        return None if value is None else enum(names.index(value))

    return LabelsRequest(
        patches=tuple(PatchLabelRequest(p["patch"], kind(Orientation, ORIENTATION_NAMES, p.get("orientation")),
                                        kind(Shaping, SHAPING_NAMES, p.get("shaping")),
                                        kind(Lean, LEAN_NAMES, p.get("lean")), p.get("texture"))
                      for p in data.get("patches") or ()),
        seams=tuple(SeamRequest(x["side"], x["seam"]) for x in data.get("seams") or ()),
        equal_counts=tuple((a, b) for a, b in data.get("equal_counts") or ()),
        textures={str(k): tuple(v) for k, v in (data.get("textures") or {}).items()})


def read_labels(doc: Any):  # noqa: ANN201, ANN401 — the core's type, imported when called
    """A labels document from outside (a labels file, a stored job's, a test's) checked in shape and made typed;
    :class:`DocumentRejected` names the entry at fault (``labels.patches[0].orientation: …``)."""
    if doc is None:
        doc = {}
    if not isinstance(doc, Mapping):
        raise DocumentRejected("labels", ["labels: the labels must be a JSON object"], ("labels",), {})
    return labels_of(_loaded(LabelsSchema(), doc, "labels", ("labels",)))


_LAYOUT_ID = {"description": "a stored layout (a layout job's result names it)"}


class DesignBody(Schema):
    layout_id = fields.String(required=True, validate=validate.Length(min=1, max=64), metadata=_LAYOUT_ID)
    labels = fields.Nested(LabelsSchema, load_default=dict)
    complete = StrictBoolean(load_default=True,
                             metadata={"description": "finish the labelling with the fewest seams (else: check)"})


class PatternParams(Schema):
    layout_id = fields.String(required=True, validate=validate.Length(min=1, max=64), metadata=_LAYOUT_ID)
    labels = fields.Nested(LabelsSchema, load_default=dict)
    gauge = fields.String(load_default=DEFAULT_GAUGE, validate=validate.Length(max=20),
                          metadata={"description": "stitches x rows per 10 cm, e.g. 22x30"})
    metres_per_100g = fields.Float(load_default=DEFAULT_METRES_PER_100G, validate=validate.Range(min=10, max=5000),
                                   metadata={"description": "the yarn's length per 100 g"})
    machine_check = StrictBoolean(load_default=True,
                                  metadata={"description": "run every program on the virtual knitting machine"})
    sizes = fields.List(
        fields.Float(validate=validate.Range(min=SIZE_CM[0], max=SIZE_CM[1],
                                             error=f"a size is its measurement in cm, {SIZE_CM[0]:g}–{SIZE_CM[1]:g}")),
        load_default=None, allow_none=True,
        validate=validate.Length(min=MIN_SIZES, max=MAX_SIZES, error=f"give {MIN_SIZES}–{MAX_SIZES} sizes"),
        metadata={"description": "graded sizes: each size's largest circumference (the widest round; for a shape "
                                 "knit flat, its widest row), cm, e.g. head circumferences [50, 54, 58]; the hand "
                                 "pattern gives every number for every size"})

    @validates("sizes")
    def _distinct_sizes(self, value: list[float] | None, **_: Any) -> None:
        if value is not None and len(set(value)) != len(value):
            raise ValidationError("each size must be different")


class PatchLabelView(Schema):
    patch = fields.Integer(required=True)
    orientation = fields.String(required=True, allow_none=True)
    shaping = fields.String(required=True, allow_none=True)
    lean = fields.String(required=True, allow_none=True)
    texture = fields.String(required=True, allow_none=True)


class SeamLabelView(Schema):
    side = fields.Integer(required=True)
    seam = fields.Boolean(required=True)


class LabelsView(Schema):
    patches = fields.List(fields.Nested(PatchLabelView), required=True)
    seams = fields.List(fields.Nested(SeamLabelView), required=True)
    equal_counts = fields.List(fields.List(fields.Integer()), required=True)
    textures = fields.Dict(keys=fields.String(), values=fields.List(fields.String()), required=True)


class StartRow(Schema):
    patch = fields.Integer(required=True)
    row = fields.Integer(required=True)


class LabelResultView(Schema):
    knittable = fields.Boolean(required=True)
    labels = fields.Nested(LabelsView, required=True, allow_none=True,
                           metadata={"description": "the complete labelling (when knittable)"})
    seams = fields.List(fields.Integer(), required=True, metadata={"description": "side ids sewn"})
    pieces = fields.List(fields.List(fields.Integer()), required=True, metadata={"description": "patch ids"})
    start_rows = fields.List(fields.Nested(StartRow), required=True)
    explanation = fields.List(fields.String(), required=True, metadata={"description": "why not, when not"})
    patches_named = fields.List(fields.Integer(), required=True)
    seconds = fields.Float(required=True)
    shaping_notes = fields.List(fields.String(), required=True, metadata={
        "description": "per patch, what its shaping does to its shape (a bend becoming short rows, rounds that "
                       "shrink) and, where the shape is lost, why; counts at the default gauge; empty when not "
                       "knittable"})


class LayoutSide(Schema):
    id = fields.Integer(required=True)
    patch = fields.Integer(required=True)
    facing = fields.String(required=True, validate=validate.OneOf(["S", "E", "N", "W"]))
    other = fields.Integer(required=True, allow_none=True, metadata={"description": "the patch across; null: edge"})
    twin = fields.Integer(required=True, allow_none=True, metadata={"description": "the same edges seen from there"})
    quads_along = fields.Integer(required=True)
    length_cm = fields.Float(required=True)


class PatchView(Schema):
    id = fields.Integer(required=True)
    quads = fields.Integer(required=True)
    tube = fields.Boolean(required=True)


class DesignResult(Schema):
    result = fields.Nested(LabelResultView, required=True)
    sides = fields.List(fields.Nested(LayoutSide), required=True)
    patches = fields.List(fields.Nested(PatchView), required=True)


class RunStart(Schema):
    patch = fields.Integer(required=True)
    cast_on = fields.Boolean(required=True)
    from_runs = fields.List(fields.Integer(), required=True)


class RunView(Schema):
    id = fields.Integer(required=True, metadata={"description": "the part's index (from 0, in URLs)"})
    part = fields.Integer(required=True, metadata={"description": "the part's number as the text, PDF and page "
                                                                  "say it (id + 1)"})
    piece = fields.Integer(required=True, metadata={"description": "the piece's index (from 0; 'piece 1' is 0)"})
    patches = fields.List(fields.Integer(), required=True)
    closed = fields.Boolean(required=True, metadata={"description": "worked in the round"})
    levels = fields.List(fields.Integer(), required=True)
    starts = fields.List(fields.Nested(RunStart), required=True)
    rows = fields.Integer(required=True)
    short_rows = fields.Integer(required=True)
    first_count = fields.Integer(required=True)
    last_count = fields.Integer(required=True)
    counts = fields.List(fields.Integer(), required=True, metadata={"description": "stitches per full row"})
    height_cm = fields.Float(required=True)


class HandSection(Schema):
    heading = fields.String(required=True)
    lines = fields.List(fields.String(), required=True)
    kind = fields.String(required=True, validate=validate.OneOf(SECTION_KINDS),
                         metadata={"description": "what the section is: " + ", ".join(SECTION_KINDS)})


class MaterialsView(Schema):
    """What a knitter gathers (``materials.Materials``): the one yarn estimate, the needle for the gauge."""

    weight_class = fields.String(required=True, metadata={"description": "Craft Yarn Council weight class"})
    weight_number = fields.Integer(required=True, metadata={"description": "its number, 0 (lace) – 7 (jumbo)"})
    metres = fields.Float(required=True, metadata={"description": "to the centimetre; the text says it to the metre"})
    yards = fields.Integer(required=True, metadata={"description": "rounded up"})
    grams = fields.Float(required=True, metadata={"description": "of the chosen yarn"})
    metres_per_100g = fields.Float(required=True)
    needle_mm = fields.Float(required=True)
    needle_us = fields.String(required=True)
    notions = fields.List(fields.String(), required=True)
    pieces = fields.List(fields.Dict(), required=True)


class HandView(Schema):
    text = fields.String(required=True)
    sections = fields.List(fields.Nested(HandSection), required=True)
    materials = fields.Nested(MaterialsView, required=True)
    seam_letters = fields.Dict(keys=fields.String(), values=fields.String(), required=True,
                               metadata={"description": "letter → the seam or marker it names"})
    parts = fields.List(fields.Dict(), required=True, metadata={"description": "each part, numbered from 1"})
    abbreviations = fields.Dict(keys=fields.String(), values=fields.String(), required=True,
                                metadata={"description": "the abbreviations the text uses"})
    sizes = fields.List(fields.Dict(), load_default=list,
                        metadata={"description": "graded: each size's name and materials, smallest first"})


class MachineCheckView(Schema):
    """Our own check of a program: a simulation of the machine over the stitch graph (``machine_check``)."""

    ok = fields.Boolean(required=True)
    summary = fields.String(required=True)
    errors = fields.List(fields.String(), required=True, metadata={"description": "each 'line N: …', 20 at most"})
    loops = fields.Integer(required=True)
    passes = fields.Integer(required=True)
    longest_float = fields.Integer(required=True, metadata={"description": "needles"})
    max_loops_on_needle = fields.Integer(required=True)
    stitches_matched = fields.Integer(required=True)
    stitches_expected = fields.Integer(required=True, allow_none=True)


class KnitoutView(Schema):
    run = fields.Integer(required=True, metadata={"description": "the first part (run) it knits"})
    runs = fields.List(fields.Integer(), required=True, metadata={"description": "every part it knits, in order"})
    machine_check = fields.Nested(MachineCheckView, required=True)
    lines = fields.Integer(required=True)
    validated = fields.Boolean(required=True)
    error = fields.String(required=True, allow_none=True, metadata={"description": "what the machine refused"})
    loops = fields.Integer(required=True)
    seconds = fields.Float(required=True)
    notes = fields.List(fields.String(), required=True)
    text = fields.String(required=True, metadata={"description": "the ;!knitout-2 program"})


class MachineSeam(Schema):
    run = fields.Integer(required=True)
    continues = fields.List(fields.Integer(), required=True)


class YarnPiece(Schema):
    piece = fields.Integer(required=True, metadata={"description": "numbered from 1, as in the text"})
    stitches = fields.Integer(required=True)
    metres = fields.Float(required=True)
    grams = fields.Float(required=True)


class YarnView(Schema):
    """The yarn estimate (``materials.yarn_estimate``): the same numbers as the text's and the PDF's."""

    pieces = fields.List(fields.Nested(YarnPiece), required=True)
    stitches = fields.Integer(required=True)
    metres = fields.Float(required=True)
    grams = fields.Float(required=True, metadata={"description": "of the chosen yarn"})
    loop_length_cm = fields.Float(required=True)
    metres_per_100g = fields.Float(required=True)
    assumption = fields.String(required=True)


class SizeView(Schema):
    """One graded size: the shape scaled by ``factor`` so its largest circumference is the size's."""

    name = fields.String(required=True, metadata={"description": "as the text names it, '54 cm'"})
    measurement_cm = fields.Float(required=True)
    factor = fields.Float(required=True, metadata={"description": "the size over the shape's own"})
    largest_circumference_cm = fields.Float(required=True, metadata={"description": "of its stitches"})
    stitches = fields.Integer(required=True)
    yarn = fields.Nested(YarnView, required=True)


class PatternResult(Schema):
    """The result of a pattern job (knit.pattern)."""

    labels = fields.Nested(LabelResultView, required=True)
    gauge = fields.String(required=True)
    stitches = fields.Integer(required=True)
    runs = fields.List(fields.Nested(RunView), required=True)
    hand = fields.Nested(HandView, required=True)
    knitout = fields.List(fields.Nested(KnitoutView), required=True)
    validated = fields.Boolean(required=True, metadata={"description": "every program passed the virtual machine"})
    checked = fields.Boolean(required=True, metadata={"description": "every program passed our own machine check"})
    machine_seams = fields.List(fields.Nested(MachineSeam), required=True)
    yarn = fields.Nested(YarnView, required=True)
    sizes = fields.List(fields.Nested(SizeView), load_default=list,
                        metadata={"description": "graded sizes, smallest first (empty for one size)"})
    notes = fields.List(fields.String(), required=True)
    seconds = fields.Float(required=True)


# --- the knit page: vocabulary, fixtures, geometry, saved designs ----------------------------------------------

class KnitRuleEntry(Schema):
    code = fields.String(required=True, metadata={"description": "C1–C3 (contractions), E1–E6 (expansions)"})
    title = fields.String(required=True, metadata={"description": "the menu's name, in a knitter's words"})
    makes = fields.String(required=True)
    kind = fields.String(required=True, validate=validate.OneOf(["contraction", "expansion"]))
    singularities = fields.List(fields.String(), required=True, metadata={"description": "indices, e.g. 1/4"})
    index_sum = fields.String(required=True, metadata={"description": "+1 for a contraction, −1 for an expansion"})


class KnitFixtureEntry(Schema):
    name = fields.String(required=True)
    title = fields.String(required=True)


class VocabularySchema(Schema):
    rules = fields.List(fields.Nested(KnitRuleEntry), required=True)
    textures = fields.Dict(keys=fields.String(), values=fields.List(fields.String()), required=True,
                           metadata={"description": "name → chart rows (k / p, right-side view, bottom row first)"})
    fixtures = fields.List(fields.Nested(KnitFixtureEntry), required=True)


class FixtureMeshBody(Schema):
    name = fields.String(required=True, validate=validate.Length(min=1, max=40),
                         metadata={"description": "a generated fixture: hat, tube, capsule, pants, elbow, torus"})


class FixtureMeshResult(Schema):
    mesh = fields.Nested(MeshSummary, required=True)
    annotations = fields.Nested(AnnotationsSchema, required=True,
                                metadata={"description": "the composition the fixture is meant for"})


class MeshGeometry(Schema):
    id = fields.String(required=True)
    vertices = answer_list(fields.List(fields.Float()), "(n, 3) cm")
    triangles = answer_list(fields.List(fields.Integer()), "(m, 3) vertex indices")


class KnitDesignBody(Schema):
    name = fields.String(load_default="My knit", validate=validate.Length(min=1, max=200))
    mesh_id = fields.String(load_default=None, allow_none=True, validate=validate.Length(min=1, max=64))
    annotations = fields.Nested(AnnotationsSchema, load_default=dict, metadata={"description": "the rules document"})
    layout_id = fields.String(load_default=None, allow_none=True, validate=validate.Length(min=1, max=64),
                              metadata={"description": "the layout made from it"})
    labels = fields.Nested(LabelsSchema, load_default=dict)
    gauge = fields.String(load_default=DEFAULT_GAUGE, validate=validate.Length(max=20))
    metres_per_100g = fields.Float(load_default=DEFAULT_METRES_PER_100G, validate=validate.Range(min=10, max=5000))


class KnitDesignUpdate(KnitDesignBody):
    version = fields.Integer(required=True, strict=True,
                             metadata={"description": "the version it was loaded at (409 if saved elsewhere since)"})


class KnitDesignSchema(Schema):
    id = fields.String(required=True)
    version = fields.Integer(required=True)
    name = fields.String(required=True)
    mesh_id = fields.String(required=True, allow_none=True)
    annotations = fields.Nested(AnnotationsSchema, required=True)
    layout_id = fields.String(required=True, allow_none=True)
    labels = fields.Nested(LabelsSchema, required=True)
    gauge = fields.String(required=True)
    metres_per_100g = fields.Float(required=True)
    created_at = fields.String(required=True, allow_none=True)
    updated_at = fields.String(required=True, allow_none=True)


class KnitDesignSummary(Schema):
    id = fields.String(required=True)
    name = fields.String(required=True)
    version = fields.Integer(required=True)
    updated_at = fields.String(required=True, allow_none=True)
