"""Reading scrap sets: folders of cropped scrap images at a known pixels-per-inch, or CSV size lists."""

from __future__ import annotations

import csv
import io
import json
import re
from collections.abc import Iterable
from pathlib import Path

import numpy as np
from PIL import Image

from .colours import dominant_colour
from .extract import largest_inscribed_rectangle
from .model import Scrap

__all__ = ["ScrapSetError", "load_image_folder", "parse_size_csv", "read_ppi", "scrap_from_image"]

IMAGE_SUFFIXES = {".png", ".jpg", ".jpeg"}
#: colours are measured on a thumbnail this many pixels on its longer side
COLOUR_SAMPLE_PX = 96
MAX_IMAGE_PIXELS = 60_000_000


class ScrapSetError(ValueError):
    """A scrap set cannot be read; the message says which file (and line) and what to fix."""

    def __init__(self, message: str, *, file: str | None = None, line: int | None = None) -> None:
        super().__init__(message)
        self.file, self.line = file, line


def _calibration_images(folder: Path) -> list[Path]:
    return sorted(p for p in folder.iterdir()
                  if p.stem.lower().endswith("_calib") and p.suffix.lower() in IMAGE_SUFFIXES)


def read_ppi(folder: Path) -> float | None:
    """The scale of a folder of scrap images.

    From ``scraps.json``, a README line, or a ``*_calib`` image (the crop of the 1-inch square, as the published
    segmenter writes it: its longer side is one inch).

    Parameters
    ----------
    folder : Path

    Returns
    -------
    float or None
        Pixels per inch; None when the folder says nothing.
    """
    meta = folder / "scraps.json"
    if meta.is_file():
        value = json.loads(meta.read_text()).get("pixels_per_inch")
        if value:
            return float(value)
    for name in ("README.md", "README"):
        readme = folder / name
        if readme.is_file():
            m = re.search(r"(\d+(?:\.\d+)?)\s*(?:pixels per inch|px/in|ppi)", readme.read_text(), re.I)
            if m:
                return float(m.group(1))
    calib = _calibration_images(folder)
    if calib:
        with Image.open(calib[0]) as img:
            return float(max(img.size))
    return None


def _colours(img: Image.Image) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    thumb = img.convert("RGBA")
    thumb.thumbnail((COLOUR_SAMPLE_PX, COLOUR_SAMPLE_PX))
    px = np.asarray(thumb, dtype=np.float64) / 255.0
    opaque = px[..., 3] > 0.5
    rgb = px[..., :3][opaque] if opaque.any() else px[..., :3].reshape(-1, 3)
    avg = tuple(float(c) for c in rgb.mean(axis=0))
    dom = tuple(float(c) for c in dominant_colour(rgb))
    return avg, dom  # type: ignore[return-value]


def scrap_from_image(data: bytes | Path, ppi: float, *, scrap_id: str, name: str) -> Scrap:
    """A scrap from an already-cropped rectangular image.

    Parameters
    ----------
    data : bytes or Path
        The image file or its path.
    ppi : float
        Its scale, pixels per inch.
    scrap_id, name : str

    Returns
    -------
    Scrap
        Its size in inches and its mean and dominant colours.
    """
    if ppi <= 0:
        raise ScrapSetError("pixels per inch must be positive", file=name)
    try:
        img = Image.open(io.BytesIO(data) if isinstance(data, bytes) else data)
        if img.width * img.height > MAX_IMAGE_PIXELS:
            raise ScrapSetError(f"{name}: {img.width}×{img.height} px is too large; scale it down", file=name)
        img.load()
    except ScrapSetError:
        raise
    except Exception:  # noqa: BLE001 — Pillow raises OSError, SyntaxError, ValueError … for a broken file
        # (its message names the in-memory buffer, "<_io.BytesIO object at 0x…>", which says nothing to a person)
        raise ScrapSetError(f"{name}: not a readable image; give a PNG or JPEG photo of the scrap", file=name) from None
    img = _usable_rectangle(img)  # type: ignore[assignment]
    avg, dom = _colours(img)
    return Scrap(id=scrap_id, name=name, width_in=round(img.width / ppi, 4), height_in=round(img.height / ppi, 4),
                 avg_rgb=avg, dominant_rgb=dom, image=name)


