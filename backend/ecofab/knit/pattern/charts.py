"""A part's chart as a knitter reads one: a square per stitch, rows from the bottom, each read from right to left on
the right side; the row numbers as the written instructions count them (the cast-on row "CO", then 1, 2, …),
right-side rows numbered at the right and wrong-side rows at the left when worked flat, every round at the right
when worked in the round, short rows marked "SR" on the side they are worked from; stitch numbers along the bottom
(stitch 1 at the right, the first one worked); a symbol per stitch in the usual chart language (Craft Yarn Council
chart symbols: blank knit, dot purl, "/" k2tog, a backslash ssk, a stroke across a cable cross) with tints for a glance;
grey "no stitch" squares where the part is narrower than its widest row; the columns of one repeat of a texture
boxed; a legend of every symbol the chart uses.

One chart model (:func:`chart_of`) is drawn two ways: whole, as SVG (:func:`chart_svg`, the API's
``charts/<run>.svg``), and split into windows of at most so many columns and rows for the PDF
(:func:`chart_windows`, :func:`chart_figure`), each window numbered again on all its sides."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..layout.labelling import Lean
from .drawing import Figure, text_width, wrap_words
from .stitches import KnitPattern
from .textures import chart as texture_chart

__all__ = ["CHART_COLOURS", "Chart", "ChartRow", "chart_figure", "chart_of", "chart_svg", "chart_windows",
           "legend_entries", "stitch_colour"]

#: tints under the symbols (light, so the black symbols read in print)
CHART_COLOURS = {"k": "#ffffff", "p": "#c8c8c8", "dec": "#f4a6a6", "inc": "#a9c4f4", "short": "#f7e08a",
                 "front": "#a8d5ae", "back": "#cdb5e6", "none": "#8f8f8f", "held": "#f3f3f3"}
REPEAT_COLOUR = "#c0392b"

_DECREASES = {"k2tog", "ssk", "p2tog", "ssp"}
_INCREASES = {"kfb", "pfb"}
#: legend order and words: what a square means on a right-side and a wrong-side row
_WORDS = {
    "k": "knit: k on a right-side row, p on a wrong-side row",
    "p": "purl: p on a right-side row, k on a wrong-side row",
    "k2tog": "k2tog, a right-leaning decrease (p2tog on a wrong-side row)",
    "ssk": "ssk, a left-leaning decrease (ssp on a wrong-side row)",
    "p2tog": "p2tog on a right-side row (k2tog on a wrong-side row)",
    "ssp": "ssp on a right-side row (ssk on a wrong-side row)",
    "kfb": "kfb, an increase: the two squares are the two stitches it makes (pfb on a wrong-side row)",
    "pfb": "pfb on a right-side row: the two squares are the two stitches it makes (kfb on a wrong-side row)",
}
_ROUND_WORDS = {"k": "knit", "p": "purl", "k2tog": "k2tog, a right-leaning decrease",
                "ssk": "ssk, a left-leaning decrease", "p2tog": "p2tog", "ssp": "ssp",
                "kfb": "kfb, an increase: the two squares are the two stitches it makes",
                "pfb": "pfb, an increase: the two squares are the two stitches it makes"}


def stitch_colour(kp: KnitPattern, s: int, children: dict[int, int], short: bool = False) -> str:
    """The tint of stitch ``s`` (``children``: how many stitches of its row each loop below gives)."""
    par = kp.parents[s]
    if len(par) == 2:
        return CHART_COLOURS["dec"]
    if len(par) == 1 and children.get(par[0], 0) == 2:
        return CHART_COLOURS["inc"]
    if short:
        return CHART_COLOURS["short"]
    if s in kp.crossing:
        return CHART_COLOURS[kp.crossing[s]]
    return CHART_COLOURS[kp.kind[s]]


@dataclass
class ChartRow:
    """One chart row: its label as the instructions say it ("CO", "3", "SR"), the side it is worked from, and its
    squares by column (0 = the rightmost column, stitch 1) → (symbol, stitch id, tint)."""

    label: str
    side: str  # "RS" or "WS"
    numbered: bool
    cells: dict[int, tuple[str, int, str]]
    #: the columns of the row's full width (a short row: of the row it is worked on), lo inclusive, hi exclusive
    span: tuple[int, int]
    short: bool = False
    #: first column → (width, "front"/"back") of each cable cross starting there
    crosses: dict[int, tuple[int, str]] = field(default_factory=dict)
    #: (lo, hi) columns of one texture repeat boxed in this row
    repeats: list[tuple[int, int]] = field(default_factory=list)


@dataclass
class Chart:
    """One part's chart: a square per stitch, row by row from the bottom, with its row numbers and legend."""

    run: int
    part: int
    closed: bool
    widest: int
    rows: list[ChartRow]
    #: symbol keys used, in legend order
    used: list[str]
    #: the textures boxed: name, repeat width (sts), height (rows)
    repeats: list[tuple[str, int, int]]

    @property
    def kind_of_row(self) -> str:
        return "round" if self.closed else "row"


