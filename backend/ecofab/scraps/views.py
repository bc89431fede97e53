"""What ScrapPack's use cases return: typed views, one per resource (``schemas.py`` declares and serialises them;
nested scraps, pieces and strips are the core dataclasses as JSON, described field by field there).

Lengths in inches, areas in square inches.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from ..views import View
from .constants import NARROW_STRIP_IN
from .scrap_set import ScrapSet
from .session import PackingSession
from .strip_options import StripOption

__all__ = ["AddedView", "AutoRunView", "InstructionsView", "OptionView", "OptionsView", "RailFenceLengthsView",
           "SessionSummaryView", "SessionView", "SetSummaryView", "SetView", "SwapsView"]




@dataclass(frozen=True)
class SetView(View):
    id: str
    version: int
    name: str
    #: each scrap with ``source`` (where in which photo it was cut; None for an image or a CSV row)
    scraps: list[dict[str, Any]]
    bins: dict[str, list[str]]
    meta_bins: dict[str, list[str]]
    count: int
    total_area_in2: float
    #: the photos its scraps were cut from (size, calibration, regions extraction was unsure of)
    photos: list[dict[str, Any]]

    @classmethod
    def of(cls, set_id: str, version: int, ss: ScrapSet) -> SetView:
        return cls(id=set_id, version=version, name=ss.name,
                   scraps=[{**asdict(s), "source": ss.sources.get(s.id), "version": ss.scrap_version(s.id)}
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
    photo: dict[str, Any] | None = None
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
    settings: dict[str, Any]
    step: int
    next_side: dict[str, Any] | None
    finished: bool
    metrics: dict[str, Any]
    #: [x0, y0, x1, y1] of the finished patchwork
    bbox: list[float]
    placed: list[dict[str, Any]]
    inventory: list[dict[str, Any]]
    strips: list[dict[str, Any]]
    bins: dict[str, list[str]]
    note: str
    #: the edge the next strip is sewn to, [x0, y0, x1, y1]
    next_edge: list[float] | None
    bins_left: dict[str, int]
    target: dict[str, Any] | None
    originals: list[dict[str, Any]]
    can_undo: bool
    can_redo: bool

    @classmethod
    def of(cls, session_id: str, version: int, session: PackingSession) -> SessionView:
        st = session.state
        side = session.next_side()
        return cls(id=session_id, version=version, settings=asdict(session.settings), step=st.step,
                   next_side=asdict(side) if side else None, finished=st.finished or side is None,
                   metrics=session.metrics(), bbox=list(st.bbox), placed=[asdict(p) for p in st.placed],
                   inventory=[asdict(s) for s in st.inventory], strips=[asdict(x) for x in st.strips],
                   bins=session.bins, note=st.note, next_edge=list(session.next_edge() or []) or None,
                   bins_left=session.pieces_left_by_bin(), target=session.target,
                   originals=[asdict(s) for s in session.scraps], can_undo=session.cursor > 0,
                   can_redo=session.cursor < len(session.states) - 1)


@dataclass(frozen=True)
class OptionView(View):
    key: str
    pieces: list[dict[str, Any]]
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
    preview: dict[str, Any] | None = None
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
                preview = {"placed": [asdict(p) for p in after.placed if p.step == step], "bbox": list(after.bbox),
                           "leftovers": [asdict(s) for s in after.inventory if s.id not in before]}
        return cls(key=o.key, pieces=[asdict(p) for p in o.pieces], thickness_in=o.thickness_in,
                   length_in=o.length_in, target_in=o.target_in, wasted_in2=o.wasted_in2,
                   fabric_count=o.fabric_count, narrow=o.thickness_in < NARROW_STRIP_IN, objective=o.objective,
                   scores=o.scores, preview=preview)


@dataclass(frozen=True)
class OptionsView(View):
    """The ``options`` job's result: the ranked options for the session's next side."""

    session_id: str
    session_version: int
    step: int
    side: dict[str, Any] | None
    options: list[OptionView]
    found: int
    budget_exhausted: bool
    seconds: float
    solver: str
    notes: list[str]
    #: when no strip fits: the nearest misses and the trim allowance that gives one (strip_options.NoOptionAdvice)
    advice: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        return {**super().to_dict(), "options": [o.to_dict() for o in self.options]}


@dataclass(frozen=True)
class SwapsView(View):
    scrap_id: str
    #: each ``{"scrap": …, "option": OptionView}``, least waste first
    candidates: list[dict[str, Any]] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {"scrap_id": self.scrap_id, "candidates": [
            {"scrap": c["scrap"], "option": c["option"].to_dict()} for c in self.candidates]}


@dataclass(frozen=True)
class RailFenceLengthsView(View):
    """The ``rail_fence_lengths`` job's result (schema ``RailFenceLengthsResult``)."""

    tries: list[dict[str, Any]]
    best_in: float


@dataclass(frozen=True)
class AutoRunView(View):
    """The ``auto`` job's result."""

    session_id: str
    metrics: dict[str, Any]
    #: why the run stopped, in words ("the target size is reached", the search's advice when no strip fits)
    stopped_because: str | None = None


@dataclass(frozen=True)
class InstructionsView(View):
    session_id: str
    version: int
    summary: list[str]
    supplies: list[dict[str, Any]]
    steps: list[dict[str, Any]]
    finished: list[str]
    #: the unit the lengths are written in ("in" or "cm")
    units: str = "in"
