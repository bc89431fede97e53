"""The JSON documents DeltaLCA's core makes and stores, typed: a design's board and components, its inventory's
parts, its footprint, a comparison's rules and result. ``schemas.py`` declares the same shapes for the REST
answers and the OpenAPI document; these are what the views hold (``views.py``), so a view's fields say what is in
them. Units: lengths mm, areas mm², carbon footprints kg CO2e as [low, central, high].
"""

from __future__ import annotations

from typing import NotRequired, TypedDict

__all__ = ["AttrValue", "BoardDoc", "ComparisonDoc", "ComponentDoc", "FootprintCategoriesDoc", "FootprintDoc",
           "JobDoc", "LciPartDoc", "ResultDoc", "StoredRuleDoc"]

#: an LCA attribute's value: a number (die_area_mm2, node_nm, mass_g, carbon_kg, area_mm2, copper_layers), a
#: name (core) or unknown
AttrValue = float | str | None


class BoardDoc(TypedDict):
    """The bare board: size, area, copper layers, thickness, outline loops of [x, y] mm, how it was read."""

    width_mm: float
    height_mm: float
    area_mm2: float
    copper_layers: int
    thickness_mm: float | None
    outline: list[list[list[float]]]
    notes: list[str]


class ComponentDoc(TypedDict):
    """A part of a design as read and classified: package, pads, body [w, h] mm, placement, LCA attributes."""

    ref: str
    value: str
    package: str
    package_norm: str
    pad_count: int
    body_mm: list[float] | None
    mpn: str
    manufacturer: str
    layer: str
    x_mm: float | None
    y_mm: float | None
    rotation_deg: float
    cls: str
    excluded: str
    attrs: dict[str, AttrValue]
    inferred: list[str]
    sources: dict[str, str]


class LciPartDoc(TypedDict):
    """A part of the comparison's inventory (Board, NonICs or a component) with its footprint interval."""

    id: str
    kind: str
    name: str
    cls: str
    attrs: dict[str, AttrValue]
    inferred: list[str]
    cf_kg: list[float] | None
    derivation: str
    package_norm: str
    body_area_mm2: float | None
    passives: dict[str, int]
    missing: list[str]
    pads: int
    estimate: bool
    quantity: int


class FootprintCategoriesDoc(TypedDict):
    """A footprint by category: board, ICs, passives, everything else, each kg CO2e [low, central, high]."""

    board: list[float]
    ics: list[float]
    passives: list[float]
    other: list[float]


class FootprintDoc(TypedDict):
    """A design's absolute footprint estimate, by category, and what it leaves out."""

    total_kg: list[float]
    by_category_kg: FootprintCategoriesDoc
    partial: list[str]
    factors_version: str


class RuleEntryDoc(TypedDict):
    part: NotRequired[str]
    name: NotRequired[str]
    quantity: NotRequired[int]


class StoredRuleDoc(TypedDict):
    """A user's rule as stored: the parts of each side and the relation between them."""

    id: str
    a: list[RuleEntryDoc]
    b: list[RuleEntryDoc]
    op: str
    note: str


class ChosenEdgeDoc(TypedDict):
    label: str
    x: list[str]
    y: list[str]
    reason: str
    balance_kg: float


class DirectionDoc(TypedDict):
    x: str
    covered: list[str]
    unmatched_y: list[str]
    unmatched_x: list[str]
    chosen_edges: list[ChosenEdgeDoc]
    cf_x: list[str]
    cf_y: list[str]
    cf_sums_kg: list[float]
    proven: bool
    seconds: float
    variables: int
    constraints: int


class PairDoc(TypedDict):
    a: str
    b: str
    heuristic: str
    reason: str


class EdgeDoc(TypedDict):
    a: str
    b: str
    heuristic: str
    reason: str
    direction: str
    balance_kg: float


class ConflictDoc(TypedDict):
    a: str
    b: str
    edges: list[EdgeDoc]


class SettleActionDoc(TypedDict):
    action: str
    side: str
    part: str
    fields: list[str]
    pooled: bool
    against: NotRequired[str]


class ExplanationDoc(TypedDict):
    part: str
    name: str
    cls: str
    why: list[str]
    what_would_settle_it: list[str]
    settle: list[SettleActionDoc]


