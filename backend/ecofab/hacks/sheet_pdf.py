"""A build sheet as a PDF (reportlab platypus): the verdict, the parts list, the positions to set, the
connections to fix, then the numbered steps, each with its picture beside its text and never split across pages.
"""

from __future__ import annotations

import io
from xml.sax.saxutils import escape

from reportlab import rl_config
from reportlab.lib import colors
from reportlab.lib.pagesizes import A4
from reportlab.lib.styles import ParagraphStyle, getSampleStyleSheet
from reportlab.lib.units import mm
from reportlab.platypus import Image as RLImage
from reportlab.platypus import KeepTogether, Paragraph, SimpleDocTemplate, Spacer, Table, TableStyle

from .build_sheet import BuildSheet, Step, verdict_words
from .sheet_render import PICTURE_SIZE

__all__ = ["sheet_pdf"]

# image streams go in as binary (reportlab's ASCII85 default is a quarter larger and encoded in pure Python)
rl_config.useA85 = 0

#: a step's picture on paper (mm); the text takes the rest of the line
PICTURE_W_MM = 88.0
PICTURE_H_MM = PICTURE_W_MM * PICTURE_SIZE[1] / PICTURE_SIZE[0]
ORANGE = colors.HexColor("#EC7018")


def _text(s: str) -> str:
    """Plain text for a Paragraph: XML-escaped, and within the standard fonts' character set (WinAnsi: a
    character outside it would print as a black box)."""
    plain = s.replace("≈", "~").replace("→", "->").replace("≤", "<=").replace("≥", ">=").replace("−", "-")
    return escape(plain.encode("cp1252", errors="replace").decode("cp1252"))


def _styles() -> dict[str, ParagraphStyle]:
    base = getSampleStyleSheet()
    body = ParagraphStyle("body", parent=base["BodyText"], fontName="Helvetica", fontSize=9.5, leading=12.5)
    return {"title": ParagraphStyle("title", parent=base["Title"], fontSize=18, leading=22, alignment=0,
                                    spaceAfter=4),
            "h2": ParagraphStyle("h2", parent=base["Heading2"], fontSize=12.5, leading=15, spaceBefore=8,
                                 spaceAfter=4),
            "verdict": ParagraphStyle("verdict", parent=body, fontName="Helvetica-Bold", fontSize=12, leading=15),
            "body": body,
            "small": ParagraphStyle("small", parent=body, fontSize=8.5, leading=11, textColor=colors.HexColor("#444")),
            "step": ParagraphStyle("step", parent=body, fontName="Helvetica-Bold", fontSize=11, leading=14,
                                   spaceAfter=3),
            "bullet": ParagraphStyle("bullet", parent=body, leftIndent=10, bulletIndent=0, spaceBefore=2)}


def _listed(items: tuple[str, ...]) -> str:
    """"a", "a and b", "a, b and c"."""
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def _grams(g: float) -> str:
    return f"{g:,.0f} g" if g >= 100 else f"{g:.1f} g"


def _parts_table(sheet: BuildSheet, st: dict[str, ParagraphStyle]) -> Table:
    rows: list[list[object]] = [["Qty", "Part", "Called in the steps", "Each", "Total"]]
    for line in sheet.parts:
        rows.append([str(line.quantity), Paragraph(_text(line.name), st["body"]),
                     Paragraph(_text(", ".join(line.labels)), st["small"]), _grams(line.mass_each_g),
                     _grams(line.mass_g)])
    rows.append(["", Paragraph("<b>Total</b>", st["body"]), "", "", _grams(sheet.total_mass_g)])
    table = Table(rows, colWidths=[12 * mm, 62 * mm, 62 * mm, 20 * mm, 20 * mm], repeatRows=1)
    table.setStyle(TableStyle([
        ("FONT", (0, 0), (-1, 0), "Helvetica-Bold", 9), ("FONT", (0, 1), (-1, -1), "Helvetica", 9.5),
        ("LINEBELOW", (0, 0), (-1, 0), 0.6, colors.black), ("LINEABOVE", (0, -1), (-1, -1), 0.6, colors.black),
        ("ALIGN", (3, 0), (-1, -1), "RIGHT"), ("ALIGN", (0, 0), (0, -1), "CENTER"),
        ("VALIGN", (0, 0), (-1, -1), "TOP"), ("FONT", (-1, -1), (-1, -1), "Helvetica-Bold", 9.5)]))
    return table


