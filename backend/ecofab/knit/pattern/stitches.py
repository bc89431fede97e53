"""From a labelled layout and a gauge to stitches (seed 4.1.4: "we convert the user-created Coarse Knit Graph to a
Knit Graph"): each piece's courses, the rows of every course with their stitch counts from the layout's real
size, the shaping placed (increases and decreases spread evenly or leaning to one side, short-row wedges), the
texture mapped onto the stitches, and the stitch graph (each stitch's parent loops) that the hand instructions
and the knitout are both written from.

Terms. A *piece* is what is knit from one yarn start: patches joined by sides that are not seams. At each level
(a row of quads) the patches of a piece worked side by side form *courses*: one closed round (a tube) or one open
row (a sheet). A *run* is a stretch of levels in which a course keeps the same patches; where that changes (a
patch ends, begins, a course splits or merges) one run ends and the next begins — the instructions say how the
next continues (picked up from the last row of the one before, or cast on). Lengths in cm.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..defaults import DEFAULT_METRES_PER_100G
from ..layout.labelling import LabelResult, Lean, Shaping, side_role
from ..layout.patch_grid import PatchLayout
from ..tolerances import LENGTH_MIN, TREND_DEADBAND
from .textures import chart, crosses, stitch_kind

__all__ = ["Gauge", "GaugeError", "KnitPattern", "Row", "Run", "StitchError", "knit_pattern", "parse_gauge"]

#: Munden's dry-relaxed constants for plain knit (D. L. Munden, "The geometry and dimensional properties of
#: plain-knit fabrics", J. Textile Inst. 50, 1959): courses/cm × loop length ≈ 5.0, wales/cm × loop length ≈ 3.8
MUNDEN_KC, MUNDEN_KW = 5.0, 3.8
#: the machine and hand limit: one stitch takes at most two loops (a decrease), one loop gives at most two
MAX_LOOPS_PER_STITCH = 2
#: most stitches a pattern may have (a 50 × 50 cm sweater front at 30 sts is ~90 000)
MAX_STITCHES = 400_000


class GaugeError(ValueError):
    """A gauge that does not read (``22x30``: stitches x rows per 10 cm)."""


class StitchError(ValueError):
    """A labelled layout that cannot be turned into stitches at this gauge (shaping steeper than 2 loops per stitch)."""


@dataclass(frozen=True)
class Gauge:
    """Stitches and rows per 10 cm, measured on a swatch in stockinette."""

    stitches_per_10cm: float
    rows_per_10cm: float

    @property
    def stitches_per_cm(self) -> float:
        return self.stitches_per_10cm / 10

    @property
    def rows_per_cm(self) -> float:
        return self.rows_per_10cm / 10

    def loop_length_cm(self) -> float:
        """Yarn per stitch: the mean of Munden's two estimates (the course and wale relations)."""
        return 0.5 * (MUNDEN_KC / self.rows_per_cm + MUNDEN_KW / self.stitches_per_cm)


def parse_gauge(text: str) -> Gauge:
    """``"22x30"``: 22 stitches and 30 rows per 10 cm (each 2–80)."""
    m = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*[x×]\s*(\d+(?:\.\d+)?)\s*", str(text))
    if not m:
        raise GaugeError(f"gauge {text!r}: give stitches x rows per 10 cm, e.g. 22x30")
    sts, rows = float(m.group(1)), float(m.group(2))
    if not (2 <= sts <= 80 and 2 <= rows <= 80):
        raise GaugeError(f"gauge {text!r}: stitches and rows per 10 cm must each be 2–80")
    return Gauge(sts, rows)


@dataclass
class Row:
    """One row (or round) of a run: the stitch ids in knitting order, the segments (patch, stitch count), and for a
    short row the span of positions it works (the rest of the row's loops wait on the needles)."""

    index: int
    stitches: list[int]
    segments: list[tuple[int, int]]
    short: tuple[int, int] | None = None

    @property
    def count(self) -> int:
        return len(self.stitches)


@dataclass
class Run:
    """A part: rows worked one after another over some patches of one piece, flat or in the round."""

    id: int
    piece: int
    patches: list[int]
    closed: bool
    levels: tuple[int, int]
    rows: list[Row] = field(default_factory=list)
    #: how each patch's first row here starts: cast on (None), or worked from the last row of these runs below
    starts: dict[int, list[int] | None] = field(default_factory=dict)
    #: the height (cm) and length (cm) of its first and last rows, from the layout
    height_cm: float = 0.0

    @property
    def full_rows(self) -> list[Row]:
        return [r for r in self.rows if r.short is None]