def _cable_words() -> dict[str, str]:
    try:
        from .hand_pattern import ABBREVIATIONS
    except ImportError:  # pragma: no cover — the abbreviations live with the text
        return {}
    return dict(ABBREVIATIONS)


def chart_of(kp: KnitPattern, run_id: int) -> Chart:
    """The chart of run ``run_id``: its rows (full and short, in working order, the first at the bottom) as squares
    by column, labelled as the instructions number them."""
    run = kp.runs[run_id]
    widest = max(r.count for r in run.full_rows)
    lab = kp.labels.labelling
    lean_of = {p: Lean(x.lean or Lean.EVEN).label for p, x in lab.patches.items()} if lab else {}
    part = run_id + 1
    cast_on = not any(src for src in run.starts.values())  # nothing worked on from a part below: a cast-on row
    rows: list[ChartRow] = []
    used: set[str] = set()
    n_full = 0
    short_turn = 0
    full_off, full_count = 0, run.full_rows[0].count
    textures: dict[int, tuple[str, int, int]] = {}
    if lab:
        for p in run.patches:
            name = lab.patches[p].texture if p in lab.patches else None
            if name and name != "stockinette":
                rows_of = texture_chart(name, lab.textures)
                w, h = len(rows_of[0]), len(rows_of)
                if w > 1 or h > 1:
                    textures[p] = (name, w, h)
    for k, row in enumerate(run.rows):
        children: dict[int, int] = {}
        for s in row.stitches:
            for x in kp.parents[s]:
                children[x] = children.get(x, 0) + 1
        if row.short is None:
            full_off, full_count = (widest - row.count) // 2, row.count
            if k == 0 and cast_on:
                label, side, numbered = "CO", "RS", False
            else:
                n_full += 1
                label, numbered = str(n_full), True
                side = "WS" if (not run.closed and n_full % 2 == 0) else "RS"
            start = full_off
        else:
            side = "WS" if short_turn % 2 == 1 else "RS"
            short_turn += 1
            label, numbered = "SR", False
            start = full_off + row.short[0]
        cr = ChartRow(label, side, numbered, {}, (full_off, full_off + full_count), short=row.short is not None)
        seen_inc: set[int] = set()
        i = 0
        while i < len(row.stitches):
            s = row.stitches[i]
            col = start + i
            tint = stitch_colour(kp, s, children, short=row.short is not None)
            par = kp.parents[s]
            if s in kp.crossing and len(par) != 2:
                n = kp.cross_width.get(s, 1)
                sym = f"C{n}{'F' if kp.crossing[s] == 'front' else 'B'}"
                cr.crosses[col] = (n, kp.crossing[s])
                for j in range(n):
                    if i + j < len(row.stitches):
                        sj = row.stitches[i + j]
                        cr.cells[col + j] = (sym, sj, stitch_colour(kp, sj, children, row.short is not None))
                used.add(sym)
                i += n
                continue
            kind = kp.kind[s]
            if len(par) == 2:
                left = lean_of.get(kp.stitch_patch[s]) == "left"
                sym = ("ssk" if left else "k2tog") if kind == "k" else ("ssp" if left else "p2tog")
            elif len(par) == 1 and children.get(par[0], 0) == 2:
                sym = "kfb" if kind == "k" else "pfb"
                seen_inc.add(par[0])
            else:
                sym = kind
            cr.cells[col] = (sym, s, tint)
            used.add(sym)
            i += 1
        if row.short is None and textures:
            pos = 0
            for p, n in row.segments:
                if p in textures and n >= textures[p][1]:
                    a = full_off + pos
                    cr.repeats.append((a, a + textures[p][1]))
                pos += n
        rows.append(cr)
    if any(r.span != (0, widest) for r in rows if not r.short):
        used.add("none")
    if any(r.short for r in rows):
        used.update({"short", "held"})
    order = ["k", "p", "k2tog", "ssk", "p2tog", "ssp", "kfb", "pfb"]
    cables = sorted(u for u in used if u.startswith("C"))
    legend = [u for u in order if u in used] + cables + [u for u in ("short", "held", "none") if u in used]
    return Chart(run_id, part, run.closed, widest, rows, legend, sorted(set(textures.values())))


