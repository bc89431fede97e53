"""Ranking and filtering strip options (seed section 5.4.3, "Ranking Criteria").

Contrast scores sum a pairwise colour distance over every pair of fabrics in an option: CIE94 (textile)
ΔE on Lab for colour, circular hue difference for tone, |ΔV| for brightness.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping, Sequence
from typing import Literal

import numpy as np

from .colours import distance_matrix
from .constants import RANK_CRITERIA
from .model import Scrap, StripOption

__all__ = ["NEEDS_TARGET", "RANK_CRITERIA", "rank_options", "score_option"]

RankCriterion = Literal["waste", "colour", "tone", "brightness", "target"]
_DISTANCE = {"colour": "colour", "tone": "tone", "brightness": "brightness"}
#: the scores :func:`score_option` computes (``target`` needs the session, see :func:`rank_options`)
_SCORED = frozenset(("waste", *_DISTANCE))
#: the refusal of a ranking by the target size when the design has none (the API and the job say it too)
NEEDS_TARGET = "ranking by closeness to the target size needs a target size: choose one first"


def score_option(option: StripOption, scraps: Mapping[str, Scrap], colour_mode: str = "dominant") -> dict[str, float]:
    """All ranking scores of one option.

    Parameters
    ----------
    option : StripOption
    scraps : mapping of str to Scrap
        The scraps by id, for their colours.
    colour_mode : {"dominant", "average"}

    Returns
    -------
    dict of str to float
        ``waste`` (in²) and the three contrast sums (tone, brightness, colour).
    """
    ids = [p.scrap_id for p in option.pieces]
    rgb = np.array([getattr(scraps[i], f"{colour_mode}_rgb") for i in ids], dtype=np.float64)
    scores = {"waste": option.wasted_in2}
    for name, criterion in _DISTANCE.items():
        d = distance_matrix(rgb, criterion) if len(ids) > 1 else np.zeros((1, 1))  # type: ignore[arg-type]
        scores[name] = float(sum(d[a, b] for a, b in itertools.combinations(range(len(ids)), 2)))
    return scores


def rank_options(options: Sequence[StripOption], scraps: Mapping[str, Scrap], *, by: RankCriterion = "waste",
                 descending: bool = False, colour_mode: str = "dominant", rescore: bool = True,
                 target_gap: Callable[[StripOption], float] | None = None) -> list[StripOption]:
    """Options ordered by a criterion (ties: less waste first), each with its ``scores`` filled in.

    Parameters
    ----------
    options : sequence of StripOption
    scraps : mapping of str to Scrap
        The scraps by id, for their colours.
    by : str
        "waste", a contrast ("tone", "brightness", "colour") or "target".
    descending : bool
    colour_mode : {"dominant", "average"}
    rescore : bool
        False keeps scores already on an option (re-ranking a growing list costs no colour work).
    target_gap : callable or None
        The session's :meth:`~ecofab.scraps.session.PackingSession.target_gap_in`, when the design has a target
        size: adds the ``target`` score, how far the block would be from the target after the option, inches.

    Returns
    -------
    list of StripOption
    """
    if by not in RANK_CRITERIA:
        raise ValueError(f"rank by one of {', '.join(RANK_CRITERIA)}, not {by!r}")
    if by == "target" and target_gap is None:
        raise ValueError(NEEDS_TARGET)
    scored = []
    for o in options:
        if rescore or not _SCORED <= o.scores.keys():
            o.scores.update(score_option(o, scraps, colour_mode))
        if target_gap is not None and "target" not in o.scores:
            o.scores["target"] = round(target_gap(o), 6)
        scored.append(o)
    sign = -1.0 if descending else 1.0
    return sorted(scored, key=lambda o: (sign * o.scores[by], o.scores["waste"], o.objective, o.key))
