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
    #: regions (x, y, width, height in full-resolution pixels) that may hold a scrap no outline covers: faint
    #: against the background, or a faint part beside a clear scrap. The page asks the user to look there
    uncertain: tuple[tuple[int, int, int, int], ...] = ()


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


#: the least colour difference from the background (OpenCV 8-bit Lab units, ~0.4 ΔE each on L) that a
#: low-contrast scrap must show, and the multiple of the background's own spread (the 99th percentile of the
#: border's difference from its median: noise, weave and uneven light) it must exceed
LOW_CONTRAST_MIN = 12.0
LOW_CONTRAST_BORDER_K = 2.0


@dataclass(frozen=True)
class Contrast:
    """The work copy against its background (:func:`_contrast`)."""

    dist: np.ndarray  # each pixel's colour difference from the background (OpenCV Lab units), blurred
    strong: np.ndarray  # uint8 0/255: clearly off the background (Otsu's threshold on ``dist``)
    t_otsu: float  # Otsu's threshold, in ``dist`` units
    t_low: float  # the faint-scrap threshold


_KERNEL = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))


def _clean(mask: np.ndarray) -> np.ndarray:
    return cv2.morphologyEx(cv2.morphologyEx(mask, cv2.MORPH_OPEN, _KERNEL), cv2.MORPH_CLOSE, _KERNEL, iterations=2)


