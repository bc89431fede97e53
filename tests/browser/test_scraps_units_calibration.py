"""ScrapPack in Chromium (issue 39): the photo's scale shown and corrected on the page, and the page in centimetres
— library sizes, the design form's seam allowance, the instructions and the PDF — on a laptop and on a phone."""

import io
import re

import pypdf
import pytest
from playwright.sync_api import expect

from tests.browser.conftest import mode_page, shot
from tests.browser.test_scraps_workflow import api_json, wait_for_options
from tests.conftest import FIXTURES

pytestmark = pytest.mark.browser
PHOTO = FIXTURES / "scraps" / "fabric_scraps_half.jpg"
ETSY_CSV = FIXTURES / "scraps" / "etsy_bag_sizes.csv"


@pytest.fixture
def screen(browser, request, width):
    with mode_page(browser, request, viewport={"width": width, "height": 844 if width < 600 else 800},
                   accept_downloads=True) as pg:
        pg.width = width
        yield pg


@pytest.mark.parametrize("width", [1280, 390])
def test_the_scale_is_shown_and_corrected_and_the_page_speaks_centimetres(screen):
    page = screen
    page.goto("/scraps/")
    page.get_by_label("New set name").fill(f"Metric {page.width}")
    page.get_by_role("button", name="Create set").click()
    page.get_by_label(re.compile("Photos of scraps")).set_input_files(str(PHOTO))
    overlay = page.get_by_role("img", name=re.compile("4 scraps found"))
    expect(overlay.locator("polygon.scrap-outline")).to_have_count(4, timeout=60_000)
    set_id = next(s["id"] for s in api_json(page, "/api/scraps/sets") if s["name"] == f"Metric {page.width}")
    found = api_json(page, f"/api/scraps/sets/{set_id}")
    ppi = found["photos"][0]["pixels_per_inch"]

    # the scale is shown with where it came from
    readout = page.locator(".calibration-readout")
    expect(readout).to_contain_text(f"{ppi:.1f} pixels per inch")
    expect(readout).to_contain_text("found from the 1-inch square")
    shot(page, f"scraps-calibration-{page.width}.png")

    # corrected: half the pixels per inch, every scrap of the photo twice the size
    page.get_by_label("Photo scale (pixels per inch)").fill(f"{ppi / 2:.3f}")
    page.get_by_role("button", name="Set the scale").click()
    expect(readout).to_contain_text("set by you")
    expect(page.get_by_role("status")).to_contain_text("measured again")
    halved = api_json(page, f"/api/scraps/sets/{set_id}")
    for a, b in zip(found["scraps"], halved["scraps"], strict=True):
        assert b["width_in"] == pytest.approx(2 * a["width_in"], abs=0.01)
    page.get_by_role("button", name="Use the found scale").click()
    expect(readout).to_contain_text("found from the 1-inch square")
    back = api_json(page, f"/api/scraps/sets/{set_id}")
    assert [s["width_in"] for s in back["scraps"]] == [s["width_in"] for s in found["scraps"]]

    # centimetres: the library's sizes, then the design form's seam allowance and the instructions (the Etsy bag's
    # sizes beside the photo's four, so that the first side has strips to choose from)
    page.get_by_label(re.compile("Sizes measured by hand")).set_input_files(str(ETSY_CSV))
    library = page.get_by_role("list", name="Scrap library")
    expect(library.get_by_role("listitem")).to_have_count(84, timeout=60_000)
    expect(library).to_contain_text('"')
    page.get_by_role("group", name="Units").get_by_role("button", name="cm").click()
    expect(library).to_contain_text(" cm")
    expect(library).not_to_contain_text('"')
    page.get_by_role("tab", name=re.compile("Design")).click()
    seam = page.get_by_label("Seam allowance (cm)")
    expect(seam).to_have_value("0.75")
    page.get_by_role("button", name="Start a new design").click()
    expect(page.get_by_text("Saved · step 0")).to_be_visible()
    designs = api_json(page, f"/api/scraps/sessions?set_id={set_id}")
    assert api_json(page, f"/api/scraps/sessions/{designs[0]['id']}")["settings"]["units"] == "cm"
    wait_for_options(page)
    page.get_by_role("list", name="Strip options").get_by_role("button").first.click()
    page.get_by_role("button", name="Sew this strip on").click()
    expect(page.get_by_test_id("metric-strips")).to_have_text("1")
    page.get_by_role("button", name="Preview the instructions").click()
    expect(page.locator(".instruction-step")).to_have_count(1)
    expect(page.get_by_text(re.compile("0.75 cm seam allowance")).first).to_be_visible()
    shot(page, f"scraps-cm-instructions-{page.width}.png")
    with page.expect_download() as dl:
        page.get_by_role("button", name="Download PDF").click()
    text = "\n".join(p.extract_text() for p in pypdf.PdfReader(io.BytesIO(open(dl.value.path(), "rb").read())).pages)
    assert "0.75 cm seam allowance" in text and '"' not in text.replace("“", "").replace("”", "")
