"""The schematic of a pattern: each part (a run of the stitch graph) drawn flat, as a knitter lays the finished
piece on a table, with its measurements in cm and inches. Widths come from the stitch counts and the gauge (stitches
÷ stitches per cm; a part worked in the round is drawn flattened, half its circumference wide, and its width said
"around"), heights from the rows (rows ÷ rows per cm); the outline follows every row's width, so the shaping shows,
and short rows raise the edge where they are worked. The cast-on and bind-off edges are drawn thick and named
(or where a part continues from or into another, which), seams lettered as the instructions letter them.

1 in = 2.54 cm exactly (the international inch, 1959)."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..tolerances import DRAWING_EXTENT_MIN, ROW_SHARE_BELOW_ONE
from .drawing import Figure, text_width, wrap_words
from .stitches import KnitPattern

if TYPE_CHECKING:
    from .hand_pattern import HandPattern

__all__ = ["PieceOutline", "piece_outlines", "schematic_figure", "schematic_svg", "seam_letter_list",
           "with_inches"]

CM_PER_INCH = 2.54
#: room (pt) at the left of a drawn part: a seam's letter at its left edge
_LEFT = 14.0
#: how far (pt) a seam bracket on a tube's far layer sits off the edge (a near one: 4 pt), so their letters clear
_BEHIND = 17.0
#: samples across a row for the outline's top edge (short rows, a tube's two layers)
_SAMPLES = 96


def with_inches(cm: float) -> str:
    """``62.3 cm (24½ in)``-style: cm to one decimal, inches to the nearest quarter as pattern books give them."""
    inches = round(cm / CM_PER_INCH * 4) / 4
    whole, frac = int(inches), inches - int(inches)
    q = {0.25: "¼", 0.5: "½", 0.75: "¾"}.get(round(frac, 2), "")
    said = f"{whole}{q}" if whole or not q else q
    return f"{cm:.1f} cm ({said} in)"


@dataclass
class Edge:
    """A measured line of the schematic: what it says and the stitch or row count it comes from."""

    count: int
    cm: float
    unit: str  # "sts" or "rows"
    around: bool = False

    def words(self) -> str:
        return f"{self.count} {self.unit} = {with_inches(self.cm)}{' around' if self.around else ''}"


@dataclass
class PieceOutline:
    """One part drawn flat: the outline (cm, x across centred on 0, y up from the first row), its measured edges
    and what its bottom and top edges are."""

    run: int
    part: int
    piece: int
    closed: bool
    outline: list[tuple[float, float]]
    bottom: Edge
    top: Edge
    widest: Edge
    height: Edge
    #: the tallest point, with short rows (cm); equals height.cm without them
    tallest_cm: float
    short_rows: int
    bottom_is: str
    top_is: str
    #: (letter, edge "first row"/"last row"/"row ends", x from, x to (cm), behind: on the far layer of a tube)
    seams: list[tuple[str, str, float, float, bool]] = field(default_factory=list)

    @property
    def drawn_width_cm(self) -> float:
        return max(abs(x) for x, _ in self.outline) * 2


def seam_letter_list(kp: KnitPattern, hand: HandPattern | None = None) -> list[str]:
    """A letter per seam of ``kp.seams``, as the instructions letter them (``hand.seam_letters``, or
    ``hand_pattern.seam_letters(kp)``: letter → what it names); A, B, C, … in the seams' order when the text does
    not letter every seam."""
    letters: dict[str, str] = {}
    if hand is not None:
        letters = hand.seam_letters
    else:
        try:
            from .hand_pattern import seam_letters

            letters = seam_letters(kp)
        except Exception:  # noqa: BLE001 — the text's letters are a nicety; the fallback letters every seam
            letters = {}
    # letter → what it names ("Seam: …", "Marker: …"): the seams' letters, in kp.seams order
    named = [k for k, v in letters.items() if v.lower().startswith("seam")]
    if len(named) == len(kp.seams):
        return named
    return [_nth_letter(k) for k in range(len(kp.seams))]


def _nth_letter(k: int) -> str:
    s = ""
    k += 1
    while k:
        k, r = divmod(k - 1, 26)
        s = chr(65 + r) + s
    return s


def _edge_words(kp: KnitPattern, run_id: int) -> tuple[str, str]:
    """What the part's bottom and top edges are: cast on / picked up from a part; bound off / into a part / held /
    gathered."""
    run = kp.runs[run_id]
    srcs = sorted({r + 1 for src in run.starts.values() if src for r in src})
    cast = any(src is None for src in run.starts.values())
    if srcs and cast:
        bottom = f"from part{'s' if len(srcs) > 1 else ''} {', '.join(map(str, srcs))} and cast on"
    elif srcs:
        bottom = f"from part{'s' if len(srcs) > 1 else ''} {', '.join(map(str, srcs))}"
    else:
        bottom = "cast on"
    last = run.full_rows[-1]
    going = set()
    for other in kp.runs:
        if other.id != run_id and any(src and run_id in src for src in other.starts.values()):
            going.add(other.id + 1)
    children: set[int] = set()
    last_ids = set(last.stitches)
    for par in kp.parents:
        for x in par:
            if x in last_ids:
                children.add(x)
    if going and len(children) < len(last_ids):
        top = f"bound off in part and into part{'s' if len(going) > 1 else ''} {', '.join(map(str, sorted(going)))}"
    elif going:
        top = f"into part{'s' if len(going) > 1 else ''} {', '.join(map(str, sorted(going)))}"
    elif run.closed and last.count <= 12:
        top = "gathered"
    else:
        top = "bound off"
    return bottom, top


def piece_outlines(kp: KnitPattern, letters: list[str] | None = None) -> list[PieceOutline]:
    """Every part's outline and measurements (see the module docstring)."""
    g = kp.gauge
    spc, rpc = g.stitches_per_cm, g.rows_per_cm
    letters = letters or seam_letter_list(kp)
    out = []
    u = (np.arange(_SAMPLES) + 0.5) / _SAMPLES
    for run in kp.runs:
        full = run.full_rows
        cov = np.zeros(_SAMPLES)
        right, left = [], []
        n_full = 0
        width_now = full[0].count
        for row in run.rows:
            if row.short is None:
                width_now = row.count
                cov += 1
                n_full += 1
            else:
                lo, hi = row.short
                cov[(u >= lo / width_now) & (u < hi / width_now)] += 1
                continue
            w = width_now / spc
            f = w / 2 if run.closed else w
            edge_r, edge_l = _edges(cov, run.closed)
            y0 = 0.0 if n_full == 1 else None
            if y0 is not None:
                right.append((f / 2, 0.0))
                left.append((-f / 2, 0.0))
            right.append((f / 2, edge_r / rpc))
            left.append((-f / 2, edge_l / rpc))
        w_last = full[-1].count / spc
        f_last = w_last / 2 if run.closed else w_last
        xs = np.linspace(f_last / 2, -f_last / 2, 41)
        top = [(float(x), float(_height_at(cov, x, f_last, run.closed)) / rpc) for x in xs]
        outline = right + top[1:-1] + list(reversed(left))
        widest = max(full, key=lambda r: r.count).count
        bottom_is, top_is = _edge_words(kp, run.id)
        piece = PieceOutline(
            run=run.id, part=run.id + 1, piece=run.piece, closed=run.closed, outline=outline,
            bottom=Edge(full[0].count, full[0].count / spc, "sts", run.closed),
            top=Edge(full[-1].count, full[-1].count / spc, "sts", run.closed),
            widest=Edge(widest, widest / spc, "sts", run.closed),
            height=Edge(len(full), len(full) / rpc, "rows"), tallest_cm=float(cov.max()) / rpc,
            short_rows=sum(r.short is not None for r in run.rows), bottom_is=bottom_is, top_is=top_is)
        out.append(piece)
    _place_seams(kp, out, letters)
    return out


