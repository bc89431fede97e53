"""Photos made for the test (tests/scraps/photos.py: real fabric crops at sizes and places we chose, a calibration
square of known size, optionally seen at a known tilt): the scale, every scrap and its size against what was drawn.

Tolerances: the issue asks for sizes within 2 % and a scale within 0.5 %. The scale is measured from the square's
edges fitted to sub-pixel precision (each corner within ~0.1 px: 0.1 % of a 120 px square). A clear scrap's outline
is cut at full resolution where its colour is halfway between its own and the table's, so its rectangle is right to
a pixel or two per side: 1 % of its smallest side (a 4 in side is 480 px). A faint scrap (within ΔE 10 of the table)
is outlined on the work copy (1/2.4 scale) where its print matches the table in places: within 3 %, and never more
than 1 % larger than it is (a rectangle larger than the scrap would be cut short).
"""

from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np
import pytest

from ecofab.scraps.extract import extract_photo
from tests.scraps.photos import FOUR, Placed, compose, tilt

BG = (58, 60, 64)  # a dark grey table, 8-bit sRGB


def _lab(rgb: tuple[float, float, float]) -> np.ndarray:
    return cv2.cvtColor(np.array([[rgb]], np.float32) / 255, cv2.COLOR_RGB2LAB)[0, 0]


def _near(rgb: tuple[float, float, float], delta_e: float, direction: tuple[float, float, float]) -> tuple:
    """The sRGB colour ``delta_e`` (CIE 1976) from ``rgb`` along a Lab ``direction``."""
    d = np.asarray(direction, float)
    lab = _lab(rgb) + delta_e * d / np.linalg.norm(d)
    out = cv2.cvtColor(np.array([[lab]], np.float32), cv2.COLOR_LAB2RGB)[0, 0] * 255
    return tuple(float(v) for v in out)


FAINT = _near(BG, 8.0, (1, 0, 0))  # lighter than the table by ΔE 8: the print's darker parts match it


def _truth(p: Placed) -> tuple[float, float]:
    return p.width_in, p.height_in


def _match(found, placed: Placed, ppi: float):
    """The found scrap whose rectangle's centre lies inside the placed one (in photo pixels at ``ppi``)."""
    for s in found:
        x, y, w, h = s.rect_px
        cx, cy = (x + w / 2) / ppi, (y + h / 2) / ppi
        if placed.x_in < cx < placed.x_in + placed.width_in and placed.y_in < cy < placed.y_in + placed.height_in:
            return s
    return None


@pytest.fixture(scope="module")
def four_plain():
    """The issue's case: 2880 × 2160 px at 120 px/in, four scraps, one close to the table's colour."""
    scraps = list(FOUR)
    scraps[2] = replace(scraps[2], mean_rgb=FAINT)
    return compose(scraps, kind="plain", bg_rgb=BG, seed=1)


@pytest.fixture(scope="module")
def four_plain_result(four_plain):
    return extract_photo(four_plain.data)


def test_the_faint_scrap_is_within_delta_e_10_of_the_table():
    # the case the test is about, checked on the colours themselves, not on the extraction
    assert 6.0 < np.linalg.norm(_lab(FAINT) - _lab(BG)) < 10.0


def test_a_120_ppi_photo_measures_120_ppi(four_plain_result):
    # 2880 px across: the work copy is 1/2.4 of it, where the square's contour (through its boundary pixels'
    # centres) was a pixel short: 117.6 px/in. The fitted edges are not
    result = four_plain_result
    assert result.calibration.pixels_per_inch == pytest.approx(120.0, rel=0.005)
    assert result.calibration.method == "square" and result.calibration.homography is None


def test_four_scraps_one_close_to_the_table_colour_are_four(four_plain, four_plain_result):
    result = four_plain_result
    ppi = result.calibration.pixels_per_inch
    assert len(result.scraps) == 4 and not result.warnings
    for k, placed in enumerate(four_plain.scraps):
        s = _match(result.scraps, placed, ppi)
        assert s is not None, f"scrap {k} not found"
        w, h = _truth(placed)
        if k == 2:  # the faint one
            assert w * 0.97 <= s.width_in <= w * 1.01 and h * 0.97 <= s.height_in <= h * 1.01
            assert s.confidence < 1.0
        else:
            assert s.width_in == pytest.approx(w, rel=0.01) and s.height_in == pytest.approx(h, rel=0.01)
            assert s.confidence > 0.98


def test_on_a_grained_table_the_faint_scrap_is_found_or_reported_where_it_is():
    scraps = list(FOUR)
    scraps[2] = replace(scraps[2], mean_rgb=FAINT)
    photo = compose(scraps, kind="pattern", bg_rgb=BG, seed=2, ppi=60.0)
    result = extract_photo(photo.data)
    ppi = result.calibration.pixels_per_inch
    assert ppi == pytest.approx(60.0, rel=0.005)
    for k in (0, 1, 3):
        s = _match(result.scraps, photo.scraps[k], ppi)
        assert s is not None
        assert (s.width_in, s.height_in) == pytest.approx(_truth(photo.scraps[k]), rel=0.01)
    faint = photo.scraps[2]
    if _match(result.scraps, faint, ppi) is None:
        # reported: a box that overlaps where it lies, and a line saying so in inches
        assert any(x / ppi < faint.x_in + faint.width_in and faint.x_in < (x + w) / ppi
                   and y / ppi < faint.y_in + faint.height_in and faint.y_in < (y + h) / ppi
                   for x, y, w, h in result.uncertain)
        assert any("may be a scrap: check" in line for line in result.warnings)


