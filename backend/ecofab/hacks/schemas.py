"""FabHacks' resources, each defined once: the REST validation, the job parameters, the OpenAPI document and
(through it) the frontend's TypeScript types come from these schemas.

Lengths mm, angles degrees, masses grams, forces newtons. Response fields every answer has are ``required``;
``allow_none`` where a value may be absent.
"""

from __future__ import annotations

import json
from typing import Any

from marshmallow import EXCLUDE, Schema, ValidationError, fields, validate

from ..fields import StrictBoolean, answer_list
from .fabhal import MAX_PROGRAM_CHARS
from .limits import (
    DEFAULT_SEARCH_STARTS,
    DEFAULT_STARTS,
    MAX_OWN_MESH_FACES,
    MAX_OWN_MESH_VERTICES,
    MAX_OWNED,
    MAX_STARTS,
)
from .solve import SHORTFALLS, VERDICTS

# --- the part library -----------------------------------------------------------------------------------

class DofSchema(Schema):
    name = fields.String(required=True)
    lo = fields.Float(required=True)
    hi = fields.Float(required=True)
    default = fields.Float(required=True)
    kind = fields.String(required=True, validate=validate.OneOf(["open", "clamped", "unbounded"]),
                         metadata={"description": "open: a connector can slide off that end"})
    spacing = fields.Boolean(required=True)


class PrimitiveSchema(Schema):
    type = fields.String(required=True, metadata={"description": "Rod, Hook, Ring, Clip, Tube, Edge, Surface, …"})
    name = fields.String(required=True)
    shape = fields.Dict(keys=fields.String(), values=fields.Float(), required=True,
                        metadata={"description": "its dimensions, mm (length, radius, arc_radius, …)"})
    is_open = fields.Boolean(required=True)
    is_open_for_connect = fields.Boolean(required=True)
    base = fields.List(fields.List(fields.Float()), required=True, metadata={"description": "4×4, part frame"})
    dofs = fields.List(fields.Nested(DofSchema), required=True)


class PartSchema(Schema):
    name = fields.String(required=True)
    group = fields.String(required=True, validate=validate.OneOf(
        ["hooks", "rods", "rings", "clips", "baskets", "environments", "targets", "my objects"]),
        metadata={"description": "where the library lists the part"})
    has_mesh = fields.Boolean(required=True,
                              metadata={"description": "the object's own mesh is shipped (else drawn from primitives)"})
    mass_mm3 = fields.Float(required=True)
    com_mm = answer_list(fields.Float(), "centre of mass, part frame")
    mass_g = fields.Float(required=True, metadata={"description": "weight in grams (data/masses.json)"})
    mass_basis = fields.String(required=True,
                               metadata={"description": "how the weight was found: solid <material>, typical, given"})
    attach_length_mm = fields.Float(required=True)
    primitives = fields.List(fields.Nested(PrimitiveSchema), required=True)


class MeshSchema(Schema):
    vertices = fields.List(fields.List(fields.Float()), required=True,
                           metadata={"description": "(n, 3) mm, part frame"})
    faces = fields.List(fields.List(fields.Integer()), required=True, metadata={"description": "(m, 3) vertex indices"})


class PartDetailSchema(PartSchema):
    mesh = fields.Nested(MeshSchema, required=True)


class ObjectMeshSchema(Schema):
    """A user's own object's display mesh (POST /api/hacks/object-meshes): put it in the part's ``mesh``."""

    vertices = fields.List(fields.List(fields.Float()), required=True, metadata={"description": "(n, 3) mm"})
    faces = fields.List(fields.List(fields.Integer()), required=True,
                        metadata={"description": f"(m, 3) vertex indices, m ≤ {MAX_OWN_MESH_FACES}"})
    faces_read = fields.Integer(required=True, metadata={"description": "triangles in the file"})
    size_mm = answer_list(fields.Float(), "bounding box size")


# --- the user's own parts (the library's JSON shape, data/parts.json) ------------------------------------------

