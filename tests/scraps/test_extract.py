import io

import numpy as np
import pytest
from PIL import Image

from ecofab.scraps.extract import ExtractionError, extract_photo, largest_inscribed_rectangle, scrap_from_polygon
from tests.scraps.helpers import PHOTO


def test_largest_inscribed_rectangle_of_an_l_shape():
    mask = np.zeros((10, 12), bool)
    mask[0:10, 0:4] = True   # a 4 x 10 column
    mask[6:10, 0:12] = True  # a 12 x 4 foot
    assert largest_inscribed_rectangle(mask) == (0, 6, 12, 4)
    assert largest_inscribed_rectangle(np.zeros((3, 3), bool))[2:] == (0, 0)


def test_the_real_photo_gives_the_square_and_four_scraps():
    result = extract_photo(PHOTO.read_bytes())
    # the 1-inch paper square, measured by hand in this half-size copy of the photo where the grey levels cross
    # halfway between table (~70) and paper (~247): row 95 from x 49.2 to 99.8, column 75 from y 70.0 to 120.8
    assert result.calibration.pixels_per_inch == pytest.approx(50.7, abs=0.3)
    assert len(result.scraps) == 4 and not result.uncertain
    for s in result.scraps:
        assert 9.5 < s.width_in < 10.6 and 7.4 < s.height_in < 8.6
        assert s.width_in * s.height_in <= s.outline_area_in2  # the rectangle lies inside the outline
        assert Image.open(io.BytesIO(s.crop_png)).size == s.rect_px[2:]
        r, g, b = s.avg_rgb
        assert r > g and r > b  # the fabrics are reds and oranges
    xs = [s.x_in for s in result.scraps]
    assert xs[0] < xs[1] and xs[2] < xs[3]  # reading order: two rows, left to right


def _table_photo(second_scrap_rgb, seed: int, weave: bool = False) -> bytes:
    """A dark grey table at 100 px/in, uneven light across it, a 1-inch white square top left, a cream 4 × 3 in
    scrap, and a 3 1/2 × 2 1/2 in second scrap of the colour given (with a fine weave if asked)."""
    rng = np.random.default_rng(seed)
    img = np.full((1200, 1600, 3), 60.0)
    img += np.linspace(-6, 6, 1600)[None, :, None]
    img[40:140, 40:140] = 245
    img[300:600, 300:700] = (225, 215, 190)
    second = np.array(second_scrap_rgb, float)[None, None, :].repeat(250, 0).repeat(350, 1)
    if weave:
        second += 6 * np.sin(np.arange(900, 1250) / 3.0)[None, :, None]
    img[600:850, 900:1250] = second
    img += rng.normal(0, 3, img.shape)
    buf = io.BytesIO()
    Image.fromarray(np.clip(img, 0, 255).astype(np.uint8)).save(buf, format="JPEG", quality=90)
    return buf.getvalue()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_navy_scrap_on_a_dark_grey_table_is_found(seed):
    # Otsu's threshold falls between the table and the cream scrap; the navy one is below it (found 1 of 2)
    result = extract_photo(_table_photo((30, 35, 72), seed, weave=True))
    ppi = result.calibration.pixels_per_inch
    assert ppi == pytest.approx(100, rel=0.03)
    assert len(result.scraps) == 2 and not result.uncertain
    navy = max(result.scraps, key=lambda s: s.rect_px[0])
    # its true size, measured at the photo's own scale (the square read a little small), within 1/8 in
    assert navy.width_in == pytest.approx(350 / ppi, abs=0.125)
    assert navy.height_in == pytest.approx(250 / ppi, abs=0.125)
    assert navy.avg_rgb[2] > navy.avg_rgb[0]  # blue, not the table's grey


def test_a_region_barely_off_the_background_is_flagged_not_guessed():
    # a little off the table's colour (under the faint-scrap threshold): no outline is made up, the region is
    # reported for the user to check
    result = extract_photo(_table_photo((74, 69, 83), 1))
    assert len(result.scraps) == 1
    assert len(result.uncertain) == 1
    x, y, w, h = result.uncertain[0]
    assert abs(x - 900) < 20 and abs(y - 600) < 20 and abs(w - 350) < 30 and abs(h - 250) < 30


def test_an_edited_outline_is_recomputed():
    photo = np.asarray(Image.open(PHOTO).convert("RGB"))
    result = extract_photo(PHOTO.read_bytes())
    first, ppi = result.scraps[0], result.calibration.pixels_per_inch
    x, y, w, h = first.rect_px
    half = [(x, y), (x + w / 2, y), (x + w / 2, y + h), (x, y + h)]  # the user keeps only the left half
    edited = scrap_from_polygon(photo, np.array(half), ppi)
    assert edited.width_in == pytest.approx(first.width_in / 2, abs=0.15)
    assert edited.height_in == pytest.approx(first.height_in, abs=0.15)


def _png(array: np.ndarray) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(array).save(buf, format="PNG")
    return buf.getvalue()


def test_a_photo_without_a_square_says_how_to_retake_it():
    img = np.full((400, 600, 3), 30, np.uint8)
    img[100:300, 250:500] = (200, 60, 40)  # a scrap, but no paper square
    with pytest.raises(ExtractionError, match="top-left corner"):
        extract_photo(_png(img))


def test_a_photo_with_only_the_square_says_no_scraps():
    img = np.full((400, 600, 3), 30, np.uint8)
    img[20:60, 20:60] = 250  # a 40 px square
    with pytest.raises(ExtractionError, match="no scrap"):
        extract_photo(_png(img))


def test_not_a_photo():
    with pytest.raises(ExtractionError, match="not a readable photo"):
        extract_photo(b"GIF89a nope")
