"""ScrapPack's resources, each defined once: the REST validation, the job parameters, the OpenAPI document and
(through it) the frontend's TypeScript types come from these schemas.

Lengths are inches, areas in², colours sRGB in 0..1. Response fields every answer has are ``required`` (the
generated types then say so); ``allow_none`` where the value may be absent.
"""

from __future__ import annotations

from typing import Any

from marshmallow import EXCLUDE, Schema, ValidationError, fields, post_load, validate, validates_schema

from ..fields import StrictBoolean
from . import commands
from .blocks import RAIL_FENCE_STRIPS, STRATEGIES
from .constants import (
    AUTO_MAX_SOLVES,
    AUTO_STEP_TIME_CEILING_S,
    CALIBRATION_SQUARE_IN,
    DEFAULT_MAX_OPTIONS,
    DEFAULT_START_LENGTH_IN,
    DEFAULT_TIME_BUDGET_S,
    DEFAULT_UNITS,
    LENGTH_THRESHOLD_IN,
    MAX_BINS,
    MAX_SEAM_ALLOWANCE_IN,
    MAX_START_LENGTH_IN,
    MAX_STRIPS,
    MAX_TARGET_IN,
    MAX_THRESHOLD_IN,
    METRIC_SEAM_ALLOWANCE_IN,
    MIN_START_LENGTH_IN,
    RANK_CRITERIA,
    SEAM_ALLOWANCE_IN,
)
from .model import Piece
from .session import PackingError, SessionSettings
from .units import UNITS, default_seam_allowance_in, print_grid_in

SIDES = ["top", "bottom", "left", "right"]


def _rgb(description: str) -> fields.List:
    return fields.List(fields.Float(), required=True, validate=validate.Length(equal=3),
                       metadata={"description": description + ", sRGB 0..1"})


# --- job parameters (the kinds of tasks.py) -----------------------------------------------------------------

class OptionsParams(Schema):
    session_id = fields.String(required=True)
    bins = fields.List(fields.String(), load_default=list, metadata={"description": "bin or meta-bin names"})
    thickness_min_in = fields.Float(load_default=None, allow_none=True, validate=validate.Range(min=0))
    thickness_max_in = fields.Float(load_default=None, allow_none=True, validate=validate.Range(min=0))
    fabric_count_min = fields.Integer(load_default=None, allow_none=True, validate=validate.Range(min=1))
    fabric_count_max = fields.Integer(load_default=None, allow_none=True, validate=validate.Range(min=1))
    required_scrap_ids = fields.List(fields.String(), load_default=list)
    rank_by = fields.String(load_default="waste", validate=validate.OneOf(RANK_CRITERIA))
    descending = StrictBoolean(load_default=False)
    colour_mode = fields.String(load_default="dominant", validate=validate.OneOf(["dominant", "average"]))
    max_options = fields.Integer(load_default=DEFAULT_MAX_OPTIONS, validate=validate.Range(min=1, max=200))
    time_budget_s = fields.Float(load_default=DEFAULT_TIME_BUDGET_S, validate=validate.Range(min=0.1, max=30))


class AutoParams(Schema):
    session_id = fields.String(required=True)
    time_budget_s = fields.Float(load_default=AUTO_STEP_TIME_CEILING_S, validate=validate.Range(min=0.1, max=30),
                                 metadata={"description": "a ceiling per step, seconds: each step first stops after "
                                           f"{AUTO_MAX_SOLVES} solves, so the block is the same on any machine"})


class RailFenceLengthsParams(Schema):
    """A survey of Rail Fence start lengths on a set (the lengths that complete a block, and how much each reuses)."""

    set_id = fields.String(required=True)
    seam_allowance_in = fields.Float(load_default=SEAM_ALLOWANCE_IN,
                                     validate=validate.Range(min=0, max=MAX_SEAM_ALLOWANCE_IN))
    threshold_in = fields.Float(load_default=LENGTH_THRESHOLD_IN, validate=validate.Range(min=0, max=MAX_THRESHOLD_IN))
    lengths = fields.List(fields.Float(validate=validate.Range(min=MIN_START_LENGTH_IN, max=MAX_START_LENGTH_IN)),
                          load_default=None, allow_none=True, validate=validate.Length(min=1, max=8),
                          metadata={"description": "start lengths to try, inches (default: some from the sizes)"})


