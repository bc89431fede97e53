"""The pattern as a document a knitter can print or publish (reportlab platypus): every page headed with the
pattern's name and "page n of m"; the first page a picture of the shape and the schematic (one per size); then the
materials, gauge, finished measurements, abbreviations, the pieces row by row and the finishing; then the charts,
each split into windows a page holds at a readable square (at least 4 mm), every window numbered on its sides and
along its bottom, its legend with it, kept together so a chart never lands alone at the foot of a page.

Paragraphs break only between words (reportlab's wrapping; no hyphenation), so no word is split across lines or
pages."""

from __future__ import annotations

import io
import math
import re
from collections.abc import Sequence
from typing import Any
from xml.sax.saxutils import escape

import numpy as np
from reportlab.lib.colors import HexColor
from reportlab.lib.pagesizes import A4
from reportlab.lib.styles import ParagraphStyle
from reportlab.lib.units import mm
from reportlab.pdfgen import canvas
from reportlab.platypus import CondPageBreak, KeepTogether, Paragraph, SimpleDocTemplate, Spacer

from ..tolerances import LENGTH_MIN
from .charts import chart_figure, chart_of, chart_windows, legend_height
from .drawing import Figure
from .hand_pattern import HandPattern
from .schematic import piece_outlines, schematic_figure, seam_letter_list
from .stitches import KnitPattern

__all__ = ["CHART_CELL_PT", "FRAME_HEIGHT", "FRAME_WIDTH", "chart_window_figures", "face_parts", "pattern_pdf"]

#: a chart square's side: 4 mm, the smallest a knitter reads comfortably off a printed page
CHART_CELL_PT = 4 * mm
_MARGIN = 15 * mm
_HEADER = 12 * mm

_BODY = ParagraphStyle("body", fontName="Helvetica", fontSize=9.5, leading=12.5, spaceAfter=2)
_ROW = ParagraphStyle("row", parent=_BODY, leftIndent=14, firstLineIndent=-14, spaceAfter=1.5)
_H1 = ParagraphStyle("h1", fontName="Helvetica-Bold", fontSize=18, leading=22, spaceAfter=6)
_H2 = ParagraphStyle("h2", fontName="Helvetica-Bold", fontSize=12.5, leading=16, spaceBefore=10, spaceAfter=4,
                     keepWithNext=True, textColor=HexColor("#1b4f8a"))
_H3 = ParagraphStyle("h3", fontName="Helvetica-Bold", fontSize=10.5, leading=13, spaceBefore=6, spaceAfter=3,
                     keepWithNext=True)
_CAPTION = ParagraphStyle("caption", parent=_BODY, fontSize=8.5, leading=11, textColor=HexColor("#333333"))

_SECTION_ORDER = ("materials", "gauge", "measurements", "abbreviations", "notes", "piece", "finishing")


class _NumberedCanvas(canvas.Canvas):
    """A canvas that holds its pages until the end, so each can say "page n of m" and carry the pattern's name."""

    title_text = "Knit pattern"

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._pages: list[dict[str, Any]] = []

    def showPage(self) -> None:  # noqa: N802 — reportlab's name
        self._pages.append(dict(self.__dict__))
        self._startPage()

    def save(self) -> None:
        total = len(self._pages)
        for n, state in enumerate(self._pages, 1):
            self.__dict__.update(state)
            self._header(n, total)
            super().showPage()
        super().save()

    def _header(self, n: int, total: int) -> None:
        w, h = A4
        y = h - _MARGIN + 2
        self.setFont("Helvetica-Bold", 9)
        self.setFillColor(HexColor("#1b1b1b"))
        self.drawString(_MARGIN, y, self.title_text)
        self.setFont("Helvetica", 9)
        self.drawRightString(w - _MARGIN, y, f"page {n} of {total}")
        self.setStrokeColor(HexColor("#9a9a9a"))
        self.setLineWidth(0.5)
        self.line(_MARGIN, y - 4, w - _MARGIN, y - 4)


def _para(text: str, style: ParagraphStyle) -> Paragraph:
    return Paragraph(escape(text), style)


