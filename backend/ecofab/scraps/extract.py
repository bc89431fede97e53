"""Scraps from a photo (OpenCV): the calibration target (a paper square, its edges fitted to sub-pixel precision, or
four corners the user marks), the photo rectified by the homography those corners give when it was taken at a tilt,
each scrap's outline (colour and texture against the background), its largest axis-aligned inscribed rectangle in
inches, a crop of that rectangle, its colours and a confidence; regions that look like fabric but were not taken are
reported with where they are.

The photo shows scraps laid flat on a contrasting background with a 1-inch paper square in the top-left corner
(seed section 5.4.1). Pixel coordinates refer to the full-resolution photo the scraps are measured on — the rectified
one when the photo was rectified; sizes are inches.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from dataclasses import dataclass, replace

import cv2
import numpy as np
from PIL import Image

from .colours import dominant_colour
from .constants import CALIBRATION_SQUARE_IN
from .tolerances import ARANGE_END_SLACK, NONZERO_DIVISOR

__all__ = ["Calibration", "ExtractedScrap", "ExtractionError", "PhotoExtraction", "extract_photo",
           "largest_inscribed_rectangle", "scrap_from_polygon"]

#: segmentation runs on a copy this many pixels on its longer side
WORK_PX = 1200
MAX_PHOTO_PIXELS = 80_000_000
#: a target whose fitted corners stray from the square (or rectangle) they should be by more than this share of its
#: side is seen at a tilt, and the photo is rectified. Sub-pixel edge fits put a corner within ~0.05 px of where it
#: is (a 120 px square: 0.04 %), so 0.25 % is several times the fit's own error; a tilt that leaves the target
#: within it changes sizes across a 24-inch photo by well under the 2 % a quilter can accept
TILT_TOL = 0.0025
#: the homography is taken from a target at least this share of the photo's longer side. A corner placed to
#: ±0.1 px (paper cut by hand is worse) on a 1-inch square at 50 px/in makes the projective terms so uncertain
#: that sizes across a 1300 px photo would move by 15 %; a target a quarter of the photo across (a 6-inch
#: square, a sheet of paper, four marked corners of a cutting mat) moves them by 0.1 %. A smaller one gives the
#: scale only (the mean of its sides)
MIN_TARGET_SHARE = 1 / 8


class ExtractionError(ValueError):
    """The photo cannot be used; the message says what to change when taking it again."""


Point = tuple[float, float]
Box = tuple[int, int, int, int]


@dataclass(frozen=True)
class Calibration:
    """A photo's scale, how it was found, and the target's corners."""

    pixels_per_inch: float
    #: the target's corners (TL, TR, BR, BL) in the photo the scraps are measured on, full-resolution pixels
    corners: tuple[Point, ...]
    #: "square" (the paper square found and its edges fitted), "corners" (marked by the user) or "given" (the
    #: user's pixels per inch)
    method: str = "square"
    #: the target's corners in the photo as uploaded (the same as ``corners`` when it was not rectified)
    photo_corners: tuple[Point, ...] = ()
    #: the 3 × 3 homography from the uploaded photo to the measured one; None when the photo was square-on
    homography: tuple[tuple[float, float, float], ...] | None = None
    #: the target's size, inches (width, height)
    target_in: tuple[float, float] = (CALIBRATION_SQUARE_IN, CALIBRATION_SQUARE_IN)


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
    #: the share of the outline's pixels that differ from the background beyond the faint-scrap threshold (twice
    #: the 99th percentile of the photo border's own difference, colour and texture): 1 for a scrap that stands out
    #: everywhere, lower for a faint one whose print matches the background in places. A drawn outline has 1
    confidence: float = 1.0


@dataclass(frozen=True)
class PhotoExtraction:
    """What a photo gave: its size, calibration, scraps, the regions to check, and the rectified photo."""

    width_px: int
    height_px: int
    calibration: Calibration
    scraps: tuple[ExtractedScrap, ...]
    #: regions (x, y, width, height in full-resolution pixels) that may hold a scrap no outline covers: faint
    #: against the background, or a faint part beside a clear scrap. The page asks the user to look there
    uncertain: tuple[tuple[int, int, int, int], ...] = ()
    #: the rectified photo (RGB) when the photo was taken at a tilt; the outlines refer to it
    rectified: np.ndarray | None = None

    @property
    def warnings(self) -> list[str]:
        """One line per uncertain region, in inches from the photo's top-left corner, for the CLI and the API."""
        ppi = self.calibration.pixels_per_inch
        return [f"a region {w / ppi:.1f} × {h / ppi:.1f} in at ({x / ppi:.1f}, {y / ppi:.1f}) in from the top left "
                f"may be a scrap: check" for x, y, w, h in self.uncertain]