class RailFenceLengthsBody(RailFenceLengthsParams):
    class Meta:
        exclude = ("set_id",)


class RailFenceTryView(Schema):
    start_length_in = fields.Float(required=True)
    strips = fields.Integer(required=True, metadata={"description": "strips the automatic run sewed (12 is whole)"})
    complete = fields.Boolean(required=True)
    reused_pct = fields.Float(required=True)
    wasted_pct = fields.Float(required=True)


class RailFenceLengthsResult(Schema):
    """The ``rail_fence_lengths`` job's result: every length tried, and the best (a whole block that reuses most,
    else the one that got furthest)."""

    tries = fields.List(fields.Nested(RailFenceTryView), required=True)
    best_in = fields.Float(required=True)


class OptionsBody(OptionsParams):
    class Meta:
        exclude = ("session_id",)


class AutoBody(AutoParams):
    class Meta:
        exclude = ("session_id",)


# --- scraps and scrap sets ----------------------------------------------------------------------------------

class ScrapSchema(Schema):
    id = fields.String(required=True)
    name = fields.String(required=True)
    width_in = fields.Float(required=True)
    height_in = fields.Float(required=True)
    avg_rgb = _rgb("mean colour")
    dominant_rgb = _rgb("dominant colour")
    image = fields.String(required=True, allow_none=True, metadata={"description": "its crop's blob id"})
    parent_id = fields.String(required=True, allow_none=True, metadata={"description": "cut from (a leftover)"})
    directional = fields.Boolean(required=True, metadata={"description": "a directional print is not rotated"})


class PhotoSource(Schema):
    photo = fields.String(required=True, metadata={"description": "the photo's blob id"})
    ppi = fields.Float(required=True, metadata={"description": "pixels per inch"})
    polygon = fields.List(fields.List(fields.Float()), required=True, metadata={"description": "[[x, y], …] px"})
    rect_px = fields.List(fields.Integer(), required=True, metadata={"description": "[x, y, w, h] cut rectangle"})
    confidence = fields.Float(metadata={"description": "share of the outline's pixels that differ clearly from the "
                                                       "background (1: stands out everywhere; lower: faint, check it)"})


class SetScrap(ScrapSchema):
    source = fields.Nested(PhotoSource, required=True, allow_none=True,
                           metadata={"description": "the photo it came from (null: an image or a CSV line)"})
    version = fields.Integer(required=True, metadata={"description": "the scrap's own version: an edit names it"})


class SetCreate(Schema):
    name = fields.String(required=True, validate=validate.Length(min=1, max=200))


class PhotoView(Schema):
    id = fields.String(required=True)
    name = fields.String(required=True, metadata={"description": "the uploaded file's name"})
    width_px = fields.Integer(required=True)
    height_px = fields.Integer(required=True)
    pixels_per_inch = fields.Float(required=True, metadata={"description": "the scale the scraps are measured at"})
    found_pixels_per_inch = fields.Float(metadata={"description": "the scale the calibration target gave"})
    calibration = fields.String(metadata={"description": "square (the paper square found), corners (marked by the "
                                                         "user) or given (pixels_per_inch set by the user)"})
    found_calibration = fields.String(metadata={"description": "square or corners: how the found scale was found"})
    target_in = fields.List(fields.Float(), metadata={"description": "the target's [width, height], inches"})
    rectified = fields.Boolean(metadata={"description": "taken at a tilt: the kept photo is the rectified one"})
    square = fields.List(fields.List(fields.Float()), required=True,
                         metadata={"description": "the target's corners (TL, TR, BR, BL) in the kept photo, px"})
    uncertain = fields.List(fields.List(fields.Integer()), required=True,
                            metadata={"description": "[x, y, w, h] px regions that may hold a scrap no outline "
                                                     "covers (faint against the background): look there"})
    warnings = fields.List(fields.String(), metadata={"description": "each uncertain region in words and inches"})


