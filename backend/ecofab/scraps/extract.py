"""Scraps from a photo (OpenCV): the 1-inch calibration square, each scrap's outline, its largest
axis-aligned inscribed rectangle in inches, a crop of that rectangle, and its colours.

The photo shows scraps laid flat on a contrasting background with a 1-inch paper square in the top-left
corner (seed section 5.4.1). Pixel coordinates refer to the full-resolution photo; sizes are inches.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from PIL import Image

from .colours import dominant_colour

__all__ = ["Calibration", "ExtractedScrap", "ExtractionError", "PhotoExtraction", "extract_photo",
           "largest_inscribed_rectangle", "scrap_from_polygon"]

#: segmentation runs on a copy this many pixels on its longer side
WORK_PX = 1200
MAX_PHOTO_PIXELS = 80_000_000


class ExtractionError(ValueError):
    """The photo cannot be used; the message says what to change when taking it again."""


@dataclass(frozen=True)
class Calibration:
    pixels_per_inch: float
    #: the square's corners, (4, 2) full-resolution pixels
    corners: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class ExtractedScrap:
    """One scrap: its outline, inscribed rectangle (pixels and inches) and colours."""

    polygon: tuple[tuple[float, float], ...]  # full-resolution pixels
    rect_px: tuple[int, int, int, int]  # x, y, width, height of the inscribed rectangle
    x_in: float
    y_in: float
    width_in: float
    height_in: float
    outline_area_in2: float
    avg_rgb: tuple[float, float, float]
    dominant_rgb: tuple[float, float, float]
    crop_png: bytes


@dataclass(frozen=True)
class PhotoExtraction:
    width_px: int
    height_px: int
    calibration: Calibration
    scraps: tuple[ExtractedScrap, ...]


def largest_inscribed_rectangle(mask: np.ndarray) -> tuple[int, int, int, int]:
    """Largest axis-aligned rectangle of True cells in a 2-D boolean mask: ``(x, y, width, height)``.

    The maximal-rectangle-in-histogram method, row by row: O(rows × cols).
    """
    mask = np.asanyarray(mask, dtype=bool)
    if mask.ndim != 2:
        raise ValueError(f"mask must be 2-D, got shape {mask.shape}")
    rows, cols = mask.shape
    heights = np.zeros(cols + 1, dtype=np.int64)  # a zero sentinel closes every run
    best = (0, 0, 0, 0, 0)  # area, x, y, w, h
    for r in range(rows):
        heights[:cols] = np.where(mask[r], heights[:cols] + 1, 0)
        stack: list[int] = []
        for c in range(cols + 1):
            h = heights[c]
            start = c
            while stack and heights[stack[-1]] >= h:
                top = stack.pop()
                height = heights[top]
                left = stack[-1] + 1 if stack else 0
                area = height * (c - left)
                if area > best[0]:
                    best = (int(area), left, r - int(height) + 1, c - left, int(height))
                start = left
            del start
            stack.append(c)
    return best[1], best[2], best[3], best[4]


def _decode(data: bytes) -> np.ndarray:
    try:
        img = Image.open(io.BytesIO(data))
        if img.width * img.height > MAX_PHOTO_PIXELS:
            raise ExtractionError(f"the photo is {img.width}×{img.height} px; send one under 80 megapixels")
        img = img.convert("RGB")  # type: ignore[assignment]
    except (OSError, Image.DecompressionBombError) as exc:
        raise ExtractionError(f"the file is not a readable photo ({exc}); send a JPEG or PNG") from None
    return np.asarray(img)


def _foreground(work: np.ndarray) -> np.ndarray:
    """Pixels that differ from the background colour (estimated from the photo's border), as uint8 0/255."""
    lab = cv2.cvtColor(work, cv2.COLOR_RGB2LAB).astype(np.float32)
    border = np.concatenate([lab[:4].reshape(-1, 3), lab[-4:].reshape(-1, 3), lab[:, :4].reshape(-1, 3),
                             lab[:, -4:].reshape(-1, 3)])
    background = np.median(border, axis=0)
    dist = np.linalg.norm(lab - background, axis=2)
    dist8 = np.clip(dist * (255.0 / max(dist.max(), 1e-6)), 0, 255).astype(np.uint8)
    dist8 = cv2.GaussianBlur(dist8, (5, 5), 0)
    _, fg = cv2.threshold(dist8, 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))
    fg = cv2.morphologyEx(fg, cv2.MORPH_OPEN, kernel)
    return cv2.morphologyEx(fg, cv2.MORPH_CLOSE, kernel, iterations=2)