def largest_inscribed_rectangle(mask: np.ndarray) -> tuple[int, int, int, int]:
    """The largest axis-aligned rectangle of True cells in a 2-D boolean mask.

    The maximal-rectangle-in-histogram method, row by row: O(rows × cols).

    Parameters
    ----------
    mask : (rows, cols) bool ndarray

    Returns
    -------
    (x, y, width, height) : tuple of 4 int
        In cells; all 0 for a mask without a True cell.

    Raises
    ------
    ValueError
        For a mask that is not 2-D.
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
            while stack and heights[stack[-1]] >= h:
                top = stack.pop()
                height = heights[top]
                left = stack[-1] + 1 if stack else 0
                area = height * (c - left)
                if area > best[0]:
                    best = (int(area), left, r - int(height) + 1, c - left, int(height))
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


# --- the background and what differs from it --------------------------------------------------------------------

#: the least difference from the background, in units of the background's own spread (see :class:`Background`),
#: that a low-contrast scrap must show, and the multiple of the border's 99th percentile it must exceed
LOW_CONTRAST_MIN = 4.5
LOW_CONTRAST_BORDER_K = 2.0
#: texture is the local standard deviation of lightness in a window this wide (work copy: ~1/6 in at 50 px/in —
#: a weave or a print's detail, not the scrap's edge)
TEXTURE_WIN = 7
#: floors of the spreads: a perfectly even background must not make a speck of JPEG noise a scrap
MIN_COLOUR_SD = 1.5
MIN_TEXTURE_SD = 0.75
#: a scrap is one piece of cloth: bays narrower than this (inches) in its outline — where its print matches the
#: background at its edge — are closed
BAY_IN = 0.5


@dataclass(frozen=True)
class Background:
    """The background as its border shows it: median Lab colour and texture, and their robust spreads."""

    lab: np.ndarray
    tex: float
    colour_sd: float
    tex_sd: float

    def score(self, lab: np.ndarray, tex: np.ndarray, *, texture: bool = True) -> np.ndarray:
        """Each pixel's difference from the background in spreads: colour (Lab distance) and texture combined."""
        c = np.linalg.norm(lab - self.lab, axis=2) / self.colour_sd
        if not texture:
            return c
        t = (tex - self.tex) / self.tex_sd
        return np.sqrt(c * c + t * t)


def _lab_tex(rgb: np.ndarray, win: int) -> tuple[np.ndarray, np.ndarray]:
    lab = cv2.GaussianBlur(cv2.cvtColor(rgb, cv2.COLOR_RGB2LAB).astype(np.float32), (3, 3), 0)
    light = lab[..., 0]
    mean = cv2.boxFilter(light, -1, (win, win))
    sq = cv2.boxFilter(light * light, -1, (win, win))
    return lab, np.sqrt(np.maximum(sq - mean * mean, 0.0))


def _border(a: np.ndarray, band: int) -> np.ndarray:
    return np.concatenate([a[:band].reshape(-1, *a.shape[2:]), a[-band:].reshape(-1, *a.shape[2:]),
                           a[:, :band].reshape(-1, *a.shape[2:]), a[:, -band:].reshape(-1, *a.shape[2:])])


def _background(lab: np.ndarray, tex: np.ndarray, band: int) -> Background:
    """The background from the photo's border (scraps are laid away from the edges). The spreads are robust (the
    median absolute deviation), so a scrap's corner reaching the border does not make the background look varied."""
    blab, btex = _border(lab, band), _border(tex, band)
    centre = np.median(blab, axis=0)
    d = np.linalg.norm(blab - centre, axis=1)
    # a distance's median is ~1.18 σ for a 2-D Gaussian spread (a, b; L adds a little): σ ≈ median / 1.2
    colour_sd = max(float(np.median(d)) / 1.2, MIN_COLOUR_SD)
    t = float(np.median(btex))
    tex_sd = max(1.4826 * float(np.median(np.abs(btex - t))), MIN_TEXTURE_SD)
    return Background(centre, t, colour_sd, tex_sd)


@dataclass(frozen=True)
class Contrast:
    """The work copy against its background (:func:`_contrast`)."""

    dist: np.ndarray  # each pixel's difference from the background (spreads, colour and texture), blurred
    strong: np.ndarray  # uint8 0/255: clearly off the background by colour (Otsu's threshold on the colour alone)
    t_otsu: float  # Otsu's threshold, in ``dist`` units
    t_low: float  # the faint-scrap threshold
    t_sure: float  # the border's 99.9th percentile: a pixel beyond it cannot pass for background


_KERNEL = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))


def _clean(mask: np.ndarray) -> np.ndarray:
    return cv2.morphologyEx(cv2.morphologyEx(mask, cv2.MORPH_OPEN, _KERNEL), cv2.MORPH_CLOSE, _KERNEL, iterations=2)