class PhotoScale(Schema):
    pixels_per_inch = fields.Float(required=True, allow_none=True, validate=validate.Range(min=1, max=2000),
                                   metadata={"description": "the photo's scale; null goes back to the found one"})
    version = fields.Integer(load_default=None, allow_none=True, validate=validate.Range(min=1),
                             metadata={"description": "the set's version it was made for: 409 if it changed since"})


class PhotoUploadForm(Schema):
    """The photo upload's optional form fields (beside its ``file``)."""

    class Meta:
        unknown = EXCLUDE

    square_in = fields.Float(load_default=CALIBRATION_SQUARE_IN, validate=validate.Range(min=0.25, max=40),
                             metadata={"description": "the paper square's side, inches (a larger one also "
                                                      "rectifies a tilted photo)"})
    pixels_per_inch = fields.Float(load_default=None, allow_none=True, validate=validate.Range(min=1, max=2000),
                                   metadata={"description": "the photo's scale, replacing the square's"})
    corners = fields.List(fields.List(fields.Float(), validate=validate.Length(equal=2)), load_default=None,
                          validate=validate.Length(equal=4),
                          metadata={"description": "four corners of a target, [[x, y], …] photo px (JSON text)"})
    target_in = fields.List(fields.Float(validate=validate.Range(min=0.25, max=200)), load_default=None,
                            validate=validate.Length(equal=2),
                            metadata={"description": "the marked target's [width, height], inches (JSON text)"})


class SetSchema(Schema):
    id = fields.String(required=True)
    version = fields.Integer(required=True)
    name = fields.String(required=True)
    scraps = fields.List(fields.Nested(SetScrap), required=True)
    bins = fields.Dict(keys=fields.String(), values=fields.List(fields.String()), required=True,
                       metadata={"description": "bin name → scrap ids"})
    meta_bins = fields.Dict(keys=fields.String(), values=fields.List(fields.String()), required=True,
                            metadata={"description": "meta-bin name → bin names"})
    count = fields.Integer(required=True)
    total_area_in2 = fields.Float(required=True)
    photos = fields.List(fields.Nested(PhotoView), required=True,
                         metadata={"description": "the photos its scraps were cut from"})


class SetSummary(Schema):
    id = fields.String(required=True)
    name = fields.String(required=True)
    scraps = fields.Integer(required=True)
    updated_at = fields.String(required=True)


class AddResult(Schema):
    set = fields.Nested(SetSchema, required=True)
    added = fields.List(fields.String(), required=True)
    photo = fields.Nested(PhotoView, metadata={"description": "for a photo upload"})


class OutlineCreate(Schema):
    polygon = fields.List(fields.List(fields.Float(), validate=validate.Length(equal=2)), required=True,
                          validate=validate.Length(min=3, max=2000),
                          metadata={"description": "the scrap's outline, [[x, y], …] in photo pixels (its corners, "
                                                   "clicked in order)"})
    name = fields.String(validate=validate.Length(min=1, max=200))


class ScrapEdit(Schema):
    #: what an edit may change: it names one at least (an edit of nothing — or no body at all — is a 422)
    CHANGES = ("name", "directional", "polygon")

    name = fields.String(validate=validate.Length(min=1, max=200))
    directional = StrictBoolean()
    polygon = fields.List(fields.List(fields.Float(), validate=validate.Length(equal=2)),
                          validate=validate.Length(min=3, max=2000),
                          metadata={"description": "corrected outline, [[x, y], …] in photo pixels"})
    version = fields.Integer(load_default=None, allow_none=True, validate=validate.Range(min=1),
                             metadata={"description": "the scrap's version it was made for: 409 if it changed since"})

    @validates_schema
    def _changes_something(self, data: dict[str, Any], **_: Any) -> None:
        if not any(k in data for k in self.CHANGES):
            raise ValidationError(f"give the scrap's new {', '.join(self.CHANGES[:-1])} or {self.CHANGES[-1]}")

    @post_load
    def command(self, data: dict[str, Any], **_: Any) -> commands.EditScrap:
        return commands.EditScrap(expected_version=data.pop("version", None), **data)