def _edges(cov: np.ndarray, closed: bool) -> tuple[float, float]:
    """The rows worked so far at the right edge (stitch 1) and the left edge of the drawn part."""
    if not closed:
        return float(cov[0]), float(cov[-1])
    half = len(cov) // 2
    return float(max(cov[0], cov[-1])), float(max(cov[half - 1], cov[half]))


def _height_at(cov: np.ndarray, x: float, f: float, closed: bool) -> float:
    """Rows worked at drawn position ``x`` (a flat part's column; a flattened tube's taller layer there)."""
    t = min(max(0.5 - x / f, 0.0), 1.0) if f > 0 else 0.5
    n = len(cov)
    if not closed:
        return float(cov[min(int(t * n), n - 1)])
    front, back = t / 2, 1 - t / 2
    return float(max(cov[min(int(front * n), n - 1)], cov[min(int(back * n), n - 1)]))


def _x_of(u: float, f: float, closed: bool) -> tuple[float, bool]:
    """A position round/along a row (0 = stitch 1) → drawn x (cm) and whether it lies on the far layer."""
    if not closed:
        return f / 2 - u * f, False
    u = u % 1.0
    if u <= 0.5:
        return f / 2 - 2 * u * f, False
    return -f / 2 + (u - 0.5) * 2 * f, True


