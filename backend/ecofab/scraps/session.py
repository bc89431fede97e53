"""A packing session: the growing patchwork, the inventory and its leftovers, with undo/redo.

Every step produces a new immutable :class:`PackingState`; undo and redo move along that list, so an
undone state is restored exactly. Areas are in², lengths inches, all sizes of placed pieces finished.

Accounting (a ledger, so it always closes): ``total`` is the area of the scraps the session started
with. A piece taken for a strip leaves the inventory whole; the part sewn in (cut to the strip's width,
seam allowances included) is *reused*, cut-offs with both sides ≥ 1 in return to the inventory as new
scraps linked to their parent, smaller ones are *wasted*, and what is still in the inventory is *unused*:
reused + wasted + unused = total.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, replace
from functools import partial
from typing import Any, TypedDict

from .blocks import RAIL_FENCE_STRIPS, STRATEGIES, Side, Strategy, next_side
from .constants import (
    AUTO_LOOKAHEAD,
    AUTO_MAX_OPTIONS,
    AUTO_MAX_SOLVES,
    AUTO_STEP_TIME_CEILING_S,
    DEFAULT_MAX_OPTIONS,
    DEFAULT_START_LENGTH_IN,
    DEFAULT_TIME_BUDGET_S,
    DEFAULT_UNITS,
    LENGTH_THRESHOLD_IN,
    MAX_SEAM_ALLOWANCE_IN,
    MAX_START_LENGTH_IN,
    MAX_STRIPS,
    MIN_LEFTOVER_IN,
    MIN_START_LENGTH_IN,
    SEAM_ALLOWANCE_IN,
    WASTE_SHARE_GOAL,
)
from .model import Piece, PlacedPiece, Scrap, StripOption
from .option_edits import OptionEditError, StripRules, evaluate_strip
from .strip_options import OptionRequest, OptionResult, option_waste, strip_options
from .tolerances import LENGTH_EPS_IN, SIZE_MATCH_IN
from .units import UNITS, fine_in

__all__ = ["Metrics", "PackingError", "PackingSession", "PackingState", "PlacedStrip", "SessionSettings", "Target"]


class Metrics(TypedDict):
    """A session's block as it stands: its size (cut and finished, inches), strips and the area ledger (in²:
    reused + wasted + unused = total), as shares of the total (%), and whether the block is whole."""

    width_in: float
    height_in: float
    finished_width_in: float
    finished_height_in: float
    strips: int
    total_in2: float
    reused_in2: float
    wasted_in2: float
    unused_in2: float
    reused_pct: float
    wasted_pct: float
    unused_pct: float
    pieces_left: int
    complete: bool
    incomplete_reason: str | None


class Target(TypedDict):
    """What the patchwork is for and the size it is meant to reach (finished inches)."""

    label: str
    width_in: float
    height_in: float


class PackingError(ValueError):
    """A request the current state cannot satisfy (nothing to undo, an order that does not fit …)."""


@dataclass(frozen=True)
class SessionSettings:
    """A design's settings: its block, seam allowance and trim allowance (inches), units."""

    strategy: Strategy = "log-cabin"
    seam_allowance_in: float = SEAM_ALLOWANCE_IN
    threshold_in: float = LENGTH_THRESHOLD_IN
    min_leftover_in: float = MIN_LEFTOVER_IN
    #: Rail Fence: finished length of the first three strips (L_S)
    start_length_in: float = DEFAULT_START_LENGTH_IN
    #: how its instructions print lengths and which ruler grid they cut on ("in" or "cm"); lengths are inches
    units: str = DEFAULT_UNITS

    def __post_init__(self) -> None:
        if self.units not in UNITS:
            raise PackingError(f"units must be one of {', '.join(UNITS)}, not {self.units!r}")
        if self.strategy not in STRATEGIES:
            raise PackingError(f"strategy must be one of {', '.join(STRATEGIES)}, not {self.strategy!r}")
        if not 0 <= self.seam_allowance_in <= MAX_SEAM_ALLOWANCE_IN:
            raise PackingError(f"seam allowance must be between 0 and {MAX_SEAM_ALLOWANCE_IN:g} inch")
        if not MIN_START_LENGTH_IN <= self.start_length_in <= MAX_START_LENGTH_IN:
            raise PackingError(f"the Rail Fence start length must be {MIN_START_LENGTH_IN:g} to "
                               f"{MAX_START_LENGTH_IN:g} inches")


@dataclass(frozen=True)
class PlacedStrip:
    """One sewn strip, for instructions: where it went, what was in it, what it cut off."""

    step: int
    side: str
    target_in: float
    thickness_in: float
    cut_width_in: float  # full width every piece is cut to (thickness + 2 sa)
    pieces: tuple[Piece, ...]
    leftover_ids: tuple[str, ...]
    wasted_in2: float
    overhang_in: float


