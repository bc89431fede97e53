"""Photos made for the extraction tests: real fabric crops (tests/fixtures/scraps/fabscrap, FABSCRAP at 100 px/in)
resized to sizes we choose and laid on a background at a known scale, with a white calibration square, optionally
seen through a known homography (a phone held at a tilt). What the extraction must find is known by construction.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from PIL import Image

FABSCRAP = Path(__file__).resolve().parents[1] / "fixtures" / "scraps" / "fabscrap"


@dataclass(frozen=True)
class Placed:
    image: str  # a file in tests/fixtures/scraps/fabscrap
    x_in: float
    y_in: float
    width_in: float
    height_in: float
    #: shift the crop's colour so its mean is this RGB (a scrap close to the background), else as photographed
    mean_rgb: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class Photo:
    data: bytes
    ppi: float
    scraps: tuple[Placed, ...]
    #: full-resolution pixel -> tilted-photo pixel, or None for a square-on photo
    homography: np.ndarray | None = None


def fabric(name: str, w_px: int, h_px: int, mean_rgb: tuple[float, float, float] | None = None) -> np.ndarray:
    crop = np.asarray(Image.open(FABSCRAP / name).convert("RGB"), dtype=np.float32)
    mh, mw = (max(2, round(0.06 * n)) for n in crop.shape[:2])
    crop = crop[mh:-mh, mw:-mw]  # the cropped scans' own edges (pinked, or a sliver of the table) left out
    out = cv2.resize(crop, (w_px, h_px), interpolation=cv2.INTER_CUBIC)
    if mean_rgb is not None:
        out += np.asarray(mean_rgb, np.float32) - out.reshape(-1, 3).mean(axis=0)
    return out


def background(kind: str, w: int, h: int, rgb: tuple[float, float, float], rng: np.random.Generator) -> np.ndarray:
    img = np.empty((h, w, 3), np.float32)
    img[:] = rgb
    img += np.linspace(-5, 5, w, dtype=np.float32)[None, :, None]  # light falling off across the table
    if kind == "pattern":
        # a wood-grain table: wavy bands of ±10 levels every ~0.6 in at 120 px/in, and a finer grain
        yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
        bands = 10 * np.sin(2 * np.pi * (yy + 12 * np.sin(xx / 150.0)) / 70.0) + 4 * np.sin(yy / 3.1 + xx / 40.0)
        img += bands[..., None] * np.array([1.0, 0.8, 0.6], np.float32)
    elif kind != "plain":
        raise ValueError(kind)
    return img


def compose(scraps: list[Placed], *, ppi: float = 120.0, size_in: tuple[float, float] = (24.0, 18.0),
            kind: str = "plain", bg_rgb: tuple[float, float, float] = (58, 60, 64), square_in: float = 1.0,
            square_at_in: tuple[float, float] = (0.8, 0.8), seed: int = 0, homography: np.ndarray | None = None,
            out_px: tuple[int, int] | None = None) -> Photo:
    """A JPEG of ``scraps`` (positions and sizes in inches) on a ``kind`` background at ``ppi``; with a
    ``homography`` (layout pixels -> photo pixels) the flat layout is warped by it into an ``out_px`` (width,
    height) photo."""
    rng = np.random.default_rng(seed)
    W, H = round(size_in[0] * ppi), round(size_in[1] * ppi)
    # seen at a tilt, the photo shows table beyond the layout: the flat table is drawn with a margin around it
    m = round(4 * ppi) if homography is not None else 0
    img = background(kind, W + 2 * m, H + 2 * m, bg_rgb, rng)
    sx, sy = (round(v * ppi) + m for v in square_at_in)
    side = round(square_in * ppi)
    img[sy:sy + side, sx:sx + side] = 246
    for p in scraps:
        x, y, w, h = (round(v * ppi) for v in (p.x_in, p.y_in, p.width_in, p.height_in))
        img[m + y:m + y + h, m + x:m + x + w] = fabric(p.image, w, h, p.mean_rgb)
    if homography is not None:
        ow, oh = out_px or (W, H)
        shift = np.array([[1, 0, -m], [0, 1, -m], [0, 0, 1.0]])
        img = cv2.warpPerspective(img, homography @ shift, (ow, oh), flags=cv2.INTER_LINEAR,
                                  borderMode=cv2.BORDER_REPLICATE)
    img += 2.5 * rng.standard_normal(img.shape, dtype=np.float32)  # sensor noise, after the optics
    buf = io.BytesIO()
    Image.fromarray(np.clip(img, 0, 255).astype(np.uint8)).save(buf, format="JPEG", quality=90)
    return Photo(buf.getvalue(), ppi, tuple(scraps), homography)


def tilt(size_px: tuple[int, int], *, pitch_deg: float, yaw_deg: float = 0.0, f_px: float | None = None
         ) -> tuple[np.ndarray, tuple[int, int]]:
    """The homography of a camera turned ``pitch_deg`` about the photo's horizontal axis and ``yaw_deg`` about its
    vertical axis (a pinhole of focal length ``f_px``, a phone's ~0.8 × the longer side), scaled and shifted so the
    tilted photo fits a canvas of the same size: H = S · K · R · K⁻¹."""
    w, h = size_px
    f = f_px or 0.8 * max(w, h)
    K = np.array([[f, 0, w / 2], [0, f, h / 2], [0, 0, 1.0]])
    p, y = np.radians(pitch_deg), np.radians(yaw_deg)
    rx = np.array([[1, 0, 0], [0, np.cos(p), -np.sin(p)], [0, np.sin(p), np.cos(p)]])
    ry = np.array([[np.cos(y), 0, np.sin(y)], [0, 1, 0], [-np.sin(y), 0, np.cos(y)]])
    Hm = K @ rx @ ry @ np.linalg.inv(K)
    corners = cv2.perspectiveTransform(np.array([[[0, 0], [w, 0], [w, h], [0, h]]], np.float64), Hm)[0]
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    s = min(w / (hi[0] - lo[0]), h / (hi[1] - lo[1]))
    S = np.array([[s, 0, -s * lo[0]], [0, s, -s * lo[1]], [0, 0, 1.0]])
    return S @ Hm, (w, h)


#: four scraps laid out on a 24 × 18 in table; the third is given a colour close to the background's (its
#: weave and print kept), the case a quilter reported as silently missed
FOUR = [Placed("1.png", 4.0, 1.5, 5.0, 4.0), Placed("22.png", 12.0, 2.0, 4.5, 6.0),
        Placed("20.png", 3.0, 9.5, 6.0, 5.0), Placed("0.png", 13.5, 10.0, 7.0, 5.5)]
