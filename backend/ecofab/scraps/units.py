"""Inches the way a sewist reads them (no dependencies: the cores' messages and the renderers share it)."""

from __future__ import annotations

__all__ = ["fraction_in", "fine_in"]


def fraction_in(value: float, denominator: int = 8) -> str:
    """Inches to the nearest 1/8 the way a sewist writes them: ``3 3/8"``, ``1/4"``, ``12"``."""
    parts = round(value * denominator)
    whole, rest = divmod(parts, denominator)
    if rest == 0:
        return f'{whole}"'
    num, den = rest, denominator
    while num % 2 == 0:
        num, den = num // 2, den // 2
    return f'{whole} {num}/{den}"' if whole else f'{num}/{den}"'


def fine_in(value: float, than: float) -> str:
    """``value`` to the 1/8 inch, or to the 1/16 where the 1/8 would make it read the same as ``than`` — so that
    "reach 9 1/16", short of the 9 1/8" side" never reads as "reach 9 1/8", short of the 9 1/8" side"."""
    text = fraction_in(value)
    return fraction_in(value, 16) if text == fraction_in(than) and abs(value - than) > 1e-9 else text