def _usable_rectangle(img: Image.Image) -> Image.Image:
    """An image cut to a polygon (transparent outside) gives its largest inscribed rectangle; an opaque
    rectangle is returned as it is. The few transparent pixels at the edge of a straight crop are tolerated."""
    if img.mode not in ("RGBA", "LA", "PA") and "transparency" not in img.info:
        return img
    alpha = np.asarray(img.convert("RGBA"))[..., 3] > 127
    if alpha.mean() > 0.99:
        return img
    scale = min(1.0, 400.0 / max(alpha.shape))
    small = alpha[:: max(1, round(1 / scale)), :: max(1, round(1 / scale))] if scale < 1 else alpha
    step = alpha.shape[0] / small.shape[0], alpha.shape[1] / small.shape[1]
    x, y, w, h = largest_inscribed_rectangle(small)
    if w == 0 or h == 0:
        raise ScrapSetError("the image is fully transparent")
    # inwards by one sample, so the crop holds no transparent pixel from the coarse grid
    box = (int((x + 1) * step[1]), int((y + 1) * step[0]), int((x + w - 1) * step[1]), int((y + h - 1) * step[0]))
    return img.crop(box)


def _natural(path: Path) -> tuple:
    return tuple(int(t) if t.isdigit() else t for t in re.split(r"(\d+)", path.stem)), path.suffix


def load_image_folder(folder: Path, ppi: float | None = None) -> list[Scrap]:
    """Every image in a folder as a scrap.

    Parameters
    ----------
    folder : Path
    ppi : float or None
        Pixels per inch (None: what :func:`read_ppi` finds).

    Returns
    -------
    list of Scrap

    Raises
    ------
    ScrapSetError
        No images, or no scale.
    """
    folder = Path(folder)
    skip = set(_calibration_images(folder))
    files = sorted((p for p in folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES and p not in skip), key=_natural)
    if not files:  # said before the scale is asked for: there is nothing to scale
        raise ScrapSetError(f"{folder}: no .png or .jpg scrap images found")
    ppi = ppi or read_ppi(folder)
    if ppi is None:
        raise ScrapSetError(f"{folder}: say its pixels per inch (--ppi, or scraps.json with pixels_per_inch)")
    return [scrap_from_image(p, ppi, scrap_id=f"s{i}", name=p.name) for i, p in enumerate(files)]


def _hex_colour(text: str, where: str, line: int) -> tuple[float, float, float]:
    m = re.fullmatch(r"#?([0-9a-fA-F]{6})", text.strip())
    if not m:
        raise ScrapSetError(f"{where} line {line}: colour {text!r} is not a hex colour like #c5132c", file=where,
                            line=line)
    h = m.group(1)
    return tuple(int(h[i:i + 2], 16) / 255.0 for i in (0, 2, 4))  # type: ignore[return-value]


def parse_size_csv(text: str | Iterable[str], where: str = "sizes.csv") -> list[Scrap]:
    """Scraps measured by hand: a CSV with columns ``name, width_in, height_in, colour`` (header required).

    Parameters
    ----------
    text : str or iterable of str
        The CSV, or its lines.
    where : str
        Its name, for messages.

    Returns
    -------
    list of Scrap
        Sizes in inches.

    Raises
    ------
    ScrapSetError
        Naming the line and what is wrong.
    """
    rows = csv.DictReader(io.StringIO(text) if isinstance(text, str) else text)
    try:
        scraps = _size_rows(rows, where)
    except csv.Error as exc:  # a stray carriage return, an unclosed quote
        raise ScrapSetError(f"{where} line {rows.line_num}: not CSV the way it is written ({exc}); save it again as "
                            "CSV", file=where, line=rows.line_num) from None
    if not scraps:
        raise ScrapSetError(f"{where}: no rows after the header", file=where)
    return scraps


def _size_rows(rows: csv.DictReader, where: str) -> list[Scrap]:
    from .scrap_set import MAX_SCRAPS

    need = {"name", "width_in", "height_in"}
    if rows.fieldnames is None or not need <= {f.strip().lower() for f in rows.fieldnames}:
        raise ScrapSetError(f"{where} line 1: the header must name the columns name, width_in, height_in "
                            "(and optionally colour)", file=where, line=1)
    scraps = []
    for i, raw in enumerate(rows):
        row = {k.strip().lower(): (v or "").strip() for k, v in raw.items() if isinstance(k, str)}
        line = i + 2
        if i >= MAX_SCRAPS:
            raise ScrapSetError(f"{where} line {line}: more than {MAX_SCRAPS} scraps; a set holds at most "
                                f"{MAX_SCRAPS}", file=where, line=line)
        try:
            w, h = float(row["width_in"]), float(row["height_in"])
        except ValueError:
            raise ScrapSetError(f"{where} line {line}: width_in and height_in must be numbers of inches",
                                file=where, line=line) from None
        if not (0 < w <= 200 and 0 < h <= 200):
            raise ScrapSetError(f"{where} line {line}: sizes must be between 0 and 200 inches", file=where, line=line)
        rgb = _hex_colour(row["colour"], where, line) if row.get("colour") else (0.5, 0.5, 0.5)
        scraps.append(Scrap(id=f"s{i}", name=row["name"] or f"scrap {i + 1}", width_in=w, height_in=h,
                            avg_rgb=rgb, dominant_rgb=rgb))
    return scraps