def _step_block(step: Step, picture: bytes, st: dict[str, ParagraphStyle]) -> KeepTogether:
    text: list[object] = [Paragraph(f"Step {step.number}", st["step"]), Paragraph(_text(step.text), st["body"])]
    for p in step.positions:
        text.append(Paragraph("<b>Set:</b> " + _text(p.text) + ".", st["bullet"], bulletText="•"))
    for f in step.fixes:
        text.append(Paragraph(f"<font color='#C01818'><b>Fix:</b></font> {_text(f.text)}.", st["bullet"],
                              bulletText="•"))
    if step.line is not None:
        text.append(Spacer(1, 3))
        text.append(Paragraph(f"Program line {step.line}.", st["small"]))
    image = RLImage(io.BytesIO(picture), width=PICTURE_W_MM * mm, height=PICTURE_H_MM * mm)
    table = Table([[image, text]], colWidths=[(PICTURE_W_MM + 3) * mm, None])
    table.setStyle(TableStyle([("VALIGN", (0, 0), (-1, -1), "TOP"), ("LEFTPADDING", (0, 0), (-1, -1), 0),
                               ("BOX", (0, 0), (0, 0), 0.4, colors.HexColor("#BBBBBB")),
                               ("TOPPADDING", (0, 0), (-1, -1), 0), ("BOTTOMPADDING", (0, 0), (-1, -1), 0),
                               ("LEFTPADDING", (1, 0), (1, 0), 6)]))
    return KeepTogether([table, Spacer(1, 6 * mm)])


def sheet_pdf(sheet: BuildSheet, pictures: list[bytes]) -> bytes:
    """The build sheet as a PDF.

    Parameters
    ----------
    sheet : BuildSheet
    pictures : list of bytes
        One PNG per step (:func:`~.sheet_render.render_step_pictures`).

    Returns
    -------
    bytes
        The PDF file.
    """
    if len(pictures) != len(sheet.steps):
        raise ValueError(f"{len(sheet.steps)} steps need as many pictures, not {len(pictures)}")
    st = _styles()
    story: list[object] = [Paragraph(_text(f"Build sheet: {sheet.title}"), st["title"]),
                           Paragraph(_text(verdict_words(sheet.verdict)), st["verdict"])]
    if sheet.message:
        story.append(Paragraph(_text(sheet.message), st["small"]))
    where = []
    if sheet.environment:
        where.append("Starts from " + _listed(sheet.environment) + ".")
    if sheet.load is not None:
        where.append(f"Holds the {sheet.load[0]} ({_grams(sheet.load[1])}).")
    if sheet.scenery:
        where.append(f"Also in the pictures: {_listed(sheet.scenery)} (nothing connects to it).")
    if where:
        story += [Spacer(1, 4), Paragraph(_text(" ".join(where)), st["body"])]
    story += [Paragraph("Parts", st["h2"]), _parts_table(sheet, st)]
    if sheet.positions:
        story.append(Paragraph("Positions to set", st["h2"]))
        for s in sheet.steps:
            for p in s.positions:
                story.append(Paragraph(_text(f"{p.text[0].upper()}{p.text[1:]} (step {s.number})."), st["bullet"],
                                       bulletText="•"))
    story.append(Paragraph("Connections to fix", st["h2"]))
    if sheet.fixes:
        for f in sheet.fixes:
            story.append(Paragraph(_text(f"{f.text} (step {f.step})."), st["bullet"], bulletText="•"))
    else:
        story.append(Paragraph("None: every connection is left free to swing and settle.", st["body"]))
    story += [Paragraph("Steps", st["h2"]),
              Paragraph("In the pictures the part a step adds is <font color='#EC7018'><b>orange</b></font> and "
                        "the connection it makes is ringed in red; parts already in place are blue-grey, the "
                        "object held green, the fixed surroundings light grey. Left, right, top and front are as "
                        "seen in the pictures. Each step's picture shows the parts where they come to rest.",
                        st["small"]), Spacer(1, 4)]
    for step, picture in zip(sheet.steps, pictures, strict=True):
        story.append(_step_block(step, picture, st))
    if not sheet.steps:
        story.append(Paragraph("Nothing to assemble: the program connects no parts.", st["body"]))

    title = _text(sheet.title)

    def footer(canvas, doc) -> None:  # noqa: ANN001 — reportlab's page callback
        canvas.saveState()
        canvas.setFont("Helvetica", 8)
        canvas.setFillColor(colors.HexColor("#666666"))
        canvas.drawString(18 * mm, 10 * mm, f"{title}: build sheet")
        canvas.drawRightString(A4[0] - 18 * mm, 10 * mm, f"page {doc.page}")
        canvas.restoreState()

    buf = io.BytesIO()
    doc = SimpleDocTemplate(buf, pagesize=A4, leftMargin=18 * mm, rightMargin=18 * mm, topMargin=16 * mm,
                            bottomMargin=18 * mm, title=f"Build sheet: {sheet.title}", author="ecofab")
    doc.build(story, onFirstPage=footer, onLaterPages=footer)
    return buf.getvalue()
