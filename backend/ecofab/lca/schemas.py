"""DeltaLCA's resources, each defined once: the REST validation, the OpenAPI document and (through it) the
frontend's TypeScript types come from these schemas.

Units: lengths mm, areas mm², carbon footprints kg CO2e as [low, central, high]. Response fields every answer
has are ``required`` (the generated types then say so); ``allow_none`` where the value may be unknown.
"""

from __future__ import annotations

from marshmallow import Schema, ValidationError, fields, validate, validates_schema

from ..api.schemas import JobSchema
from ..fields import answer_list
from .compare import MAX_RULES, RULE_OPS
from .model import COMPONENT_CLASSES

__all__ = ["ComparisonCreate", "ComparisonEdit", "ComparisonSchema", "ComparisonSummary", "DesignSchema",
           "DesignSummary", "FactorsSchema", "OverridesSchema", "PartEdit", "RuleSchema"]

CLAIMS = ["A>B", "B>A", "both"]
VERDICTS = ["A>B", "B>A", "equal", "undecided"]


def _interval(description: str, allow_none: bool = False) -> fields.List:
    return fields.List(fields.Float(), required=True, allow_none=allow_none, validate=validate.Length(equal=3),
                       metadata={"description": description + ", kg CO2e [low, central, high]"})



# --- designs ------------------------------------------------------------------------------------------

class BoardSchema(Schema):
    width_mm = fields.Float(required=True)
    height_mm = fields.Float(required=True)
    area_mm2 = fields.Float(required=True)
    copper_layers = fields.Integer(required=True)
    thickness_mm = fields.Float(required=True, allow_none=True)
    outline = fields.List(fields.List(fields.List(fields.Float())), required=True,
                          metadata={"description": "closed loops of [x, y] mm"})
    notes = answer_list(fields.String(), "how the board was read")


class ComponentSchema(Schema):
    ref = fields.String(required=True)
    value = fields.String(required=True)
    package = fields.String(required=True)
    package_norm = fields.String(required=True)
    pad_count = fields.Integer(required=True)
    body_mm = fields.List(fields.Float(), required=True, allow_none=True, metadata={"description": "[w, h] mm"})
    mpn = fields.String(required=True)
    manufacturer = fields.String(required=True)
    layer = fields.String(required=True)
    x_mm = fields.Float(required=True, allow_none=True)
    y_mm = fields.Float(required=True, allow_none=True)
    rotation_deg = fields.Float(required=True)
    cls = fields.String(required=True, metadata={"description": "ic, resistor, capacitor, …, unknown"})
    excluded = fields.String(required=True, metadata={"description": "why it is not a part ('' when it is)"})
    attrs = fields.Dict(keys=fields.String(), values=fields.Raw(), required=True,
                        metadata={"description": "LCA attributes: die_area_mm2, node_nm, mass_g, carbon_kg, core"})
    inferred = answer_list(fields.String(), "attributes inferred, not given")
    sources = fields.Dict(keys=fields.String(), values=fields.String(), required=True)


class LciPartSchema(Schema):
    id = fields.String(required=True, metadata={"description": "Board, NonICs, or a reference"})
    kind = fields.String(required=True, validate=validate.OneOf(["board", "nonics", "component"]))
    name = fields.String(required=True)
    cls = fields.String(required=True)
    attrs = fields.Dict(keys=fields.String(), values=fields.Raw(), required=True)
    inferred = answer_list(fields.String())
    cf_kg = _interval("the part's footprint (null: unknown)", allow_none=True)
    derivation = fields.String(required=True)
    package_norm = fields.String(required=True)
    body_area_mm2 = fields.Float(required=True, allow_none=True)
    passives = fields.Dict(keys=fields.String(), values=fields.Integer(), required=True,
                           metadata={"description": "NonICs: passive key → count"})
    missing = answer_list(fields.String(), "attributes it lacks for a footprint")
    pads = fields.Integer(required=True)


class FootprintCategories(Schema):
    board = _interval("the board")
    ics = _interval("integrated circuits")
    passives = _interval("passives")
    other = _interval("everything else")


class FootprintSchema(Schema):
    total_kg = _interval("the whole design")
    by_category_kg = fields.Nested(FootprintCategories, required=True)
    # (not an attribute named `partial`: that is marshmallow's partial-loading switch)
    partial_parts = fields.List(fields.String(), required=True, data_key="partial", attribute="partial",
                                metadata={"description": "what the estimate leaves out"})
    factors_version = fields.String(required=True)