def _find_square(contours: Sequence[np.ndarray], work: np.ndarray) -> int | None:
    """Index of the calibration square: square, solid, pale, in the top-left quarter."""
    h, w = work.shape[:2]
    hsv = cv2.cvtColor(work, cv2.COLOR_RGB2HSV)
    best, best_score = None, 0.0
    for i, c in enumerate(contours):
        (cx, cy), (rw, rh), _ = cv2.minAreaRect(c)
        if not (cx < w / 2 and cy < h / 2) or min(rw, rh) < 6:
            continue
        aspect = min(rw, rh) / max(rw, rh)
        fill = cv2.contourArea(c) / max(rw * rh, 1e-6)
        if aspect < 0.8 or fill < 0.85 or rw * rh > 0.05 * w * h:
            continue
        m = np.zeros((h, w), np.uint8)
        cv2.drawContours(m, [c], -1, 255, -1)
        sat, val = cv2.mean(hsv[..., 1], m)[0], cv2.mean(hsv[..., 2], m)[0]
        if sat > 70 or val < 150:  # white or pale paper
            continue
        score = aspect * fill * (1.0 - (cx + cy) / (w + h))  # nearer the top-left corner wins ties
        if score > best_score:
            best, best_score = i, score
    return best


def scrap_from_polygon(photo: np.ndarray, polygon: np.ndarray, ppi: float) -> ExtractedScrap:
    """A scrap from its outline ((n, 2) full-resolution pixels) in an RGB photo at ``ppi``."""
    poly = np.asanyarray(polygon, dtype=np.float64).reshape(-1, 2)
    if len(poly) < 3:
        raise ExtractionError("an outline needs at least 3 points")
    H, W = photo.shape[:2]
    poly = np.clip(poly, [0, 0], [W - 1, H - 1])
    x0, y0 = np.floor(poly.min(axis=0)).astype(int)
    x1, y1 = np.ceil(poly.max(axis=0)).astype(int) + 1
    # the inscribed rectangle is searched on a copy at most 400 px across: ±1/40 in on a 10 in scrap
    scale = min(1.0, 400.0 / max(x1 - x0, y1 - y0, 1))
    mw, mh = max(1, int((x1 - x0) * scale)), max(1, int((y1 - y0) * scale))
    mask = np.zeros((mh, mw), np.uint8)
    cv2.fillPoly(mask, [np.round((poly - [x0, y0]) * scale).astype(np.int32)], 1)
    rx, ry, rw, rh = largest_inscribed_rectangle(mask.astype(bool))
    if rw == 0 or rh == 0:
        raise ExtractionError("the outline encloses no area")
    # back to full resolution, shrunk inwards by a pixel of the work scale so no background is included
    fx0 = x0 + int(np.ceil(rx / scale)) + 1
    fy0 = y0 + int(np.ceil(ry / scale)) + 1
    fx1 = x0 + int(np.floor((rx + rw) / scale)) - 1
    fy1 = y0 + int(np.floor((ry + rh) / scale)) - 1
    fx1, fy1 = max(fx1, fx0 + 1), max(fy1, fy0 + 1)
    crop = photo[fy0:fy1, fx0:fx1]
    small = cv2.resize(crop, (min(96, crop.shape[1]), min(96, crop.shape[0])), interpolation=cv2.INTER_AREA)
    px = small.reshape(-1, 3).astype(np.float64) / 255.0
    buf = io.BytesIO()
    Image.fromarray(crop).save(buf, format="PNG")
    area_px = cv2.contourArea(poly.astype(np.float32))
    return ExtractedScrap(
        polygon=tuple((round(float(x), 1), round(float(y), 1)) for x, y in poly),
        rect_px=(int(fx0), int(fy0), int(fx1 - fx0), int(fy1 - fy0)),
        x_in=round(float(fx0 / ppi), 3), y_in=round(float(fy0 / ppi), 3),
        width_in=round(float((fx1 - fx0) / ppi), 3), height_in=round(float((fy1 - fy0) / ppi), 3),
        outline_area_in2=round(float(area_px / ppi**2), 3),
        avg_rgb=tuple(float(c) for c in px.mean(axis=0)),  # type: ignore[arg-type]
        dominant_rgb=tuple(float(c) for c in dominant_colour(px)),  # type: ignore[arg-type]
        crop_png=buf.getvalue())


