"""Sewing instructions as a PDF (reportlab): supplies, one section per strip, the final size.

Dimensions are cut sizes (seam allowance included) in inches on the 1/8 inch a sewist measures: the printed plan
(:mod:`.printed`) cuts each strip on that grid and derives every later size from the printed ones, so they add up.
"""

from __future__ import annotations

import io
from collections.abc import Callable
from typing import TypedDict

from PIL import Image
from reportlab import rl_config
from reportlab.graphics.shapes import Drawing, Line, Rect, String
from reportlab.lib import colors
from reportlab.lib.pagesizes import letter
from reportlab.lib.styles import getSampleStyleSheet
from reportlab.lib.units import inch
from reportlab.platypus import Image as RLImage
from reportlab.platypus import PageBreak, Paragraph, SimpleDocTemplate, Spacer, Table, TableStyle

from .constants import NARROW_STRIP_IN
from .model import Scrap
from .printed import PrintedStrip, printed_plan
from .render import hex_colour, patchwork_png
from .session import PackingSession, PackingState, PlacedStrip
from .tolerances import LENGTH_EPS_IN, NONZERO_DIVISOR
from .units import grid_words, length, print_grid_in, seam_length

__all__ = ["InstructionStep", "Instructions", "Supply", "instruction_steps", "instructions_pdf", "piece_label"]


class Supply(TypedDict):
    """A piece to cut: which scrap, at what size (as a sewist's ruler reads it), for which step, its label."""

    scrap_id: str
    name: str
    cut_size: str
    #: "centre" or "step N"
    used_in: str
    label: str


class InstructionStep(TypedDict):
    """One strip's step: its side, title and lines, the finished size after it (inches), its pieces' scrap ids
    and labels in sewing order."""

    step: int
    side: str
    title: str
    lines: list[str]
    size_after: list[float]
    pieces: list[str]
    labels: list[str]


class Instructions(TypedDict):
    """The sewing instructions as data: what the PDF prints and the app previews."""

    summary: list[str]
    supplies: list[Supply]
    steps: list[InstructionStep]
    finished: list[str]
    #: the unit the lengths are written in ("in" or "cm")
    units: str

# image streams go into the PDF as binary: reportlab's default ASCII85 text form is a quarter larger and, without its
# C accelerator (not in the wheels), encoded in pure Python — 17 of a 27-second build of 110 pictures
rl_config.useA85 = 0

_SIDE_WORDS = {"left": "left", "right": "right", "top": "top", "bottom": "bottom"}


#: pictures are embedded at this resolution at their printed size: a sewist's printer needs no more, and a photo
#: page at 24 px per inch of the quilt encoded losslessly was 1.4 MB (a 21-strip design: 22 pages, 30 MB, 116 s)
PRINT_DPI = 150
#: 75: the finished-top page added a twenty-first picture and took a 20-strip design with photos past 2 MB at 82
JPEG_QUALITY = 75
#: the patchwork pictures' largest printed size (inches) and their resolution cap (pixels per inch of the quilt)
PICTURE_W_IN, PICTURE_H_IN = 6.5, 5.5
PICTURE_MAX_PX_PER_IN = 24.0


def _jpeg_flowable(img: Image.Image, max_w: float, max_h: float) -> RLImage:
    """``img`` fitted into ``max_w`` × ``max_h`` points, resampled to PRINT_DPI at that size, as an embedded JPEG
    (reportlab copies JPEG bytes into the PDF as they are, where a PNG is decoded and deflated again)."""
    scale = min(max_w / img.width, max_h / img.height)
    w_pt, h_pt = img.width * scale, img.height * scale
    px = (max(1, round(w_pt / 72 * PRINT_DPI)), max(1, round(h_pt / 72 * PRINT_DPI)))
    if px[0] < img.width:
        img = img.resize(px, Image.Resampling.LANCZOS)
    buf = io.BytesIO()
    img.convert("RGB").save(buf, format="JPEG", quality=JPEG_QUALITY, optimize=True)
    buf.seek(0)
    return RLImage(buf, width=w_pt, height=h_pt)