_ROW_ENDS = re.compile(r"row ends at the (right|left) edge[^)]*\)? of Part (\d+)", re.IGNORECASE)


def _row_end_sides(kp: KnitPattern) -> dict[tuple[str, int], str]:
    """(seam letter, part) → "right"/"left": which row ends a seam joins, as the instructions' finishing says."""
    try:
        from .hand_pattern import seam_letters

        said = seam_letters(kp)
    except Exception:  # noqa: BLE001 — without the text's words the schematic places row-end seams by order
        said = {}
    out: dict[tuple[str, int], str] = {}
    for letter, words in said.items():
        for side, part in _ROW_ENDS.findall(words):
            out[(letter, int(part))] = side.lower()
    return out


def _place_seams(kp: KnitPattern, pieces: list[PieceOutline], letters: list[str]) -> None:
    spc = kp.gauge.stitches_per_cm
    ends = _row_end_sides(kp) if kp.seams else {}
    row_end_count: dict[tuple[int, int], int] = {}
    for k, seam in enumerate(kp.seams):
        for join in seam["joins"]:
            patch, edge = join["patch"], join["edge"]
            runs = [r for r in kp.runs if patch in r.patches]
            if not runs:
                continue
            run = runs[-1] if edge == "last row" else runs[0]
            piece = pieces[run.id]
            row = run.full_rows[-1] if edge == "last row" else run.full_rows[0]
            f = row.count / spc / (2 if run.closed else 1)
            if edge == "row ends":
                # which end: as the instructions say it ("the row ends at the right edge (RS facing) of Part 2"),
                # else the first such seam of a part at its right edge (stitch 1), the next at its left
                n = row_end_count.get((run.id, patch), 0)
                row_end_count[(run.id, patch)] = n + 1
                # the seam guide's "end": "start" is the start of the right-side rows (stitch 1, drawn at the
                # right), "end" their end (the left)
                said = {"start": "right", "end": "left"}.get(join.get("end") or "") or ends.get((letters[k],
                                                                                                 run.id + 1))
                right = said == "right" if said else n % 2 == 0
                x = f / 2 if right else -f / 2
                piece.seams.append((letters[k], edge, x, x, False))
                continue
            pos = 0
            for p, cnt in row.segments:
                if p == patch:
                    a, back = _x_of(pos / row.count, f, run.closed)
                    b, _ = _x_of(min((pos + cnt) / row.count, 1.0 - ROW_SHARE_BELOW_ONE), f, run.closed)
                    piece.seams.append((letters[k], edge, a, b, back))
                    break
                pos += cnt


# --- drawing ---------------------------------------------------------------------------------------------------

