"""Hand edits of a strip option before it is sewn: reorder, turn a piece, swap one fabric for another.

The study's participants asked for these (seed section 5.7.3, "Feature suggestions" (3)). Every edit
returns a new, re-evaluated :class:`StripOption` (thickness, length, true waste by the same rules as the
generator), or raises :class:`OptionEditError` saying why the edited strip cannot be sewn. Swapping is an
exact re-solve with every other piece fixed in and the swapped piece fixed out: with one free slot the
integer program reduces to trying each remaining scrap in each allowed orientation, so it is enumerated.

All lengths are full (cut) inches unless named ``finished``; areas in².
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from .constants import MIN_LEFTOVER_IN
from .model import Piece, Scrap, StripOption
from .strip_options import option_waste
from .tolerances import AREA_TIE_IN2, LENGTH_EPS_IN
from .units import fine_in, fraction_in

__all__ = ["OptionEditError", "StripRules", "evaluate_strip", "reorder_option", "swap_candidates", "turn_piece"]


class OptionEditError(ValueError):
    """An edit that leaves a strip that cannot be sewn to the side (too short, a piece too thin …)."""


@dataclass(frozen=True)
class StripRules:
    """What a strip for the next side must satisfy (inches, finished unless noted)."""

    target_in: float
    seam_allowance_in: float
    threshold_in: float
    thickness_max_in: float | None = None
    min_leftover_in: float = MIN_LEFTOVER_IN


def evaluate_strip(pieces: Sequence[Piece], rules: StripRules) -> StripOption:
    """The strip some pieces make, sewn in the given order.

    The strip must reach the side, overshoot it by at most ``threshold_in`` plus what the last piece can give (its
    overhang is trimmed off the last piece), and every piece must keep a finished thickness.

    Parameters
    ----------
    pieces : sequence of Piece
        In sewing order, full sizes in inches.
    rules : StripRules
        The side's target and trim allowance, the seam allowance and the thickness limits, inches.

    Returns
    -------
    StripOption
        Its finished thickness and length (inches) and waste (in²).

    Raises
    ------
    OptionEditError
        Why the pieces make no strip for the side.
    """
    if not pieces:
        raise OptionEditError("a strip needs at least one piece")
    if len({p.scrap_id for p in pieces}) != len(pieces):
        raise OptionEditError("a fabric can appear only once in a strip")
    sa = rules.seam_allowance_in
    lengths = [p.along_in - 2 * sa for p in pieces]
    if min(lengths) <= LENGTH_EPS_IN:
        raise OptionEditError("a piece is shorter than its two seam allowances along the strip")
    thickness = min(p.across_in for p in pieces) - 2 * sa
    if thickness <= LENGTH_EPS_IN:
        raise OptionEditError("a piece is narrower than its two seam allowances across the strip")
    if rules.thickness_max_in is not None and thickness > rules.thickness_max_in + LENGTH_EPS_IN:
        raise OptionEditError(f"the strip would be {fine_in(thickness, rules.thickness_max_in)} thick; this side "
                              f"allows at most {fraction_in(rules.thickness_max_in)}")
    length = sum(lengths)
    overhang = length - rules.target_in
    if overhang < -LENGTH_EPS_IN:
        raise OptionEditError(f"the pieces reach {fine_in(length, rules.target_in)}, short of the "
                              f"{fraction_in(rules.target_in)} side")
    if overhang > lengths[-1] + LENGTH_EPS_IN:
        raise OptionEditError("the last piece is too short to take the trimmed overhang; put a longer piece last")
    waste, _ = option_waste(pieces, rules.target_in, sa, rules.min_leftover_in)
    return StripOption(pieces=tuple(pieces), thickness_in=round(thickness, 6), length_in=round(length, 6),
                       target_in=rules.target_in, wasted_in2=round(waste, 6))


def _index(option: StripOption, scrap_id: str) -> int:
    for k, p in enumerate(option.pieces):
        if p.scrap_id == scrap_id:
            return k
    raise OptionEditError(f"scrap {scrap_id} is not in this strip")


def reorder_option(option: StripOption, order: Sequence[str], rules: StripRules) -> StripOption:
    """The option sewn in another order.

    Waste can change: the overhang comes off the last piece, which keeps it as a leftover only if it is large
    enough.

    Parameters
    ----------
    option : StripOption
    order : sequence of str
        A permutation of its scrap ids.
    rules : StripRules
        The side's target and trim allowance, the seam allowance and the thickness limits, inches.

    Returns
    -------
    StripOption

    Raises
    ------
    OptionEditError
        Not a permutation of its pieces, or a strip that no longer fits.
    """
    by_id = {p.scrap_id: p for p in option.pieces}
    if sorted(order) != sorted(by_id):
        raise OptionEditError("the order must name each fabric of the strip exactly once")
    return evaluate_strip([by_id[s] for s in order], rules)


def turn_piece(option: StripOption, scrap_id: str, rules: StripRules) -> StripOption:
    """The option with one piece turned 90° (its other side runs along the strip).

    Directional prints may be turned by hand: the generator never turns them, but a quilter may want the print to
    run across a strip on purpose.

    Parameters
    ----------
    option : StripOption
    scrap_id : str
        The piece to turn.
    rules : StripRules
        The side's target and trim allowance, the seam allowance and the thickness limits, inches.

    Returns
    -------
    StripOption

    Raises
    ------
    OptionEditError
        No such piece, or a strip that no longer fits.
    """
    k = _index(option, scrap_id)
    p = option.pieces[k]
    turned = Piece(p.scrap_id, along_in=p.across_in, across_in=p.along_in, rotated=not p.rotated)
    pieces = list(option.pieces)
    pieces[k] = turned
    return evaluate_strip(pieces, rules)


def swap_candidates(option: StripOption, scrap_id: str, available: Sequence[Scrap], rules: StripRules,
                    *, limit: int = 30) -> list[tuple[Scrap, StripOption]]:
    """Every way to replace one fabric of an option by another scrap, least waste first.

    The replacement takes the swapped piece's place in the sewing order; if it is then too short to be last, the
    longest piece is moved last (the generator's rule). Directional scraps are only tried upright here, as in the
    generator.

    Parameters
    ----------
    option : StripOption
    scrap_id : str
        The piece to replace.
    available : sequence of Scrap
        The scraps that may take its place.
    rules : StripRules
        The side's target and trim allowance, the seam allowance and the thickness limits, inches.
    limit : int
        The most candidates returned.

    Returns
    -------
    list of (Scrap, StripOption)
        Each replacement and the option it makes.
    """
    k = _index(option, scrap_id)
    others = {p.scrap_id for p in option.pieces}
    out: list[tuple[Scrap, StripOption]] = []
    for s in available:
        if s.id in others:
            continue
        best: StripOption | None = None
        for rotated in (False, True):
            if rotated and (s.directional or abs(s.width_in - s.height_in) < LENGTH_EPS_IN):
                continue
            along, across = (s.height_in, s.width_in) if rotated else (s.width_in, s.height_in)
            pieces = list(option.pieces)
            pieces[k] = Piece(s.id, along, across, rotated)
            for attempt in (pieces, sorted(pieces, key=lambda p: p.along_in)):
                try:
                    candidate = evaluate_strip(attempt, rules)
                except OptionEditError:
                    continue
                if candidate.length_in > rules.target_in + rules.threshold_in + LENGTH_EPS_IN:
                    break  # the generator's length cap (THRESH), so a swap never offers a strip it would not
                if best is None or candidate.wasted_in2 < best.wasted_in2 - AREA_TIE_IN2:
                    best = candidate
                break
        if best is not None:
            out.append((s, best))
    out.sort(key=lambda sc: (sc[1].wasted_in2, -sc[1].thickness_in, sc[0].id))
    return out[:limit]