def extract_photo(data: bytes, *, min_scrap_in: float = 1.0) -> PhotoExtraction:
    """Calibrate on the 1-inch square and extract every scrap of a photo.

    Raises
    ------
    ExtractionError
        no calibration square, or no scrap, with what to change in the photo.
    """
    photo = _decode(data)
    H, W = photo.shape[:2]
    scale = min(1.0, WORK_PX / max(H, W))
    work = cv2.resize(photo, (int(W * scale), int(H * scale)), interpolation=cv2.INTER_AREA) if scale < 1 else photo
    fg = _foreground(work)
    contours, _ = cv2.findContours(fg, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    contours = [c for c in contours if cv2.contourArea(c) >= 30]
    sq = _find_square(contours, work)
    if sq is None:
        raise ExtractionError(
            "No 1-inch calibration square was found. Put a square of white paper, exactly 1 inch on each side, "
            "in the top-left corner of the photo, on the background and away from the scraps; photograph from "
            "straight above in even light, with a background that contrasts with both paper and fabric.")
    rect = cv2.minAreaRect(contours[sq])
    side_work = (rect[1][0] + rect[1][1]) / 2.0
    ppi = side_work / scale
    corners = tuple((round(float(x / scale), 1), round(float(y / scale), 1)) for x, y in cv2.boxPoints(rect))
    min_area_work = (min_scrap_in * side_work) ** 2
    scraps = []
    for i, c in enumerate(contours):
        if i == sq or cv2.contourArea(c) < min_area_work:
            continue
        eps = 0.002 * cv2.arcLength(c, True)
        poly = cv2.approxPolyDP(c, eps, True).reshape(-1, 2) / scale
        try:
            scraps.append(scrap_from_polygon(photo, poly, ppi))
        except ExtractionError:
            continue
    if not scraps:
        raise ExtractionError(
            f"The calibration square was found ({ppi:.0f} pixels per inch) but no scrap of at least "
            f"{min_scrap_in:g} × {min_scrap_in:g} in. Lay the scraps flat, apart from each other, on a background "
            "that contrasts with them (a dark table for light fabric, a light sheet for dark fabric).")
    return PhotoExtraction(W, H, Calibration(round(float(ppi), 3), corners), tuple(_reading_order(scraps)))


def _reading_order(scraps: list[ExtractedScrap]) -> list[ExtractedScrap]:
    """Rows top to bottom (a scrap joins a row when its centre is within the row's first scrap), then left to right."""
    rows: list[list[ExtractedScrap]] = []
    for s in sorted(scraps, key=lambda s: s.rect_px[1] + s.rect_px[3] / 2):
        centre = s.rect_px[1] + s.rect_px[3] / 2
        if rows and rows[-1][0].rect_px[1] <= centre <= rows[-1][0].rect_px[1] + rows[-1][0].rect_px[3]:
            rows[-1].append(s)
        else:
            rows.append([s])
    return [s for row in rows for s in sorted(row, key=lambda s: s.rect_px[0])]
