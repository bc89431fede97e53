"""The knit tool's resources, each defined once: the REST validation, the job parameters, the OpenAPI document and
(through it) the frontend's TypeScript types come from these schemas. The annotations of a layout (the rules
file's content) are validated in shape here, in meaning by the core (``rules``, ``seams``, ``symmetry``).

Lengths cm; response fields every answer has are ``required``, ``allow_none`` where a value may be absent."""

from __future__ import annotations

from marshmallow import Schema, fields, validate

from ..fields import answer_list

__all__ = ["ANNOTATION_KEYS", "AnnotationsSchema", "FieldParams", "FieldResult", "GridBody", "GridResult",
           "LayoutParams", "MeshSummary", "RulesBody", "RulesCheck", "TemplateBody", "TemplateParams", "TemplateResult"]

#: the keys of a rules document that reach the core
ANNOTATION_KEYS = ("grid_cm", "rules", "strokes", "seams", "features", "symmetry")


class AnnotationsSchema(Schema):
    grid_cm = fields.Float(allow_none=True, validate=validate.Range(min=0.01, max=1000),
                           metadata={"description": "quad size, cm"})
    rules = fields.List(fields.Dict(), load_default=list, validate=validate.Length(max=200),
                        metadata={"description": '[{"rule": "C1"…"E6", "at": [x, y, z] cm, "spread_cm": 3, '
                                                 '"axis": [x, y, z]}]'})
    strokes = fields.List(fields.Dict(), load_default=list, validate=validate.Length(max=50),
                          metadata={"description": '[{"points": [[x, y, z], …] cm, "direction": "course" or '
                                                   '"wale", "hard": false}]'})
    seams = fields.List(fields.Dict(), load_default=list, validate=validate.Length(max=50),
                        metadata={"description": '[{"points": [[x, y, z], …] cm, "closed": false}]: cut and sewn'})
    features = fields.List(fields.Dict(), load_default=list, validate=validate.Length(max=50),
                           metadata={"description": '[{"points": [[x, y, z], …] cm, "closed": false, "seam": '
                                                    'false}]: lines the rows or columns follow'})
    symmetry = fields.Dict(allow_none=True, load_default=None,
                           metadata={"description": '{"point": [x, y, z] cm, "normal": [x, y, z]}: the other half '
                                                    "gets every annotation mirrored"})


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
    on_triangle = answer_list(fields.List(fields.Float()), "per quad vertex: [triangle, u, v] on the map")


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
    """The result of a layout job (knit.layout: POST /layouts, /meshes/<id>/grid)."""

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
