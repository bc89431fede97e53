"""Drawings of a patchwork: SVG (vector, for the web app) and PNG (raster, for previews and the PDF)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from xml.sax.saxutils import escape

from PIL import Image, ImageDraw

from .model import PlacedPiece, Scrap
from .session import PackingState

__all__ = ["hex_colour", "patchwork_png", "patchwork_svg"]


def hex_colour(rgb: tuple[float, float, float]) -> str:
    """An sRGB colour as ``#rrggbb``.

    Parameters
    ----------
    rgb : tuple of 3 float
        sRGB, 0..1 (clipped).

    Returns
    -------
    str
    """
    return "#" + "".join(f"{max(0, min(255, round(c * 255))):02x}" for c in rgb)


def _origin(state: PackingState) -> tuple[float, float]:
    return state.bbox[0], state.bbox[1]


def patchwork_svg(state: PackingState, scraps: Mapping[str, Scrap], *, px_per_in: float = 20.0,
                  highlight_step: int | None = None) -> str:
    """The patchwork as SVG, one rectangle per piece in its fabric's dominant colour.

    Parameters
    ----------
    state : PackingState
    scraps : mapping of str to Scrap
        The scraps by id, for their colours.
    px_per_in : float
        The drawing's scale.
    highlight_step : int or None
        A step whose pieces are outlined.

    Returns
    -------
    str
        The SVG document.
    """
    x0, y0 = _origin(state)
    w, h = state.width_in * px_per_in, state.height_in * px_per_in
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w:.1f}" height="{h:.1f}" '
           f'viewBox="0 0 {w:.1f} {h:.1f}">']
    for p in state.placed:
        s = scraps.get(p.scrap_id)
        fill = hex_colour(s.dominant_rgb) if s else "#cccccc"
        stroke = ' stroke="#111" stroke-width="3"' if p.step == highlight_step else ' stroke="#fff" stroke-width="1"'
        title = escape(f"{s.name if s else p.scrap_id}: {p.width_in:.2f} × {p.height_in:.2f} in (step {p.step + 1})")
        out.append(f'<rect x="{(p.x_in - x0) * px_per_in:.2f}" y="{(p.y_in - y0) * px_per_in:.2f}" '
                   f'width="{p.width_in * px_per_in:.2f}" height="{p.height_in * px_per_in:.2f}" fill="{fill}"'
                   f'{stroke}><title>{title}</title></rect>')
    out.append("</svg>")
    return "".join(out)


def patchwork_png(state: PackingState, scraps: Mapping[str, Scrap], *, px_per_in: float = 20.0,
                  image_for: Callable[[Scrap], Image.Image | None] | None = None,
                  highlight_step: int | None = None) -> Image.Image:
    """The patchwork as an RGB image; fabric photos are used where ``image_for`` gives them.

    Parameters
    ----------
    state : PackingState
    scraps : mapping of str to Scrap
        The scraps by id, for their colours.
    px_per_in : float
        The picture's scale.
    image_for : callable or None
        A scrap's photo (a PIL image).
    highlight_step : int or None
        A step whose pieces are outlined.

    Returns
    -------
    PIL.Image.Image
    """
    x0, y0 = _origin(state)
    size = (max(1, round(state.width_in * px_per_in)), max(1, round(state.height_in * px_per_in)))
    img = Image.new("RGB", size, "white")
    draw = ImageDraw.Draw(img)
    for p in state.placed:
        box = _box(p, x0, y0, px_per_in)
        s = scraps.get(p.scrap_id)
        photo = image_for(s) if (s is not None and image_for is not None) else None
        if photo is not None:
            tile = photo.convert("RGB")
            if p.rotated:
                tile = tile.rotate(90, expand=True)
            img.paste(tile.resize((max(1, box[2] - box[0]), max(1, box[3] - box[1]))), box[:2])
        else:
            draw.rectangle(box, fill=hex_colour(s.dominant_rgb) if s else "#cccccc")
        draw.rectangle(box, outline="#111111" if p.step == highlight_step else "#ffffff",
                       width=3 if p.step == highlight_step else 1)
    return img


def _box(p: PlacedPiece, x0: float, y0: float, k: float) -> tuple[int, int, int, int]:
    return (round((p.x_in - x0) * k), round((p.y_in - y0) * k),
            round((p.x_in - x0 + p.width_in) * k) - 1, round((p.y_in - y0 + p.height_in) * k) - 1)