@dataclass
class KnitPattern:
    """The stitch graph of a labelled layout at a gauge: stitches (their run, row, patch, kind and parent loops)
    and the runs and rows that order them."""

    gauge: Gauge
    runs: list[Run]
    kind: list[str]  # "k" or "p" seen from the right side (a stitch of a cable cross is a "k")
    parents: list[tuple[int, ...]]
    stitch_row: list[tuple[int, int]]  # (run, row index)
    stitch_patch: list[int]
    labels: LabelResult
    notes: list[str] = field(default_factory=list)
    #: each seam: its side, the two patches and what edge of each it joins (first row, last row, row ends), cm
    seams: list[dict[str, Any]] = field(default_factory=list)
    #: each stitch of a cable cross → which half lies on top: "front" (C4F: the half met first, held in front) or
    #: "back" (C4B: that half held behind); its parents are the loops of the other half below
    crossing: dict[int, str] = field(default_factory=dict)
    #: each stitch of a cable cross → the stitches the cross spans (4 for a C4F); the cross starts at its first
    #: stitch in the row's order
    cross_width: dict[int, int] = field(default_factory=dict)

    @property
    def stitches(self) -> int:
        return len(self.kind)

    def yarn(self, metres_per_100g: float = DEFAULT_METRES_PER_100G) -> dict[str, Any]:
        """Yarn length and weight per piece and in total: :func:`materials.yarn_estimate` (the one estimate)."""
        from .materials import yarn_estimate

        return yarn_estimate(self, metres_per_100g)


# --- courses and runs -----------------------------------------------------------------------------------------

@dataclass
class _Level:
    """The patches a course holds at one level, in knitting order, and whether it closes round."""

    patches: tuple[int, ...]
    closed: bool


def _courses_at(layout: PatchLayout, labels: LabelResult, piece: list[int], level: int) -> list[_Level]:
    orient = labels.orientations()
    t = labels.start_rows
    seams = set(labels.seams)
    active = [p for p in piece if t[p] <= level < t[p] + layout.grids[p].height(orient[p])]
    # side by side at this level: a row-end side that is not a seam, with the rows there at this level
    to_left: dict[int, int] = {}
    for a, b in layout.interior_pairs():
        if a.id in seams or a.patch == b.patch or a.patch not in active or b.patch not in active:
            continue
        oa, ob = orient[a.patch], orient[b.patch]
        if side_role(a.label, oa) != "wale" or side_role(b.label, ob) != "wale":
            continue
        ga = layout.grids[a.patch]
        k = {int(q): i for i, q in enumerate(ga.quads)}
        rows = ga.rows(oa)
        if not any(int(rows[k[q]]) + t[a.patch] == level for q, _, _, _ in a.edges):
            continue
        if a.label == (oa + 1) % 4:  # a's left end: b follows a
            to_left[a.patch] = b.patch
        else:
            to_left[b.patch] = a.patch
    out, seen = [], set()
    heads = [p for p in active if p not in to_left.values()]
    for head in heads + active:
        if head in seen:
            continue
        chain, p = [], head
        while p not in seen:
            seen.add(p)
            chain.append(p)
            if p not in to_left:
                break
            p = to_left[p]
        closed = (p == chain[0] and p in to_left and len(chain) > 1) or (
            len(chain) == 1 and layout.grids[chain[0]].courses_closed(orient[chain[0]]))
        if closed and len(chain) > 1:  # a canonical start for a round: its lowest patch
            i = chain.index(min(chain))
            chain = chain[i:] + chain[:i]
        out.append(_Level(tuple(chain), bool(closed)))
    return out