def _contrast(work: np.ndarray) -> Contrast:
    """Scraps against the background by their colour difference from it (estimated from the photo's border)."""
    lab = cv2.cvtColor(work, cv2.COLOR_RGB2LAB).astype(np.float32)
    border = np.concatenate([lab[:4].reshape(-1, 3), lab[-4:].reshape(-1, 3), lab[:, :4].reshape(-1, 3),
                             lab[:, -4:].reshape(-1, 3)])
    background = np.median(border, axis=0)
    dist = cv2.GaussianBlur(np.linalg.norm(lab - background, axis=2), (5, 5), 0)
    spread = float(np.percentile(np.linalg.norm(border - background, axis=1), 99))
    top = max(float(dist.max()), 1e-6)
    dist8 = np.clip(dist * (255.0 / top), 0, 255).astype(np.uint8)
    t_otsu, strong = cv2.threshold(dist8, 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
    return Contrast(dist, _clean(strong), t_otsu * top / 255.0, max(LOW_CONTRAST_MIN, LOW_CONTRAST_BORDER_K * spread))


def _faint_regions(work: np.ndarray, c: Contrast, min_area_px: float
                   ) -> tuple[list[np.ndarray], list[tuple[int, int, int, int]]]:
    """Low-contrast scraps (one mask each, refined by GrabCut) and uncertain regions (work-pixel boxes).

    Otsu's threshold splits the difference at the contrast of the brightest scraps, so a navy scrap on a dark grey
    table fell below it and was not found (3 of 4 on a held-back photo). A second, lower threshold — several times
    the background's own spread — finds such scraps; each faint region that touches no clear scrap is refined by
    GrabCut (colour models of it and its surroundings, seeded by the region) into its outline. Regions just under
    that threshold, or faint parts beside a clear scrap, are reported as uncertain rather than guessed.
    """
    faint: list[np.ndarray] = []
    uncertain: list[tuple[int, int, int, int]] = []
    if c.t_low >= c.t_otsu:  # the clear scraps are the faint ones already
        return faint, uncertain
    strong, dist, t_low = c.strong, c.dist, c.t_low
    kernel = _KERNEL
    near_strong = cv2.dilate(strong, kernel, iterations=4) > 0
    for threshold, found in ((t_low, True), (t_low / 2, False)):
        weak = _clean((dist > threshold).astype(np.uint8) * 255)
        n, labels, stats, _ = cv2.connectedComponentsWithStats(weak)
        for k in range(1, n):
            x, y, w, h, area = (int(v) for v in stats[k])
            if area < min_area_px:
                continue
            region = labels == k
            beside = region & near_strong
            if beside.any():
                # a faint part joined to a clear scrap: a scrap of its own beside it, or a shadow
                rest = int(region.sum() - (region & (strong > 0)).sum() - beside.sum())
                if found and rest >= min_area_px:
                    uncertain.append((x, y, w, h))
                continue
            if any(_overlap((x, y, w, h), m) for m in faint):
                continue
            if found:
                faint.append(_grabcut(work, region, (x, y, w, h)))
            elif not any(_inside((x, y, w, h), u) for u in uncertain):
                uncertain.append((x, y, w, h))
    return faint, uncertain


def _overlap(box: tuple[int, int, int, int], mask: np.ndarray) -> bool:
    x, y, w, h = box
    return bool(mask[y:y + h, x:x + w].any())


def _inside(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> bool:
    return b[0] <= a[0] and b[1] <= a[1] and a[0] + a[2] <= b[0] + b[2] and a[1] + a[3] <= b[1] + b[3]


def _grabcut(work: np.ndarray, region: np.ndarray, box: tuple[int, int, int, int]) -> np.ndarray:
    """The scrap in ``region`` refined by GrabCut on a window around it: the eroded region is surely the scrap,
    the region probably, a ring around it probably background, beyond surely background."""
    H, W = region.shape
    x, y, w, h = box
    pad = max(10, (w + h) // 10)
    x0, y0, x1, y1 = max(0, x - pad), max(0, y - pad), min(W, x + w + pad), min(H, y + h + pad)
    seed = region[y0:y1, x0:x1].astype(np.uint8)
    kernel = _KERNEL
    mask = np.full(seed.shape, cv2.GC_BGD, np.uint8)
    mask[cv2.dilate(seed, kernel, iterations=3) > 0] = cv2.GC_PR_BGD
    mask[seed > 0] = cv2.GC_PR_FGD
    mask[cv2.erode(seed, kernel, iterations=3) > 0] = cv2.GC_FGD
    out = np.zeros((H, W), np.uint8)
    try:
        bgd, fgd = np.zeros((1, 65), np.float64), np.zeros((1, 65), np.float64)
        # (the rectangle is not read when the mask seeds the models)
        cv2.grabCut(np.ascontiguousarray(work[y0:y1, x0:x1]), mask, (0, 0, 0, 0), bgd, fgd, 3, cv2.GC_INIT_WITH_MASK)
        fg = np.isin(mask, (cv2.GC_FGD, cv2.GC_PR_FGD))
    except cv2.error:  # too few pixels of one kind for its colour model: keep the seed
        fg = seed > 0
    out[y0:y1, x0:x1] = np.where(fg, 255, 0).astype(np.uint8)
    return cv2.morphologyEx(out, cv2.MORPH_OPEN, kernel)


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
    if abs(cv2.contourArea(poly.astype(np.float32))) < 1.0:
        raise ExtractionError("the outline encloses no area: give its corners in order around the scrap")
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
    contrast = _contrast(work)  # the clear regions first: the paper square is one, and it gives the scale
    contours, _ = cv2.findContours(contrast.strong, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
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
    faint, unsure = _faint_regions(work, contrast, min_area_work)
    for m in faint:  # each low-contrast scrap's largest outline
        cs, _ = cv2.findContours(m, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        if cs:
            contours.append(max(cs, key=cv2.contourArea))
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
    # an uncertain region that an accepted outline covers for the most part is not news
    outlined = np.zeros(work.shape[:2], np.uint8)
    for e in scraps:
        cv2.fillPoly(outlined, [np.round(np.asarray(e.polygon) * scale).astype(np.int32)], 255)
    uncertain = tuple((int(x / scale), int(y / scale), int(np.ceil(w / scale)), int(np.ceil(h / scale)))
                      for x, y, w, h in unsure if (outlined[y:y + h, x:x + w] > 0).mean() < 0.5)
    return PhotoExtraction(W, H, Calibration(round(float(ppi), 3), corners), tuple(_reading_order(scraps)),
                           uncertain)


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
