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
    # the 1-inch paper square is about 52 px wide in this half-size copy of the photo
    assert result.calibration.pixels_per_inch == pytest.approx(52.2, abs=1.5)
    assert len(result.scraps) == 4
    for s in result.scraps:
        assert 9.5 < s.width_in < 10.6 and 7.4 < s.height_in < 8.6
        assert s.width_in * s.height_in <= s.outline_area_in2  # the rectangle lies inside the outline
        assert Image.open(io.BytesIO(s.crop_png)).size == s.rect_px[2:]
        r, g, b = s.avg_rgb
        assert r > g and r > b  # the fabrics are reds and oranges
    xs = [s.x_in for s in result.scraps]
    assert xs[0] < xs[1] and xs[2] < xs[3]  # reading order: two rows, left to right


def test_an_edited_outline_is_recomputed():
    photo = np.asarray(Image.open(PHOTO).convert("RGB"))
    first = extract_photo(PHOTO.read_bytes()).scraps[0]
    x, y, w, h = first.rect_px
    half = [(x, y), (x + w / 2, y), (x + w / 2, y + h), (x, y + h)]  # the user keeps only the left half
    edited = scrap_from_polygon(photo, np.array(half), 52.2)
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