def _runs(layout: PatchLayout, labels: LabelResult) -> list[Run]:
    orient = labels.orientations()
    runs: list[Run] = []
    for piece_id, piece in enumerate(labels.pieces):
        top = max(labels.start_rows[p] + layout.grids[p].height(orient[p]) for p in piece)
        open_runs: dict[tuple[tuple[int, ...], bool], Run] = {}
        for level in range(top):
            now = {(c.patches, c.closed): c for c in _courses_at(layout, labels, piece, level)}
            for key in list(open_runs):
                if key not in now:
                    del open_runs[key]
            for key, c in now.items():
                if key in open_runs:
                    run = open_runs[key]
                    run.levels = (run.levels[0], level)
                else:
                    run = Run(len(runs), piece_id, list(c.patches), c.closed, (level, level))
                    runs.append(run)
                    open_runs[key] = run
    return runs


# --- geometry of a run ----------------------------------------------------------------------------------------

def _patch_row(layout: PatchLayout, p: int, orientation: int, row: int) -> dict[str, Any]:
    """One row of quads of a patch: its bottom and top lengths (sums of course edges) and its height, overall
    and at its right and left ends (cm)."""
    g = layout.grids[p]
    rows, cols = g.rows(orientation), g.columns(orientation)
    members = np.flatnonzero(rows == row)
    members = members[np.argsort(cols[members])]
    bottom = top = 0.0
    heights = []
    for k in members:
        q = int(g.quads[k])
        by_label = {int((e + g.rot[k]) % 4): layout.edge_length(q, e) for e in range(4)}
        bottom += by_label[(orientation + 2) % 4]
        top += by_label[orientation]
        heights.append((by_label[(orientation + 1) % 4], by_label[(orientation + 3) % 4]))
    columns = [0.5 * (a + b) for a, b in heights]
    return {"bottom": bottom, "top": top, "height": float(np.mean(columns)), "columns": columns,
            "quads": len(members)}


def _allocate(total: float, n: int) -> list[int]:
    """``n`` positions spread evenly over ``total`` items: the indices where each falls (0 ≤ i < total)."""
    return [int(math.floor((i + 0.5) * total / n)) for i in range(n)] if n else []


#: how far a row's count may be from its length × the gauge (stitches): under one, as the pattern promises
PACE_TOLERANCE = 0.9