# --- drawing ---------------------------------------------------------------------------------------------------

def _symbol(fig: Figure, sym: str, x: float, y: float, c: float, tint: str) -> None:
    """One stitch's square: its tint, then its symbol in black."""
    fig.rect(x, y, c, c, fill=tint, stroke="#6b6b6b", width=0.35, stitch=True)
    _symbol_marks(fig, sym, x, y, c)


def _cross_stroke(fig: Figure, x_right: float, y: float, c: float, n: int, side: str) -> None:
    """The stroke over a cross of ``n`` squares whose first (rightmost) square is at ``x_right``: the stitches on
    top travel up to the left for a front cross, up to the right for a back cross."""
    left, right = x_right - (n - 1) * c, x_right + c
    a, b = (right, left) if side == "front" else (left, right)
    fig.line(a, y + c, b, y, stroke="#1b1b1b", width=c / 6, cross=True)


def legend_entries(ch: Chart) -> list[tuple[str, str]]:
    """(symbol key, words) for every symbol the chart uses."""
    words = _ROUND_WORDS if ch.closed else _WORDS
    cable = _cable_words()
    out = []
    for u in ch.used:
        if u in words:
            out.append((u, words[u]))
        elif u.startswith("C"):
            said = cable.get(u, "a cable cross")
            side = "green" if u.endswith("F") else "purple"
            out.append((u, f"{u} ({side}): {said}" + ("" if ch.closed else f"; from the wrong side {u}p")))
        elif u == "short":
            out.append((u, "yellow: a stitch of a short row (worked, then wrap and turn, w&t)"))
        elif u == "held":
            out.append((u, "not worked in this short row: the stitch waits on the needle"))
        elif u == "none":
            out.append((u, "no stitch: the part is narrower here than at its widest"))
    for name, w, h in ch.repeats:
        out.append(("repeat", f"red box: one repeat of {name} ({w} st{'s' if w > 1 else ''} wide, {h} "
                              f"{ch.kind_of_row}{'s' if h > 1 else ''} high), repeated across"))
    return out


def _legend(fig: Figure, ch: Chart, x0: float, y0: float, width: float, size: float) -> float:
    """The legend laid out in two columns from ``y0`` (top); returns the y below it."""
    entries = legend_entries(ch)
    sw = size * 1.6
    cols = 2 if width > 300 else 1
    colw = width / cols
    y = y0
    for k in range(0, len(entries), cols):
        line_h = 0.0
        for j, (sym, words) in enumerate(entries[k: k + cols]):
            x = x0 + j * colw
            if sym == "repeat":
                fig.rect(x, y, sw, sw, fill=None, stroke=REPEAT_COLOUR, width=1.2)
            elif sym == "held":
                fig.rect(x, y, sw, sw, fill=CHART_COLOURS["held"], stroke="#6b6b6b", width=0.35)
            elif sym == "none":
                fig.rect(x, y, sw, sw, fill=CHART_COLOURS["none"], stroke="#6b6b6b", width=0.35)
            elif sym == "short":
                fig.rect(x, y, sw, sw, fill=CHART_COLOURS["short"], stroke="#6b6b6b", width=0.35)
            elif sym.startswith("C"):
                n = int(sym[1])
                cw = sw * 2 / n * 1.0
                for i in range(n):
                    fig.rect(x + i * cw, y, cw, sw, fill="#ffffff", stroke="#6b6b6b", width=0.35)
                a, b = (x + n * cw, x) if sym.endswith("F") else (x, x + n * cw)
                fig.line(a, y + sw, b, y, width=sw / 8)
            else:
                # a legend square is not one of the chart's stitches: drawn as a path, not a stitch cell
                fig.rect(x, y, sw, sw, fill={"p": CHART_COLOURS["p"], "k": "#ffffff"}.get(
                    sym, CHART_COLOURS["dec"] if sym in _DECREASES else CHART_COLOURS["inc"]),
                    stroke="#6b6b6b", width=0.35)
                _symbol_marks(fig, sym, x, y, sw)
            tx = x + (2 * sw if sym.startswith("C") else sw) + 4
            lines = wrap_words(words, colw - (tx - x) - 6, size)
            for i, ln in enumerate(lines):
                fig.text(tx, y + size * 1.05 + i * size * 1.2, ln, size)
            line_h = max(line_h, sw, len(lines) * size * 1.2)
        y += line_h + size * 0.6
    return y