class ShapeParams(fields.Field):
    """A primitive's shape parameters, mm: ``{"length": 37, "radius": 5.7}``, or that object as JSON text (as the
    shipped library writes them); loaded as the object."""

    def _deserialize(self, value: Any, attr: str | None, data: Any, **kwargs: Any) -> dict[str, float]:  # noqa: ANN401
        if isinstance(value, str):
            try:
                value = json.loads(value)
            except ValueError:
                raise ValidationError("shape parameters are an object of numbers (mm), or it as JSON") from None
        numbers = isinstance(value, dict) and all(
            isinstance(k, str) and isinstance(v, (int, float)) and not isinstance(v, bool) for k, v in value.items())
        if not numbers:
            raise ValidationError("shape parameters are an object of numbers (mm): {\"length\": 37, \"radius\": 5.7}")
        return {k: float(v) for k, v in value.items()}

    def _serialize(self, value: Any, attr: str | None, obj: Any, **kwargs: Any) -> Any:  # noqa: ANN401
        return value


def _vector3(description: str, **kw: Any) -> fields.List:  # noqa: ANN401
    return fields.List(fields.Float(allow_nan=False), validate=validate.Length(equal=3),
                       metadata={"description": description}, **kw)


class UserPrimitiveSchema(Schema):
    """One primitive of a user's part, at its base frame in the part frame."""

    class Meta:
        unknown = EXCLUDE

    var = fields.String(required=True, validate=validate.Length(min=1, max=100),
                        metadata={"description": "its name within the part (hook1, rod2, …)"})
    type = fields.String(required=True, validate=validate.Length(min=1, max=40), metadata={
        "description": "the primitive kind: Rod, Hook, Ring, Clip, Tube, Edge, Surface, Hemisphere, or a variant "
                       "(RodCtl, HookFlex, …)"})
    params = ShapeParams(required=True, metadata={
        "description": "shape parameters, mm (length, radius, arc_radius, arc_angle, thickness, …), or them as JSON",
        "oneOf": [{"type": "object", "additionalProperties": {"type": "number"}}, {"type": "string"}]})
    pos = _vector3("base frame position, mm", required=True)
    rot = _vector3("base frame rotation, XYZ Euler degrees", required=True)
    is_open = fields.Boolean(allow_none=True, metadata={"description": "a connector can slide off its ends"})
    is_open_for_connect = fields.Boolean(allow_none=True)
    ranges = fields.List(fields.Float(), allow_none=True, validate=validate.Length(equal=2),
                         metadata={"description": "the usable part of a hook's or ring's arc, degrees [from, to]"})
    phi_ranges = fields.List(fields.Float(), allow_none=True, validate=validate.Length(equal=2),
                             metadata={"description": "a flexing hook's tilt range, degrees [from, to]"})


class UserMeshSchema(Schema):
    """A user part's own display mesh (POST /api/hacks/object-meshes makes one from a mesh file)."""

    vertices = fields.List(fields.List(fields.Float(allow_nan=False), validate=validate.Length(equal=3)),
                           required=True, validate=validate.Length(max=MAX_OWN_MESH_VERTICES),
                           metadata={"description": "(n, 3) mm, part frame"})
    faces = fields.List(fields.List(fields.Integer(), validate=validate.Length(equal=3)), required=True,
                        validate=validate.Length(min=1, max=MAX_OWN_MESH_FACES),
                        metadata={"description": "(m, 3) vertex indices"})


class UserPartSchema(Schema):
    """A user's own part in the library's JSON shape (data/parts.json): its name, primitives, weight and, if
    given, mesh volume, centre of mass and display mesh. Keys the library's files carry beside these
    (bbox_extent, symmetry_groups) are accepted and left out."""

    class Meta:
        unknown = EXCLUDE

    name = fields.String(required=True, validate=validate.Regexp(
        r"^[A-Za-z_][A-Za-z0-9_]*$", error="\"name\" must be a name a program can call (letters, digits, _)"))
    prims = fields.List(fields.Nested(UserPrimitiveSchema), required=True, validate=validate.Length(min=1, max=50),
                        metadata={"description": "its primitives (at least one)"})
    mass_mm3 = fields.Float(validate=validate.Range(min=0), metadata={
        "description": "its volume, mm³ (default: the display mesh's)"})
    com = _vector3("centre of mass, mm, part frame (default: the display mesh's)")
    attach_length = fields.Float(validate=validate.Range(min=0), metadata={"description": "mm"})
    density = fields.Float(validate=validate.Range(min=0, min_inclusive=False), metadata={
        "description": "g/cm³, for a weight from the volume (default 1)"})
    mass_g = fields.Float(allow_none=True, validate=validate.Range(min=0, max=1e9),
                          metadata={"description": "its weight in grams (default: from the volume)"})
    mesh = fields.Nested(UserMeshSchema, allow_none=True)
    pairwise_ranges = fields.Dict(keys=fields.String(), values=fields.List(fields.Float(),
                                                                            validate=validate.Length(equal=2)),
                                  allow_none=True, metadata={
                                      "description": "distance ranges between its primitives, mm, in pair order"})


