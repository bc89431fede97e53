import numpy as np
import pytest

from ecofab.scraps.colours import bin_scraps, distance_matrix, rgb_to_lab, suggest_bin_count
from ecofab.scraps.inventory import ScrapSetError, load_image_folder, parse_size_csv, read_ppi
from tests.scraps.helpers import FABSCRAP, POLYGONS


def test_cropped_images_are_read_at_their_pixels_per_inch():
    scraps = load_image_folder(FABSCRAP)
    assert read_ppi(FABSCRAP) == 100
    first = scraps[0]  # 0.png is 183 x 185 px at 100 px/in
    assert (first.name, first.width_in, first.height_in) == ("0.png", 1.83, 1.85)
    # the published inventory lists its mean colour as #c5132c
    assert first.avg_rgb == pytest.approx((0xC5 / 255, 0x13 / 255, 0x2C / 255), abs=0.02)
    assert len(scraps) == 12


def test_a_folder_without_a_scale_says_how_to_give_it(tmp_path):
    (tmp_path / "a.png").write_bytes((FABSCRAP / "0.png").read_bytes())
    with pytest.raises(ScrapSetError, match="pixels per inch"):
        load_image_folder(tmp_path)
    assert load_image_folder(tmp_path, ppi=50)[0].width_in == pytest.approx(3.66)


def test_size_csv_and_its_errors_name_the_line():
    scraps = parse_size_csv("name,width_in,height_in,colour\nred,4,6,#ff0000\nblue,3.5,2,#0000ff\n")
    assert [(s.name, s.width_in, s.height_in) for s in scraps] == [("red", 4, 6), ("blue", 3.5, 2)]
    assert scraps[0].avg_rgb == (1.0, 0.0, 0.0)
    with pytest.raises(ScrapSetError, match="line 3: width_in and height_in must be numbers") as err:
        parse_size_csv("name,width_in,height_in\nok,1,2\nbad,wide,2\n")
    assert err.value.line == 3
    with pytest.raises(ScrapSetError, match="line 2: colour 'reddish'"):
        parse_size_csv("name,width_in,height_in,colour\nx,1,2,reddish\n")
    with pytest.raises(ScrapSetError, match="header"):
        parse_size_csv("a,b\n1,2\n")


def test_lab_and_cie94_textile_distance_on_known_colours():
    assert rgb_to_lab([1.0, 1.0, 1.0]) == pytest.approx([100.0, 0.0, 0.0], abs=0.01)
    d = distance_matrix(np.array([[1.0, 0, 0], [1.0, 0, 0], [0, 0, 1.0]]), "colour")
    assert d[0, 1] == 0 and d[0, 2] > 40 and d[0, 2] == pytest.approx(d[2, 0])
    # textile weights halve the lightness term: a pure lightness step of 10 gives ΔE94 = 5
    grey = np.array([[0.5, 0.5, 0.5], [0.6, 0.6, 0.6]])
    lab = rgb_to_lab(grey)
    assert distance_matrix(grey, "colour")[0, 1] == pytest.approx(abs(lab[0, 0] - lab[1, 0]) / 2, rel=1e-3)


def test_tone_is_circular_and_brightness_is_not():
    red_low, red_high = [1.0, 0.0, 0.02], [1.0, 0.02, 0.0]  # hues just either side of 0
    assert distance_matrix(np.array([red_low, red_high]), "tone")[0, 1] < 0.02
    assert distance_matrix(np.array([[0.05] * 3, [0.95] * 3]), "brightness")[0, 1] == pytest.approx(0.9)


def test_binning_groups_similar_colours_and_suggests_a_count():
    rgb = [[0.9, 0.1, 0.1], [0.85, 0.12, 0.1], [0.1, 0.2, 0.9], [0.12, 0.22, 0.85], [0.1, 0.8, 0.2], [0.12, 0.75, 0.2]]
    labels, k = bin_scraps(rgb, "colour")
    assert k == 3
    assert labels[0] == labels[1] and labels[2] == labels[3] and labels[4] == labels[5]
    assert len(set(labels)) == 3
    assert bin_scraps(rgb, "tone", 2)[1] == 2
    assert suggest_bin_count(distance_matrix(np.array(rgb), "colour")) == 3


def test_fabscrap_fixture_bins_by_brightness_in_ascending_order():
    scraps = load_image_folder(FABSCRAP)
    labels, k = bin_scraps([s.avg_rgb for s in scraps], "brightness", 3)
    values = [max(s.avg_rgb) for s in scraps]
    means = [np.mean([v for v, lab in zip(values, labels, strict=True) if lab == b]) for b in range(k)]
    assert means == sorted(means)


def test_segmenter_polygons_give_their_inscribed_rectangle_at_the_calibration_scale():
    from PIL import Image

    assert read_ppi(POLYGONS) == 114  # scrap1_calib.png is 114 x 111 px: its longer side is one inch
    scraps = load_image_folder(POLYGONS)
    assert [s.name for s in scraps] == ["scrap1_polygon-01.png", "scrap1_polygon-04.png"]  # the square is not a scrap
    for s in scraps:
        w_px, h_px = Image.open(POLYGONS / s.name).size
        # the rectangle lies inside the polygon, so inside its bounding box, and keeps most of it
        assert s.width_in < w_px / 114 and s.height_in < h_px / 114
        assert s.width_in * s.height_in > 0.6 * (w_px / 114) * (h_px / 114)