class DesignSchema(Schema):
    id = fields.String(required=True)
    version = fields.Integer(required=True)
    name = fields.String(required=True)
    source_format = fields.String(required=True)
    board = fields.Nested(BoardSchema, required=True)
    components = fields.List(fields.Nested(ComponentSchema), required=True)
    warnings = answer_list(fields.String())
    counts_by_class = fields.Dict(keys=fields.String(), values=fields.Integer(), required=True)
    lci = fields.List(fields.Nested(LciPartSchema), required=True,
                      metadata={"description": "the comparison's parts: Board, NonICs, the rest"})
    footprint = fields.Nested(FootprintSchema, required=True,
                              metadata={"description": "absolute estimate"})


class DesignSummary(Schema):
    id = fields.String(required=True)
    name = fields.String(required=True)
    format = fields.String(required=True)
    parts = fields.Integer(required=True)
    updated_at = fields.String(required=True)


class PartEdit(Schema):
    die_area_mm2 = fields.Float(allow_none=True, validate=validate.Range(min=0, max=10_000))
    node_nm = fields.Float(allow_none=True, validate=validate.Range(min=1, max=10_000))
    mass_g = fields.Float(allow_none=True, validate=validate.Range(min=0, max=100_000))
    carbon_kg = fields.Float(allow_none=True, validate=validate.Range(min=0, max=10_000),
                             metadata={"description": "a known carbon footprint for this part, kg CO2e"})
    core = fields.String(allow_none=True, validate=validate.Length(max=120))
    cls = fields.String(validate=validate.OneOf(COMPONENT_CLASSES),
                        metadata={"description": "the part's class; 'mechanical' leaves it out of the inventory"})
    version = fields.Integer(validate=validate.Range(min=1),
                             metadata={"description": "the design's version the edit was made for (409 if it "
                                                      "changed since); without it the edit applies to the newest"})


# --- rules and comparisons ------------------------------------------------------------------------------

class RuleEntry(Schema):
    part = fields.String(metadata={"description": "a part id of the inventory (Board, NonICs, a reference)"})
    name = fields.String(metadata={"description": "or: parts by name …"})
    quantity = fields.Integer(load_default=1, validate=validate.Range(min=1, max=1000),
                              metadata={"description": "… and how many"})

    @validates_schema
    def _one_of(self, data, **kwargs):  # noqa: ANN001, ANN003
        if ("part" in data) == ("name" in data):
            raise ValidationError("give either part (an id) or name (with quantity)")


class RuleSchema(Schema):
    id = fields.String(validate=validate.Length(min=1, max=40))
    a = fields.List(fields.Nested(RuleEntry), required=True, validate=validate.Length(min=1, max=200))
    b = fields.List(fields.Nested(RuleEntry), required=True, validate=validate.Length(min=1, max=200))
    op = fields.String(load_default=">=", validate=validate.OneOf(RULE_OPS))
    note = fields.String(load_default="", validate=validate.Length(max=500))


class ComparisonCreate(Schema):
    design_a = fields.String(required=True)
    design_b = fields.String(required=True)
    claim = fields.String(load_default="both", validate=validate.OneOf(CLAIMS),
                          metadata={"description": "the claim to test; both: decide"})
    rules = fields.List(fields.Nested(RuleSchema), load_default=list, validate=validate.Length(max=MAX_RULES))


class ComparisonEdit(Schema):
    claim = fields.String(required=True, validate=validate.OneOf(CLAIMS))


class ChosenEdgeSchema(Schema):
    label = fields.String(required=True)
    x = answer_list(fields.String(), "parts of the larger side")
    y = answer_list(fields.String(), "parts it covers")
    reason = fields.String(required=True)


class DirectionSchema(Schema):
    x = fields.String(required=True, validate=validate.OneOf(["A", "B"]), metadata={"description": "the larger side"})
    covered = answer_list(fields.String())
    unmatched_y = answer_list(fields.String())
    unmatched_x = answer_list(fields.String())
    chosen_edges = fields.List(fields.Nested(ChosenEdgeSchema), required=True)
    cf_x = answer_list(fields.String())
    cf_y = answer_list(fields.String())
    cf_sums_kg = fields.List(fields.Float(), required=True, metadata={"description": "[x, y]"})
    proven = fields.Boolean(required=True)
    seconds = fields.Float(required=True)
    variables = fields.Integer(required=True)
    constraints = fields.Integer(required=True)