def schematic_figure(kp: KnitPattern, width: float = 515.0, size_name: str | None = None,
                     letters: list[str] | None = None, max_height: float | None = None) -> Figure:
    """All parts of ``kp`` at one scale (the same cm for every part), side by side in rows of up to three, each with
    its measurements, in a figure ``width`` points wide (at most ``max_height`` tall: the scale shrinks to fit)."""
    pieces = piece_outlines(kp, letters)
    font = 7.0
    side_w = {p.run: _side_width(p, font) for p in pieces}
    title_h = 16.0 if size_name else 0.0
    tallest_cm = max(max(p.tallest_cm for p in pieces), DRAWING_EXTENT_MIN)

    def plan(per_row: int) -> tuple[float, list[list[PieceOutline]]]:
        """The scale (pt per cm) with ``per_row`` parts a row: the widest row fills the width, no part taller
        than 200 pt, and within ``max_height``."""
        rows = [pieces[i: i + per_row] for i in range(0, len(pieces), per_row)]
        sc = min((width - sum(side_w[p.run] + _LEFT + 10 for p in row))
                 / max(sum(p.drawn_width_cm for p in row), DRAWING_EXTENT_MIN) for row in rows)
        sc = max(0.5, min(sc, 200.0 / tallest_cm))
        if max_height is not None:
            while height_at(sc, rows) > max_height and sc > 0.5:
                sc *= 0.92
        return sc, rows

    def height_at(sc: float, rows: list[list[PieceOutline]]) -> float:
        return title_h + sum(_row_layout(row, sc, side_w, width, font)[1] for row in rows)

    # as many parts a row as keep them largest (one scale for all: the parts compare by eye)
    scale, rows = max((plan(k) for k in range(1, min(3, len(pieces)) + 1)), key=lambda x: (x[0], -len(x[1])))
    fig = Figure(width, height_at(scale, rows) + 2, title="Schematic" + (f", size {size_name}" if size_name else ""))
    if size_name:
        fig.text(0, 11, f"Size {size_name}", 10, bold=True)
    y = title_h
    for row in rows:
        slots, h, base_off = _row_layout(row, scale, side_w, width, font)
        for pc, (x0, sw) in zip(row, slots, strict=True):
            _draw_piece(fig, pc, x0, sw, y, y + base_off, scale, font)
        y += h
    return fig


def _side_width(pc: PieceOutline, font: float) -> float:
    """Room at the right of a drawn part for its height bar and words (and a seam letter on its right edge)."""
    words = [pc.height.words()] + ([_short_words(pc)] if pc.short_rows else [])
    return max(text_width(w, font) for w in words) + 14 + (12 if any(e == "row ends" for _, e, *_ in pc.seams) else 0)


def _short_words(pc: PieceOutline) -> str:
    return f"+ {pc.short_rows} short rows: {with_inches(pc.tallest_cm)} at the tallest"


def _texts(pc: PieceOutline) -> tuple[str, list[str]]:
    top = f"{pc.top_is}: {pc.top.words()}"
    bottom = [f"{pc.bottom_is}: {pc.bottom.words()}"]
    if pc.widest.count not in (pc.bottom.count, pc.top.count):
        bottom.append(f"widest: {pc.widest.words()}")
    return top, bottom


def _row_layout(row: list[PieceOutline], scale: float, side_w: dict[int, float], width: float,
                font: float) -> tuple[list[tuple[float, float]], float, float]:
    """The slots (x, width) of a row of parts, the row's height and where its first-row line (the base) is."""
    need = [p.drawn_width_cm * scale + side_w[p.run] + _LEFT + 10 for p in row]
    spare = max(0.0, width - sum(need)) / len(row)
    slots, x = [], 0.0
    for n in need:
        slots.append((x, n + spare))
        x += n + spare
    lead = font * 1.2
    top_lines = max(len(wrap_words(_texts(p)[0], sw - 6, font)) for p, (_, sw) in zip(row, slots, strict=True))
    bottom_lines = max(sum(len(wrap_words(t, sw - 6, font)) for t in _texts(p)[1])
                       for p, (_, sw) in zip(row, slots, strict=True))
    tallest = max(p.tallest_cm for p in row) * scale
    base = font + 6 + top_lines * lead + 30 + tallest
    below = max(_below_base(p, font) for p in row)
    return slots, base + 6 + below + bottom_lines * lead + 10, base


def _below_base(pc: PieceOutline, font: float) -> float:
    """Room under the first row's line for the letters of seams along it (before the bottom edge's words)."""
    first = [behind for _, edge, _, _, behind in pc.seams if edge == "first row"]
    if not first:
        return 0.0
    return (_BEHIND if any(first) else 4.0) + font + 5