def _user_parts(description: str, **kw: Any) -> fields.List:  # noqa: ANN401
    return fields.List(fields.Nested(UserPartSchema), validate=validate.Length(max=50),
                       metadata={"description": description}, **kw)


class UserPartsBody(Schema):
    parts = fields.List(fields.Nested(UserPartSchema), required=True, validate=validate.Length(min=1, max=50),
                        metadata={"description": "parts in the library's JSON shape (name, mass_mm3, com, prims…)"})


class ConnectivitySchema(Schema):
    pairs = fields.List(fields.List(fields.String()), required=True,
                        metadata={"description": "kinds of primitive that connect, each pair sorted by name"})


class GalleryEntrySchema(Schema):
    name = fields.String(required=True)
    title = fields.String(required=True)
    description = fields.String(required=True)
    program = fields.String(required=True, metadata={"description": "FabHaL program text"})
    parameters = fields.Dict(keys=fields.String(), values=fields.List(fields.Raw()), required=True,
                             metadata={"description": "a search family's free parameters and suggested values"})


# --- programs and their pre-check --------------------------------------------------------------------------

def _owned(description: str) -> fields.Dict:
    """How many of each part the user owns (part name → 0 … MAX_OWNED)."""
    return fields.Dict(keys=fields.String(validate=validate.Length(max=100)),
                       values=fields.Integer(strict=True, validate=validate.Range(min=0, max=MAX_OWNED)),
                       load_default=dict, validate=validate.Length(max=200), metadata={"description": description})


def _bindings() -> fields.Dict:
    return fields.Dict(keys=fields.String(validate=validate.Regexp(r"^[A-Za-z_][A-Za-z0-9_]*$")),
                       values=fields.Raw(validate=lambda v: isinstance(v, (int, float, str)) and not isinstance(
                           v, bool)), load_default=dict, validate=validate.Length(max=6),
                       metadata={"description": "values of a program family's free names (one search variant: "
                                                "numbers or part class names)"})


class ProgramBody(Schema):
    program = fields.String(required=True, validate=validate.Length(min=1, max=MAX_PROGRAM_CHARS),
                            metadata={"description": "FabHaL program text"})
    parts = _user_parts("user-defined parts (the library's JSON shape)", load_default=list)
    bindings = _bindings()


class FrameSchema(Schema):
    pos = answer_list(fields.Float(), "mm")
    rot = answer_list(fields.Float(), "XYZ Euler, degrees")


class PlacedRef(Schema):
    ref = fields.String(required=True)
    frame = fields.Nested(FrameSchema, required=True, allow_none=True)
    line = fields.Integer(required=True, allow_none=True)
    col = fields.Integer(required=True, allow_none=True)


class ProgramPart(Schema):
    """A part of the program: a library part (``type``, its class) or a lone primitive (``primitive`` and its
    ``shape``, e.g. a rod declared with its length and radius)."""

    id = fields.String(required=True)
    type = fields.String(metadata={"description": "the library class, for a library part"})
    primitive = fields.String(metadata={"description": "the primitive kind, for a lone primitive"})
    shape = fields.Dict(keys=fields.String(), values=fields.Float(), metadata={"description": "mm, a lone primitive's"})


class EnvironmentSchema(Schema):
    id = fields.String(required=True)
    members = fields.Dict(keys=fields.String(), values=fields.String(), required=True,
                          metadata={"description": "member name → part id"})


class ConnectionSchema(Schema):
    a = fields.String(required=True)
    b = fields.String(required=True)
    alignment = fields.String(required=True)
    is_fixed = fields.Boolean(required=True)
    closes_cycle = fields.Boolean(required=True)
    line = fields.Integer(required=True, allow_none=True)
    col = fields.Integer(required=True, allow_none=True)


class DiagnosticSchema(Schema):
    severity = fields.String(required=True, validate=validate.OneOf(["error", "warning"]))
    message = fields.String(required=True)
    line = fields.Integer(required=True, allow_none=True)
    col = fields.Integer(required=True, allow_none=True)


