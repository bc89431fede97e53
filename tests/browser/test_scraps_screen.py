"""ScrapPack, screen 1 (issue 4, in progress): a scrap set from a photo, a CSV and cropped images."""

import re

import pytest
from playwright.sync_api import expect

from tests.conftest import FIXTURES

pytestmark = pytest.mark.browser
PHOTO = FIXTURES / "scraps" / "fabric_scraps_half.jpg"


def test_a_photo_is_extracted_drawn_and_added_to_the_library(page, tmp_path):
    page.goto("/scraps/")
    page.get_by_label("New set name").fill("Tote bag scraps")
    page.get_by_role("button", name="Create set").click()
    page.get_by_label(re.compile("Photos of scraps")).set_input_files(str(PHOTO))

    overlay = page.get_by_role("img", name=re.compile(r"fabric_scraps_half\.jpg: 4 scraps found, 5\d pixels per inch"))
    expect(overlay).to_be_visible(timeout=30_000)
    expect(overlay.locator("polygon.scrap-outline")).to_have_count(4)
    expect(overlay.locator("rect.scrap-rect")).to_have_count(4)
    library = page.get_by_role("list", name="Scrap library")
    expect(library.get_by_role("listitem")).to_have_count(4)
    expect(page.get_by_text(re.compile(r"^4 scraps, 3\d\d\.\d in² in all$"))).to_be_visible()

    csv = tmp_path / "measured.csv"
    csv.write_text("name,width_in,height_in,colour\nblue check,5,7,#2040a0\nyellow,3.5,4,#e0c020\n")
    page.get_by_label(re.compile("Sizes measured by hand")).set_input_files(str(csv))
    expect(library.get_by_role("listitem")).to_have_count(6)
    expect(library.get_by_text('5" × 7"')).to_be_visible()

    page.get_by_role("button", name="Delete yellow").click()
    expect(library.get_by_role("listitem")).to_have_count(5)

    page.reload()  # the set is on the server: it is still there, with the same scraps
    expect(page.get_by_role("list", name="Scrap library").get_by_role("listitem")).to_have_count(5)
    page.screenshot(path=str(tmp_path / "scraps-screen.png"), full_page=True)


def test_a_photo_without_a_square_says_what_to_fix(page, tmp_path):
    from PIL import Image

    Image.new("RGB", (400, 300), (30, 30, 30)).save(tmp_path / "dark.png")
    page.goto("/scraps/")
    page.get_by_role("button", name="Create set").click()
    page.get_by_label(re.compile("Photos of scraps")).set_input_files(str(tmp_path / "dark.png"))
    expect(page.get_by_role("alert")).to_contain_text("1-inch", timeout=20_000)
