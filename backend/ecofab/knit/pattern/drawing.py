"""A small vector figure (rectangles, lines, polygons, circles, text) drawn once and written two ways: as SVG for
the API and the page, and as a reportlab graphics ``Drawing`` for the PDF — so a chart or a schematic says the same
numbers, symbols and words in both. Coordinates in points, y downwards (as in SVG); the reportlab side flips them.
Text widths are measured with reportlab's Helvetica metrics, so a caption wrapped here fits in either."""

from __future__ import annotations

from dataclasses import dataclass, field
from xml.sax.saxutils import escape

from reportlab.graphics.shapes import Circle, Drawing, Line, Polygon, PolyLine, Rect, String
from reportlab.lib.colors import HexColor
from reportlab.pdfbase.pdfmetrics import stringWidth

__all__ = ["Figure", "text_width", "wrap_words"]

FONT, BOLD = "Helvetica", "Helvetica-Bold"


def text_width(text: str, size: float, bold: bool = False) -> float:
    """Width in points of ``text`` in Helvetica at ``size``."""
    return stringWidth(text, BOLD if bold else FONT, size)


def wrap_words(text: str, width: float, size: float, bold: bool = False) -> list[str]:
    """``text`` broken into lines no wider than ``width`` at whole words (a word wider than the line stays whole on
    its own line: a word is never split)."""
    lines: list[str] = []
    line = ""
    for word in text.split():
        trial = f"{line} {word}" if line else word
        if line and text_width(trial, size, bold) > width:
            lines.append(line)
            line = word
        else:
            line = trial
    if line:
        lines.append(line)
    return lines


