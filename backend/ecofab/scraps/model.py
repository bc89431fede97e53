"""The ScrapPack domain: scraps, strip options and placed pieces, all rectangles in inches."""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Piece", "PlacedPiece", "Scrap", "StripOption"]


@dataclass(frozen=True)
class Scrap:
    """A rectangular fabric scrap, full size (seam allowance included).

    Attributes
    ----------
    width_in, height_in : float
        Cut size, inches.
    avg_rgb, dominant_rgb : tuple of 3 float
        sRGB colour in 0..1.
    parent_id : str or None
        The scrap this one was cut from (a leftover), else None.
    directional : bool
        A directional print may not be rotated: only its width may run along a strip.
    """

    id: str
    name: str
    width_in: float
    height_in: float
    avg_rgb: tuple[float, float, float] = (0.5, 0.5, 0.5)
    dominant_rgb: tuple[float, float, float] = (0.5, 0.5, 0.5)
    parent_id: str | None = None
    directional: bool = False
    image: str | None = None

    @property
    def area_in2(self) -> float:
        return self.width_in * self.height_in


@dataclass(frozen=True)
class Piece:
    """One scrap in a strip option. ``rotated`` means its height runs along the strip."""

    scrap_id: str
    along_in: float  # full size along the strip
    across_in: float  # full size across the strip
    rotated: bool


@dataclass(frozen=True)
class StripOption:
    """A set of pieces whose finished lengths reach the target, cut to the thinnest piece.

    Attributes
    ----------
    pieces : tuple of Piece
        In sewing order (first piece at the start of the side).
    thickness_in : float
        Finished strip thickness (thinnest piece across, minus two seam allowances).
    length_in : float
        Finished length before the overhang is trimmed (sum of finished along-lengths).
    target_in : float
        The finished side length it is sewn to.
    wasted_in2 : float
        True waste: thickness trims and overhang too small to keep (the leftover rule).
    """

    pieces: tuple[Piece, ...]
    thickness_in: float
    length_in: float
    target_in: float
    wasted_in2: float
    objective: float = 0.0
    scores: dict[str, float] = field(default_factory=dict, compare=False, hash=False)

    @property
    def key(self) -> str:
        ordered = sorted(self.pieces, key=lambda p: p.scrap_id)
        return "+".join(f"{p.scrap_id}{'r' if p.rotated else ''}" for p in ordered)

    @property
    def fabric_count(self) -> int:
        return len(self.pieces)


@dataclass(frozen=True)
class PlacedPiece:
    """A piece sewn into the patchwork: its finished rectangle in patchwork coordinates (inches, y down)."""

    scrap_id: str
    step: int
    x_in: float
    y_in: float
    width_in: float
    height_in: float
    rotated: bool