def _row_para(line: str) -> Paragraph:
    """An instruction row with its label in bold ("Rnd 3:", "Row 2 (WS):", "Short row (RS, sts 1–9):")."""
    m = re.match(r"^(\s*(?:Rnds?|Rows?|Short row|Seam|Set-up|Next)[^:]{0,40}:)(.*)$", line)
    if m:
        return Paragraph(f"<b>{escape(m.group(1).strip())}</b>{escape(m.group(2))}", _ROW)
    return _para(line.strip(), _ROW)


def _sections(hand: HandPattern) -> list[tuple[str, str, list[str]]]:
    """(kind, heading, lines) of the pattern: ``hand.sections`` when they are structured (``Section``), else read
    off ``hand.text`` (a heading is a line in capitals or a "Part n" line)."""
    secs = getattr(hand, "sections", None)
    if secs and all(hasattr(s, "heading") and hasattr(s, "lines") for s in secs):
        return [(getattr(s, "kind", "notes"), s.heading, list(s.lines)) for s in secs]
    out: list[tuple[str, str, list[str]]] = []
    lines = hand.text.splitlines()[1:]  # the first line is the title
    kind, heading, body = "notes", "", list[str]()
    for raw in lines:
        line = raw.rstrip()
        if not line.strip():
            continue
        stripped = line.strip()
        is_head = (stripped.isupper() and len(stripped) < 40) or (stripped.startswith("Part ") and not
                                                                  raw.startswith(" "))
        if is_head:
            if heading or body:
                out.append((kind, heading, body))
            low = stripped.lower()
            kind = ("piece" if low.startswith(("piece", "part")) else "finishing" if "finish" in low
                    else low if low in _SECTION_ORDER else "notes")
            heading, body = stripped.title() if stripped.isupper() else stripped, []
        else:
            body.append(line)
    if heading or body:
        out.append((kind, heading, body))
    return out


def _title(hand: HandPattern, title: str | None) -> str:
    if title:
        return title
    first = hand.text.splitlines()[0].strip() if hand.text.strip() else ""
    return first or "Knit pattern"


def _abbreviations(hand: HandPattern) -> list[str]:
    """The abbreviations the text uses, each with its meaning (when the pattern's sections carry none)."""
    from .hand_pattern import ABBREVIATIONS

    words = set(re.findall(r"[A-Za-z0-9&]+", hand.text))
    return [f"{k}: {v}" for k, v in ABBREVIATIONS.items() if k in words]


def _measurements(kps: Sequence[KnitPattern], names: Sequence[str] | None, letters: list[list[str]]) -> list[str]:
    """Finished measurements from the schematic (each part's widths and height), every size on one line."""
    outs = [piece_outlines(kp, lt) for kp, lt in zip(kps, letters, strict=True)]
    lines = []
    for k, pc in enumerate(outs[0]):
        def each(get: Any, pieces: list = outs, k: int = k) -> str:  # noqa: ANN401
            vals = [get(p[k]) for p in pieces if k < len(p)]
            return vals[0] if len(vals) == 1 else f"{vals[0]} ({', '.join(vals[1:])})"
        kind = "around" if pc.closed else "wide"
        lines.append(f"Part {pc.part}: {each(lambda p: f'{p.bottom.cm:.1f}')} cm {kind} at the first row, "
                     f"{each(lambda p: f'{p.top.cm:.1f}')} cm at the last, "
                     f"{each(lambda p: f'{p.height.cm:.1f}')} cm long "
                     f"({each(lambda p: f'{p.bottom.cm / 2.54:.1f}')} in, {each(lambda p: f'{p.top.cm / 2.54:.1f}')} "
                     f"in, {each(lambda p: f'{p.height.cm / 2.54:.1f}')} in).")
    if names and len(names) > 1:
        lines.insert(0, f"Sizes {names[0]} ({', '.join(names[1:])}): figures for the larger sizes in parentheses.")
    return lines


# --- the picture of the shape ------------------------------------------------------------------------------