class ExplanationsDoc(TypedDict):
    a_over_b: NotRequired[list[ExplanationDoc]]
    b_over_a: NotRequired[list[ExplanationDoc]]


class RuleStateDoc(TypedDict):
    used: bool
    status: str
    reason: str | None


class RuleDirectionsDoc(TypedDict):
    a_over_b: RuleStateDoc
    b_over_a: RuleStateDoc


class NormalisedRuleDoc(TypedDict):
    id: str
    op: str
    a: list[str]
    b: list[str]
    note: str
    used: bool
    status: str
    reason: str | None
    directions: RuleDirectionsDoc


class SideCountsDoc(TypedDict):
    inventory: int
    passives: int
    modules: list[str]
    parts: int
    cancelled: int
    cancelled_pairs: int
    passives_cancelled: int
    left: int
    covered: int | None
    sentence: str


class CountsDoc(TypedDict):
    a: SideCountsDoc
    b: SideCountsDoc


class PartRowDoc(TypedDict):
    part: str
    name: str
    cls: str
    kind: str
    quantity: int
    cf_kg: list[float] | None
    estimate: bool
    source: str
    status: str
    by: str


class PartRowsDoc(TypedDict):
    a: list[PartRowDoc]
    b: list[PartRowDoc]


class RuleTargetDoc(TypedDict):
    part: str
    name: str
    cls: str
    kind: str
    quantity: int
    pooled: bool


class RuleTargetsDoc(TypedDict):
    a: list[RuleTargetDoc]
    b: list[RuleTargetDoc]


class HeuristicUsedDoc(TypedDict):
    name: str
    source: str


class LcaDominantPartDoc(TypedDict):
    part: str
    name: str
    cls: str
    quantity: int
    cf_kg: list[float]
    share: float
    estimate: bool


class LcaSwapDoc(TypedDict):
    what: str
    parts: list[str]
    saving_kg: list[float]
    cumulative_kg: float
    closes_gap: bool


class WhereToCutDoc(TypedDict):
    totals_kg: dict[str, list[float]]
    dominant: dict[str, list[LcaDominantPartDoc]]
    larger: str
    gap_kg: float
    swaps: list[LcaSwapDoc]
    note: str


class ResultDoc(TypedDict):
    """A comparison's result (``compare.ComparisonResult.to_dict``): the verdict, the proof and its explanations."""

    verdict: str
    sentence: str
    claim: str
    a_over_b: DirectionDoc | None
    b_over_a: DirectionDoc | None
    cancelled: list[PairDoc]
    edges: list[EdgeDoc]
    conflicts: list[ConflictDoc]
    explanations: ExplanationsDoc
    coverage_b: float | None
    coverage_a: float | None
    unmatched_a: list[str]
    unmatched_b: list[str]
    seconds: float
    solver: str
    rules: list[NormalisedRuleDoc]
    tolerance: float
    counts: CountsDoc
    parts: PartRowsDoc
    rule_targets: RuleTargetsDoc
    heuristics: list[HeuristicUsedDoc]
    where_to_cut: WhereToCutDoc | None



class JobErrorDoc(TypedDict):
    code: str
    message: str
    detail: NotRequired[str | None]


class JobDoc(TypedDict):
    """A background job as the jobs API shows it (``jobs.job_view``); ``params`` and ``partial`` are per kind."""

    id: str
    tool: str
    kind: str
    owner: str
    params: dict[str, object]
    status: str
    progress: float
    message: str
    error: JobErrorDoc | None
    attempts: int
    max_attempts: int
    time_limit_s: float
    cancel_requested: bool
    worker_id: str | None
    version: int
    created_at: str
    started_at: str | None
    finished_at: str | None
    heartbeat_at: str | None
    has_result: bool
    partial: NotRequired[dict[str, object] | None]


class ComparisonDoc(TypedDict):
    """A comparison as stored: the claim, its size tolerance, the user's rules, the last result and whether it is
    stale (a design or rule changed since), and the job that made it."""

    claim: str
    rules: list[StoredRuleDoc]
    tolerance: NotRequired[float]
    result: NotRequired[ResultDoc | None]
    stale: NotRequired[bool]
    last_job: NotRequired[str | None]