def _symbol_marks(fig: Figure, sym: str, x: float, y: float, c: float) -> None:
    m = c * 0.2
    if sym in ("p", "p2tog", "ssp", "pfb"):
        fig.circle(x + c / 2, y + c / 2, c * 0.12)
    if sym in ("k2tog", "p2tog"):
        fig.line(x + m, y + c - m, x + c - m, y + m, width=c * 0.09)
    elif sym in ("ssk", "ssp"):
        fig.line(x + m, y + m, x + c - m, y + c - m, width=c * 0.09)
    elif sym in ("kfb", "pfb"):
        fig.line(x + m, y + m, x + c / 2, y + c - m, width=c * 0.08)
        fig.line(x + c / 2, y + c - m, x + c - m, y + m, width=c * 0.08)


def legend_height(ch: Chart, width: float, size: float = 7.0) -> float:
    """How tall the legend is at ``width`` (for fitting a chart window on a page)."""
    probe = Figure(width, 10)
    return _legend(probe, ch, 0, 0, width, size)


def _row_range(ch: Chart, r0: int, r1: int) -> str:
    labels = [r.label for r in ch.rows[r0:r1] if r.numbered or r.label == "CO"]
    if not labels:
        return "short rows only"
    word = "Rnds" if ch.closed else "Rows"
    return f"{word} {labels[0]}–{labels[-1]}" if len(labels) > 1 else f"{word[:-1]} {labels[0]}"