@dataclass(frozen=True)
class PackingState:
    """One state of a design: the pieces placed, the inventory left, the strips sewn and the area ledger (in²)."""

    step: int
    placed: tuple[PlacedPiece, ...]
    inventory: tuple[Scrap, ...]
    strips: tuple[PlacedStrip, ...] = ()
    reused_in2: float = 0.0
    wasted_in2: float = 0.0
    #: bounding box of the finished patchwork (x0, y0, x1, y1), inches
    bbox: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    rail_sizes: tuple[float, ...] = ()
    finished: bool = False
    note: str = ""

    @property
    def width_in(self) -> float:
        return self.bbox[2] - self.bbox[0]

    @property
    def height_in(self) -> float:
        return self.bbox[3] - self.bbox[1]


def _centre_piece(scraps: Sequence[Scrap], sa: float) -> Scrap:
    usable = [s for s in scraps if min(s.width_in, s.height_in) > 2 * sa + LENGTH_EPS_IN]
    if not usable:
        raise PackingError("no scrap is larger than its seam allowances; nothing can be sewn")
    return max(usable, key=lambda s: (min(s.width_in, s.height_in), s.area_in2, s.id))


class PackingSession:
    """The design of one patchwork block from one inventory of scraps."""

    def __init__(self, scraps: Sequence[Scrap], settings: SessionSettings | None = None,
                 bins: dict[str, list[str]] | None = None) -> None:
        self.settings = settings or SessionSettings()
        self.scraps = tuple(scraps)
        if len({s.id for s in self.scraps}) != len(self.scraps):
            raise PackingError("scrap ids must be unique")
        self.total_in2 = sum(s.area_in2 for s in self.scraps)
        self.bins = {name: list(ids) for name, ids in (bins or {}).items()}
        self.states: list[PackingState] = [self._initial_state()]
        self.cursor = 0
        #: what the patchwork is for, e.g. {"label": "tote bag panel", "width_in": 14, "height_in": 16}
        self.target: Target | None = None
        #: why the last automatic run stopped, in words (not stored: it describes a run, not the design)
        self.stopped_because: str | None = None

    # --- state ------------------------------------------------------------------------------------

    def _initial_state(self) -> PackingState:
        sa = self.settings.seam_allowance_in
        if self.settings.strategy == "rail-fence":
            return PackingState(step=0, placed=(), inventory=self.scraps)
        centre = _centre_piece(self.scraps, sa)
        w, h = centre.width_in - 2 * sa, centre.height_in - 2 * sa
        piece = PlacedPiece(centre.id, -1, 0.0, 0.0, w, h, False)
        return PackingState(step=0, placed=(piece,), inventory=tuple(s for s in self.scraps if s.id != centre.id),
                            reused_in2=centre.area_in2, bbox=(0.0, 0.0, w, h),
                            note=f"centre piece {centre.name}")

    @property
    def state(self) -> PackingState:
        return self.states[self.cursor]

    def next_side(self) -> Side | None:
        st = self.state
        if st.finished:
            return None
        return next_side(self.settings.strategy, st.step, st.width_in, st.height_in,
                         start_length_in=self.settings.start_length_in, rail_sizes=st.rail_sizes)

    def next_edge(self) -> tuple[float, float, float, float] | None:
        """The segment (x0, y0, x1, y1), patchwork inches, the next strip is sewn along; None when complete."""
        side = self.next_side()
        if side is None:
            return None
        if self.settings.strategy == "rail-fence":
            # with zero thickness the strip's origin is the line it is sewn along (block 4 grows leftwards)
            (x, y), horizontal = _rail_origin(side, self.state.rail_sizes, self.settings.start_length_in, 0.0)
        else:
            x0, y0, x1, y1 = self.state.bbox
            x, y = {"left": (x0, y0), "right": (x1, y0), "top": (x0, y0), "bottom": (x0, y1)}[side.side]
            horizontal = side.side in ("top", "bottom")
        t = side.target_in
        return (x, y, x + t, y) if horizontal else (x, y, x, y + t)

    # --- options ----------------------------------------------------------------------------------

    def available(self, bins: Sequence[str] | None = None) -> list[Scrap]:
        """Inventory scraps, optionally only those in the named bins (leftovers follow their parent)."""
        inv = list(self.state.inventory)
        if not bins:
            return inv
        unknown = [b for b in bins if b not in self.bins]
        if unknown:
            raise PackingError(f"no bin named {', '.join(unknown)}; bins are: {', '.join(self.bins) or 'none'}")
        members = {sid for b in bins for sid in self.bins[b]}
        return [s for s in inv if self._root(s) in members or s.id in members]

    @staticmethod
    def _root(scrap: Scrap) -> str:
        # a leftover's id is "<parent id>~<step>.<k>", so the original scrap is what precedes the first "~"
        # (the parent itself has left the inventory by then, so its chain cannot be walked)
        return scrap.id.split("~", 1)[0]

    def options(self, *, bins: Sequence[str] | None = None, thickness_min_in: float | None = None,
                thickness_max_in: float | None = None, fabric_count_min: int | None = None,
                fabric_count_max: int | None = None, required_scrap_ids: Sequence[str] = (),
                max_options: int = DEFAULT_MAX_OPTIONS, time_budget_s: float = DEFAULT_TIME_BUDGET_S,
                on_option: Callable[[StripOption], None] | None = None,
                max_solves: int | None = None) -> OptionResult:
        """Strip options for the next side (see :func:`~ecofab.scraps.strip_options.strip_options`)."""
        side = self.next_side()
        if side is None:
            return OptionResult([], 0, False, 0.0, "none", ["the block is complete"])
        cap = side.thickness_max_in
        if cap is not None and cap <= LENGTH_EPS_IN:
            return OptionResult([], 0, False, 0.0, "none", ["the last sub-block is already as wide as the first"])
        t_max = thickness_max_in if cap is None else (cap if thickness_max_in is None else min(cap, thickness_max_in))
        req = OptionRequest(target_in=round(side.target_in, 6), seam_allowance_in=self.settings.seam_allowance_in,
                            threshold_in=self.settings.threshold_in, thickness_min_in=thickness_min_in,
                            thickness_max_in=t_max, fabric_count_min=fabric_count_min,
                            fabric_count_max=fabric_count_max, required_scrap_ids=tuple(required_scrap_ids),
                            max_options=max_options, time_budget_s=time_budget_s, max_solves=max_solves)
        return strip_options(self.available(bins), req, on_option)

    # --- placing ----------------------------------------------------------------------------------

    def strip_rules(self) -> StripRules:
        """What a strip for the next side must satisfy (for hand edits of an option)."""
        side = self.next_side()
        if side is None:
            raise PackingError("the block is complete; nothing more can be attached")
        return StripRules(target_in=side.target_in, seam_allowance_in=self.settings.seam_allowance_in,
                          threshold_in=self.settings.threshold_in, thickness_max_in=side.thickness_max_in,
                          min_leftover_in=self.settings.min_leftover_in)

    def place(self, option: StripOption, order: Sequence[str] | None = None) -> PackingState:
        """Sew ``option`` to the next side; ``order`` (scrap ids) may permute its pieces first."""
        if self.state.step >= MAX_STRIPS:
            raise PackingError(f"a block has at most {MAX_STRIPS} strips; this one is complete")
        new = self.preview(option, order)
        self.states = self.states[: self.cursor + 1] + [new]
        self.cursor += 1
        return new

    def preview(self, option: StripOption, order: Sequence[str] | None = None) -> PackingState:
        """The state ``place`` would make, without making it (for previews on the canvas)."""
        side = self.next_side()
        if side is None:
            raise PackingError("the block is complete; nothing more can be attached")
        sa = self.settings.seam_allowance_in
        st = self.state
        inv = {s.id: s for s in st.inventory}
        missing = [p.scrap_id for p in option.pieces if p.scrap_id not in inv]
        if missing:
            raise PackingError(f"scrap(s) {', '.join(missing)} are no longer in the inventory; request new options")
        for p in option.pieces:
            src = inv[p.scrap_id]
            # a directional print may be turned by hand (the generator never turns one)
            expect = (src.height_in, src.width_in) if p.rotated else (src.width_in, src.height_in)
            if abs(p.along_in - expect[0]) > SIZE_MATCH_IN or abs(p.across_in - expect[1]) > SIZE_MATCH_IN:
                raise PackingError(f"piece {p.scrap_id} does not match its scrap's size; request new options")
        if abs(option.target_in - side.target_in) > SIZE_MATCH_IN:
            raise PackingError(f"this option was made for a {fine_in(option.target_in, side.target_in)} side, "
                               f"but the next side is {fine_in(side.target_in, option.target_in)}; request new options")
        pieces = _reorder(option.pieces, order)
        try:
            evaluate_strip(pieces, self.strip_rules())
        except OptionEditError as exc:
            raise PackingError(str(exc)) from None
        lengths = [p.along_in - 2 * sa for p in pieces]
        overhang = sum(lengths) - side.target_in
        cut_width = min(p.across_in for p in pieces)
        thickness = cut_width - 2 * sa
        waste, cutoffs = option_waste(pieces, side.target_in, sa, self.settings.min_leftover_in)
        leftovers = []
        for k, (parent, a, b) in enumerate(cutoffs):
            src = inv[parent]
            # a cut-off of a cut-off keeps one "(leftover)" in its name, not one per generation
            name = src.name if src.parent_id else f"{src.name} (leftover)"
            leftovers.append(Scrap(id=f"{parent}~{st.step}.{k}", name=name, width_in=round(a, 6),
                                   height_in=round(b, 6), avg_rgb=src.avg_rgb, dominant_rgb=src.dominant_rgb,
                                   parent_id=parent, directional=src.directional, image=src.image))
        reused = sum(p.along_in for p in pieces) * cut_width - max(0.0, overhang) * cut_width
        placed, bbox, rail = self._lay_out(side, pieces, lengths, thickness)
        used = {p.scrap_id for p in pieces}
        strip = PlacedStrip(step=st.step, side=side.side, target_in=side.target_in, thickness_in=thickness,
                            cut_width_in=cut_width, pieces=pieces, leftover_ids=tuple(s.id for s in leftovers),
                            wasted_in2=waste, overhang_in=max(0.0, overhang))
        new = replace(st, step=st.step + 1, placed=st.placed + placed,
                      inventory=tuple(s for s in st.inventory if s.id not in used) + tuple(leftovers),
                      strips=st.strips + (strip,), reused_in2=st.reused_in2 + reused, wasted_in2=st.wasted_in2 + waste,
                      bbox=bbox, rail_sizes=rail, note="")
        if self.settings.strategy == "rail-fence" and new.step == RAIL_FENCE_STRIPS:
            new = self._compose_rail_fence(new)
        return new

    def _lay_out(self, side: Side, pieces: Sequence[Piece], lengths: Sequence[float],
                 t: float) -> tuple[tuple[PlacedPiece, ...], tuple[float, float, float, float], tuple[float, ...]]:
        st = self.state
        x0, y0, x1, y1 = st.bbox
        rail = st.rail_sizes
        if self.settings.strategy == "rail-fence":
            origin, horizontal = _rail_origin(side, rail, self.settings.start_length_in, t)
            rail = rail + (t,)
        elif side.side in ("left", "right"):
            origin, horizontal = ((x0 - t, y0) if side.side == "left" else (x1, y0)), False
        else:
            origin, horizontal = ((x0, y0 - t) if side.side == "top" else (x0, y1)), True
        placed, pos = [], 0.0
        for p, ln in zip(pieces, lengths, strict=True):
            ln = min(ln, side.target_in - pos)
            if horizontal:
                rect = (origin[0] + pos, origin[1], ln, t)
            else:
                rect = (origin[0], origin[1] + pos, t, ln)
            x_in, y_in, w_in, h_in = (round(v, 6) for v in rect)
            placed.append(PlacedPiece(p.scrap_id, st.step, x_in, y_in, w_in, h_in, p.rotated))
            pos += ln
        xs = [v for q in placed for v in (q.x_in, q.x_in + q.width_in)] + ([x0, x1] if st.placed else [])
        ys = [v for q in placed for v in (q.y_in, q.y_in + q.height_in)] + ([y0, y1] if st.placed else [])
        return tuple(placed), (min(xs), min(ys), max(xs), max(ys)), rail

    def _compose_rail_fence(self, st: PackingState) -> PackingState:
        """Crop the top half to the bottom half's width (the two halves of the pinwheel must match)."""
        t = st.rail_sizes
        ls = self.settings.start_length_in
        crop = ls - sum(t[9:12])
        if crop <= LENGTH_EPS_IN:
            return replace(st, finished=True)
        h1 = sum(t[0:3])
        kept = []
        for q in st.placed:
            if q.step <= 2 and q.x_in < crop:  # block 1 pieces lose their part left of the crop line
                right = q.x_in + q.width_in
                if right - crop > LENGTH_EPS_IN:
                    kept.append(replace(q, x_in=round(crop, 6), width_in=round(right - crop, 6)))
                continue
            kept.append(q)
        lost = crop * h1
        x0, y0, x1, y1 = st.bbox
        return replace(st, placed=tuple(kept), bbox=(crop, y0, x1, y1), reused_in2=st.reused_in2 - lost,
                       wasted_in2=st.wasted_in2 + lost, finished=True,
                       note=f"top half trimmed by {crop:.2f} in to match the bottom half")

    # --- undo / redo ------------------------------------------------------------------------------

    def undo(self) -> PackingState:
        if self.cursor == 0:
            raise PackingError("nothing to undo")
        self.cursor -= 1
        return self.state

    def redo(self) -> PackingState:
        if self.cursor >= len(self.states) - 1:
            raise PackingError("nothing to redo")
        self.cursor += 1
        return self.state

    # --- metrics and automatic mode ---------------------------------------------------------------

    def completeness(self) -> tuple[bool, str | None]:
        """Whether the block is whole, and if not why: a Rail Fence needs its RAIL_FENCE_STRIPS strips; a Log
        Cabin is whole after each round of its four sides, Courthouse Steps after each pair of opposite sides.
        A block that stopped in between says so (the JSON of an automatic run used to look finished)."""
        st = self.state
        n = len(st.strips)
        side = self.next_side()
        waiting = f"; the {side.side} side is next" if side is not None else ""
        if self.settings.strategy == "rail-fence":
            if st.finished or side is None:
                return True, None
            return False, f"the Rail Fence has {n} of its {RAIL_FENCE_STRIPS} strips{waiting}"
        per_round = 4 if self.settings.strategy == "log-cabin" else 2
        if n and n % per_round == 0:
            return True, None
        if not n:
            return False, "no strip yet"
        kind = "round of four sides" if per_round == 4 else "pair of opposite sides"
        return False, f"the last {kind} has {n % per_round} of its {per_round} strips{waiting}"

    def metrics(self) -> Metrics:
        st = self.state
        sa = self.settings.seam_allowance_in
        unused = sum(s.area_in2 for s in st.inventory)
        total = self.total_in2 or 1.0
        complete, why = self.completeness()
        return {
            "width_in": round(st.width_in + 2 * sa, 4) if st.placed else 0.0,
            "height_in": round(st.height_in + 2 * sa, 4) if st.placed else 0.0,
            "finished_width_in": round(st.width_in, 4), "finished_height_in": round(st.height_in, 4),
            "strips": len(st.strips), "total_in2": round(self.total_in2, 4),
            "reused_in2": round(st.reused_in2, 4), "wasted_in2": round(st.wasted_in2, 4),
            "unused_in2": round(unused, 4),
            "reused_pct": round(100 * st.reused_in2 / total, 3), "wasted_pct": round(100 * st.wasted_in2 / total, 3),
            "unused_pct": round(100 * unused / total, 3), "pieces_left": len(st.inventory),
            "complete": complete, "incomplete_reason": why,
        }

    def pieces_left_by_bin(self) -> dict[str, int]:
        """Inventory pieces (leftovers included) still in each bin; "(no bin)" counts the rest."""
        counts = {name: 0 for name in self.bins}
        member_of = {sid: name for name, ids in self.bins.items() for sid in ids}
        for scrap in self.state.inventory:
            name = member_of.get(self._root(scrap)) or member_of.get(scrap.id)
            if name is None:
                counts["(no bin)"] = counts.get("(no bin)", 0) + 1
            else:
                counts[name] += 1
        return counts

    def auto_complete(self, progress: Callable[[float, str], None] | None = None, *, max_steps: int = MAX_STRIPS,
                      time_budget_s: float = AUTO_STEP_TIME_CEILING_S, max_options: int = AUTO_MAX_OPTIONS,
                      max_solves: int | None = AUTO_MAX_SOLVES) -> PackingState:
        """Take the least-waste option at every step until none remains (the paper's evaluation protocol). With a
        target size, stop once the block reaches it, and prefer strips that do not grow it past the target.

        Greedy least waste can end above the waste goal (``WASTE_SHARE_GOAL``: Etsy bag Courthouse 2.14 %): the
        run is then made again from the same state looking one strip ahead (:meth:`_lookahead_pick`), and the
        better block kept (within the goal with more reuse, else the less wasteful). A Rail Fence takes the
        thickest thrifty strip (:func:`rail_fence_pick`); if that leaves the block unfinished (thick strips use the
        scraps up sooner), it runs again with least waste and keeps the one that got further. ``stopped_because``
        says afterwards why it stopped, in words.

        Each step's search is bounded by ``max_solves`` (work) first; ``time_budget_s`` is a ceiling per step, so
        the block does not depend on how busy the machine is."""
        def run(pick: Callable[[Sequence[StripOption]], StripOption] | None) -> PackingState:
            return self._auto_steps(progress, max_steps=max_steps, time_budget_s=time_budget_s,
                                    max_options=max_options, max_solves=max_solves, pick=pick)

        if self.target:
            return run(None)
        plans: list[Callable[[Sequence[StripOption]], StripOption] | None]
        key: Callable[[PackingState], tuple[Any, ...]]
        if self.settings.strategy == "rail-fence":
            plans = [rail_fence_pick, None]
            done, key = (lambda st: bool(st.finished)), _progress_key
        else:
            plans = [None, partial(self._lookahead_pick, time_budget_s=time_budget_s, max_solves=max_solves)]
            # within the goal: more reuse; outside it: less waste
            done, key = self._within_waste_goal, (lambda st: (True, st.reused_in2) if self._within_waste_goal(st)
                                                  else (False, -st.wasted_in2))
        start, history = self.cursor, self.states[: self.cursor + 1]
        best: tuple[list[PackingState], int, str | None] | None = None
        for pick in plans:
            self.states, self.cursor = list(history), start
            run(pick)
            if best is None or key(self.state) > key(best[0][best[1]]):
                best = (self.states, self.cursor, self.stopped_because)
            if done(self.state):
                break
        assert best is not None
        self.states, self.cursor, self.stopped_because = best
        return self.state

    def _within_waste_goal(self, st: PackingState) -> bool:
        return st.wasted_in2 <= WASTE_SHARE_GOAL * self.total_in2 + LENGTH_EPS_IN

    def _lookahead_pick(self, options: Sequence[StripOption], *, time_budget_s: float,
                        max_solves: int | None) -> StripOption:
        """Of the ``AUTO_LOOKAHEAD`` least-waste options, the one whose waste plus the next strip's least waste is
        least (the greedy choice can leave only wasteful strips for the next, longer side)."""
        ranked = sorted(options, key=lambda o: (o.wasted_in2, o.objective, o.key))[:AUTO_LOOKAHEAD]
        if len(ranked) == 1:
            return ranked[0]

        def two_strips(option: StripOption) -> tuple[float, str]:
            self.place(option)
            try:
                after = self.options(max_options=1, time_budget_s=time_budget_s, max_solves=max_solves)
            finally:
                self.undo()
            return round(option.wasted_in2 + (after.options[0].wasted_in2 if after.options else 0.0), 6), option.key

        return min(ranked, key=two_strips)

    def _auto_steps(self, progress: Callable[[float, str], None] | None, *, max_steps: int, time_budget_s: float,
                    max_options: int, max_solves: int | None,
                    pick: Callable[[Sequence[StripOption]], StripOption] | None = None) -> PackingState:
        """One automatic run from the current state, ``pick`` choosing each strip (default: least waste)."""
        self.stopped_because = f"{min(max_steps, MAX_STRIPS)} strips, the most asked for"
        while self.state.step < min(max_steps, MAX_STRIPS):
            if self.target_reached():
                self.stopped_because = "the target size is reached"
                break
            result = self.options(max_options=max_options, time_budget_s=time_budget_s, max_solves=max_solves)
            if not result.options:
                # the search's own words: the block is complete, or by how much the nearest strips miss and what
                # would give one (a larger trim allowance, longer scraps)
                self.stopped_because = (result.advice.message if result.advice else
                                        "; ".join(result.notes) or "no strip fits the next side")
                break
            if self.target:
                # towards the target: least waste among the strips that take the block no further past it (to
                # 1/1000 in), else the one that overshoots least
                before = self._past_target(self.state)
                best = min(result.options, key=lambda o: (round(self._past_target(self.preview(o)) - before, 3),
                                                          o.wasted_in2, o.objective, o.key))
            elif pick:
                best = pick(result.options)
            else:
                best = min(result.options, key=lambda o: (o.wasted_in2, o.objective, o.key))
            self.place(best)
            if progress:
                m = self.metrics()
                rail = self.settings.strategy == "rail-fence"
                expected = RAIL_FENCE_STRIPS if rail else max(12, len(self.scraps) // 2)
                progress(min(0.99, self.state.step / expected),
                         f"strip {self.state.step}: {m['width_in']:.1f} × {m['height_in']:.1f} in, "
                         f"{m['reused_pct']:.1f}% reused")
        return self.state

    # --- target size ------------------------------------------------------------------------------

    def _target_size(self) -> tuple[float, float] | None:
        if not self.target:
            return None
        return float(self.target["width_in"]), float(self.target["height_in"])

    def _past_target(self, state: PackingState) -> float:
        """How far ``state``'s finished size is past the target, summed over width and height (inches)."""
        size = self._target_size()
        if size is None:
            return 0.0
        return max(0.0, state.width_in - size[0]) + max(0.0, state.height_in - size[1])

    def target_reached(self) -> bool:
        """The design has a target size and the block is at least that large both ways (finished)."""
        size = self._target_size()
        return size is not None and self.state.width_in >= size[0] - LENGTH_EPS_IN \
            and self.state.height_in >= size[1] - LENGTH_EPS_IN

    def target_gap_in(self, option: StripOption) -> float:
        """|w − W| + |h − H|: how far the block would be from the target size W × H after sewing ``option``
        (finished sizes, inches). Lower approaches the target; a strip that grows the block past it scores worse
        again. Without a target, 0."""
        size = self._target_size()
        if size is None:
            return 0.0
        after = self.preview(option)
        return abs(after.width_in - size[0]) + abs(after.height_in - size[1])

    # --- persistence ------------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """The session as JSON: the first state whole, every later one as what changed from the one before (its
        new pieces and strips, the scraps it used up, the leftovers it made) — a step used to repeat the whole
        inventory and every placed piece, so a 20-strip design stored each scrap 20 times."""
        states = [_state_dict(self.states[0])]
        states += [_state_delta(a, b) for a, b in zip(self.states, self.states[1:], strict=False)]
        return {"settings": asdict(self.settings), "scraps": [asdict(s) for s in self.scraps], "bins": self.bins,
                "states": states, "cursor": self.cursor, "target": self.target}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PackingSession:
        self = cls.__new__(cls)
        self.stopped_because = None
        self.settings = SessionSettings(**data["settings"])
        self.scraps = tuple(_scrap(s) for s in data["scraps"])
        self.total_in2 = sum(s.area_in2 for s in self.scraps)
        self.bins = {k: list(v) for k, v in data.get("bins", {}).items()}
        self.states = []
        for d in data["states"]:  # whole states (and every state of a session stored before deltas), or deltas
            self.states.append(_apply_delta(self.states[-1], d["delta"]) if "delta" in d else _state(d))
        self.cursor = int(data["cursor"])
        self.target = data.get("target")
        return self


def _reorder(pieces: tuple[Piece, ...], order: Sequence[str] | None) -> tuple[Piece, ...]:
    if order is None:
        return pieces
    by_id = {p.scrap_id: p for p in pieces}
    if sorted(order) != sorted(by_id):
        raise PackingError("the order must name each scrap of the option exactly once")
    return tuple(by_id[sid] for sid in order)


def _rail_origin(side: Side, rail: tuple[float, ...], ls: float, t: float) -> tuple[tuple[float, float], bool]:
    k = side.step
    if side.sub_block == 0:
        return (0.0, sum(rail[0:k])), True
    h1 = sum(rail[0:3])
    if side.sub_block == 1:
        return (ls + sum(rail[3:k]), 0.0), False
    if side.sub_block == 2:
        return (ls, h1 + sum(rail[6:k])), True
    return (ls - sum(rail[9:k]) - t, h1), False


def _scrap(d: dict[str, Any]) -> Scrap:
    return Scrap(**{**d, "avg_rgb": tuple(d["avg_rgb"]), "dominant_rgb": tuple(d["dominant_rgb"])})


def _piece(d: dict[str, Any]) -> Piece:
    return Piece(**d)


def _state_dict(s: PackingState) -> dict[str, Any]:
    return asdict(s)


def _state_delta(prev: PackingState, cur: PackingState) -> dict[str, Any]:
    """``cur`` as a change of ``prev``; the whole state when it is not one (pieces or strips taken away)."""
    n_placed, n_strips = len(prev.placed), len(prev.strips)
    if cur.placed[:n_placed] != prev.placed or cur.strips[:n_strips] != prev.strips:
        return _state_dict(cur)
    before = {x.id for x in prev.inventory}
    now = {x.id for x in cur.inventory}
    delta = {"placed": [asdict(x) for x in cur.placed[n_placed:]], "strips": [asdict(x) for x in cur.strips[n_strips:]],
             "used": [x.id for x in prev.inventory if x.id not in now],
             "leftovers": [asdict(x) for x in cur.inventory if x.id not in before],
             **{k: v for k, v in asdict(cur).items() if k not in ("placed", "strips", "inventory")}}
    if _apply_delta(prev, delta) != cur:  # an inventory reordered, say: keep it exact
        return _state_dict(cur)
    return {"delta": delta}


def _apply_delta(prev: PackingState, d: dict[str, Any]) -> PackingState:
    used = set(d["used"])
    whole = {**asdict(prev), **{k: v for k, v in d.items() if k not in ("placed", "strips", "used", "leftovers")}}
    whole["placed"] = [asdict(x) for x in prev.placed] + d["placed"]
    whole["strips"] = [asdict(x) for x in prev.strips] + d["strips"]
    whole["inventory"] = [asdict(x) for x in prev.inventory if x.id not in used] + d["leftovers"]
    return _state(whole)


def _state(d: dict[str, Any]) -> PackingState:
    strips = tuple(PlacedStrip(**{**x, "pieces": tuple(_piece(p) for p in x["pieces"]),
                                  "leftover_ids": tuple(x["leftover_ids"])}) for x in d["strips"])
    return PackingState(step=d["step"], placed=tuple(PlacedPiece(**p) for p in d["placed"]),
                        inventory=tuple(_scrap(s) for s in d["inventory"]), strips=strips,
                        reused_in2=d["reused_in2"], wasted_in2=d["wasted_in2"], bbox=tuple(d["bbox"]),
                        rail_sizes=tuple(d["rail_sizes"]), finished=d["finished"], note=d["note"])




def rail_fence_start_lengths(scraps: Sequence[Scrap], sa: float = SEAM_ALLOWANCE_IN) -> list[float]:
    """Start lengths worth trying for a Rail Fence: the published fallback (1.2 × the mean short side, at
    least the shortest long side) and a 4–12 in grid, as finished inches."""
    shorts = [min(s.width_in, s.height_in) - 2 * sa for s in scraps]
    longs = [max(s.width_in, s.height_in) - 2 * sa for s in scraps]
    fallback = max(1.2 * sum(shorts) / max(len(shorts), 1), min(longs, default=0.0))
    return sorted({round(v, 2) for v in [fallback, 4.0, 6.0, 8.0, 10.0, 12.0] if v > 0})


@dataclass(frozen=True)
class RailFenceTry:
    """One start length tried by :func:`rail_fence_survey`: how far the automatic run got from it."""

    start_length_in: float
    strips: int
    complete: bool
    reused_pct: float
    wasted_pct: float


def rail_fence_pick(options: Sequence[StripOption]) -> StripOption:
    """The thickest option whose waste is at most ``WASTE_SHARE_GOAL`` of its finished area (a Rail
    Fence block has twelve strips, so thicker strips reuse more), else the thickest of all; ties by least waste."""
    thrifty = [o for o in options
               if o.wasted_in2 <= WASTE_SHARE_GOAL * o.thickness_in * o.target_in + LENGTH_EPS_IN]
    return min(thrifty or options, key=lambda o: (-round(o.thickness_in, 6), o.wasted_in2, o.objective, o.key))


def _progress_key(st: PackingState) -> tuple[bool, int, float]:
    """How far an automatic run got: a whole block, then more strips, then more reuse."""
    return bool(st.finished), len(st.strips), st.reused_in2


def _survey_key(session: PackingSession) -> tuple[bool, int, bool, float]:
    """Which Rail Fence run is best: a whole block, then more strips, then waste within the goal (the thickest
    strips reuse most but may leave a larger crop), then reuse."""
    st = session.state
    thrifty = st.wasted_in2 <= WASTE_SHARE_GOAL * session.total_in2 + LENGTH_EPS_IN
    return bool(st.finished), len(st.strips), thrifty, st.reused_in2


def rail_fence_survey(scraps: Sequence[Scrap], settings: SessionSettings, *,
                      time_budget_s: float = AUTO_STEP_TIME_CEILING_S,
                      lengths: Sequence[float] | None = None,
                      progress: Callable[[float, str], None] | None = None,
                      max_solves: int | None = AUTO_MAX_SOLVES) -> tuple[list[RailFenceTry], PackingSession]:
    """The automatic Rail Fence from each start length (by default :func:`rail_fence_start_lengths`), and the best
    session (:func:`_survey_key`: a whole block within the waste goal that reuses most, else the one that got
    furthest). A fixed 8 in start left FABSCRAP's block at 11 of 12 strips; the published code tried one length and
    left 4 of 6 blocks unfinished."""
    lengths = list(lengths or rail_fence_start_lengths(scraps, settings.seam_allowance_in))
    best: PackingSession | None = None
    tries = []
    for k, length in enumerate(lengths):
        session = PackingSession(scraps, replace(settings, strategy="rail-fence", start_length_in=length))
        session.auto_complete(time_budget_s=time_budget_s, max_solves=max_solves)
        m = session.metrics()
        tries.append(RailFenceTry(length, len(session.state.strips), bool(session.state.finished),
                                  round(m["reused_pct"], 2), round(m["wasted_pct"], 2)))
        if progress:
            progress((k + 1) / len(lengths), f"start length {length:g} in: {len(session.state.strips)} strips")
        if best is None or _survey_key(session) > _survey_key(best):
            best = session
    assert best is not None
    return tries, best


def best_rail_fence(scraps: Sequence[Scrap], settings: SessionSettings, *,
                    time_budget_s: float = AUTO_STEP_TIME_CEILING_S,
                    lengths: Sequence[float] | None = None,
                    progress: Callable[[float, str], None] | None = None,
                    max_solves: int | None = AUTO_MAX_SOLVES) -> PackingSession:
    """The best session of :func:`rail_fence_survey`."""
    return rail_fence_survey(scraps, settings, time_budget_s=time_budget_s, lengths=lengths, progress=progress,
                             max_solves=max_solves)[1]