def _shrunk_photos(image_for: Callable[[Scrap], Image.Image | None] | None,
                   px_per_in: float) -> Callable[[Scrap], Image.Image | None] | None:
    """``image_for`` read once per scrap and reduced to what ``px_per_in`` draws of it: every page of a design
    shows most of its scraps again, and a full photo crop was decoded and resized for each of them."""
    if image_for is None:
        return None
    memo: dict[str, Image.Image | None] = {}

    def shrunk(scrap: Scrap) -> Image.Image | None:
        if scrap.id not in memo:
            photo = image_for(scrap)
            if photo is not None:
                photo = photo.convert("RGB")
                # 2×: headroom for the resize; at least the supplies table's 96 px swatch
                side = max(96, round(2 * px_per_in * max(scrap.width_in, scrap.height_in)))
                photo.thumbnail((side, side), Image.Resampling.LANCZOS)
            memo[scrap.id] = photo
        return memo[scrap.id]

    return shrunk


def piece_label(step: int, k: int) -> str:
    """The label a piece has in the cut list, its step's lines and its strip diagram.

    Parameters
    ----------
    step : int
        The strip's step, 0-based.
    k : int
        The piece's place in sewing order, 0-based.

    Returns
    -------
    str
        The step's number and the piece's letter: "3b" for step 3's second piece.
    """
    letters = "abcdefghijklmnopqrstuvwxyz"
    return f"{step + 1}{letters[k] if k < len(letters) else f'-{k + 1}'}"


def _swatch(scrap: Scrap, image_for: Callable[[Scrap], Image.Image | None] | None) -> RLImage:
    photo = image_for(scrap) if image_for else None
    img = photo.convert("RGB") if photo is not None else Image.new("RGB", (32, 32), hex_colour(scrap.dominant_rgb))
    img.thumbnail((96, 96))
    return _jpeg_flowable(img, 0.5 * inch, 0.5 * inch)


def _overhang_in(strip: PlacedStrip, printed: PrintedStrip, sa: float) -> float:
    """What comes off the end of the sewn strip to bring it to the printed side (finished lengths, inches)."""
    return max(0.0, sum(p.along_in - 2 * sa for p in strip.pieces) - printed.side_in)


def _strip_diagram(strip: PlacedStrip, printed: PrintedStrip, known: dict[str, Scrap], sa: float, units: str,
                   max_width: float = 6.5 * inch) -> Drawing:
    """The strip before trimming: each piece at its size with its label, the red dashed line it is cut along
    (the part below is kept), and the dashed end line where the overhang comes off."""
    total = sum(p.along_in for p in strip.pieces)
    tallest = max(p.across_in for p in strip.pieces)
    k = min(max_width / max(total, NONZERO_DIVISOR), 1.6 * inch / max(tallest, NONZERO_DIVISOR))
    base = 14.0  # room under the pieces for the caption, descenders included
    d = Drawing(total * k + 4, tallest * k + base + 4)
    x = 2.0
    for n, p in enumerate(strip.pieces):
        s = known.get(p.scrap_id)
        rgb = s.dominant_rgb if s else (0.8, 0.8, 0.8)
        d.add(Rect(x, base, p.along_in * k, p.across_in * k, fillColor=colors.HexColor(hex_colour(rgb)),
                   strokeColor=colors.white))
        # the label in black or white, whichever reads on the fabric's colour (relative luminance)
        light = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2] > 0.5
        d.add(String(x + p.along_in * k / 2, base + min(p.across_in, printed.cut_width_in) * k / 2 - 4,
                     piece_label(strip.step, n), fontSize=9, textAnchor="middle",
                     fillColor=colors.black if light else colors.white))
        x += p.along_in * k
    cut = base + printed.cut_width_in * k
    d.add(Line(2, cut, x, cut, strokeColor=colors.red, strokeDashArray=[4, 3], strokeWidth=1.2))
    overhang = _overhang_in(strip, printed, sa)
    if overhang > LENGTH_EPS_IN:
        end = x - overhang * k
        d.add(Line(end, base, end, cut, strokeColor=colors.red, strokeDashArray=[4, 3], strokeWidth=1.2))
    tail = "; cut off the end beyond the upright dashed line" if overhang >= 1 / 16 else ""
    d.add(String(2, 3, f"Keep the part below the red dashed line ({length(printed.cut_width_in, units)} wide) and "
                       f"trim off what is above it{tail}.", fontSize=8))
    return d


def _state_after(session: PackingSession, step: int) -> PackingState:
    return next(s for s in session.states[: session.cursor + 1] if s.step == step + 1)


def _known_scraps(session: PackingSession) -> dict[str, Scrap]:
    known: dict[str, Scrap] = {s.id: s for s in session.scraps}
    for st in session.states[: session.cursor + 1]:
        known.update({s.id: s for s in st.inventory})
    return known