def chart_figure(ch: Chart, cols: tuple[int, int] | None = None, rows: tuple[int, int] | None = None,
                 cell: float = 11.34, width: float | None = None, caption: str | None = None,
                 legend: bool = True, font: float = 7.0) -> Figure:
    """A window of the chart (columns ``cols`` = (lo, hi), 0 the rightmost; chart rows ``rows`` = (lo, hi), 0 the
    bottom) as a figure at least as wide as ``width`` (points): the caption wrapped to that width above, row
    numbers on both sides, stitch numbers along the bottom, the legend below. ``cell``: the square's side (points;
    11.34 pt = 4 mm)."""
    c0, c1 = cols or (0, ch.widest)
    r0, r1 = rows or (0, len(ch.rows))
    nc, nr = c1 - c0, r1 - r0
    num = max(text_width("SR", font), text_width(str(max(len(ch.rows), 1)), font)) + 6
    grid_w = nc * cell
    W = max(width or 0.0, grid_w + 2 * num)
    gx = num + (W - 2 * num - grid_w) / 2  # the grid centred
    caption = caption or (f"Part {ch.part}: {_row_range(ch, r0, r1)}, stitches {c0 + 1}–{c1} of {ch.widest}; "
                          f"each {ch.kind_of_row} read from right to left, from the bottom up")
    cap_lines = wrap_words(caption, W, font + 1, bold=True)
    top = (len(cap_lines)) * (font + 1) * 1.25 + 4
    gy = top
    grid_h = nr * cell
    bottom_numbers = font * 1.6
    leg_h = legend_height(ch, W, font) if legend else 0.0
    H = gy + grid_h + bottom_numbers + (leg_h + 6 if legend else 0) + 2
    fig = Figure(W, H, title=f"Chart of part {ch.part}")
    for i, ln in enumerate(cap_lines):
        fig.text(0, (font + 1) * (1 + i * 1.25), ln, font + 1, bold=True)

    def xcol(c: int) -> float:  # column c (0 = rightmost) → x of its left edge
        return gx + (c1 - 1 - c) * cell

    def yrow(r: int) -> float:  # chart row r (0 = bottom) → y of its top edge
        return gy + (r1 - 1 - r) * cell

    for r in range(r0, r1):
        row = ch.rows[r]
        y = yrow(r)
        lo, hi = row.span
        for c in range(c0, c1):
            if c in row.cells:
                sym, _, tint = row.cells[c]
                _symbol(fig, sym, xcol(c), y, cell, tint)
            elif lo <= c < hi:  # a short row's stitches that wait
                fig.rect(xcol(c), y, cell, cell, fill=CHART_COLOURS["held"], stroke="#b5b5b5", width=0.3)
            else:
                fig.rect(xcol(c), y, cell, cell, fill=CHART_COLOURS["none"], stroke="#6b6b6b", width=0.3)
        for c, (n, side) in row.crosses.items():
            if c0 <= c and c + n <= c1:
                _cross_stroke(fig, xcol(c), y, cell, n, side)
        # row number: right-side rows (and every round) at the right, wrong-side rows at the left
        if row.side == "RS":
            fig.text(gx + grid_w + 3, y + cell * 0.5 + font * 0.35, row.label, font)
        else:
            fig.text(gx - 3, y + cell * 0.5 + font * 0.35, row.label, font, anchor="end")
    # the repeat boxes: each row's repeat edges, closed at the bottom and top of each stretch
    for r in range(r0, r1):
        y = yrow(r)
        for a, b in ch.rows[r].repeats:
            a2, b2 = max(a, c0), min(b, c1)
            if a2 >= b2:
                continue
            xl, xr = xcol(b2 - 1), xcol(a2) + cell
            if b <= c1:
                fig.line(xl, y, xl, y + cell, stroke=REPEAT_COLOUR, width=1.3)
            if a >= c0:
                fig.line(xr, y, xr, y + cell, stroke=REPEAT_COLOUR, width=1.3)
            below = ch.rows[r - 1].repeats if r - 1 >= r0 else []
            above = ch.rows[r + 1].repeats if r + 1 < r1 else []
            if (a, b) not in below:
                fig.line(xl, y + cell, xr, y + cell, stroke=REPEAT_COLOUR, width=1.3)
            if (a, b) not in above:
                fig.line(xl, y, xr, y, stroke=REPEAT_COLOUR, width=1.3)
    # stitch numbers: stitch 1 at the right; every one where they fit, else 1, 5, 10, … and the window's ends
    every = 1 if text_width(str(ch.widest), font) + 1 < cell else 5
    ny = gy + grid_h + font * 1.2
    for c in range(c0, c1):
        n = c + 1
        if every == 1 or n % every == 0 or c in (c0, c1 - 1):
            fig.text(xcol(c) + cell / 2, ny, str(n), font, anchor="middle")
    if legend:
        _legend(fig, ch, 0, gy + grid_h + bottom_numbers + 6, W, font)
    return fig


def chart_windows(ch: Chart, max_cols: int, max_rows: int) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """The chart cut into windows of at most ``max_cols`` × ``max_rows`` squares, of near-equal sizes (not two full
    pages and a sliver), in reading order: from the bottom up, each band from right to left. A band's windows cover
    only the columns its rows use (no window of "no stitch" squares alone)."""
    def cuts(lo: int, hi: int, most: int) -> list[tuple[int, int]]:
        n = hi - lo
        k = max(1, -(-n // max(most, 1)))
        edges = [lo + round(i * n / k) for i in range(k + 1)]
        return [(edges[i], edges[i + 1]) for i in range(k)]

    out = []
    for r0, r1 in cuts(0, len(ch.rows), max_rows):
        band = ch.rows[r0:r1]
        lo = min(min(r.span[0], min(r.cells, default=r.span[0])) for r in band)
        hi = max(max(r.span[1], max(r.cells, default=r.span[1] - 1) + 1) for r in band)
        out += [(c, (r0, r1)) for c in cuts(lo, hi, max_cols)]
    return out


def chart_svg(kp: KnitPattern, run_id: int, cell: float = 10.0) -> str:
    """The chart of run ``run_id`` whole, with its numbers and legend, as SVG."""
    ch = chart_of(kp, run_id)
    return chart_figure(ch, cell=cell, width=max(420.0, ch.widest * cell + 60)).svg()