def _surface_figure(surface: tuple[Any, Any], width: float, height: float,
                    face_colour: Sequence[str] | None = None) -> Figure:
    """The surface seen from the front, a little from above and turned (a fixed oblique view), faces painted
    back to front, shaded by how much they face the light."""
    V = np.asarray(surface[0], dtype=float)
    F = np.asarray(surface[1], dtype=int)
    a, e = math.radians(-35), math.radians(22)
    x = V[:, 0] * math.cos(a) - V[:, 1] * math.sin(a)
    yd = V[:, 0] * math.sin(a) + V[:, 1] * math.cos(a)
    # looking along +yd and down by e: the screen's up is (sin e, cos e) in (yd, z), the depth (cos e, −sin e)
    sx, sy = x, yd * math.sin(e) + V[:, 2] * math.cos(e)
    depth = yd * math.cos(e) - V[:, 2] * math.sin(e)
    P = np.column_stack([sx, sy])
    lo, hi = P.min(axis=0), P.max(axis=0)
    s = min((width - 10) / max(hi[0] - lo[0], LENGTH_MIN), (height - 10) / max(hi[1] - lo[1], LENGTH_MIN))
    fig = Figure(width, height, title="The shape")
    off = np.array([(width - (hi[0] - lo[0]) * s) / 2, (height - (hi[1] - lo[1]) * s) / 2])
    order = np.argsort(depth[F].mean(axis=1))[::-1]  # far faces first
    light = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    for f in order:
        idx = F[f]
        q = V[idx]
        n = np.cross(q[1] - q[0], q[2] - q[0])
        n = n / (np.linalg.norm(n) or 1.0)
        shade = 0.45 + 0.55 * abs(float(n @ light))
        base = HexColor(face_colour[f]) if face_colour is not None else HexColor("#9fb8d6")
        r, g, b = (min(1.0, c * shade) for c in (base.red, base.green, base.blue))
        pts = [((P[i, 0] - lo[0]) * s + off[0], height - ((P[i, 1] - lo[1]) * s + off[1])) for i in idx]
        fig.poly(pts, fill=f"#{int(r * 255):02x}{int(g * 255):02x}{int(b * 255):02x}", stroke="#3a4a5c", width=0.15)
    return fig


def face_parts(kp: KnitPattern, patch_of_face: Sequence[int]) -> list[int]:
    """Per face of the layout's quads (``patch_of_face``: each quad's patch), the part (run id) that knits it —
    the ``face_part`` of :func:`pattern_pdf` (a patch in several parts takes its first)."""
    first: dict[int, int] = {}
    for run in kp.runs:
        for p in run.patches:
            first.setdefault(int(p), run.id)
    return [first.get(int(p), 0) for p in patch_of_face]


_PART_COLOURS = ("#9fb8d6", "#e3b58c", "#a8d5ae", "#d9a7c7", "#e6d38a", "#b7b0e0", "#9fd3d0", "#e0a3a3")