class AutoBin(Schema):
    criterion = fields.String(load_default="colour", validate=validate.OneOf(["tone", "brightness", "colour"]))
    colour_mode = fields.String(load_default="dominant", validate=validate.OneOf(["dominant", "average"]))
    n_bins = fields.Integer(load_default=None, allow_none=True, validate=validate.Range(min=1, max=MAX_BINS),
                            metadata={"description": "null: suggest (best silhouette width of 2–10 bins)"})


class BinsEdit(Schema):
    bins = fields.Dict(keys=fields.String(), values=fields.List(fields.String()), required=True)
    meta_bins = fields.Dict(keys=fields.String(), values=fields.List(fields.String()), load_default=None,
                            allow_none=True)
    version = fields.Integer(load_default=None, allow_none=True, validate=validate.Range(min=1),
                             metadata={"description": "the set's version it was made for: 409 if it changed since"})



# --- packing sessions ---------------------------------------------------------------------------------------

class SessionBinsEdit(Schema):
    """Re-bin an open design: ``from_set`` takes the set's bins as they are now; else ``bins`` (and meta-bins)."""

    from_set = StrictBoolean(load_default=False)
    bins = fields.Dict(keys=fields.String(), values=fields.List(fields.String()), load_default=None, allow_none=True)
    meta_bins = fields.Dict(keys=fields.String(), values=fields.List(fields.String()), load_default=None,
                            allow_none=True)

    @post_load
    def command(self, data: dict[str, Any], **_: Any) -> commands.SessionBins:
        if not data["from_set"] and data["bins"] is None:
            raise ValidationError("give the bins, or from_set: true for the set's bins as they are now", "bins")
        return commands.SessionBins(from_set=data["from_set"], bins=data["bins"], meta_bins=data["meta_bins"])


class SessionCreate(Schema):
    set_id = fields.String(required=True)
    strategy = fields.String(load_default="log-cabin", validate=validate.OneOf(STRATEGIES))
    seam_allowance_in = fields.Float(load_default=None, allow_none=True,
                                     validate=validate.Range(min=0, max=MAX_SEAM_ALLOWANCE_IN),
                                     metadata={"description": "inches; default 1/4 in, or 0.75 cm with units cm"})
    threshold_in = fields.Float(load_default=LENGTH_THRESHOLD_IN, validate=validate.Range(min=0, max=MAX_THRESHOLD_IN))
    start_length_in = fields.Float(load_default=DEFAULT_START_LENGTH_IN,
                                   validate=validate.Range(min=MIN_START_LENGTH_IN, max=MAX_START_LENGTH_IN))
    units = fields.String(load_default=DEFAULT_UNITS, validate=validate.OneOf(UNITS),
                          metadata={"description": "in or cm: how the design's instructions print lengths"})

    @post_load
    def command(self, data: dict[str, Any], **_: Any) -> commands.NewSession:
        set_id = data.pop("set_id")
        if data["seam_allowance_in"] is None:
            data["seam_allowance_in"] = default_seam_allowance_in(data["units"])
        try:
            return commands.NewSession(set_id=set_id, settings=SessionSettings(**data))
        except PackingError as exc:
            raise ValidationError(str(exc)) from None