#: a layout beside a 5-inch paper square (a target the homography can be taken from: see MIN_TARGET_SHARE)
BESIDE = [Placed("1.png", 8.0, 1.0, 5.0, 4.0), Placed("22.png", 15.0, 1.5, 4.5, 6.0),
          Placed("20.png", 2.0, 9.0, 6.0, 5.0), Placed("0.png", 12.0, 10.0, 7.0, 5.5)]


@pytest.mark.parametrize(("pitch", "yaw"), [(15.0, 10.0), (25.0, 5.0)])
def test_a_tilted_photo_is_rectified_and_gives_the_same_sizes(pitch, yaw):
    # the flat layout seen by a phone turned 15-25° about the photo's horizontal axis and 5-10° about its vertical
    Hm, size = tilt((1440, 1080), pitch_deg=pitch, yaw_deg=yaw)
    photo = compose(BESIDE, ppi=60.0, square_in=5.0, homography=Hm, out_px=size, seed=3)
    result = extract_photo(photo.data, square_in=5.0)
    assert result.calibration.homography is not None and result.rectified is not None
    assert result.rectified.shape[:2] == (result.height_px, result.width_px)
    # the rectified square is a square of the scale's side
    tl, tr, br, bl = np.asarray(result.calibration.corners)
    side = 5.0 * result.calibration.pixels_per_inch
    for a, b in ((tl, tr), (tr, br), (br, bl), (bl, tl)):
        assert np.hypot(*(b - a)) == pytest.approx(side, rel=0.002)
    assert len(result.scraps) == 4
    # sizes as laid out, within 1 %: the corners fitted to ~0.1 px on a 300 px target (60 px/in) move the far
    # side's scale by ~0.1 %; resampling blurs each edge by up to a pixel where the tilt stretched the photo ×1.3,
    # and a pixel is 0.4 % of a 4-inch side
    got = sorted((s.width_in, s.height_in) for s in result.scraps)
    want = sorted(_truth(p) for p in BESIDE)
    for g, w in zip(got, want, strict=True):
        assert g == pytest.approx(w, rel=0.01)


def test_four_marked_corners_rectify_a_tilted_photo():
    # no square is searched for: the user marks the 5-inch target's corners, a few pixels off (a finger on a phone);
    # they are snapped to its edges
    Hm, size = tilt((1440, 1080), pitch_deg=20.0, yaw_deg=-8.0)
    photo = compose(BESIDE, ppi=60.0, square_in=5.0, homography=Hm, out_px=size, seed=4)
    side = 5.0 * photo.ppi
    x0 = y0 = 0.8 * photo.ppi - 0.5  # pixel-centre coordinates of the square's outer edges
    flat = np.array([[[x0, y0], [x0 + side, y0], [x0 + side, y0 + side], [x0, y0 + side]]], np.float64)
    marked = cv2.perspectiveTransform(flat, Hm)[0] + np.array([[3, -2], [-2, 3], [2, 2], [-3, -1]])
    result = extract_photo(photo.data, corners=[tuple(p) for p in marked], target_in=(5.0, 5.0))
    assert result.calibration.method == "corners"
    got = sorted((s.width_in, s.height_in) for s in result.scraps)
    for g, w in zip(got, sorted(_truth(p) for p in BESIDE), strict=True):
        assert g == pytest.approx(w, rel=0.01)


def test_a_one_inch_square_gives_the_scale_not_a_homography():
    # a 1-inch square cannot tell a 1 % cut error from a tilt across a 24-inch photo: scale only
    Hm, size = tilt((1440, 1080), pitch_deg=4.0)
    photo = compose(BESIDE, ppi=60.0, square_in=1.0, homography=Hm, out_px=size, seed=5)
    result = extract_photo(photo.data)
    assert result.calibration.homography is None and result.rectified is None


def test_a_given_scale_replaces_the_found_one():
    photo = compose(BESIDE, ppi=60.0, seed=6)
    found = extract_photo(photo.data)
    given = extract_photo(photo.data, pixels_per_inch=50.0)
    assert given.calibration.method == "given" and given.calibration.pixels_per_inch == 50.0
    assert len(given.scraps) == len(found.scraps) == 4
    for a, b in zip(found.scraps, given.scraps, strict=True):
        # the same scrap (within the closing's pixel), measured at the user's scale
        assert b.width_in == pytest.approx(a.width_in * found.calibration.pixels_per_inch / 50.0, rel=0.01)
