"""What ScrapPack's use cases return: typed views, one per resource (``schemas.py`` declares and serialises them;
nested scraps, pieces, strips and settings are the core's dataclasses and records, made JSON by ``View.to_dict``
and described field by field there).

Lengths in inches, areas in square inches.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from ..views import View
from .blocks import Side
from .constants import NARROW_STRIP_IN
from .instructions import InstructionStep, Supply
from .model import Piece, PlacedPiece, Scrap
from .scrap_set import PhotoRecord, PhotoSourceRecord, ScrapSet
from .session import Metrics, PackingSession, PlacedStrip, RailFenceTry, SessionSettings, Target
from .strip_options import NoOptionAdvice, StripOption

__all__ = ["AddedView", "AdviceView", "AutoRunView", "InstructionsView", "NearMissView", "OptionPreview",
           "OptionView", "OptionsView", "RailFenceLengthsView", "ScrapName", "SessionSummaryView", "SessionView",
           "SetScrapView", "SetSummaryView", "SetView", "SwapCandidate", "SwapsView"]


@dataclass(frozen=True)
class SetScrapView(Scrap):
    """A scrap of a set: the scrap, where in which photo it was cut, and its own version (an edit names it)."""

    #: None for an image or a CSV row
    source: PhotoSourceRecord | None = None
    version: int = 1


@dataclass(frozen=True)
class SetView(View):
    id: str
    version: int
    name: str
    #: each scrap with ``source`` (where in which photo it was cut; None for an image or a CSV row)
    scraps: list[SetScrapView]
    bins: dict[str, list[str]]
    meta_bins: dict[str, list[str]]
    count: int
    total_area_in2: float
    #: the photos its scraps were cut from (size, calibration, regions extraction was unsure of)
    photos: list[PhotoRecord]

    @classmethod
    def of(cls, set_id: str, version: int, ss: ScrapSet) -> SetView:
        return cls(id=set_id, version=version, name=ss.name,
                   scraps=[SetScrapView(**vars(s), source=ss.sources.get(s.id), version=ss.scrap_version(s.id))
                           for s in ss.scraps],
                   bins=ss.bins, meta_bins=ss.meta_bins, count=len(ss.scraps),
                   total_area_in2=round(sum(s.area_in2 for s in ss.scraps), 3), photos=list(ss.photos))


@dataclass(frozen=True)
class SetSummaryView(View):
    id: str
    name: str
    scraps: int
    updated_at: str | None


@dataclass(frozen=True)
class AddedView(View):
    """An upload's result: the set after it and the ids of the scraps it added."""

    set: SetView
    added: list[str]
    #: the photo (its blob id, size in px, calibration) for a photo upload
    photo: PhotoRecord | None = None
    _optional = ("photo",)


@dataclass(frozen=True)
class SessionSummaryView(View):
    id: str
    strategy: str
    step: int
    updated_at: str | None
    version: int


@dataclass(frozen=True)
class SessionView(View):
    id: str
    version: int
    settings: SessionSettings
    step: int
    next_side: Side | None
    finished: bool
    metrics: Metrics
    #: [x0, y0, x1, y1] of the finished patchwork
    bbox: list[float]
    placed: list[PlacedPiece]
    inventory: list[Scrap]
    strips: list[PlacedStrip]
    bins: dict[str, list[str]]
    note: str
    #: the edge the next strip is sewn to, [x0, y0, x1, y1]
    next_edge: list[float] | None
    bins_left: dict[str, int]
    target: Target | None
    originals: list[Scrap]
    can_undo: bool
    can_redo: bool

    @classmethod
    def of(cls, session_id: str, version: int, session: PackingSession) -> SessionView:
        st = session.state
        side = session.next_side()
        return cls(id=session_id, version=version, settings=session.settings, step=st.step,
                   next_side=side, finished=st.finished or side is None,
                   metrics=session.metrics(), bbox=list(st.bbox), placed=list(st.placed),
                   inventory=list(st.inventory), strips=list(st.strips),
                   bins=session.bins, note=st.note, next_edge=list(session.next_edge() or []) or None,
                   bins_left=session.pieces_left_by_bin(), target=session.target,
                   originals=list(session.scraps), can_undo=session.cursor > 0,
                   can_redo=session.cursor < len(session.states) - 1)


@dataclass(frozen=True)
class OptionPreview:
    """Where an option's pieces would go (finished rectangles in patchwork inches) and the leftovers it makes."""

    placed: list[PlacedPiece]
    #: [x0, y0, x1, y1] of the patchwork with it
    bbox: list[float]
    leftovers: list[Scrap]