def _draw_piece(fig: Figure, pc: PieceOutline, x0: float, sw: float, y_top: float, base_y: float, scale: float,
                font: float) -> None:
    """One part in its slot: heading, the top edge's words, the outline on the base line, seams, the bottom
    edge's words, the height bar."""
    lead = font * 1.2
    cx = x0 + _LEFT + pc.drawn_width_cm * scale / 2
    fig.text(x0 + 2, y_top + font + 2, f"Part {pc.part} ({'in the round, drawn flat' if pc.closed else 'flat'})",
             font + 1, bold=True)
    top_words, bottom_words = _texts(pc)
    ty = y_top + font + 4 + lead
    for ln in wrap_words(top_words, sw - 6, font):
        fig.text(x0 + 2, ty, ln, font)
        ty += lead

    def pt(x: float, y: float) -> tuple[float, float]:
        return cx + x * scale, base_y - y * scale

    pts = [pt(x, y) for x, y in pc.outline]
    fig.poly(pts, fill="#eef3f8", stroke="#1b1b1b", width=0.8)
    f0 = pc.bottom.cm / (2 if pc.closed else 1)
    # cast-on edge thick blue along the bottom; bound-off edge thick red along the top outline
    bx0, by = pt(-f0 / 2, 0)
    bx1, _ = pt(f0 / 2, 0)
    cast = pc.bottom_is.endswith("cast on")
    fig.line(bx0, by, bx1, by, stroke="#1b4f8a" if cast else "#1b1b1b", width=2.4 if cast else 0.8)
    if pc.top_is in ("bound off", "gathered") or pc.top_is.startswith("bound off"):
        right_n = pc.height.count + 1
        n_top = len(pc.outline) - 2 * right_n
        top_pts = [pts[right_n - 1]] + pts[right_n: right_n + max(n_top, 0)] + [pts[-right_n]]
        fig.poly(top_pts, fill=None, stroke="#8a1b1b", width=2.4, closed=False)
    ly = by + font * 1.5 + _below_base(pc, font)
    for t in bottom_words:
        for ln in wrap_words(t, sw - 6, font):
            fig.text(x0 + 2, ly, ln, font)
            ly += lead
    # the height: a bar at the right with its words
    hx = cx + pc.drawn_width_cm * scale / 2 + 6 + (12 if any(e == "row ends" for _, e, *_ in pc.seams) else 0)
    y_lo, y_hi = base_y, base_y - pc.height.cm * scale
    for a, b, c, d in ((hx, y_lo, hx, y_hi), (hx - 2, y_lo, hx + 2, y_lo), (hx - 2, y_hi, hx + 2, y_hi)):
        fig.line(a, b, c, d, stroke="#555555", width=0.5)
    fig.text(hx + 3, (y_lo + y_hi) / 2 + font * 0.35, pc.height.words(), font)
    if pc.short_rows:
        fig.text(hx + 3, (y_lo + y_hi) / 2 + font * 1.6, _short_words(pc), font)
    # seams: a bracket along the edge, its letter beside it (dashed: on the far layer of a tube)
    for letter, edge, a, b, behind in pc.seams:
        if edge == "row ends":
            x, _ = pt(a, 0)
            fig.line(x, base_y, x, base_y - pc.height.cm * scale, stroke="#c0392b", width=1.6, dash=(3, 2))
            fig.text(x + (7 if a > 0 else -7), base_y - pc.height.cm * scale * 0.75, letter, font + 3, bold=True,
                     anchor="middle", colour="#c0392b")
            continue
        y = 0.0 if edge == "first row" else pc.height.cm
        xa, ya = pt(a, y)
        xb, _ = pt(b, y)
        dy = (4 if not behind else _BEHIND) * (1 if edge == "first row" else -1)
        fig.line(min(xa, xb) + 1, ya + dy, max(xa, xb) - 1, ya + dy, stroke="#c0392b", width=1.4,
                 dash=(2, 1.5) if behind else None)
        fig.text((xa + xb) / 2, ya + dy + (font + 3 if dy > 0 else -2), letter, font + 3, bold=True,
                 anchor="middle", colour="#c0392b")


def schematic_svg(kp: KnitPattern, size_name: str | None = None, letters: list[str] | None = None) -> str:
    """The schematic as SVG (the API's ``schematic.svg``)."""
    return schematic_figure(kp, width=640.0, size_name=size_name, letters=letters).svg()