class LimitsView(Schema):
    """The defaults and limits of a new design, as the core defines them (the page's form reads them here).
    Every value is its field's ``dump_default``: the resource is these constants."""

    default_seam_allowance_in = fields.Float(required=True, dump_default=SEAM_ALLOWANCE_IN)
    metric_seam_allowance_in = fields.Float(required=True, dump_default=METRIC_SEAM_ALLOWANCE_IN,
                                            metadata={"description": "the default with units cm (0.75 cm)"})
    default_units = fields.String(required=True, dump_default=DEFAULT_UNITS)
    units = fields.List(fields.String(), required=True, dump_default=list(UNITS))
    print_grid_in = fields.Dict(keys=fields.String(), values=fields.Float(), required=True,
                                dump_default={u: print_grid_in(u) for u in UNITS},
                                metadata={"description": "each unit's ruler grid, inches (1/8 in, 0.5 cm)"})
    max_seam_allowance_in = fields.Float(required=True, dump_default=MAX_SEAM_ALLOWANCE_IN)
    default_threshold_in = fields.Float(required=True, dump_default=LENGTH_THRESHOLD_IN,
                                        metadata={"description": "trim allowance: how much longer a strip may be"})
    max_threshold_in = fields.Float(required=True, dump_default=MAX_THRESHOLD_IN)
    default_start_length_in = fields.Float(required=True, dump_default=DEFAULT_START_LENGTH_IN)
    min_start_length_in = fields.Float(required=True, dump_default=MIN_START_LENGTH_IN)
    max_start_length_in = fields.Float(required=True, dump_default=MAX_START_LENGTH_IN)
    rail_fence_strips = fields.Integer(required=True, dump_default=RAIL_FENCE_STRIPS,
                                       metadata={"description": "strips of a whole Rail Fence block"})
    max_strips = fields.Integer(required=True, dump_default=MAX_STRIPS,
                                metadata={"description": "strips one block may have"})
    max_target_in = fields.Float(required=True, dump_default=MAX_TARGET_IN,
                                 metadata={"description": "a target size's largest side (the smallest is 1)"})
    max_bins = fields.Integer(required=True, dump_default=MAX_BINS,
                              metadata={"description": "the most bins an automatic sorting makes"})


class SettingsView(Schema):
    strategy = fields.String(required=True, validate=validate.OneOf(STRATEGIES))
    seam_allowance_in = fields.Float(required=True)
    threshold_in = fields.Float(required=True)
    min_leftover_in = fields.Float(required=True)
    start_length_in = fields.Float(required=True)
    units = fields.String(required=True, validate=validate.OneOf(UNITS))


class SideView(Schema):
    step = fields.Integer(required=True)
    side = fields.String(required=True, validate=validate.OneOf(SIDES))
    target_in = fields.Float(required=True)
    thickness_max_in = fields.Float(required=True, allow_none=True)
    sub_block = fields.Integer(required=True, allow_none=True, metadata={"description": "Rail Fence: 0..3"})


class MetricsView(Schema):
    width_in = fields.Float(required=True, metadata={"description": "cut size with the outer seam allowance"})
    height_in = fields.Float(required=True)
    finished_width_in = fields.Float(required=True)
    finished_height_in = fields.Float(required=True)
    strips = fields.Integer(required=True)
    total_in2 = fields.Float(required=True)
    reused_in2 = fields.Float(required=True)
    wasted_in2 = fields.Float(required=True)
    unused_in2 = fields.Float(required=True)
    reused_pct = fields.Float(required=True)
    wasted_pct = fields.Float(required=True)
    unused_pct = fields.Float(required=True)
    pieces_left = fields.Integer(required=True)
    complete = StrictBoolean(required=True, metadata={
        "description": "the block is whole: Rail Fence's 12 strips, a Log Cabin round of 4, a Courthouse pair"})
    incomplete_reason = fields.String(required=True, allow_none=True)


class PieceSchema(Schema):
    scrap_id = fields.String(required=True)
    along_in = fields.Float(required=True)
    across_in = fields.Float(required=True)
    rotated = StrictBoolean(required=True)