def _paced_counts(lengths: dict[int, list[float]]) -> dict[int, list[int]]:
    """Each segment's stitch count row by row, from its length in stitches (``lengths``: per patch, per row): as a
    designer paces shaping — the count kept while it stays within :data:`PACE_TOLERANCE` of the length, and where a
    segment must change, every segment that may take a step the way it is going takes it on the same row, so
    shaping falls on a few rows with plain rows between ("k to 2 sts before m, k2tog, sm, k to 2 sts before m,
    k2tog …", then "Rnds 5–6: k to end") instead of one decrease here and one there on every row. The first and the
    last row are the length rounded (they meet the parts and seams around them); every row is within one stitch of
    its length, and a step never takes more than half the loops (two loops a stitch at most)."""
    lengths = {p: [float(x) for x in g] for p, g in lengths.items()}
    out: dict[int, list[int]] = {p: [max(1, int(round(g[0])))] for p, g in lengths.items()}
    n_rows = len(next(iter(lengths.values()))) if lengths else 0

    def allowed(c: int, g: float) -> bool:
        return abs(c - g) <= PACE_TOLERANCE

    for k in range(1, n_rows):
        last = k == n_rows - 1
        now = {p: out[p][-1] for p in lengths}
        if last or not all(allowed(now[p], g[k]) for p, g in lengths.items()):
            for p, g in lengths.items():
                c = now[p]
                target = max(1, int(round(g[k])))
                if not last:
                    # the way it goes from here to the end; a step that way if the count may take it
                    trend = int(g[-1] > g[k] + TREND_DEADBAND) - int(g[-1] < g[k] - TREND_DEADBAND)
                    if not allowed(c, g[k]):
                        target = min((x for x in range(int(g[k] - 1), int(g[k] + 2)) if allowed(x, g[k])),
                                     key=lambda x: (abs(x - c), -trend * x), default=target)
                    elif trend and allowed(c + trend, g[k]):
                        target = c + trend
                    else:
                        target = c
                # never more than two loops a stitch (half the loops at most) or two stitches a loop
                if target < c and c - target > c // 2 or target > c and target - c > c:
                    target = max(1, int(round(g[k])))
                out[p].append(max(1, target))
        else:
            for p in lengths:
                out[p].append(now[p])
    # a count kept to the end of its tolerance may leave too big a step for the last rows (3 → 1 at the tip of a
    # cap): from the end back, each row brought near enough to the next for two loops a stitch, two stitches a loop
    for seq in out.values():
        for k in range(len(seq) - 1, 1, -1):
            seq[k - 1] = min(seq[k - 1], 2 * seq[k]) if seq[k] < seq[k - 1] else max(seq[k - 1], (seq[k] + 1) // 2)
    return out


def _even_starts(n: int, d: int, width: int) -> list[int]:
    """Where ``d`` shapings spread evenly over ``n`` loops start, as a designer spaces them: every ``q = n // d``
    loops (the shaping the last ``width`` of each ``q``), the ``n − d·q`` loops left over split before the first
    and after the last — so the row reads as one repeat ("k1, *k8, k2tog; rep from * 5 more times, k2"). Each
    shaping is less than one repeat from where an exact spacing of n/d would put it."""
    q = n // d
    head = (n - d * q) // 2
    return [head + i * q + q - width for i in range(d)]


def _shape(prev: list[int], n_next: int, lean: str, where: str) -> list[tuple[int, ...]]:
    """Parents (loop ids from ``prev``) of each of ``n_next`` new stitches: decreases merge two neighbours,
    increases give a loop two stitches; ``lean``: spread evenly, or at the right (start) or left (end) of the row.
    At most two loops per stitch and two stitches per loop (the machine and the hand limit)."""
    n = len(prev)
    if n_next == n:
        return [(x,) for x in prev]
    if n_next < n:
        d = n - n_next
        if d > n // 2:
            raise StitchError(f"{where}: {n} → {n_next} stitches needs more than {MAX_LOOPS_PER_STITCH} loops per "
                              "stitch; use short rows or a finer grid, or split the patch")
        if lean == "right":
            starts = [2 * i for i in range(d)]
        elif lean == "left":
            starts = [n - 2 * (d - i) for i in range(d)]
        else:
            starts = _even_starts(n, d, 2)
        out: list[tuple[int, ...]] = []
        i, merge = 0, set(starts)
        while i < n:
            if i in merge:
                out.append((prev[i], prev[i + 1]))
                i += 2
            else:
                out.append((prev[i],))
                i += 1
        return out
    u = n_next - n
    if u > n:
        raise StitchError(f"{where}: {n} → {n_next} stitches gives a loop more than {MAX_LOOPS_PER_STITCH} "
                          "stitches; use short rows or a finer grid")
    if lean == "right":
        doubled = set(range(u))
    elif lean == "left":
        doubled = set(range(n - u, n))
    else:
        doubled = set(_even_starts(n, u, 1))
    out = []
    for i, x in enumerate(prev):
        out.append((x,))
        if i in doubled:
            out.append((x,))
    return out


def _texture(name: str | None, extra: dict[str, tuple[str, ...]], row: int, col: int) -> str:
    """The chart's letter at ``row`` and ``col`` of a patch, the chart repeated (``stitch_kind`` says what it looks
    like on the right side)."""
    line = _chart_row(name, extra, row)
    return line[col % len(line)]


def _chart_row(name: str | None, extra: dict[str, tuple[str, ...]], row: int) -> str:
    c = chart(name or "stockinette", extra)
    return c[row % len(c)]


def _crosses_in(line: str, lo: int, hi: int) -> tuple[list[tuple[int, int, str]], int]:
    """The crosses of a chart row repeated over columns ``lo``–``hi`` of a patch (the repeat starts at column 0):
    (first column, half width, side) of those whole inside, and how many the span's ends cut."""
    whole, cut = [], 0
    width = len(line)
    for a, w, side in crosses(line):
        c = a + width * max(0, (lo - a + width - 1) // width)
        while c < hi:
            if c + 2 * w <= hi:
                whole.append((c, w, side))
            else:
                cut += 1
            c += width
    return whole, cut


def knit_pattern(layout: PatchLayout, labels: LabelResult, gauge: Gauge) -> KnitPattern:
    """The stitch graph of a completed labelling (``labels`` from :func:`complete_labelling` or a sat check).

    Raises :class:`StitchError` when shaping is steeper than two loops per stitch or the pattern is too big."""
    if not labels.sat or labels.labelling is None:
        raise StitchError("the labelling is not knittable; fix it (see its explanation) before generating stitches")
    b = _Builder(layout, labels, gauge)
    for run in b.runs:
        b.lay_out(run)
    b.say_skipped_crosses()
    return KnitPattern(gauge, b.runs, b.kind, b.parents, b.where_of, b.patch_of, labels, b.notes, b.seam_guide(),
                       crossing=b.crossing, cross_width=b.cross_width)


class _Builder:
    def __init__(self, layout: PatchLayout, labels: LabelResult, gauge: Gauge) -> None:
        self.layout, self.labels, self.gauge = layout, labels, gauge
        assert labels.labelling is not None
        self.lab = labels.labelling.patches
        self.orient = labels.orientations()
        self.extra = labels.labelling.textures
        self.kind: list[str] = []
        self.parents: list[tuple[int, ...]] = []
        self.where_of: list[tuple[int, int]] = []
        self.patch_of: list[int] = []
        self.notes: list[str] = []
        self.crossing: dict[int, str] = {}
        self.cross_width: dict[int, int] = {}
        #: per patch, cable crosses of its chart knit plain, by why: "shaped", "short", "cut"
        self.skipped: dict[int, dict[str, int]] = {}
        #: added to a run's row index to find its chart row (see lay_out)
        self.chart_shift = 0
        self.runs = _runs(layout, labels)
        #: (run, patch) → the loops of that patch's segment in the run's last row
        self.last: dict[tuple[int, int], list[int]] = {}
        self.scale = self._equal_scales()

    def seam_guide(self) -> list[dict[str, Any]]:
        edge = {"bottom": "first row", "top": "last row", "wale": "row ends"}
        out = []
        for sid in self.labels.seams:
            a = self.layout.sides[sid]
            b = self.layout.sides[a.twin] if a.twin is not None else a
            parts = {p: [r.id + 1 for r in self.runs if p in r.patches] for p in (a.patch, b.patch)}
            # a row-end edge is at the end of the right-side rows (the patch's left end, where the course goes on
            # to the next patch: see _courses_at) or at their start
            out.append({"side": sid, "length_cm": round(a.length_cm, 1), "joins": [
                {"patch": s.patch, "parts": parts[s.patch], "edge": edge[side_role(s.label, self.orient[s.patch])],
                 "end": ("end" if s.label == (self.orient[s.patch] + 1) % 4 else "start")
                 if side_role(s.label, self.orient[s.patch]) == "wale" else None}
                for s in (a, b)]})
        return out

    def _equal_scales(self) -> dict[tuple[int, str], float]:
        """Equal-count sides along rows: each line is scaled to the mean of the two sides' lengths."""
        out: dict[tuple[int, str], float] = {}
        assert self.labels.labelling is not None
        for s1, s2 in self.labels.labelling.equal_counts:
            a, b = self.layout.sides[s1], self.layout.sides[s2]
            mean = 0.5 * (a.length_cm + b.length_cm)
            for side in (a, b):
                role = side_role(side.label, self.orient[side.patch])
                if role in ("bottom", "top"):
                    out[(side.patch, role)] = mean / max(side.length_cm, LENGTH_MIN)
        return out

    def _skip(self, p: int, why: str, n: int) -> None:
        if n:
            counts = self.skipped.setdefault(p, {})
            counts[why] = counts.get(why, 0) + n

    def say_skipped_crosses(self) -> None:
        """One note per patch whose chart has cable crosses that were knit plain, and why."""
        words = {"shaped": "on rows that change the stitch count or begin a part (a cable crosses only over a row "
                           "of the same count below)",
                 "short": "on short rows", "cut": "cut by the patch's edges (the repeat does not fit the width)"}
        for p, counts in sorted(self.skipped.items()):
            total = sum(counts.values())
            why = "; ".join(f"{n} {words[k]}" for k, n in counts.items())
            self.notes.append(f"patch {p}: {total} cable cross{'es' if total > 1 else ''} of its texture knit plain "
                              f"— {why}")

    def _cross(self, p: int, row: int, n: int, shaped: list[tuple[int, ...]], same_count: bool
               ) -> list[tuple[int, int, str]]:
        """Cross the parents of the cable crosses the chart puts in this row of patch ``p`` (``shaped``: the
        row's parents, in place): each half of a cross is worked from the other half's loops. Only over a row of
        the same count below (its stitches stand on the loops below one to one); otherwise the crosses are knit
        plain and counted for the note. → the crosses made (first column, half width, side)."""
        line = _chart_row(self.lab[p].texture, self.extra, row + self.chart_shift)
        if not set(line) - {"k", "p"}:
            return []
        whole, cut = _crosses_in(line, 0, n)
        self._skip(p, "cut", cut)
        if not same_count:
            self._skip(p, "shaped", len(whole))
            return []
        for c, w, _ in whole:
            shaped[c: c + 2 * w] = shaped[c + w: c + 2 * w] + shaped[c: c + w]
        return whole

    def _stitch(self, run: Run, row: int, p: int, col: int, par: tuple[int, ...]) -> int:
        sid = len(self.kind)
        self.kind.append(stitch_kind(_texture(self.lab[p].texture, self.extra, row + self.chart_shift, col)))
        self.parents.append(par)
        self.where_of.append((run.id, row))
        self.patch_of.append(p)
        if len(self.kind) > MAX_STITCHES:
            raise StitchError(f"more than {MAX_STITCHES} stitches: use a coarser gauge or a smaller size")
        return sid

    def _sources(self, run: Run, p: int) -> tuple[list[int], list[int]] | None:
        """The loops the first row of patch ``p`` in ``run`` is worked from, and the runs they are in; None: cast on."""
        t, L0 = self.labels.start_rows, run.levels[0]
        if t[p] < L0:  # the patch went on below, in another run
            parents = [p]
        else:
            parents = []
            for a, b in self.layout.interior_pairs():
                if a.id in self.labels.seams:
                    continue
                for me, other in ((a, b), (b, a)):
                    if (me.patch == p and side_role(me.label, self.orient[p]) == "bottom"
                            and side_role(other.label, self.orient[other.patch]) == "top"):
                        parents.append(other.patch)
        loops, src = [], []
        for q in parents:
            for r in self.runs:
                if r.levels[1] == L0 - 1 and (r.id, q) in self.last and r.piece == run.piece:
                    loops += self.last[(r.id, q)]
                    src.append(r.id)
        return (loops, sorted(set(src))) if loops else None

    def lay_out(self, run: Run) -> None:
        layout, lab, gauge, t = self.layout, self.lab, self.gauge, self.labels.start_rows
        geo = {p: [_patch_row(layout, p, self.orient[p], lv - t[p]) for lv in range(run.levels[0], run.levels[1] + 1)]
               for p in run.patches}
        heights = [float(np.mean([geo[p][i]["height"] for p in run.patches])) for i in range(len(geo[run.patches[0]]))]
        H = float(sum(heights))
        run.height_cm = H
        n_rows = max(2, int(round(H * gauge.rows_per_cm)))
        edges = np.concatenate([[0.0], np.cumsum(heights)])

        def length(p: int, y: float) -> float:
            i = min(max(int(np.searchsorted(edges, y, side="right")) - 1, 0), len(edges) - 2)
            f = (y - edges[i]) / max(edges[i + 1] - edges[i], LENGTH_MIN)
            row = geo[p][i]
            level = run.levels[0] + i
            bottom = row["bottom"] * (self.scale.get((p, "bottom"), 1.0) if level == t[p] else 1.0)
            top_level = t[p] + layout.grids[p].height(self.orient[p]) - 1
            top = row["top"] * (self.scale.get((p, "top"), 1.0) if level == top_level else 1.0)
            return (1 - f) * bottom + f * top

        shorts = self._short_plan(run, geo, n_rows)
        # chart row i is the part's row i as its hand instructions count rows: a part that is cast on counts the
        # cast-on as row 0, one worked on from another part's loops calls its first row Row 1 (short rows come in
        # pairs) — so a dictionary's right-side rows (odd in the library's charts) are right-side rows either way
        self.chart_shift = 1 if any(self._sources(run, p) is not None for p in run.patches) else 0
        prev: dict[int, list[int]] = {}
        first: dict[int, int] = {}
        counts = _paced_counts({p: [length(p, H * k / (n_rows - 1)) * gauge.stitches_per_cm for k in range(n_rows)]
                                for p in run.patches})
        for k in range(n_rows):
            segments, ids = [], []
            for p in run.patches:
                n = counts[p][k]
                if (lab[p].shaping or Shaping.NONE) == Shaping.NONE and p in first:
                    n = first[p]
                first.setdefault(p, n)
                segments.append((p, n))
                where = f"run {run.id}, row {k + 1} (patch {p})"
                lean = Lean(lab[p].lean or Lean.EVEN).label if lab[p].shaping == Shaping.INCDEC else "even"
                if p in prev:
                    shaped = _shape(prev[p], n, lean, where)
                else:
                    src = self._sources(run, p)
                    run.starts[p] = None if src is None else src[1]
                    if src is None:
                        shaped = [() for _ in range(n)]
                    else:
                        loops = src[0]
                        try:
                            shaped = _shape(loops, n, "even", where)
                        except StitchError:  # picked up along an edge: one stitch per chosen loop
                            shaped = [(loops[min(i * len(loops) // n, len(loops) - 1)],) for i in range(n)]
                            self.notes.append(f"{where}: {n} stitches picked up from {len(loops)} loops")
                made = self._cross(p, len(run.rows), n, shaped, p in prev and len(prev[p]) == n)
                seg = [self._stitch(run, len(run.rows), p, c, par) for c, par in enumerate(shaped)]
                for c, w, side in made:
                    for sid in seg[c: c + 2 * w]:
                        self.crossing[sid] = side
                        self.cross_width[sid] = 2 * w
                prev[p] = seg
                ids += seg
            run.rows.append(Row(len(run.rows), ids, segments))
            for p, f0, f1 in shorts.get(k, []):
                seg = prev[p]
                n = len(seg)
                lo = min(int(round(f0 * n)), n - 1)
                hi = max(int(round(f1 * n)), lo + 1)
                offset = sum(m for q, m in segments[: run.patches.index(p)])
                line = _chart_row(lab[p].texture, self.extra, len(run.rows) + self.chart_shift)
                if set(line) - {"k", "p"}:  # a short row is shaping: its crosses are knit plain
                    whole, _ = _crosses_in(line, lo, hi)
                    self._skip(p, "short", len(whole))
                new = [self._stitch(run, len(run.rows), p, lo + c, (seg[lo + c],)) for c in range(hi - lo)]
                prev[p] = seg[:lo] + new + seg[hi:]
                run.rows.append(Row(len(run.rows), new, segments, (offset + lo, offset + hi)))
        for p in run.patches:
            self.last[(run.id, p)] = prev[p]

    def _short_plan(self, run: Run, geo: dict[int, list[dict[str, Any]]],
                    n_rows: int) -> dict[int, list[tuple[int, float, float]]]:
        """Short rows of each short-rowed segment: where its columns of quads are taller than its shortest, pairs
        of partial rows (there and back) over the stitches of each block of taller columns, the j-th pair over those
        at least j pairs of rows taller — a wedge at one end or both, a bump round a bend — spread over the run's
        rows.
        → per row: (patch, first, last) as fractions of the segment's width."""
        plan: dict[int, list[tuple[int, float, float]]] = {}
        for p in run.patches:
            if self.lab[p].shaping != Shaping.SHORT_ROWS:
                continue
            # the column heights summed up the patch; a patch whose rows of quads are not all as wide (a patch that
            # narrows towards a singularity) has each row's columns resampled across the widest row first
            width = max(len(r["columns"]) for r in geo[p])
            at = (np.arange(width) + 0.5) / width
            cols = np.sum([np.interp(at, (np.arange(len(r["columns"])) + 0.5) / len(r["columns"]), r["columns"])
                           for r in geo[p] if len(r["columns"])], axis=0)
            extra_rows = (cols - cols.min()) * self.gauge.rows_per_cm
            pairs = int(extra_rows.max() // 2)
            w = len(cols)
            for j, row in enumerate(_allocate(n_rows - 1, pairs)):
                taller = np.flatnonzero(extra_rows >= 2 * (j + 1) - 1)
                # every block of neighbouring taller columns gets its pair — a patch longer at both ends (the
                # pants' legs) is shaped at both, as the label check says; a round's block may not wrap past its
                # start, so one that would is two, one at each end
                for block in np.split(taller, np.flatnonzero(np.diff(taller) > 1) + 1):
                    if len(block):
                        span = (block[0] / w, (block[-1] + 1) / w)
                        plan.setdefault(row, []).extend([(p, *span), (p, *span)])
        return plan
