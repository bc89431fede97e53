"""What ScrapPack's use cases are asked to do: typed commands (``schemas.py`` validates a request body and loads
it into one of these; the services take them, so nothing below the API reads an untyped dict). Lengths in inches.
"""

from __future__ import annotations

from dataclasses import dataclass

from .constants import CALIBRATION_SQUARE_IN
from .model import Piece, StripOption
from .session import SessionSettings

__all__ = ["ChosenStrip", "EditScrap", "FindSwaps", "NewSession", "PhotoCalibration", "PlaceStrip", "ReviseStrip",
           "Target"]


@dataclass(frozen=True)
class ChosenStrip:
    """An option as an options job returned it: its pieces (in sewing order) and the side length it was for."""

    pieces: tuple[Piece, ...]
    target_in: float

    def strip(self) -> StripOption:
        """As the core's option: thickness, length and waste are re-evaluated from the pieces when it is used."""
        return StripOption(pieces=self.pieces, thickness_in=0.0, length_in=0.0, target_in=self.target_in,
                           wasted_in2=0.0)


@dataclass(frozen=True)
class NewSession:
    set_id: str
    settings: SessionSettings


@dataclass(frozen=True)
class SessionBins:
    """New bins for an open design: the set's bins as they are now (``from_set``), or bins and meta-bins given."""

    from_set: bool
    bins: dict[str, list[str]] | None = None
    meta_bins: dict[str, list[str]] | None = None


@dataclass(frozen=True)
class TrimAllowance:
    """How much longer than its side a strip may be before it is trimmed (inches): the one-click fix the options
    offer when no strip fits."""

    threshold_in: float


@dataclass(frozen=True)
class Target:
    """The size the patchwork is meant to reach, e.g. a cushion front."""

    label: str
    width_in: float
    height_in: float
    #: the session's version the target was set on; None: whatever it is now
    expected_version: int | None = None


@dataclass(frozen=True)
class PlaceStrip:
    option: ChosenStrip
    #: scrap ids in sewing order (a permutation of the option's)
    order: list[str] | None = None
    #: the session version the option was made for (a 409 when it moved on)
    expected_version: int | None = None


@dataclass(frozen=True)
class ReviseStrip:
    """A hand edit of an option: a new sewing order, one piece turned 90°, or one fabric swapped for another."""

    option: ChosenStrip
    order: list[str] | None = None
    turn: str | None = None
    #: (out, in) scrap ids
    swap: tuple[str, str] | None = None
    expected_version: int | None = None


@dataclass(frozen=True)
class FindSwaps:
    option: ChosenStrip
    scrap_id: str
    #: only from these bins (none: any)
    bins: list[str] | None = None
    expected_version: int | None = None


@dataclass(frozen=True)
class EditScrap:
    """What to change of one scrap; None leaves it as it is."""

    name: str | None = None
    directional: bool | None = None
    #: a corrected outline, [[x, y], …] in photo pixels
    polygon: list[list[float]] | None = None
    #: the scrap's version the edit was made for (SetView's ``scraps[].version``); None: whatever it is now
    expected_version: int | None = None


@dataclass(frozen=True)
class PhotoCalibration:
    """How a photo is calibrated: the paper square's side (searched for), or four marked corners of a target of
    ``target_in`` (width, height) inches; ``pixels_per_inch`` replaces the scale either gives (the user's
    correction)."""

    square_in: float = CALIBRATION_SQUARE_IN
    corners: list[tuple[float, float]] | None = None
    target_in: tuple[float, float] | None = None
    pixels_per_inch: float | None = None