class PlacedView(Schema):
    scrap_id = fields.String(required=True)
    step = fields.Integer(required=True)
    x_in = fields.Float(required=True)
    y_in = fields.Float(required=True)
    width_in = fields.Float(required=True)
    height_in = fields.Float(required=True)
    rotated = fields.Boolean(required=True)


class StripView(Schema):
    step = fields.Integer(required=True)
    side = fields.String(required=True, validate=validate.OneOf(SIDES))
    target_in = fields.Float(required=True)
    thickness_in = fields.Float(required=True)
    pieces = fields.List(fields.Nested(PieceSchema), required=True)
    cut_width_in = fields.Float(required=True)
    overhang_in = fields.Float(required=True)
    wasted_in2 = fields.Float(required=True)
    leftover_ids = fields.List(fields.String(), required=True)


class TargetView(Schema):
    label = fields.String(required=True)
    width_in = fields.Float(required=True)
    height_in = fields.Float(required=True)


class SessionSchema(Schema):
    id = fields.String(required=True)
    version = fields.Integer(required=True)
    settings = fields.Nested(SettingsView, required=True)
    step = fields.Integer(required=True)
    next_side = fields.Nested(SideView, required=True, allow_none=True)
    finished = fields.Boolean(required=True)
    metrics = fields.Nested(MetricsView, required=True)
    bbox = fields.List(fields.Float(), required=True, metadata={"description": "[x0, y0, x1, y1]"})
    placed = fields.List(fields.Nested(PlacedView), required=True)
    inventory = fields.List(fields.Nested(ScrapSchema), required=True)
    strips = fields.List(fields.Nested(StripView), required=True)
    bins = fields.Dict(keys=fields.String(), values=fields.List(fields.String()), required=True)
    note = fields.String(required=True)
    next_edge = fields.List(fields.Float(), required=True, allow_none=True,
                            metadata={"description": "[x0, y0, x1, y1] in inches: where the next strip is sewn"})
    bins_left = fields.Dict(keys=fields.String(), values=fields.Integer(), required=True,
                            metadata={"description": "inventory pieces still in each bin"})
    target = fields.Nested(TargetView, required=True, allow_none=True)
    originals = fields.List(fields.Nested(ScrapSchema), required=True,
                            metadata={"description": "the scraps the session started with"})
    can_undo = fields.Boolean(required=True)
    can_redo = fields.Boolean(required=True)


class SessionSummary(Schema):
    id = fields.String(required=True)
    strategy = fields.String(required=True, validate=validate.OneOf(STRATEGIES))
    step = fields.Integer(required=True)
    updated_at = fields.String(required=True)
    version = fields.Integer(required=True)


class SessionQuery(Schema):
    set_id = fields.String(required=True, metadata={"description": "the scrap set whose sessions to list"})


class TargetSchema(Schema):
    label = fields.String(load_default="target", validate=validate.Length(max=80))
    width_in = fields.Float(required=True, validate=validate.Range(min=1, max=MAX_TARGET_IN))
    height_in = fields.Float(required=True, validate=validate.Range(min=1, max=MAX_TARGET_IN))
    version = fields.Integer(load_default=None, allow_none=True, validate=validate.Range(min=1),
                             metadata={"description": "the design's version it was made for (409 if not)"})

    @post_load
    def command(self, data: dict[str, Any], **_: Any) -> commands.Target:
        return commands.Target(label=data["label"] or "target", width_in=data["width_in"],
                               height_in=data["height_in"], expected_version=data.get("version"))


class TrimAllowanceSchema(Schema):
    threshold_in = fields.Float(required=True, validate=validate.Range(min=0, max=MAX_THRESHOLD_IN),
                                metadata={"description": "how much longer than its side a strip may be, inches"})

    @post_load
    def command(self, data: dict[str, Any], **_: Any) -> commands.TrimAllowance:
        return commands.TrimAllowance(threshold_in=data["threshold_in"])


class VersionBody(Schema):
    version = fields.Integer(load_default=None, allow_none=True,
                             metadata={"description": "the session version this request was made for"})