class PairSchema(Schema):
    a = fields.String(required=True)
    b = fields.String(required=True)
    heuristic = fields.String(required=True)
    reason = fields.String(required=True)


class EdgeSchema(PairSchema):
    direction = fields.String(required=True, validate=validate.OneOf(["A>B", "B>A"]))


class ConflictSchema(Schema):
    a = fields.String(required=True)
    b = fields.String(required=True)
    edges = fields.List(fields.Nested(EdgeSchema), required=True)


class ExplanationSchema(Schema):
    part = fields.String(required=True)
    name = fields.String(required=True)
    cls = fields.String(required=True)
    why = answer_list(fields.String())
    what_would_settle_it = answer_list(fields.String())


class ExplanationsSchema(Schema):
    a_over_b = fields.List(fields.Nested(ExplanationSchema))
    b_over_a = fields.List(fields.Nested(ExplanationSchema))


class NormalisedRule(Schema):
    id = fields.String(required=True)
    op = fields.String(required=True)
    a = answer_list(fields.String())
    b = answer_list(fields.String())
    note = fields.String(required=True)


class ResultSchema(Schema):
    verdict = fields.String(required=True, validate=validate.OneOf(VERDICTS))
    sentence = fields.String(required=True)
    claim = fields.String(required=True)
    a_over_b = fields.Nested(DirectionSchema, required=True, allow_none=True)
    b_over_a = fields.Nested(DirectionSchema, required=True, allow_none=True)
    cancelled = fields.List(fields.Nested(PairSchema), required=True)
    edges = fields.List(fields.Nested(EdgeSchema), required=True)
    conflicts = fields.List(fields.Nested(ConflictSchema), required=True)
    explanations = fields.Nested(ExplanationsSchema, required=True)
    coverage_b = fields.Float(required=True, allow_none=True,
                              metadata={"description": "share of B covered for A > B; null when not asked (claim B>A)"})
    coverage_a = fields.Float(required=True, allow_none=True,
                              metadata={"description": "share of A covered for B > A; null when not asked (claim A>B)"})
    unmatched_a = answer_list(fields.String())
    unmatched_b = answer_list(fields.String())
    seconds = fields.Float(required=True)
    solver = fields.String(required=True)
    rules = fields.List(fields.Nested(NormalisedRule), required=True)


class StoredRule(Schema):
    id = fields.String(required=True)
    a = fields.List(fields.Nested(RuleEntry), required=True)
    b = fields.List(fields.Nested(RuleEntry), required=True)
    op = fields.String(required=True, validate=validate.OneOf(RULE_OPS))
    note = fields.String(required=True)


class ComparisonSchema(Schema):
    id = fields.String(required=True)
    version = fields.Integer(required=True)
    design_a = fields.String(required=True)
    design_b = fields.String(required=True)
    claim = fields.String(required=True, validate=validate.OneOf(CLAIMS))
    rules = fields.List(fields.Nested(StoredRule), required=True)
    result = fields.Nested(ResultSchema, required=True, allow_none=True)
    stale = fields.Boolean(required=True)
    last_job = fields.String(required=True, allow_none=True)
    job = fields.Nested(JobSchema, allow_none=True, metadata={"description": "the job started for it (on create)"})


class ComparisonSummary(Schema):
    id = fields.String(required=True)
    design_a = fields.String(required=True)
    design_b = fields.String(required=True)
    claim = fields.String(required=True)
    verdict = fields.String(required=True, allow_none=True)
    stale = fields.Boolean(required=True)
    updated_at = fields.String(required=True)


class FactorsSchema(Schema):
    factors = fields.Dict(required=True, metadata={"description": "the versioned, sourced emission-factor database"})
    known_ics = fields.Dict(required=True, metadata={"description": "the known-IC table"})
    overrides = fields.Dict(required=True, metadata={"description": "the user's overrides applied"})


class OverridesSchema(Schema):
    factors = fields.Dict(keys=fields.String(), values=fields.Raw(), required=True,
                          metadata={"description": "dotted factor path → value, e.g. board.high_kg_per_m2_per_layer "
                                                   "({} for none)"})
    known_ics = fields.List(fields.Dict(), load_default=list,
                            metadata={"description": "entries {match, core, node_nm, die_area_mm2, source}"})