def _fine_texture(photo: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Texture at full resolution (lightness's local spread in 5 × 5 pixels: a weave, a print's fine detail),
    averaged down to the work copy's ``size`` (width, height) — the work copy's own pixels have lost it."""
    light = cv2.cvtColor(photo, cv2.COLOR_RGB2LAB)[..., 0].astype(np.float32)
    mean = cv2.boxFilter(light, -1, (5, 5))
    sq = cv2.boxFilter(light * light, -1, (5, 5))
    tex = np.sqrt(np.maximum(sq - mean * mean, 0.0))
    return cv2.resize(tex, size, interpolation=cv2.INTER_AREA) if tex.shape[::-1] != size else tex


def _contrast(work: np.ndarray, photo: np.ndarray | None = None) -> Contrast:
    """Scraps against the background: the clear ones by colour (Otsu's threshold on the colour difference), the
    faint ones by colour and texture together (a print or weave on a plain table, a plain fabric on a grained one),
    each pixel's difference in units of the background's own spread, estimated from the border. Texture is not
    used for the clear ones: a texture window lights up every edge, and a dark scrap's edge ring would win Otsu's
    split over its own inside."""
    lab, tex = _lab_tex(work, TEXTURE_WIN)
    band = 4 + TEXTURE_WIN
    bg = _background(lab, tex, band)
    colour = cv2.GaussianBlur(bg.score(lab, tex, texture=False), (5, 5), 0)
    score = bg.score(lab, tex)
    if photo is not None and photo.shape[:2] != work.shape[:2]:
        # the weave too: a texture the work copy's own pixels have averaged away
        fine = _fine_texture(photo, (work.shape[1], work.shape[0]))
        bf = _background(lab, fine, band)
        score = np.sqrt(score * score + ((fine - bf.tex) / bf.tex_sd) ** 2)
    dist = cv2.GaussianBlur(score, (5, 5), 0)
    border = _border(dist, band)
    spread = float(np.percentile(border, 99))
    top = max(float(colour.max()), NONZERO_DIVISOR)
    colour8 = np.clip(colour * (255.0 / top), 0, 255).astype(np.uint8)
    t_otsu, strong = cv2.threshold(colour8, 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
    return Contrast(dist, _clean(strong), t_otsu * top / 255.0,
                    max(LOW_CONTRAST_MIN, LOW_CONTRAST_BORDER_K * spread), float(np.percentile(border, 99.9)))


def _background_of(photo: np.ndarray, band: int = 16, win: int = 5) -> Background:
    """:func:`_background` of a full-resolution photo, computed on its four border strips only."""
    strips = [photo[:band], photo[-band:], np.ascontiguousarray(photo[:, :band]),
              np.ascontiguousarray(photo[:, -band:])]
    labs, texs = zip(*(_lab_tex(s, win) for s in strips), strict=True)
    lab = np.concatenate([a.reshape(-1, 3) for a in labs])[:, None, :]
    tex = np.concatenate([t.reshape(-1) for t in texs])[:, None]
    return _background(lab, tex, 1)


def _faint_regions(work: np.ndarray, c: Contrast, min_area_px: float
                   ) -> tuple[list[np.ndarray], list[tuple[int, int, int, int]]]:
    """Low-contrast scraps (one mask each, refined by GrabCut) and uncertain regions (work-pixel boxes).

    Otsu's threshold splits the difference at the contrast of the brightest scraps, so a navy scrap on a dark grey
    table fell below it and was not found (3 of 4 on a held-back photo). A second, lower threshold — several times
    the background's own spread, on colour and texture — finds such scraps; each faint region is refined by GrabCut
    (colour models of it and its surroundings, seeded by the region) into its outline. A faint region may hold
    clear patches (a print's light motifs on a scrap otherwise the table's colour): when they are under half of it,
    it is one faint scrap and the clear patches are part of it. Regions just under that threshold, or faint parts
    beside a clear scrap, are reported as uncertain rather than guessed.
    """
    faint: list[np.ndarray] = []
    uncertain: list[tuple[int, int, int, int]] = []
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
                clear = int((region & (strong > 0)).sum())
                if found and clear < 0.5 * area and not any(_overlap((x, y, w, h), m) for m in faint):
                    faint.append(_grabcut(work, region, (x, y, w, h)))
                    continue
                # a faint part joined to a clear scrap: a scrap of its own beside it, or a shadow
                rest = int(area - clear - beside.sum())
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


def _within(inner: np.ndarray, outer: np.ndarray) -> bool:
    """Most of contour ``inner``'s points inside contour ``outer``."""
    pts = inner.reshape(-1, 2)
    inside = sum(cv2.pointPolygonTest(outer, (float(x), float(y)), False) >= 0 for x, y in pts)
    return inside >= 0.8 * len(pts)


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
    """Index of the calibration square: square (a tilt leaves it a near-square quadrilateral), solid, pale, in the
    top-left quarter."""
    h, w = work.shape[:2]
    hsv = cv2.cvtColor(work, cv2.COLOR_RGB2HSV)
    best, best_score = None, 0.0
    for i, c in enumerate(contours):
        (cx, cy), (rw, rh), _ = cv2.minAreaRect(c)
        if not (cx < w / 2 and cy < h / 2) or min(rw, rh) < 6:
            continue
        aspect = min(rw, rh) / max(rw, rh)
        fill = cv2.contourArea(c) / max(rw * rh, NONZERO_DIVISOR)
        if aspect < 0.75 or fill < 0.85 or rw * rh > 0.12 * w * h:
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


# --- the calibration target: sub-pixel corners, and the homography when seen at a tilt -----------------------------

def _order_quad(pts: np.ndarray) -> np.ndarray:
    """Four points as top-left, top-right, bottom-right, bottom-left (clockwise on screen, y down)."""
    pts = np.asarray(pts, np.float64).reshape(4, 2)
    c = pts.mean(axis=0)
    pts = pts[np.argsort(np.arctan2(pts[:, 1] - c[1], pts[:, 0] - c[0]))]  # clockwise from the left
    start = int(np.argmin(pts.sum(axis=1)))
    return np.roll(pts, -start, axis=0)


def _quad_of(contour: np.ndarray) -> np.ndarray:
    """The contour's four corners: a polygon simplified to 4 vertices, else its minimum-area rectangle."""
    peri = cv2.arcLength(contour, True)
    for eps in (0.02, 0.04, 0.06, 0.1):
        approx = cv2.approxPolyDP(contour, eps * peri, True)
        if len(approx) == 4:
            return _order_quad(approx.reshape(4, 2))
    return _order_quad(cv2.boxPoints(cv2.minAreaRect(contour)))


def _intersect(a: tuple[np.ndarray, np.ndarray], b: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    (p, d), (q, e) = a, b
    t = np.linalg.solve(np.column_stack([d, -e]), q - p)[0]
    return p + t * d


def _refine_quad(gray: np.ndarray, quad: np.ndarray, rounds: int = 3) -> np.ndarray:
    """The target's corners to sub-pixel precision: along each side, profiles across the edge (bilinear samples a
    quarter pixel apart) are cut where they pass halfway between the paper's and the background's levels — where a
    symmetric blur leaves a step edge — and a line is fitted through those points; the corners are where adjacent
    lines meet. Rounding the square's contour to whole pixels of a downscaled copy read a 120 px/in square as
    117.6 px/in (the contour runs through the centres of its boundary pixels, a pixel of the copy short)."""
    quad = np.asarray(quad, np.float64)
    g = gray.astype(np.float32)
    for _ in range(rounds):
        centre = quad.mean(axis=0)
        lines = []
        for i in range(4):
            p, q = quad[i], quad[(i + 1) % 4]
            d = q - p
            length = float(np.hypot(*d))
            t = d / length
            n = np.array([t[1], -t[0]])
            if np.dot((p + q) / 2 - centre, n) < 0:
                n = -n  # outwards
            r = max(3.0, 0.15 * length)
            ts = np.linspace(0.15, 0.85, 32)
            ss = np.arange(-r, r + ARANGE_END_SLACK, 0.25)
            pts = p + ts[:, None, None] * d + ss[None, :, None] * n
            prof = cv2.remap(g, pts[..., 0].astype(np.float32), pts[..., 1].astype(np.float32), cv2.INTER_LINEAR,
                             borderMode=cv2.BORDER_REPLICATE).astype(np.float64)
            k = max(1, len(ss) // 5)
            inner = np.median(prof[:, :k], axis=1)
            outer = np.median(prof[:, -k:], axis=1)
            mid = (inner + outer) / 2
            edge = []
            for j in range(len(ts)):
                above = (prof[j] - mid[j]) * np.sign(inner[j] - outer[j]) > 0  # on the paper's side
                cross = np.nonzero(above[:-1] & ~above[1:])[0]
                if len(cross) == 0 or abs(inner[j] - outer[j]) < 10:
                    continue
                c = cross[np.argmin(np.abs(ss[cross]))]  # the crossing nearest the rough edge
                f = (prof[j, c] - mid[j]) / (prof[j, c] - prof[j, c + 1])
                edge.append(p + ts[j] * d + (ss[c] + f * 0.25) * n)
            if len(edge) < 8:
                return quad  # no clear edge (a torn or shaded square): keep what the contour gave
            e = np.asarray(edge)
            vx, vy, x0, y0 = cv2.fitLine(e.astype(np.float32), cv2.DIST_HUBER, 0, 0.01, 0.01).ravel()
            lines.append((np.array([x0, y0], np.float64), np.array([vx, vy], np.float64)))
        quad = np.array([_intersect(lines[i - 1], lines[i]) for i in range(4)])
    return quad


def _similar_target(quad: np.ndarray, size_in: tuple[float, float]) -> tuple[np.ndarray, float]:
    """The rectangle of ``size_in`` the target would be square-on: same centre and in-plane turn, its mean scale
    (pixels per inch). Keeping the turn matters: the scraps are laid square to the photo, not to the paper."""
    w_in, h_in = size_in
    tl, tr, br, bl = quad
    ppi = ((np.hypot(*(tr - tl)) + np.hypot(*(br - bl))) / (2 * w_in)
           + (np.hypot(*(bl - tl)) + np.hypot(*(br - tr))) / (2 * h_in)) / 2
    # the mean direction of the four sides, each turned onto the top side's (angles mod 90° averaged as vectors)
    angles = [np.arctan2(*(tr - tl)[::-1]), np.arctan2(*(br - bl)[::-1]),
              np.arctan2(*(bl - tl)[::-1]) - np.pi / 2, np.arctan2(*(br - tr)[::-1]) - np.pi / 2]
    v = np.sum([[np.cos(4 * a), np.sin(4 * a)] for a in angles], axis=0)
    theta = np.arctan2(v[1], v[0]) / 4
    rot = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    half = np.array([[-w_in, -h_in], [w_in, -h_in], [w_in, h_in], [-w_in, h_in]]) * ppi / 2
    return quad.mean(axis=0) + half @ rot.T, float(ppi)


def _rectify(photo: np.ndarray, quad: np.ndarray, size_in: tuple[float, float]
             ) -> tuple[np.ndarray, np.ndarray | None, float, np.ndarray]:
    """(photo to measure, homography or None, pixels per inch, the target's corners in it). The photo is warped
    only when the target is seen at a tilt (beyond :data:`TILT_TOL`): resampling costs sharpness."""
    dst, ppi = _similar_target(quad, size_in)
    h, w = photo.shape[:2]
    small = ppi * min(size_in) < MIN_TARGET_SHARE * max(h, w)
    if small or np.max(np.hypot(*(quad - dst).T)) <= TILT_TOL * ppi * min(size_in):
        return photo, None, ppi, quad
    centre = dst.mean(axis=0)
    half = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * np.array(size_in) * ppi / 2
    Hm = cv2.getPerspectiveTransform(quad.astype(np.float32), (centre + half).astype(np.float32)).astype(np.float64)
    # the target's sides become the rectified photo's axes: it is laid square to the scraps, as a quilter lays a
    # ruler (a slant read off the tilted photo is not one: a trapezoid's sides lean by the tilt, not by a turn)
    dst = cv2.perspectiveTransform(quad.reshape(1, 4, 2).astype(np.float64), Hm)[0]
    out = cv2.perspectiveTransform(np.array([[[0, 0], [w, 0], [w, h], [0, h]]], np.float64), Hm)[0]
    lo, hi = out.min(axis=0), out.max(axis=0)
    # the rectified photo keeps the target's resolution; a steep tilt stretches the far side, so it is cropped to
    # twice the photo's own size around the target at most (a region that far is too blurred to measure anyway)
    lo = np.maximum(lo, dst.mean(axis=0) - [w, h])
    hi = np.minimum(hi, dst.mean(axis=0) + [w, h])
    T = np.array([[1, 0, -lo[0]], [0, 1, -lo[1]], [0, 0, 1.0]])
    Hm = T @ Hm
    size = (int(np.ceil(hi[0] - lo[0])), int(np.ceil(hi[1] - lo[1])))
    warped = cv2.warpPerspective(photo, Hm, size, flags=cv2.INTER_CUBIC, borderMode=cv2.BORDER_REPLICATE)
    return warped, Hm, ppi, dst - lo


# --- outlines at full resolution -----------------------------------------------------------------------------------

def _refine_outline(photo: np.ndarray, contour_work: np.ndarray, scale: float, bg_full: Background
                    ) -> np.ndarray | None:
    """The scrap's outline at full resolution, from its outline on the work copy: the scrap's difference from the
    background cut halfway between its own level inside and the background's just outside (an unbiased edge for a
    symmetric blur, as for the target) — colour alone when the colour tells them apart (texture windows blur an
    edge outwards), colour and texture for a scrap that differs mostly by its weave or print."""
    H, W = photo.shape[:2]
    x, y, w, h = cv2.boundingRect(contour_work)
    pad = 6
    x0, y0 = max(0, int((x - pad) / scale)), max(0, int((y - pad) / scale))
    x1, y1 = min(W, int((x + w + pad) / scale) + 1), min(H, int((y + h + pad) / scale) + 1)
    win = photo[y0:y1, x0:x1]
    seed = np.zeros(win.shape[:2], np.uint8)
    cv2.fillPoly(seed, [np.round(contour_work.reshape(-1, 2) / scale - [x0, y0]).astype(np.int32)], 1)
    r = max(2, int(round(2 / scale)))  # two work pixels, in full-resolution pixels
    k = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1))
    inner = cv2.erode(seed, k, iterations=2) > 0
    near = cv2.dilate(seed, k, iterations=2) > 0
    ring = (cv2.dilate(seed, k, iterations=3) > 0) & ~near
    if inner.sum() < 16 or ring.sum() < 16:
        return None
    lab, tex = _lab_tex(win, 5)
    colour = bg_full.score(lab, tex, texture=False)
    if np.median(colour[inner]) - np.median(colour[ring]) < 6.0:
        # a scrap that differs mostly by its weave or print: its colour does not place its edge, and a texture
        # window blurs the edge outwards; the work copy's outline stands (within a work pixel)
        return None
    t = (float(np.median(colour[inner])) + float(np.median(colour[ring]))) / 2
    m = ((colour > t) & near).astype(np.uint8)
    # square kernels: an opening with a disc rounds a scrap's corners, and a rounded corner costs its inscribed
    # rectangle a pixel or two in one direction or the other
    small = np.ones((5, 5), np.uint8)
    m = np.asarray(cv2.morphologyEx(cv2.morphologyEx(m, cv2.MORPH_CLOSE, small, iterations=2), cv2.MORPH_OPEN,
                                    small), dtype=np.uint8)
    cs, _ = cv2.findContours(m, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    if not cs:
        return None
    best = max(cs, key=cv2.contourArea)
    if cv2.contourArea(best) < 0.5 * seed.sum():
        return None  # the refinement lost the scrap (a print matching the table): keep the work outline
    best = cv2.approxPolyDP(best, 0.75, True)
    return best.reshape(-1, 2).astype(np.float64) + [x0, y0]


def _upscaled_outline(contour_work: np.ndarray, scale: float) -> np.ndarray:
    """A work-copy outline at full resolution: the region it fills, enlarged smoothly (a contour runs through its
    boundary pixels' centres, half a work pixel inside the region's edge: 2 % of a 2-inch scrap at 1/2.4 scale)."""
    x, y, w, h = cv2.boundingRect(contour_work)
    m = np.zeros((h + 4, w + 4), np.float32)
    cv2.fillPoly(m, [contour_work.reshape(-1, 2) - [x - 2, y - 2]], 1.0)
    up = cv2.resize(m, (int(round((w + 4) / scale)), int(round((h + 4) / scale))), interpolation=cv2.INTER_LINEAR)
    cs, _ = cv2.findContours((up >= 0.5).astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    best = cv2.approxPolyDP(max(cs, key=cv2.contourArea), 0.75, True).reshape(-1, 2).astype(np.float64)
    # resize maps pixel centres: work pixel i covers full-resolution [i / scale, (i + 1) / scale)
    return best * ((w + 4) / scale) / up.shape[1] + np.array([x - 2, y - 2]) / scale


def _grow_rectangle(mask: np.ndarray, rect: tuple[int, int, int, int]) -> tuple[int, int, int, int]:
    """A rectangle found on a reduced copy, fitted to the full-resolution ``mask``: each side moved out while the
    row or column beyond it is all inside, and in while its own is not (a few rounds, until nothing moves)."""
    x0, y0, x1, y1 = rect[0], rect[1], rect[0] + rect[2], rect[1] + rect[3]  # half-open
    H, W = mask.shape
    x0, y0, x1, y1 = max(0, x0), max(0, y0), min(W, x1), min(H, y1)
    for _ in range(8):
        moved = False
        while x1 - x0 > 1 and not mask[y0:y1, x0].all():
            x0 += 1
            moved = True
        while x1 - x0 > 1 and not mask[y0:y1, x1 - 1].all():
            x1 -= 1
            moved = True
        while y1 - y0 > 1 and not mask[y0, x0:x1].all():
            y0 += 1
            moved = True
        while y1 - y0 > 1 and not mask[y1 - 1, x0:x1].all():
            y1 -= 1
            moved = True
        while x0 > 0 and mask[y0:y1, x0 - 1].all():
            x0 -= 1
            moved = True
        while x1 < W and mask[y0:y1, x1].all():
            x1 += 1
            moved = True
        while y0 > 0 and mask[y0 - 1, x0:x1].all():
            y0 -= 1
            moved = True
        while y1 < H and mask[y1, x0:x1].all():
            y1 += 1
            moved = True
        if not moved:
            break
    return x0, y0, x1 - x0, y1 - y0


def scrap_from_polygon(photo: np.ndarray, polygon: np.ndarray, ppi: float, confidence: float = 1.0
                       ) -> ExtractedScrap:
    """A scrap from its outline in a photo.

    Parameters
    ----------
    photo : (h, w, 3) uint8 ndarray
        The RGB photo, full resolution.
    polygon : (n, 2) float ndarray
        The outline, pixels (x, y).
    ppi : float
        The photo's scale, pixels per inch.
    confidence : float
        Share of the outline's pixels that differ clearly from the background (1: stands out everywhere).

    Returns
    -------
    ExtractedScrap
        Its inscribed rectangle in inches, colours, crop and outline.
    """
    poly = np.asanyarray(polygon, dtype=np.float64).reshape(-1, 2)
    if len(poly) < 3:
        raise ExtractionError("an outline needs at least 3 points")
    H, W = photo.shape[:2]
    poly = np.clip(poly, [0, 0], [W - 1, H - 1])
    if abs(cv2.contourArea(poly.astype(np.float32))) < 1.0:
        raise ExtractionError("the outline encloses no area: give its corners in order around the scrap")
    x0, y0 = np.floor(poly.min(axis=0)).astype(int)
    x1, y1 = np.ceil(poly.max(axis=0)).astype(int) + 1
    # the inscribed rectangle is searched on a copy at most 240 px across (the search is pure Python: 0.6 s per
    # scrap at 400 px), then fitted to the outline at full resolution side by side, to the pixel. At 160 px the
    # fitting, greedy from a coarser start, settled 3 % of area short on the real photo's wavy-edged scrap
    # (10.10 × 8.05 in where 400 px finds 10.41 × 8.03); at 240 px within 0.3 %
    scale = min(1.0, 240.0 / max(x1 - x0, y1 - y0, 1))
    mw, mh = max(1, int((x1 - x0) * scale)), max(1, int((y1 - y0) * scale))
    mask = np.zeros((mh, mw), np.uint8)
    cv2.fillPoly(mask, [np.round((poly - [x0, y0]) * scale).astype(np.int32)], 1)
    rx, ry, rw, rh = largest_inscribed_rectangle(mask.astype(bool))
    if rw == 0 or rh == 0:
        raise ExtractionError("the outline encloses no area")
    full = np.zeros((y1 - y0, x1 - x0), np.uint8)
    cv2.fillPoly(full, [np.round(poly - [x0, y0]).astype(np.int32)], 1)
    start = (int(np.ceil(rx / scale)) + 1, int(np.ceil(ry / scale)) + 1,
             max(1, int(np.floor(rw / scale)) - 2), max(1, int(np.floor(rh / scale)) - 2))
    gx, gy, gw, gh = _grow_rectangle(full.astype(bool), start)
    fx0, fy0, fx1, fy1 = x0 + gx, y0 + gy, x0 + gx + gw, y0 + gy + gh
    crop = photo[fy0:fy1, fx0:fx1]
    small = cv2.resize(crop, (min(96, crop.shape[1]), min(96, crop.shape[0])), interpolation=cv2.INTER_AREA)
    px = small.reshape(-1, 3).astype(np.float64) / 255.0
    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(crop)).save(buf, format="PNG")
    area_px = cv2.contourArea(poly.astype(np.float32))
    return ExtractedScrap(
        polygon=tuple((round(float(x), 1), round(float(y), 1)) for x, y in poly),
        rect_px=(int(fx0), int(fy0), int(fx1 - fx0), int(fy1 - fy0)),
        x_in=round(float(fx0 / ppi), 3), y_in=round(float(fy0 / ppi), 3),
        width_in=round(float((fx1 - fx0) / ppi), 3), height_in=round(float((fy1 - fy0) / ppi), 3),
        outline_area_in2=round(float(area_px / ppi**2), 3),
        avg_rgb=tuple(float(c) for c in px.mean(axis=0)),  # type: ignore[arg-type]
        dominant_rgb=tuple(float(c) for c in dominant_colour(px)),  # type: ignore[arg-type]
        crop_png=buf.getvalue(), confidence=round(float(confidence), 3))


_NO_SQUARE = ("No 1-inch calibration square was found. Put a square of white paper, exactly 1 inch on each side, "
              "in the top-left corner of the photo, on the background and away from the scraps; photograph from "
              "straight above in even light, with a background that contrasts with both paper and fabric.")


def _work_copy(photo: np.ndarray) -> tuple[np.ndarray, float]:
    H, W = photo.shape[:2]
    scale = min(1.0, WORK_PX / max(H, W))
    if scale >= 1:
        return photo, 1.0
    return cv2.resize(photo, (int(W * scale), int(H * scale)), interpolation=cv2.INTER_AREA), scale


def _outer_contours(mask: np.ndarray) -> list[np.ndarray]:
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    return [c for c in contours if cv2.contourArea(c) >= 30]


def _calibrate(photo: np.ndarray, square_in: float, corners: Sequence[Point] | None,
               target_in: tuple[float, float] | None) -> tuple[np.ndarray, np.ndarray, tuple[float, float], str]:
    """(the target's corners in the uploaded photo TL, TR, BR, BL; the rough ones; its size; the method)."""
    if corners is not None:
        quad = _order_quad(np.asarray(corners, np.float64))
        size = target_in or (square_in, square_in)
        gray = cv2.cvtColor(photo, cv2.COLOR_RGB2GRAY)
        # marked corners snapped to the target's edges when it has clear ones (a sheet of paper), else as marked
        return _refine_quad(gray, quad), quad, size, "corners"
    work, scale = _work_copy(photo)
    contours = _outer_contours(_contrast(work).strong)
    sq = _find_square(contours, work)
    if sq is None:
        raise ExtractionError(_NO_SQUARE)
    rough = _quad_of(contours[sq]) / scale
    gray = cv2.cvtColor(photo, cv2.COLOR_RGB2GRAY)
    return _refine_quad(gray, rough), rough, (square_in, square_in), "square"


def extract_photo(data: bytes, *, min_scrap_in: float = 1.0, square_in: float = CALIBRATION_SQUARE_IN,
                  corners: Sequence[Point] | None = None, target_in: tuple[float, float] | None = None,
                  pixels_per_inch: float | None = None) -> PhotoExtraction:
    """Calibrate on the target and extract every scrap of a photo.

    Parameters
    ----------
    data : bytes
        A JPEG or PNG file.
    min_scrap_in : float
        A region's shortest side, inches, to be a scrap.
    square_in : float
        The paper square's side, inches (a larger one also rectifies a tilted photo).
    corners : sequence of 4 (x, y) or None
        Four corners of the uploaded photo (pixels, any order) marking a target of ``target_in`` inches, in place of
        the paper square being searched for.
    target_in : (width, height) float or None
        The marked target's size, inches.
    pixels_per_inch : float or None
        Replaces the scale the target gives (the user's correction; the target still rectifies a tilted photo).

    Returns
    -------
    PhotoExtraction
        The calibration, the scraps, the regions it was unsure of, and the rectified photo when it was tilted.

    Raises
    ------
    ExtractionError
        No calibration square, or no scrap, with what to change in the photo.
    """
    photo = _decode(data)
    quad0, _, size_in, method = _calibrate(photo, square_in, corners, target_in)
    measured, Hm, ppi, quad = _rectify(photo, quad0, size_in)
    if pixels_per_inch is not None:
        ppi, method = float(pixels_per_inch), "given"
    H, W = measured.shape[:2]
    work, scale = _work_copy(measured)
    contrast = _contrast(work, measured)
    contours = _outer_contours(contrast.strong)
    # the target is no scrap: whatever outline holds its centre is left out
    tc = tuple(float(v) for v in quad.mean(axis=0) * scale)
    contours = [c for c in contours if cv2.pointPolygonTest(c, tc, False) < 0]
    min_area_work = (min_scrap_in * ppi * scale) ** 2
    faint, unsure = _faint_regions(work, contrast, min_area_work)
    # a faint scrap's print matches the background in patches, some at its edge: bays up to 1/2 in across are
    # closed (a scrap is one piece of cloth; a closing keeps a rectangle's corners)
    d = max(5, int(round(BAY_IN * ppi * scale)) | 1)
    bays = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (d, d))
    for m in faint:  # each low-contrast scrap's largest outline; the clear patches of its print are part of it
        cs, _ = cv2.findContours(cv2.morphologyEx(m, cv2.MORPH_CLOSE, bays), cv2.RETR_EXTERNAL,
                                 cv2.CHAIN_APPROX_SIMPLE)
        if cs:
            outline = max(cs, key=cv2.contourArea)
            contours = [c for c in contours if not _within(c, outline)]
            contours.append(outline)
    bg_full = _background_of(measured)
    scraps = []
    for c in contours:
        if cv2.contourArea(c) < min_area_work:
            continue
        poly = _refine_outline(measured, c, scale, bg_full)
        if poly is None:
            poly = _upscaled_outline(c, scale)
        inside = np.zeros(work.shape[:2], np.uint8)
        cv2.fillPoly(inside, [np.round(poly * scale).astype(np.int32)], 1)
        confidence = float((contrast.dist[inside > 0] > contrast.t_low).mean()) if inside.any() else 0.0
        try:
            e = scrap_from_polygon(measured, poly, ppi, confidence)
        except ExtractionError:
            continue
        # the rectangle is cut from the pixel-fine outline; the outline kept (drawn, dragged by its corners to
        # correct it) is simplified to within 0.2 % of its perimeter: a few handles, not a hundred
        c32 = np.asarray(poly, np.float32).reshape(-1, 1, 2)
        simple = cv2.approxPolyDP(c32, 0.002 * cv2.arcLength(c32, True), True).reshape(-1, 2)
        scraps.append(replace(e, polygon=tuple((round(float(x), 1), round(float(y), 1)) for x, y in simple)))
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
    pt = lambda q: tuple((round(float(x), 2), round(float(y), 2)) for x, y in q)  # noqa: E731
    calibration = Calibration(round(float(ppi), 3), pt(quad), method, pt(quad0),
                              None if Hm is None else tuple(tuple(float(v) for v in row) for row in Hm),  # type: ignore[misc]
                              size_in)
    return PhotoExtraction(W, H, calibration, tuple(_reading_order(scraps)), uncertain,
                           None if Hm is None else measured)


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