# --- strip options and hand edits ---------------------------------------------------------------------------

class OptionIn(Schema):
    """An option as an options job returned it; only its pieces and side are needed back."""

    class Meta:
        unknown = EXCLUDE

    pieces = fields.List(fields.Nested(PieceSchema), required=True, validate=validate.Length(min=1, max=200))
    target_in = fields.Float(required=True, validate=validate.Range(min=0))

    @post_load
    def command(self, data: dict[str, Any], **_: Any) -> commands.ChosenStrip:
        return commands.ChosenStrip(pieces=tuple(Piece(**p) for p in data["pieces"]), target_in=data["target_in"])


class PlaceBody(Schema):
    option = fields.Nested(OptionIn, required=True, metadata={"description": "an option from an options job"})
    order = fields.List(fields.String(), load_default=None, allow_none=True,
                        metadata={"description": "scrap ids in sewing order (a permutation of the option's)"})
    version = fields.Integer(load_default=None, allow_none=True,
                             metadata={"description": "the session version the option was made for"})

    @post_load
    def command(self, data: dict[str, Any], **_: Any) -> commands.PlaceStrip:
        return commands.PlaceStrip(option=data["option"], order=data["order"], expected_version=data["version"])


class SwapSchema(Schema):
    out = fields.String(required=True, data_key="out", metadata={"description": "scrap id to take out"})
    in_ = fields.String(required=True, data_key="in", metadata={"description": "scrap id to put in"})


class ReviseBody(Schema):
    option = fields.Nested(OptionIn, required=True)
    order = fields.List(fields.String(), load_default=None, allow_none=True)
    turn = fields.String(load_default=None, allow_none=True, metadata={"description": "scrap id to turn 90°"})
    swap = fields.Nested(SwapSchema, load_default=None, allow_none=True)
    version = fields.Integer(load_default=None, allow_none=True)

    @post_load
    def command(self, data: dict[str, Any], **_: Any) -> commands.ReviseStrip:
        swap = data["swap"] and (data["swap"]["out"], data["swap"]["in_"])
        return commands.ReviseStrip(option=data["option"], order=data["order"], turn=data["turn"], swap=swap,
                                    expected_version=data["version"])


class SwapsBody(Schema):
    option = fields.Nested(OptionIn, required=True)
    scrap_id = fields.String(required=True, metadata={"description": "the fabric to replace"})
    bins = fields.List(fields.String(), load_default=list, metadata={"description": "only from these bins"})
    version = fields.Integer(load_default=None, allow_none=True)

    @post_load
    def command(self, data: dict[str, Any], **_: Any) -> commands.FindSwaps:
        return commands.FindSwaps(option=data["option"], scrap_id=data["scrap_id"], bins=data["bins"] or None,
                                  expected_version=data["version"])


class ScoresView(Schema):
    waste = fields.Float(required=True, metadata={"description": "in²"})
    tone = fields.Float(required=True)
    brightness = fields.Float(required=True)
    colour = fields.Float(required=True)
    target = fields.Float(metadata={"description": "inches the block would be from the target size after this "
                                                   "strip (|w − W| + |h − H|); only when the design has a target"})


class PreviewView(Schema):
    placed = fields.List(fields.Nested(PlacedView), required=True)
    bbox = fields.List(fields.Float(), required=True)
    leftovers = fields.List(fields.Nested(ScrapSchema), required=True)


class OptionView(Schema):
    key = fields.String(required=True)
    pieces = fields.List(fields.Nested(PieceSchema), required=True)
    thickness_in = fields.Float(required=True)
    length_in = fields.Float(required=True)
    target_in = fields.Float(required=True)
    wasted_in2 = fields.Float(required=True)
    fabric_count = fields.Integer(required=True)
    narrow = fields.Boolean(required=True, metadata={"description": "thinner once sewn than NARROW_STRIP_IN (1 in): "
                                                                    "fiddly to sew and press"})
    objective = fields.Float(required=True)
    scores = fields.Nested(ScoresView, required=True)
    preview = fields.Nested(PreviewView, metadata={"description": "where its pieces would go"})