class ProgramCheck(Schema):
    ok = fields.Boolean(required=True)
    assembly = fields.String(required=True)
    parts = fields.List(fields.Nested(ProgramPart), required=True)
    environments = fields.List(fields.Nested(EnvironmentSchema), required=True)
    starts = fields.List(fields.Nested(PlacedRef), required=True)
    connections = fields.List(fields.Nested(ConnectionSchema), required=True)
    end = fields.Nested(PlacedRef, required=True, allow_none=True)
    diagnostics = fields.List(fields.Nested(DiagnosticSchema), required=True,
                              metadata={"description": "pre-check results with line and column"})
    dofs = fields.Integer(metadata={"description": "when the program is well formed"})
    loops = fields.Integer(metadata={"description": "when the program is well formed"})


# --- jobs: parameters and results ---------------------------------------------------------------------------

class SolveParams(Schema):
    program = fields.String(required=True, validate=validate.Length(min=1, max=MAX_PROGRAM_CHARS),
                            metadata={"description": "FabHaL program text"})
    starts = fields.Integer(load_default=DEFAULT_STARTS, strict=True, validate=validate.Range(min=1, max=MAX_STARTS),
                            metadata={"description": "starting points of step 1 (more are tried before a failure "
                                                     "is reported)"})
    relax = StrictBoolean(load_default=True, metadata={"description": "step 2: relax under gravity"})
    seed = fields.Integer(load_default=0, strict=True, validate=validate.Range(min=0, max=2**31 - 1),
                          metadata={"description": "seed of the start sample (one seed, one answer)"})
    bindings = _bindings()
    load_g = fields.Float(load_default=None, allow_none=True, validate=validate.Range(min=0, max=100_000),
                          metadata={"description": "the target object's weight in grams (default: the library's)"})
    parts = _user_parts("user-defined parts (the library's JSON shape)", load_default=list)


class SearchParams(Schema):
    program = fields.String(required=True, validate=validate.Length(min=1, max=MAX_PROGRAM_CHARS),
                            metadata={"description": "FabHaL program text using the parameter names"})
    parameters = fields.Dict(keys=fields.String(validate=validate.Regexp(r"^[A-Za-z_][A-Za-z0-9_]*$")),
                             values=fields.List(fields.Raw(), validate=validate.Length(min=1, max=50)),
                             required=True, validate=validate.Length(min=1, max=6),
                             metadata={"description": "name → values (numbers or part class names); every "
                                                      "combination is solved"})
    starts = fields.Integer(load_default=DEFAULT_SEARCH_STARTS, strict=True,
                            validate=validate.Range(min=1, max=MAX_STARTS))
    owned = _owned("how many of each part the user owns: a variant needing more is reported, not solved")



class FallSchema(Schema):
    part = fields.String(required=True, allow_none=True)
    primitive = fields.String(required=True, allow_none=True)
    host = fields.String(required=True)
    host_primitive = fields.String(required=True)
    parameter = fields.String(required=True)
    where_mm = answer_list(fields.Float(), "where it slides off")
    message = fields.String(required=True, metadata={"description": "what slides off what, and what to try"})


class ForceSchema(Schema):
    a = fields.String(required=True)
    b = fields.String(required=True)
    loop = fields.Boolean(required=True)
    newtons = fields.Float(required=True)
    line = fields.Integer(required=True, allow_none=True)


class FixSchema(Schema):
    a = fields.String(required=True, metadata={"description": "part.primitive"})
    b = fields.String(required=True, metadata={"description": "part.primitive"})
    line = fields.Integer(required=True, allow_none=True, metadata={"description": "the program line connecting them"})


class PartPose(Schema):
    position_mm = answer_list(fields.Float())
    rotation_deg = answer_list(fields.Float(), "XYZ Euler")
    matrix = fields.List(fields.List(fields.Float()), required=True,
                         metadata={"description": "4×4 world frame at rest (let go under gravity)"})
    designed_matrix = fields.List(fields.List(fields.Float()), required=True,
                                  metadata={"description": "4×4 world frame of the designed pose (step 1)"})
    mass_g = fields.Float(required=True)