@dataclass
class Figure:
    """Shapes in drawing order, on a canvas ``width`` × ``height`` points (y down)."""

    width: float
    height: float
    title: str = ""
    items: list[tuple] = field(default_factory=list)

    # --- shapes --------------------------------------------------------------------------------------------
    def rect(self, x: float, y: float, w: float, h: float, fill: str | None = None, stroke: str | None = "#555555",
             width: float = 0.4, stitch: bool = False) -> None:
        """A rectangle; ``stitch``: a chart's stitch cell (an SVG ``<rect>``; every other rectangle is a
        ``<path>``, so a reader counts a chart's stitches as its ``<rect>`` elements)."""
        self.items.append(("rect", x, y, w, h, fill, stroke, width, stitch))

    def line(self, x1: float, y1: float, x2: float, y2: float, stroke: str = "#1b1b1b", width: float = 0.6,
             dash: tuple[float, float] | None = None, cross: bool = False) -> None:
        """A line; ``cross``: a cable cross's stroke in a chart (an SVG ``<line>``; other lines are ``<path>``)."""
        self.items.append(("line", x1, y1, x2, y2, stroke, width, dash, cross))

    def poly(self, points: list[tuple[float, float]], fill: str | None = None, stroke: str | None = "#1b1b1b",
             width: float = 0.6, closed: bool = True) -> None:
        self.items.append(("poly", [(float(a), float(b)) for a, b in points], fill, stroke, width, closed))

    def circle(self, cx: float, cy: float, r: float, fill: str = "#1b1b1b") -> None:
        self.items.append(("circle", cx, cy, r, fill))

    def text(self, x: float, y: float, text: str, size: float = 8.0, anchor: str = "start", bold: bool = False,
             colour: str = "#1b1b1b") -> None:
        """``y`` is the baseline; ``anchor`` start, middle or end."""
        self.items.append(("text", x, y, text, size, anchor, bold, colour))

    def paragraph(self, x: float, y: float, text: str, width: float, size: float = 8.0, bold: bool = False,
                  leading: float | None = None) -> float:
        """``text`` wrapped to ``width`` with its first baseline at ``y``; returns the baseline after the last."""
        lead = leading or size * 1.25
        for line in wrap_words(text, width, size, bold):
            self.text(x, y, line, size, bold=bold)
            y += lead
        return y

    # --- output --------------------------------------------------------------------------------------------
    def svg(self) -> str:
        w, h = self.width, self.height
        out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w:.1f}" height="{h:.1f}" '
               f'viewBox="0 0 {w:.1f} {h:.1f}" font-family="Helvetica, Arial, sans-serif">']
        if self.title:
            out.append(f"<title>{escape(self.title)}</title>")
        out.append(f'<path d="M0 0h{w:.1f}v{h:.1f}h{-w:.1f}z" fill="#ffffff"/>')  # not a stitch: no <rect>
        for item in self.items:
            kind = item[0]
            if kind == "rect":
                _, x, y, rw, rh, fill, stroke, sw, stitch = item
                paint = f'fill="{fill or "none"}" stroke="{stroke or "none"}" stroke-width="{sw:g}"'
                if stitch:
                    out.append(f'<rect x="{x:.2f}" y="{y:.2f}" width="{rw:.2f}" height="{rh:.2f}" {paint}/>')
                else:
                    out.append(f'<path d="M{x:.2f} {y:.2f}h{rw:.2f}v{rh:.2f}h{-rw:.2f}z" {paint}/>')
            elif kind == "line":
                _, x1, y1, x2, y2, stroke, sw, dash, cross = item
                d = f' stroke-dasharray="{dash[0]:g} {dash[1]:g}"' if dash else ""
                if cross:
                    out.append(f'<line x1="{x1:.2f}" y1="{y1:.2f}" x2="{x2:.2f}" y2="{y2:.2f}" stroke="{stroke}" '
                               f'stroke-width="{sw:g}"{d}/>')
                else:
                    out.append(f'<path d="M{x1:.2f} {y1:.2f}L{x2:.2f} {y2:.2f}" stroke="{stroke}" '
                               f'stroke-width="{sw:g}" fill="none"{d}/>')
            elif kind == "poly":
                _, pts, fill, stroke, sw, closed = item
                tag = "polygon" if closed else "polyline"
                p = " ".join(f"{a:.2f},{b:.2f}" for a, b in pts)
                out.append(f'<{tag} points="{p}" fill="{fill or "none"}" stroke="{stroke or "none"}" '
                           f'stroke-width="{sw:g}" stroke-linejoin="round"/>')
            elif kind == "circle":
                _, cx, cy, r, fill = item
                out.append(f'<circle cx="{cx:.2f}" cy="{cy:.2f}" r="{r:.2f}" fill="{fill}"/>')
            elif kind == "text":
                _, x, y, text, size, anchor, bold, colour = item
                weight = ' font-weight="bold"' if bold else ""
                out.append(f'<text x="{x:.2f}" y="{y:.2f}" font-size="{size:g}" text-anchor="{anchor}" '
                           f'fill="{colour}"{weight}>{escape(text)}</text>')
        out.append("</svg>")
        return "\n".join(out) + "\n"

    def drawing(self, scale: float = 1.0) -> Drawing:
        """The figure as a reportlab ``Drawing`` (a flowable), ``scale`` times its size."""
        h = self.height
        d = Drawing(self.width * scale, self.height * scale)

        def fy(y: float) -> float:
            return (h - y) * scale

        def col(c: str | None):  # noqa: ANN202 — a reportlab colour or None
            return HexColor(c) if c else None

        for item in self.items:
            kind = item[0]
            if kind == "rect":
                _, x, y, rw, rh, fill, stroke, sw, _ = item
                d.add(Rect(x * scale, fy(y + rh), rw * scale, rh * scale, fillColor=col(fill), strokeColor=col(stroke),
                           strokeWidth=sw * scale))
            elif kind == "line":
                _, x1, y1, x2, y2, stroke, sw, dash, _ = item
                d.add(Line(x1 * scale, fy(y1), x2 * scale, fy(y2), strokeColor=col(stroke), strokeWidth=sw * scale,
                           strokeDashArray=[dash[0] * scale, dash[1] * scale] if dash else None))
            elif kind == "poly":
                _, pts, fill, stroke, sw, closed = item
                flat = [v for a, b in pts for v in (a * scale, fy(b))]
                if closed:
                    d.add(Polygon(flat, fillColor=col(fill), strokeColor=col(stroke), strokeWidth=sw * scale,
                                  strokeLineJoin=1))
                else:
                    d.add(PolyLine(flat, strokeColor=col(stroke), strokeWidth=sw * scale, strokeLineJoin=1))
            elif kind == "circle":
                _, cx, cy, r, fill = item
                d.add(Circle(cx * scale, fy(cy), r * scale, fillColor=col(fill), strokeColor=None))
            elif kind == "text":
                _, x, y, text, size, anchor, bold, colour = item
                d.add(String(x * scale, fy(y), text, fontName=BOLD if bold else FONT, fontSize=size * scale,
                             textAnchor=anchor, fillColor=col(colour)))
        return d