class NearMissScrap(Schema):
    id = fields.String(required=True)
    name = fields.String(required=True)


class NearMiss(Schema):
    """Scraps sewn end to end that come nearest to the side (finished inches)."""

    scraps = fields.List(fields.Nested(NearMissScrap), required=True)
    length_in = fields.Float(required=True)
    by_in = fields.Float(required=True, metadata={"description": "how far short of the side, or over it"})


class NoOptionAdvice(Schema):
    """Why no strip fits the side, in numbers, and the trim allowance that would give one."""

    target_in = fields.Float(required=True)
    threshold_in = fields.Float(required=True)
    short = fields.Nested(NearMiss, required=True, allow_none=True)
    over = fields.Nested(NearMiss, required=True, allow_none=True)
    suggested_threshold_in = fields.Float(required=True, allow_none=True)
    message = fields.String(required=True)


class AutoRunResult(Schema):
    """The result of an automatic run (an ``auto`` job)."""

    session_id = fields.String(required=True)
    metrics = fields.Nested(MetricsView, required=True)
    stopped_because = fields.String(allow_none=True, metadata={"description": "why the run stopped, in words"})


class OptionsResult(Schema):
    """The result of an options job (GET /api/jobs/<id>/result → result)."""

    session_id = fields.String(required=True)
    session_version = fields.Integer(required=True)
    step = fields.Integer(required=True)
    side = fields.Nested(SideView, required=True, allow_none=True)
    options = fields.List(fields.Nested(OptionView), required=True)
    found = fields.Integer(required=True)
    budget_exhausted = fields.Boolean(required=True)
    seconds = fields.Float(required=True)
    solver = fields.String(required=True)
    notes = fields.List(fields.String(), required=True)
    advice = fields.Nested(NoOptionAdvice, required=True, allow_none=True)


class SwapCandidate(Schema):
    scrap = fields.Nested(ScrapSchema, required=True)
    option = fields.Nested(OptionView, required=True)


class SwapsView(Schema):
    scrap_id = fields.String(required=True)
    candidates = fields.List(fields.Nested(SwapCandidate), required=True)


class SupplyView(Schema):
    scrap_id = fields.String(required=True)
    name = fields.String(required=True)
    cut_size = fields.String(required=True)
    used_in = fields.String(required=True)
    label = fields.String(required=True, metadata={"description": "the piece's label in its step and diagram ('3b')"})


class StepView(Schema):
    step = fields.Integer(required=True)
    side = fields.String(required=True)
    title = fields.String(required=True)
    lines = fields.List(fields.String(), required=True)
    size_after = fields.List(fields.Float(), required=True, metadata={"description": "[width, height] in"})
    pieces = fields.List(fields.String(), required=True)
    labels = fields.List(fields.String(), required=True, metadata={"description": "the pieces' labels, in order"})


class InstructionsView(Schema):
    session_id = fields.String(required=True)
    version = fields.Integer(required=True)
    summary = fields.List(fields.String(), required=True)
    supplies = fields.List(fields.Nested(SupplyView), required=True)
    steps = fields.List(fields.Nested(StepView), required=True)
    finished = fields.List(fields.String(), required=True)
    units = fields.String(required=True, validate=validate.OneOf(UNITS),
                          metadata={"description": "the unit the lengths are written in"})


class UnitsQuery(Schema):
    units = fields.String(load_default=None, allow_none=True, validate=validate.OneOf(UNITS),
                          metadata={"description": "in or cm: lengths in that unit, cut on its ruler's grid "
                                                   "(1/8 in, 0.5 cm); default the design's own"})


class RenderQuery(Schema):
    step = fields.Integer(load_default=None, allow_none=True, validate=validate.Range(min=0, max=10_000),
                          metadata={"description": "the patchwork after this step (0-based), that strip highlighted"})