class SolveResult(Schema):
    """The result of a solve job (GET /api/jobs/<id>/result → result)."""

    success = fields.Boolean(required=True, metadata={"description": "true for reached and stands only"})
    verdict = fields.String(required=True, validate=validate.OneOf(VERDICTS), metadata={
        "description": "judged at rest, where the fixture hangs when let go: reached (within tolerance and stable), "
                       "stands (no target), held_if_fixed (only with the connections in `fix` glued, taped or "
                       "clipped), short, falls (something slides off), open (a loop cannot close)"})
    shortfall = fields.String(required=True, allow_none=True, validate=validate.OneOf(SHORTFALLS))
    message = fields.String(required=True)
    dofs = fields.Integer(required=True)
    loops = fields.Integer(required=True)
    max_residual_mm = fields.Float(required=True)
    target_error_mm = fields.Float(required=True, metadata={"description": "at rest (with `fix` fixed, if any)"})
    target_error_deg = fields.Float(required=True)
    designed_error_mm = fields.Float(required=True)
    designed_error_deg = fields.Float(required=True)
    tolerance_mm = fields.Float(required=True)
    tolerance_deg = fields.Float(required=True)
    fell_off = fields.List(fields.String(), required=True)
    falls = fields.List(fields.Nested(FallSchema), required=True)
    forces = fields.List(fields.Nested(ForceSchema), required=True)
    total_mass_g = fields.Float(required=True)
    fix = fields.List(fields.Nested(FixSchema), required=True, metadata={
        "description": "held_if_fixed: the connections to glue, tape or clip where the designed pose has them"})
    unfixed_error_mm = fields.Float(required=True, metadata={"description": "at rest with nothing fixed"})
    unfixed_error_deg = fields.Float(required=True)
    symmetry = fields.String(required=True, allow_none=True, metadata={
        "description": "how the orientation error is measured up to the end primitive's symmetry (null: the "
                       "whole frame)"})
    parts = fields.Dict(keys=fields.String(), values=fields.Nested(PartPose), required=True)
    seconds = fields.Float(required=True)
    starts_tried = fields.Integer(required=True)
    relaxed = fields.Boolean(required=True)
    parameters = answer_list(fields.Float(), "the solved connection parameters")
    history = fields.List(fields.String(), required=True)


class VariantSchema(Schema):
    """One variant of a search: its bindings and verdict; the figures only for a variant that was solved (one
    refused before solving — not FabHaL, a quick reject, more parts than owned — has its message only)."""

    parameters = fields.Dict(keys=fields.String(), values=fields.Raw(), required=True)
    success = fields.Boolean(required=True)
    message = fields.String(required=True)
    designed_error_mm = fields.Float()
    designed_error_deg = fields.Float()
    verdict = fields.String(validate=validate.OneOf(VERDICTS))
    target_error_mm = fields.Float(metadata={"description": "at rest"})
    target_error_deg = fields.Float(metadata={"description": "at rest"})
    max_residual_mm = fields.Float()
    fell_off = fields.List(fields.String())
    parts = fields.Integer()
    dofs = fields.Integer()
    seconds = fields.Float()


class SearchResult(Schema):
    """The result of a search job: every variant, best first."""

    variants = fields.List(fields.Nested(VariantSchema), required=True)
    count = fields.Integer(required=True)
    solved = fields.Integer(required=True)
    seconds = fields.Float(required=True)


# --- saved designs ------------------------------------------------------------------------------------------

class HackDesignBody(Schema):
    name = fields.String(load_default="My hack", validate=validate.Length(min=1, max=200))
    program = fields.String(load_default="", validate=validate.Length(max=MAX_PROGRAM_CHARS),
                            metadata={"description": "FabHaL program text (empty for a design not begun)"})
    owned = _owned("how many of each part the user owns: search uses no more")
    parts = _user_parts("the user's own parts (the library's JSON shape)", load_default=list)


class HackDesignUpdate(HackDesignBody):
    version = fields.Integer(required=True, strict=True,
                             metadata={"description": "the version it was loaded at (409 if saved elsewhere since)"})


class HackDesignSchema(Schema):
    id = fields.String(required=True)
    version = fields.Integer(required=True)
    name = fields.String(required=True)
    program = fields.String(required=True)
    owned = fields.Dict(keys=fields.String(), values=fields.Integer(), required=True)
    parts = fields.List(fields.Nested(UserPartSchema), required=True)
    created_at = fields.String(required=True, allow_none=True)
    updated_at = fields.String(required=True, allow_none=True)


class HackDesignSummary(Schema):
    id = fields.String(required=True)
    name = fields.String(required=True)
    version = fields.Integer(required=True)
    updated_at = fields.String(required=True, allow_none=True)