@dataclass(frozen=True)
class OptionView(View):
    key: str
    pieces: list[Piece]
    thickness_in: float
    length_in: float
    target_in: float
    wasted_in2: float
    fabric_count: int
    #: thinner once sewn than NARROW_STRIP_IN: fiddly to sew and press (flagged in the list and the instructions)
    narrow: bool
    objective: float
    scores: dict[str, float]
    #: where its pieces would go (finished rectangles in patchwork inches) and the leftovers it would make
    preview: OptionPreview | None = None
    _optional = ("preview",)

    @classmethod
    def of(cls, o: StripOption, session: PackingSession | None = None) -> OptionView:
        """``o`` as the API shows it; with ``session``, with its preview (none when it no longer fits)."""
        from .session import PackingError

        preview = None
        if session is not None:
            try:
                after = session.preview(o)
            except PackingError:
                after = None
            if after is not None:
                step, before = session.state.step, {s.id for s in session.state.inventory}
                preview = OptionPreview(placed=[p for p in after.placed if p.step == step], bbox=list(after.bbox),
                                        leftovers=[s for s in after.inventory if s.id not in before])
        return cls(key=o.key, pieces=list(o.pieces), thickness_in=o.thickness_in,
                   length_in=o.length_in, target_in=o.target_in, wasted_in2=o.wasted_in2,
                   fabric_count=o.fabric_count, narrow=o.thickness_in < NARROW_STRIP_IN, objective=o.objective,
                   scores=o.scores, preview=preview)


@dataclass(frozen=True)
class ScrapName:
    id: str
    name: str


@dataclass(frozen=True)
class NearMissView:
    """A strip that nearly fits: its scraps, its finished length and by how much it misses (inches)."""

    scraps: list[ScrapName]
    length_in: float
    by_in: float


@dataclass(frozen=True)
class AdviceView:
    """When no strip fits a side: the nearest misses and the trim allowance that gives one
    (``strip_options.NoOptionAdvice`` with the scraps' names)."""

    target_in: float
    threshold_in: float
    short: NearMissView | None
    over: NearMissView | None
    suggested_threshold_in: float | None
    message: str

    @classmethod
    def of(cls, advice: NoOptionAdvice, known: dict[str, Scrap]) -> AdviceView:
        def miss(m: Any) -> NearMissView | None:  # noqa: ANN401 (a strip_options.NearMiss)
            if m is None:
                return None
            return NearMissView(scraps=[ScrapName(i, known[i].name if i in known else i) for i in m.scrap_ids],
                                length_in=m.length_in, by_in=m.by_in)

        return cls(target_in=advice.target_in, threshold_in=advice.threshold_in, short=miss(advice.short),
                   over=miss(advice.over), suggested_threshold_in=advice.suggested_threshold_in,
                   message=advice.message)


@dataclass(frozen=True)
class OptionsView(View):
    """The ``options`` job's result: the ranked options for the session's next side."""

    session_id: str
    session_version: int
    step: int
    side: Side | None
    options: list[OptionView]
    found: int
    budget_exhausted: bool
    seconds: float
    solver: str
    notes: list[str]
    #: when no strip fits: the nearest misses and the trim allowance that gives one (strip_options.NoOptionAdvice)
    advice: AdviceView | None = None

    def to_dict(self) -> dict[str, Any]:
        return {**super().to_dict(), "options": [o.to_dict() for o in self.options]}


@dataclass(frozen=True)
class SwapCandidate:
    """A scrap that could take a piece's place, and the option it makes."""

    scrap: Scrap
    option: OptionView


@dataclass(frozen=True)
class SwapsView(View):
    scrap_id: str
    #: least waste first
    candidates: list[SwapCandidate] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {"scrap_id": self.scrap_id, "candidates": [
            {"scrap": asdict(c.scrap), "option": c.option.to_dict()} for c in self.candidates]}


@dataclass(frozen=True)
class RailFenceLengthsView(View):
    """The ``rail_fence_lengths`` job's result (schema ``RailFenceLengthsResult``)."""

    tries: list[RailFenceTry]
    best_in: float


@dataclass(frozen=True)
class AutoRunView(View):
    """The ``auto`` job's result."""

    session_id: str
    metrics: Metrics
    #: why the run stopped, in words ("the target size is reached", the search's advice when no strip fits)
    stopped_because: str | None = None


@dataclass(frozen=True)
class InstructionsView(View):
    session_id: str
    version: int
    summary: list[str]
    supplies: list[Supply]
    steps: list[InstructionStep]
    finished: list[str]
    #: the unit the lengths are written in ("in" or "cm")
    units: str = "in"