def instruction_steps(session: PackingSession, units: str | None = None) -> Instructions:
    """The instructions for the session's current state as data: what the PDF prints and the app previews.

    Sizes are written as a sewist measures them; a piece has one label (:func:`piece_label`) in the cut list, its
    step's lines and its strip diagram.

    Parameters
    ----------
    session : PackingSession
    units : {"in", "cm"} or None
        How lengths are written (None: the session's own).

    Returns
    -------
    Instructions
        The summary, the supplies (each piece to cut), the steps (each with its lines, finished size after it in
        inches, its pieces and labels), the finishing lines, and the units.
    """
    state = session.state
    sa = session.settings.seam_allowance_in
    u = units or session.settings.units
    half_grid = print_grid_in(u) / 2  # under it a length reads 0 on the ruler: no "trim 0" line

    def ruler(value_in: float) -> str:  # a size as the unit's ruler reads it
        return length(value_in, u)

    known = _known_scraps(session)
    m = session.metrics()
    plan = printed_plan(session, u)
    width, height = plan.size_in
    summary = [f"{session.settings.strategy.replace('-', ' ').title()} block, {m['strips']} strips. "
               f"Finished size {ruler(width)} × {ruler(height)} "
               f"({ruler(width + 2 * sa)} × {ruler(height + 2 * sa)} with its outer seam allowance).",
               f"Reused {m['reused_pct']:.1f}% of your scraps, wasted {m['wasted_pct']:.1f}%, "
               f"{m['unused_pct']:.1f}% left over for another project.",
               "You will need: a sewing machine or needle, thread, scissors or a rotary cutter and mat, "
               "a ruler, an iron and ironing board, pins or clips. Sew every seam with a "
               f"{seam_length(sa, u)} seam allowance and press seams open. Every size is to the {grid_words(u)} "
               "of your ruler and follows from the ones before it: cut, sew and trim to the printed sizes."]
    supplies: list[Supply] = []
    first = session.states[0]
    if first.placed and plan.centre_cut_in:
        c = known[first.placed[0].scrap_id]
        supplies.append({"scrap_id": c.id, "name": c.name,
                         "cut_size": f"{ruler(plan.centre_cut_in[0])} × {ruler(plan.centre_cut_in[1])}",
                         "used_in": "centre", "label": "centre"})
    for strip, printed in zip(state.strips, plan.strips, strict=True):
        for k, p in enumerate(strip.pieces):
            s = known[p.scrap_id]
            supplies.append({"scrap_id": s.id, "name": s.name,
                             "cut_size": f"{ruler(p.along_in)} × {ruler(printed.cut_width_in)}",
                             "used_in": f"step {strip.step + 1}", "label": piece_label(strip.step, k)})
    steps: list[InstructionStep] = []
    for strip, printed in zip(state.strips, plan.strips, strict=True):
        strip_long = ruler(printed.side_in + 2 * sa)
        lines = [f"Cut each piece {ruler(printed.cut_width_in)} wide and sew them end to end, in this order; "
                 f"the strip is then trimmed to {strip_long} long:"]
        for k, p in enumerate(strip.pieces):
            s = known[p.scrap_id]
            trim = p.across_in - printed.cut_width_in
            how = f" — trim {ruler(trim)} off its side first" if trim >= half_grid else ""
            turn = " (turned 90°)" if p.rotated else ""
            lines.append(f"{piece_label(strip.step, k)}. {s.name}{turn}: {ruler(p.along_in)} × "
                         f"{ruler(printed.cut_width_in)}{how}")
        if printed.thickness_in < NARROW_STRIP_IN:
            lines.append(f"A narrow strip: {ruler(printed.thickness_in)} wide once sewn "
                         f"({ruler(printed.cut_width_in)} cut) — sew it slowly and press with care.")
        if _overhang_in(strip, printed, sa) >= half_grid:
            lines.append(f"Trim the end of the last piece so that the strip is {strip_long} long, as long as the "
                         "side it is sewn to.")
        kept = [known[i] for i in strip.leftover_ids if i in known]
        if kept:
            lines.append("Keep these cut-offs for later: " + "; ".join(
                f"{s.name} {ruler(s.width_in)} × {ruler(s.height_in)}" for s in kept) + ".")
        w_after, h_after = printed.size_after_in
        lines.append(f"Sew the strip to the {_SIDE_WORDS[strip.side]} side of the patchwork and press the seam. "
                     f"It now measures {ruler(w_after)} × {ruler(h_after)} finished "
                     f"({ruler(w_after + 2 * sa)} × {ruler(h_after + 2 * sa)} with its edges).")
        steps.append({"step": strip.step, "side": strip.side,
                      "title": f"Step {strip.step + 1}: a strip for the {_SIDE_WORDS[strip.side]} side",
                      "lines": lines, "size_after": [w_after, h_after],
                      "pieces": [p.scrap_id for p in strip.pieces],
                      "labels": [piece_label(strip.step, k) for k in range(len(strip.pieces))]})
    finished = []
    if plan.crop_in >= half_grid:
        finished.append(f"Trim {ruler(plan.crop_in)} off the left end of the first three strips, so that the "
                        "top half is as wide as the bottom half.")
    finished.append(f"Your patchwork measures {ruler(width + 2 * sa)} × {ruler(height + 2 * sa)} "
                    f"including the outer {seam_length(sa, u)} seam allowance ({ruler(width)} × "
                    f"{ruler(height)} once sewn into a project).")
    return {"summary": summary, "supplies": supplies, "steps": steps, "finished": finished, "units": u}


