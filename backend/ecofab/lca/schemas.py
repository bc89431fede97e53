"""DeltaLCA's resources, each defined once: the REST validation, the OpenAPI document and (through it) the
frontend's TypeScript types come from these schemas.

Units: lengths mm, areas mm², carbon footprints kg CO2e as [low, central, high]. Response fields every answer
has are ``required`` (the generated types then say so); ``allow_none`` where the value may be unknown.
"""

from __future__ import annotations

from marshmallow import Schema, ValidationError, fields, validate, validates_schema

from ..api.schemas import JobSchema
from ..fields import answer_list
from .compare import MAX_RULES, RULE_OPS, RULE_STATUSES
from .heuristics import MAX_TOLERANCE, TOLERANCE
from .model import COMPONENT_CLASSES

__all__ = ["ComparisonCreate", "ComparisonEdit", "ComparisonSchema", "ComparisonSummary", "DesignEdit", "DesignSchema",
           "DesignSummary", "FactorsSchema", "OverridesSchema", "PartEdit", "RuleEdit", "RuleSchema"]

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
    estimate = fields.Boolean(required=True, metadata={
        "description": "cf_kg is a wide estimate (an IC of unknown die or node, bounded by its package and pins)"})
    quantity = fields.Integer(required=True, metadata={"description": "pieces it stands for (NonICs: its passives)"})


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


class DesignEdit(Schema):
    board_width_mm = fields.Float(validate=validate.Range(min=1, max=2000), metadata={
        "description": "a BOM's board width (a board file's outline is its own)"})
    board_height_mm = fields.Float(validate=validate.Range(min=1, max=2000))
    layers = fields.Integer(validate=validate.Range(min=1, max=64), metadata={"description": "copper layers"})
    version = fields.Integer(validate=validate.Range(min=1), metadata={
        "description": "the design's version the edit was made for (409 if it changed since)"})

    @validates_schema
    def _something(self, data, **kwargs):  # noqa: ANN001, ANN003
        if not {"board_width_mm", "board_height_mm", "layers"} & set(data):
            raise ValidationError("give board_width_mm and board_height_mm, or layers")
        if ("board_width_mm" in data) != ("board_height_mm" in data):
            raise ValidationError("give board_width_mm and board_height_mm together")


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


def _tolerance(**kw) -> fields.Float:  # noqa: ANN003
    return fields.Float(validate=validate.Range(min=0, max=MAX_TOLERANCE), metadata={
        "description": f"relative size difference below which two parts count as the same size (default "
                       f"{TOLERANCE:g}, at most {MAX_TOLERANCE:g})"}, **kw)


class RuleSchema(Schema):
    id = fields.String(validate=validate.Length(min=1, max=40))
    a = fields.List(fields.Nested(RuleEntry), required=True, validate=validate.Length(min=1, max=200))
    b = fields.List(fields.Nested(RuleEntry), required=True, validate=validate.Length(min=1, max=200))
    op = fields.String(load_default=">=", validate=validate.OneOf(RULE_OPS))
    note = fields.String(load_default="", validate=validate.Length(max=500))


class RuleEdit(RuleSchema):
    version = fields.Integer(load_only=True, validate=validate.Range(min=1), metadata={
        "description": "the comparison's version the edit was made for (409 if it changed since); without it the "
                       "edit applies to the newest"})


class ComparisonCreate(Schema):
    design_a = fields.String(required=True)
    design_b = fields.String(required=True)
    claim = fields.String(load_default="both", validate=validate.OneOf(CLAIMS),
                          metadata={"description": "the claim to test; both: decide"})
    rules = fields.List(fields.Nested(RuleSchema), load_default=list, validate=validate.Length(max=MAX_RULES))
    tolerance = _tolerance(load_default=TOLERANCE)


class ComparisonEdit(Schema):
    claim = fields.String(validate=validate.OneOf(CLAIMS))
    tolerance = _tolerance()
    version = fields.Integer(validate=validate.Range(min=1), metadata={
        "description": "the comparison's version the edit was made for (409 if it changed since)"})

    @validates_schema
    def _something(self, data, **kwargs):  # noqa: ANN001, ANN003
        if "claim" not in data and "tolerance" not in data:
            raise ValidationError("give claim or tolerance (or both)")