def _rings_figure(kp: KnitPattern, width: float, height: float) -> Figure:
    """The knitted parts seen a little from above, from the stitch graph alone: each round a ring of its stitches'
    circumference (count ÷ stitches per cm), each flat part a sheet; a part worked on from others sits on them
    (a flat one as a lid), the others side by side."""
    g = kp.gauge
    spc, rpc = g.stitches_per_cm, g.rows_per_cm
    tilt = 0.32  # how flat a ring looks from a little above
    place: dict[int, tuple[float, float]] = {}  # run → (centre x cm, base y cm)
    tops: dict[int, float] = {}
    radius: dict[int, float] = {}
    next_x = 0.0
    shapes: list[tuple[int, str, Any]] = []
    for run in kp.runs:
        full = run.full_rows
        srcs = sorted({r for src in run.starts.values() if src for r in src})
        r_max = max(r.count for r in full) / spc / (2 * math.pi if run.closed else 2)
        if srcs:
            cx = float(np.mean([place[r][0] for r in srcs]))
            base = max(tops[r] for r in srcs)
        else:
            cx = next_x + r_max
            base = 0.0
            next_x = cx + r_max + 4.0
        place[run.id] = (cx, base)
        radius[run.id] = r_max
        if run.closed:
            rings = []
            step = max(1, len(full) // 24)
            for k in list(range(0, len(full), step)) + [len(full) - 1]:
                rings.append((full[k].count / spc / (2 * math.pi), base + k / rpc))
            shapes.append((run.id, "tube", rings))
            tops[run.id] = base + len(full) / rpc
        elif srcs:  # a lid over the part below
            shapes.append((run.id, "lid", (full[0].count / spc, len(full) / rpc, base)))
            tops[run.id] = base
        else:
            shapes.append((run.id, "sheet", (max(r.count for r in full) / spc, len(full) / rpc, base)))
            tops[run.id] = base + len(full) / rpc
    xs = [place[r][0] - radius[r] for r in place] + [place[r][0] + radius[r] for r in place]
    ys = [0.0] + list(tops.values()) + [place[r][1] for r in place]
    lo_x, hi_x = min(xs), max(xs)
    lo_y, hi_y = min(ys) - max(radius.values()) * tilt, max(ys) + max(radius.values()) * tilt
    s = min((width - 10) / max(hi_x - lo_x, LENGTH_MIN), (height - 10) / max(hi_y - lo_y, LENGTH_MIN))
    ox = (width - (hi_x - lo_x) * s) / 2

    def pt(x: float, y: float) -> tuple[float, float]:
        return ox + (x - lo_x) * s, height - 5 - (y - lo_y) * s

    fig = Figure(width, height, title="The shape")
    for run_id, kind, data in shapes:
        cx = place[run_id][0]
        colour = _PART_COLOURS[run_id % len(_PART_COLOURS)]
        if kind == "tube":
            left = [pt(cx - r, y) for r, y in data]
            right = [pt(cx + r, y) for r, y in data]
            r0, y0 = data[0]
            r1, y1 = data[-1]
            under = [pt(cx + r0 * math.cos(t), y0 + r0 * tilt * math.sin(t)) for t in np.linspace(0, -math.pi, 25)]
            over = [pt(cx + r1 * math.cos(t), y1 + r1 * tilt * math.sin(t)) for t in np.linspace(math.pi, 0, 25)]
            fig.poly(under + left[1:] + over + list(reversed(right))[:-1], fill=colour, stroke=None)
            for r, y in data:  # each ring: its far half faint, its near half drawn
                far = [pt(cx + r * math.cos(t), y + r * tilt * math.sin(t)) for t in np.linspace(0, math.pi, 25)]
                near = [pt(cx + r * math.cos(t), y + r * tilt * math.sin(t))
                        for t in np.linspace(math.pi, 2 * math.pi, 25)]
                fig.poly(far, stroke="#7d8a99", width=0.3, closed=False)
                fig.poly(near, stroke="#2b3a4a", width=0.5, closed=False)
            fig.poly(left, stroke="#1b1b1b", width=0.8, closed=False)
            fig.poly(right, stroke="#1b1b1b", width=0.8, closed=False)
        elif kind == "lid":
            w, d, base = data
            pts = [pt(cx - w / 2, base - d * tilt / 2), pt(cx + w / 2, base - d * tilt / 2),
                   pt(cx + w / 2, base + d * tilt / 2), pt(cx - w / 2, base + d * tilt / 2)]
            fig.poly(pts, fill=colour, stroke="#1b1b1b", width=0.8)
        else:
            w, h, base = data
            fig.poly([pt(cx - w / 2, base), pt(cx + w / 2, base), pt(cx + w / 2, base + h), pt(cx - w / 2, base + h)],
                     fill=colour, stroke="#1b1b1b", width=0.8)
        label_x, label_y = pt(cx, place[run_id][1] + (tops[run_id] - place[run_id][1]) / 2)
        fig.text(label_x, label_y, f"part {run_id + 1}", 8, anchor="middle", bold=True)
    return fig


# --- the document ----------------------------------------------------------------------------------------------

def _drawing_flowable(fig: Figure, max_w: float, max_h: float) -> Any:  # noqa: ANN401 — a reportlab Drawing
    s = min(1.0, max_w / fig.width, max_h / fig.height)
    d = fig.drawing(s)
    d.hAlign = "CENTER"
    return d


def chart_window_figures(kp: KnitPattern, frame_w: float, frame_h: float,
                         size_name: str | None = None) -> list[tuple[Figure, float]]:
    """Every part's chart cut into windows a page of ``frame_w`` × ``frame_h`` points holds whole at squares of at
    least :data:`CHART_CELL_PT` (a small chart: up to 6 mm), each with its caption (wrapped to the width), numbers and
    legend: (figure, square side) in reading order."""
    out = []
    font = 7.0
    num_w = 2 * 22.0
    for run in kp.runs:
        ch = chart_of(kp, run.id)
        cell = CHART_CELL_PT
        max_cols = max(8, int((frame_w - num_w) // cell))
        leg = legend_height(ch, frame_w, font)
        caption_h = 3 * 8 * 1.25 + 6
        room = frame_h - caption_h - leg - 2 * font - 30
        windows = chart_windows(ch, max_cols, max(6, int(room // cell)))
        if len(windows) == 1:  # a small chart may use larger squares
            cols, rows = windows[0]
            cell = max(CHART_CELL_PT, min(6 * mm, (frame_w - num_w) / max(cols[1] - cols[0], 1),
                                          room / max(rows[1] - rows[0], 1)))
        for k, (cols, rows) in enumerate(windows):
            word = "rounds" if ch.closed else "rows"
            where = (f" (chart {k + 1} of {len(windows)}: {word} from the bottom, stitches from the right)"
                     if len(windows) > 1 else "")
            size = f", size {size_name}" if size_name else ""
            labels = [r.label for r in ch.rows[rows[0]: rows[1]] if r.numbered or r.label == "CO"]
            span = f"{labels[0]}–{labels[-1]}" if len(labels) > 1 else (labels[0] if labels else "short rows")
            caption = (f"Part {ch.part}{size}: {'Rnds' if ch.closed else 'Rows'} {span}, stitches "
                       f"{cols[0] + 1}–{cols[1]} of {ch.widest}{where}. Read each {ch.kind_of_row} from right to "
                       "left" + ("" if ch.closed else " on right-side rows (numbers at the right), from left to "
                                 "right on wrong-side rows (numbers at the left)") + ".")
            out.append((chart_figure(ch, cols, rows, cell=cell, width=frame_w, caption=caption, font=font), cell))
    return out


#: the page's frame (points) the PDF lays out in: A4 less the margins and the header
FRAME_WIDTH, FRAME_HEIGHT = A4[0] - 2 * _MARGIN - 12, A4[1] - 2 * _MARGIN - _HEADER - 12


def pattern_pdf(kp: KnitPattern, hand: HandPattern, sizes: Sequence[KnitPattern] | None = None,
                size_names: Sequence[str] | None = None, *, title: str | None = None,
                surface: tuple[Any, Any] | None = None, face_part: Sequence[int] | None = None) -> bytes:
    """The pattern as PDF bytes.

    Parameters
    ----------
    kp, hand
        The stitch graph and its instructions (for graded sizes: the first size's).
    sizes, size_names
        Graded sizes: one stitch graph per size (``kp`` among them or not) and their names; a schematic and charts
        for each.
    title
        The pattern's name on every page (default: the instructions' first line).
    surface
        ``(vertices (n, 3) cm, faces (m, 3 or 4))`` to picture the shape (the layout's quads); without it the
        picture is drawn from the stitch graph (rings of each round).
    face_part
        Per face of ``surface``, the part (run id) it is knit in, to colour the parts.
    """
    kps = list(sizes) if sizes else [kp]
    names = list(size_names) if size_names else None
    if names is not None and len(names) != len(kps):
        raise ValueError(f"{len(names)} size names for {len(kps)} sizes")
    name = _title(hand, title)
    buf = io.BytesIO()
    doc = SimpleDocTemplate(buf, pagesize=A4, leftMargin=_MARGIN, rightMargin=_MARGIN,
                            topMargin=_MARGIN + _HEADER, bottomMargin=_MARGIN, title=name, author="ecofab",
                            subject="Hand-knitting pattern")
    frame_w, frame_h = FRAME_WIDTH, FRAME_HEIGHT  # doc.width, doc.height less platypus' frame padding
    letters = [seam_letter_list(k, hand if k is kp else None) for k in kps]
    story: list[Any] = [_para(name, _H1)]
    g = kp.gauge
    story.append(_para(f"{len(kp.runs)} part{'s' if len(kp.runs) > 1 else ''} in "
                       f"{len({r.piece for r in kp.runs})} piece{'s' if len({r.piece for r in kp.runs}) > 1 else ''}"
                       f", at {g.stitches_per_10cm:g} sts and {g.rows_per_10cm:g} rows to 10 cm"
                       + (f"; sizes {', '.join(names)}" if names else "") + ".", _CAPTION))
    # first page: the shape, then the schematic(s)
    pic_h = min(230.0, frame_h * 0.33)
    if surface is not None:
        colours = ([_PART_COLOURS[p % len(_PART_COLOURS)] for p in face_part] if face_part is not None else None)
        pic = _surface_figure(surface, frame_w, pic_h, colours)
        pic_caption = "The shape, as the pieces make it up (each part its own colour)."
    else:
        pic = _rings_figure(kp, frame_w, pic_h)
        pic_caption = ("The parts as knitted, from the stitch counts: each round a ring of its circumference, "
                       "each part its own colour.")
    story += [_drawing_flowable(pic, frame_w, pic_h), _para(pic_caption, _CAPTION), Spacer(1, 6)]
    sch_caption = _para("Measurements in cm (inches); a part worked in the round is drawn flat, half its "
                        "circumference wide. Thick edges: cast on (blue) and bound off (red); red letters: the seams "
                        "named in the finishing (a dashed line: on the far side of the part drawn flat).", _CAPTION)

    def height(f: Any) -> float:  # noqa: ANN401 — a flowable
        return float(f.wrap(frame_w, frame_h)[1]) + f.getSpaceBefore() + f.getSpaceAfter()

    # the first schematic fits what page 1 has left under the picture (the page shows the shape and the schematic)
    first_heading = _para("Schematic" + (f", size {names[0]}" if names else ""), _H2)
    room = frame_h - sum(height(f) for f in story) - height(first_heading) - height(sch_caption) - 8
    for k, (kk, lt) in enumerate(zip(kps, letters, strict=True)):
        limit = room if k == 0 else frame_h - 60
        sch = schematic_figure(kk, width=frame_w, letters=lt, max_height=limit)  # the heading names the size
        block = [first_heading if k == 0 else _para(f"Schematic, size {names[k]}", _H2) if names else None,
                 _drawing_flowable(sch, frame_w, limit)]
        if k == 0:
            block.append(sch_caption)
        story.append(KeepTogether([b for b in block if b is not None]))
    # the text, in the order a pattern prints it
    sections = _sections(hand)
    kinds = {k for k, _, _ in sections}
    extra: list[tuple[str, str, list[str]]] = []
    if "measurements" not in kinds:
        extra.append(("measurements", "Finished measurements", _measurements(kps, names, letters)))
    if "abbreviations" not in kinds:
        abbr = _abbreviations(hand)
        if abbr:
            extra.append(("abbreviations", "Abbreviations", abbr))
    ordered = sorted(sections + extra, key=lambda s: _SECTION_ORDER.index(s[0]) if s[0] in _SECTION_ORDER else 4)
    last_kind = None
    for kind, heading, lines in ordered:
        if kind == "piece" and last_kind != "piece":
            story.append(CondPageBreak(120))
        head = [_para(heading, _H3 if kind == "piece" and heading.lower().startswith("part") else _H2)] \
            if heading else []
        body = [(_row_para(ln) if kind in ("piece", "finishing") else _para(ln.strip(), _BODY)) for ln in lines
                if ln.strip()]
        # a section's heading and its first lines stay together (never a heading alone at a page's foot)
        story.append(KeepTogether(head + body[:3]))
        story += body[3:]
        last_kind = kind
    # the charts
    # every window leaves room for the charts' heading (it goes with the first)
    charts = [fig for k, kk in enumerate(kps)
              for fig, _ in chart_window_figures(kk, frame_w, frame_h - 50, names[k] if names else None)]
    intro = [_para("Charts", _H2),
             _para("One square per stitch, read from the bottom up; stitch 1 is the first worked on the right "
                   "side, at the right. Row numbers follow the instructions.", _CAPTION)]
    for k, fig in enumerate(charts):
        # the charts' heading goes with the first chart (never alone at a page's foot), each chart whole on a page
        story.append(KeepTogether((intro if k == 0 else []) + [_drawing_flowable(fig, frame_w, frame_h),
                                                                Spacer(1, 8)]))

    canvas_class = type("_Canvas", (_NumberedCanvas,), {"title_text": name})
    doc.build(story, canvasmaker=canvas_class)
    return buf.getvalue()
