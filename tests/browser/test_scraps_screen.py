"""ScrapPack, screens 1 and 2: a scrap set from a photo, a CSV and cropped images; colour bins."""

import re

import pytest
from playwright.sync_api import expect

from tests.browser.conftest import both_modes
from tests.conftest import FIXTURES

pytestmark = pytest.mark.browser
PHOTO = FIXTURES / "scraps" / "fabric_scraps_half.jpg"


@both_modes("page")
def test_a_photo_is_extracted_drawn_and_added_to_the_library(page, tmp_path):
    page.goto("/scraps/")
    page.get_by_label("New set name").fill("Tote bag scraps")
    page.get_by_role("button", name="Create set").click()
    page.get_by_label(re.compile("Photos of scraps")).set_input_files(str(PHOTO))

    overlay = page.get_by_role("img", name=re.compile(r"fabric_scraps_half\.jpg: 4 scraps found, 5\d pixels per inch"))
    expect(overlay).to_be_visible(timeout=60_000)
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
    expect(page.get_by_role("alert")).to_contain_text("1-inch", timeout=60_000)


@both_modes("page")
def test_bins_sort_move_rename_and_meta_bins_persist(page, tmp_path):
    csv = tmp_path / "colours.csv"
    csv.write_text("name,width_in,height_in,colour\n"
                   "red a,4,5,#d02020\nred b,4,6,#c81818\nred c,3,5,#e02828\n"
                   "blue a,4,5,#2030d0\nblue b,5,5,#1828c8\nblue c,3,4,#2838e0\n")
    page.goto("/scraps/")
    page.get_by_role("button", name="Create set").click()
    page.get_by_label(re.compile("Sizes measured by hand")).set_input_files(str(csv))
    expect(page.get_by_role("list", name="Scrap library").get_by_role("listitem")).to_have_count(6)
    page.get_by_role("tab", name="2. Bins").click()

    page.get_by_label("Number of bins").fill("2")
    page.get_by_role("button", name="Sort into bins").click()
    first, second = page.get_by_role("group", name="Bin bin 1"), page.get_by_role("group", name="Bin bin 2")
    expect(first.get_by_role("listitem")).to_have_count(3)
    expect(second.get_by_role("listitem")).to_have_count(3)
    reds = "bin 1" if first.get_by_text("red a").count() else "bin 2"
    blues = "bin 2" if reds == "bin 1" else "bin 1"

    page.get_by_label(f"Name of bin {reds}").fill("reds")
    page.get_by_label(f"Name of bin {reds}").press("Enter")
    expect(page.get_by_role("group", name="Bin reds")).to_be_visible()
    page.get_by_label("Move blue c to").select_option("reds")
    expect(page.get_by_role("group", name="Bin reds").get_by_role("listitem")).to_have_count(4)
    # drag and drop works too: red a back into the other bin
    target = page.get_by_role("group", name=f"Bin {blues}")
    page.get_by_role("group", name="Bin reds").get_by_text("red a").drag_to(target)
    expect(page.get_by_role("group", name=f"Bin {blues}").get_by_role("listitem")).to_have_count(3)

    page.get_by_label("Meta-bin name").fill("everything")
    page.get_by_role("checkbox", name="reds").check()
    page.get_by_role("checkbox", name=blues).check()
    page.get_by_role("button", name="Add meta-bin").click()
    expect(page.get_by_role("list", name="Meta-bins")).to_contain_text("everything")

    page.reload()
    expect(page.get_by_role("group", name="Bin reds").get_by_role("listitem")).to_have_count(3)
    expect(page.get_by_role("list", name="Meta-bins")).to_contain_text("everything")
    page.get_by_role("button", name="Remove bin reds").click()
    expect(page.get_by_role("group", name="Bin not in a bin").get_by_role("listitem")).to_have_count(3)


def test_an_outline_is_corrected_by_dragging_a_corner(page):
    page.goto("/scraps/")
    page.get_by_role("button", name="Create set").click()
    page.get_by_label(re.compile("Photos of scraps")).set_input_files(str(PHOTO))
    overlay = page.get_by_role("img", name=re.compile("4 scraps found"))
    expect(overlay.locator("polygon.scrap-outline")).to_have_count(4, timeout=60_000)
    first = overlay.locator("g[data-scrap]").first
    width_before = float(first.locator("rect.scrap-rect").get_attribute("width"))

    first.locator("polygon.scrap-outline").click()
    handles = first.locator("circle.vertex")
    expect(handles.first).to_be_visible()
    xs = handles.evaluate_all("els => els.map(e => Number(e.getAttribute('cx')))")
    rightmost = handles.nth(xs.index(max(xs)))
    box, outline = rightmost.bounding_box(), first.locator("polygon.scrap-outline").bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.down()
    page.mouse.move(outline["x"] + outline["width"] * 0.5, box["y"] + box["height"] / 2, steps=8)
    page.mouse.up()
    page.get_by_role("button", name="Save outline").click()

    expect(handles).to_have_count(0)
    rect = first.locator("rect.scrap-rect")
    expect(rect).not_to_have_attribute("width", str(int(width_before)))
    assert float(rect.get_attribute("width")) < width_before


def test_outline_points_are_added_and_removed_and_a_false_detection_is_deleted(page):
    page.goto("/scraps/")
    page.get_by_role("button", name="Create set").click()
    page.get_by_label(re.compile("Photos of scraps")).set_input_files(str(PHOTO))
    overlay = page.get_by_role("img", name=re.compile("4 scraps found"))
    expect(overlay.locator("polygon.scrap-outline")).to_have_count(4, timeout=60_000)
    first = overlay.locator("g[data-scrap]").first
    first.locator("polygon.scrap-outline").click()
    vertices = first.locator("circle.vertex")
    n = vertices.count()
    assert n >= 3
    add = first.locator("circle.vertex-add").first.bounding_box()
    page.mouse.move(add["x"] + add["width"] / 2, add["y"] + add["height"] / 2)
    page.mouse.down()
    page.mouse.move(add["x"] + add["width"] / 2 - 6, add["y"] + add["height"] / 2 - 6, steps=4)
    page.mouse.up()
    expect(vertices).to_have_count(n + 1)
    vertices.nth(1).dblclick()
    expect(vertices).to_have_count(n)
    page.get_by_role("button", name="Save outline").click()
    expect(vertices).to_have_count(0)

    overlay.locator("g[data-scrap]").nth(1).locator("polygon.scrap-outline").click()
    page.get_by_role("button", name="Not a scrap: delete it").click()
    after = page.get_by_role("img", name=re.compile("3 scraps found"))
    expect(after.locator("polygon.scrap-outline")).to_have_count(3)
    expect(page.get_by_role("list", name="Scrap library").get_by_role("listitem")).to_have_count(3)