class ChosenEdgeSchema(Schema):
    label = fields.String(required=True)
    x = answer_list(fields.String(), "parts of the larger side")
    y = answer_list(fields.String(), "parts it covers")
    reason = fields.String(required=True)
    balance_kg = fields.Float(required=True, metadata={
        "description": "what the link pays into the footprint sum (a surplus > 0) or takes from it (a deficit < 0)"})


class DirectionSchema(Schema):
    x = fields.String(required=True, validate=validate.OneOf(["A", "B"]), metadata={"description": "the larger side"})
    covered = answer_list(fields.String())
    unmatched_y = answer_list(fields.String())
    unmatched_x = answer_list(fields.String())
    chosen_edges = fields.List(fields.Nested(ChosenEdgeSchema), required=True)
    cf_x = answer_list(fields.String())
    cf_y = answer_list(fields.String())
    cf_sums_kg = fields.List(fields.Float(), required=True, metadata={
        "description": "[x, y]: the larger side's footprints at their low ends plus the used links' balances, the "
                       "other side's at their high ends"})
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
    balance_kg = fields.Float(required=True, metadata={
        "description": "a lower bound on the larger part's footprint minus the smaller's, paid into the footprint "
                       "sum when used (0: only 'at least as large')"})


class ConflictSchema(Schema):
    a = fields.String(required=True)
    b = fields.String(required=True)
    edges = fields.List(fields.Nested(EdgeSchema), required=True)


class SettleAction(Schema):
    action = fields.String(required=True, validate=validate.OneOf(["values", "rule"]), metadata={
        "description": "values: open the part editor with these fields; rule: open the rule editor with the part "
                       "ticked on its side"})
    side = fields.String(required=True, validate=validate.OneOf(["a", "b"]))
    part = fields.String(required=True)
    fields_ = fields.List(fields.String(), required=True, data_key="fields", attribute="fields",
                          metadata={"description": "the part's values that would settle it (PartEdit names)"})
    pooled = fields.Boolean(required=True, metadata={"description": "the part is a pool (NonICs)"})
    against = fields.String(validate=validate.OneOf(["a", "b"]), metadata={
        "description": "rule: the side whose parts it is compared with"})


class ExplanationSchema(Schema):
    part = fields.String(required=True)
    name = fields.String(required=True)
    cls = fields.String(required=True)
    why = answer_list(fields.String())
    what_would_settle_it = answer_list(fields.String())
    settle = fields.List(fields.Nested(SettleAction), required=True, metadata={
        "description": "what 'settle this' opens: the part editor and/or the rule editor"})


class ExplanationsSchema(Schema):
    a_over_b = fields.List(fields.Nested(ExplanationSchema))
    b_over_a = fields.List(fields.Nested(ExplanationSchema))


class RuleStateSchema(Schema):
    used = fields.Boolean(required=True)
    status = fields.String(required=True, validate=validate.OneOf(RULE_STATUSES))
    reason = fields.String(required=True, allow_none=True, metadata={"description": "why not used (null: used)"})


class RuleDirections(Schema):
    a_over_b = fields.Nested(RuleStateSchema, required=True)
    b_over_a = fields.Nested(RuleStateSchema, required=True)


class NormalisedRule(Schema):
    id = fields.String(required=True)
    op = fields.String(required=True)
    a = answer_list(fields.String())
    b = answer_list(fields.String())
    note = fields.String(required=True)
    used = fields.Boolean(required=True, metadata={"description": "the verdict's proof used it"})
    status = fields.String(required=True, validate=validate.OneOf(RULE_STATUSES), metadata={
        "description": "used, or why not: already matched, outside tolerance, contradicts a heuristic, parts used "
                       "elsewhere, other direction, not asked"})
    reason = fields.String(required=True, allow_none=True, metadata={"description": "a sentence (null when used)"})
    directions = fields.Nested(RuleDirections, required=True)