def instructions_pdf(session: PackingSession, *, title: str = "Scrap patchwork",
                     image_for: Callable[[Scrap], Image.Image | None] | None = None, units: str | None = None) -> bytes:
    """The sewing instructions for the session's current state as a PDF (one page per step).

    Parameters
    ----------
    session : PackingSession
    title : str
        The first page's title.
    image_for : callable or None
        A scrap's photo (a PIL image), drawn in place of its colour where given.
    units : {"in", "cm"} or None
        How lengths are printed (None: the session's own).

    Returns
    -------
    bytes
        The PDF file.
    """
    styles = getSampleStyleSheet()
    u = units or session.settings.units
    data = instruction_steps(session, u)
    plan = printed_plan(session, u)
    sa = session.settings.seam_allowance_in
    known = _known_scraps(session)
    final = session.state
    # the final patchwork is the largest picture: every step's is drawn at the scale that prints it at PRINT_DPI
    px_per_in = min(PICTURE_MAX_PX_PER_IN, PRINT_DPI * min(PICTURE_W_IN / max(final.width_in, NONZERO_DIVISOR),
                                                            PICTURE_H_IN / max(final.height_in, NONZERO_DIVISOR)))
    image_for = _shrunk_photos(image_for, px_per_in)  # the swatches of the supplies table read these too
    story = [Paragraph(title, styles["Title"])]
    for k, line in enumerate(data["summary"]):
        story += ([Spacer(1, 8)] if k == 2 else []) + [Paragraph(line, styles["Normal"])]
    story += [Spacer(1, 8), Paragraph("Supplies: pieces to cut", styles["Heading2"])]
    rows = [["", "piece", "fabric", "cut size", "used in"]]
    for row in data["supplies"]:
        rows.append([_swatch(known[row["scrap_id"]], image_for), row["label"], row["name"], row["cut_size"],
                     row["used_in"]])
    table = Table(rows, colWidths=[0.7 * inch, 0.6 * inch, 2.4 * inch, 1.4 * inch, 0.9 * inch], repeatRows=1)
    table.setStyle(TableStyle([("GRID", (0, 0), (-1, -1), 0.3, colors.grey), ("VALIGN", (0, 0), (-1, -1), "MIDDLE"),
                               ("BACKGROUND", (0, 0), (-1, 0), colors.whitesmoke)]))
    story += [table]
    strips = {x.step: x for x in session.state.strips}
    for step in data["steps"]:
        strip = strips[step["step"]]
        after = _state_after(session, strip.step)
        story += [PageBreak(), Paragraph(step["title"], styles["Heading1"])]
        story += [Paragraph(line, styles["Normal"]) for line in step["lines"]]
        picture = patchwork_png(after, known, px_per_in=px_per_in, image_for=image_for, highlight_step=strip.step)
        story += [Spacer(1, 8), _strip_diagram(strip, plan.strips[strip.step], known, sa, u), Spacer(1, 8),
                  _jpeg_flowable(picture, PICTURE_W_IN * inch, PICTURE_H_IN * inch)]
    story += [PageBreak(), Paragraph("Finished", styles["Heading1"])]
    story += [Paragraph(line, styles["Normal"]) for line in data["finished"]]
    if final.placed:  # the finished top, every strip in place
        top = patchwork_png(final, known, px_per_in=px_per_in, image_for=image_for)
        story += [Spacer(1, 8), _jpeg_flowable(top, PICTURE_W_IN * inch, PICTURE_H_IN * inch)]
    buf = io.BytesIO()
    SimpleDocTemplate(buf, pagesize=letter, title=title, author="ecofab ScrapPack",
                      leftMargin=0.75 * inch, rightMargin=0.75 * inch).build(story)
    return buf.getvalue()