class SideCountsSchema(Schema):
    inventory = fields.Integer(required=True, metadata={"description": "parts in the design's inventory"})
    passives = fields.Integer(required=True, metadata={"description": "passives pooled into NonICs"})
    modules = answer_list(fields.String(), "modules split into their board, chips and rest")
    parts = fields.Integer(required=True, metadata={"description": "parts in the comparison (the coverage's "
                                                                   "denominator)"})
    cancelled = fields.Integer(required=True, metadata={"description": "parts cancelled as identical"})
    cancelled_pairs = fields.Integer(required=True)
    passives_cancelled = fields.Integer(required=True, metadata={"description": "passives cancelled piece by piece"})
    left = fields.Integer(required=True)
    covered = fields.Integer(required=True, allow_none=True, metadata={
        "description": "of the parts left, covered by the other side (null: that direction not asked)"})
    sentence = fields.String(required=True)


class CountsSchema(Schema):
    a = fields.Nested(SideCountsSchema, required=True)
    b = fields.Nested(SideCountsSchema, required=True)


class PartRowSchema(Schema):
    part = fields.String(required=True)
    name = fields.String(required=True)
    cls = fields.String(required=True)
    kind = fields.String(required=True)
    quantity = fields.Integer(required=True)
    cf_kg = _interval("its footprint (null: none)", allow_none=True)
    estimate = fields.Boolean(required=True)
    source = fields.String(required=True)
    status = fields.String(required=True, validate=validate.OneOf(
        ["cancelled", "used", "covered", "not needed", "unmatched", "not compared"]))
    by = fields.String(required=True, metadata={"description": "the heuristic, rule or sum that matched it"})


class PartRows(Schema):
    a = fields.List(fields.Nested(PartRowSchema), required=True)
    b = fields.List(fields.Nested(PartRowSchema), required=True)


class RuleTargetSchema(Schema):
    part = fields.String(required=True)
    name = fields.String(required=True)
    cls = fields.String(required=True)
    kind = fields.String(required=True)
    quantity = fields.Integer(required=True)
    pooled = fields.Boolean(required=True, metadata={"description": "a pool (NonICs): one part of many pieces"})


class RuleTargets(Schema):
    a = fields.List(fields.Nested(RuleTargetSchema), required=True)
    b = fields.List(fields.Nested(RuleTargetSchema), required=True)


class HeuristicUsed(Schema):
    name = fields.String(required=True)
    source = fields.String(required=True)


class LcaDominantPart(Schema):
    part = fields.String(required=True)
    name = fields.String(required=True)
    cls = fields.String(required=True)
    quantity = fields.Integer(required=True)
    cf_kg = _interval("its footprint")
    share = fields.Float(required=True, metadata={"description": "of the design's central total"})
    estimate = fields.Boolean(required=True)


class LcaSwap(Schema):
    what = fields.String(required=True)
    parts = answer_list(fields.String())
    saving_kg = _interval("saved")
    cumulative_kg = fields.Float(required=True, metadata={"description": "central savings so far, this one included"})
    closes_gap = fields.Boolean(required=True)


class WhereToCut(Schema):
    totals_kg = fields.Dict(keys=fields.String(), values=fields.List(fields.Float()), required=True,
                            metadata={"description": "a and b: [low, central, high] of the parts compared"})
    dominant = fields.Dict(keys=fields.String(), values=fields.List(fields.Nested(LcaDominantPart)), required=True,
                           metadata={"description": "a and b: the top 5 parts by central footprint"})
    larger = fields.String(required=True, validate=validate.OneOf(["A", "B"]))
    gap_kg = fields.Float(required=True, metadata={"description": "the larger's central total minus the other's"})
    swaps = fields.List(fields.Nested(LcaSwap), required=True)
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
    tolerance = fields.Float(required=True)
    counts = fields.Nested(CountsSchema, required=True, metadata={"description": "how the inventories became the "
                                                                               "parts the coverage counts"})
    parts = fields.Nested(PartRows, required=True, metadata={"description": "per part: class, quantity, interval, "
                                                                          "source and what the proof did with it"})
    rule_targets = fields.Nested(RuleTargets, required=True, metadata={
        "description": "the parts a rule may name (what cancellation left, pools included)"})
    heuristics = fields.List(fields.Nested(HeuristicUsed), required=True, metadata={
        "description": "the heuristics the result used, with their sources"})
    where_to_cut = fields.Nested(WhereToCut, required=True, allow_none=True)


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
    tolerance = fields.Float(required=True)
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
