"""The knit-template page in real Chromium, used as a knitter would (issues 20, 33): open the hat, which comes with
its crown rule placed (no click on the view), mesh it, label a texture and decreases, complete the labelling,
generate the pattern, see its materials, schematic and a chart large enough to read, download its knitout and PDF;
reload and find the design and its shape (its stored layout read by id); at 390 px the view and the controls are
within reach; a stitch-patch size out of the server's bounds is refused at its field; a rule is placed with the
keyboard, then by clicking and dragging; upload Spot, place two C1 by clicking, mesh it, forbid every seam and see
why its pattern fails. Screenshots (1280×800 and 390×844) go to the test artifacts; timings are printed here."""

from __future__ import annotations

import gzip
import math
import re
import time

import pytest
from playwright.sync_api import expect

from tests.conftest import FIXTURES

from .conftest import both_modes, mode_page, shot

pytestmark = pytest.mark.browser
JOB_WAIT_MS = 240_000  # a meshing or pattern job on a shared 2-core machine: generous, never a pass condition


@pytest.fixture
def knit(browser, request):
    with mode_page(browser, request, viewport={"width": 1280, "height": 800}, accept_downloads=True) as pg:
        pg.goto("/knit/")
        yield pg


def _click_view(page, fx: float, fy: float) -> None:
    """Click the 3-D view at a fraction of its width and height."""
    box = page.get_by_test_id("knit-view").bounding_box()
    page.mouse.click(box["x"] + fx * box["width"], box["y"] + fy * box["height"])


@both_modes("knit")
def test_hat_from_crown_rule_to_pattern_and_back_after_a_reload(knit, browser, request):
    page = knit
    shot(page, "knit-empty-desktop.png")
    page.get_by_label("Start from a shape").select_option("hat")
    expect(page.get_by_test_id("mesh-summary")).to_contain_text("1 opening")
    # a hat is a disc (χ 1): it needs one closing rule, and comes with it placed at the crown — nothing to click
    budget = page.get_by_test_id("budget")
    expect(budget).to_have_text(re.compile(r"χ = 1: the rules add up \(C3\)"))
    expect(page.get_by_test_id("suggested-note")).to_contain_text("suggested rules are placed (C3)")
    placed = page.get_by_role("list", name="Placed rules").inner_text()
    x, y, z = (float(v) for v in re.search(r"at \(([-\d.]+), ([-\d.]+), ([-\d.]+)\) cm", placed).groups())
    assert abs(x) < 1.5 and abs(y) < 1.5 and z > 9.5, placed  # the crown of a 10 cm hemisphere: (0, 0, 10)
    expect(page.get_by_label("Start from a shape")).to_have_value("hat")  # the picker says what is loaded
    expect(page.get_by_role("button", name="Mesh it")).to_be_enabled()
    shot(page, "knit-composition-desktop.png", full_page=False)

    page.get_by_role("button", name="Turn the view").click()
    t0 = time.perf_counter()
    page.get_by_role("button", name="Mesh it").click()
    summary = page.get_by_test_id("layout-summary")
    summary.wait_for(timeout=JOB_WAIT_MS)
    print(f"[knit] hat meshing job, click → layout drawn: {time.perf_counter() - t0:.1f} s")
    text = summary.inner_text()
    patches = int(re.search(r"^(\d+) patches of [\d,]+ stitch patches", text).group(1))
    assert "no row spirals" in text and patches >= 2, text
    assert not re.search(r"\d s\b|\bms\b|grid_map|field \d", page.locator("main").inner_text()), "developer text"
    shot(page, "knit-layout-desktop.png")

    # label: a rib texture on one patch, decreases on another; the check answers at once
    page.get_by_role("button", name=re.compile(r"^Patch 0 ")).click()
    page.get_by_text("rib-2x2", exact=True).first.click()
    page.get_by_role("button", name=re.compile(r"^Patch 0 ")).click()
    page.get_by_role("button", name=re.compile(r"^Patch 1 ")).click()
    page.get_by_label("Shaping of patch 1").select_option("incdec")
    expect(page.get_by_role("button", name=re.compile(r"^Patch 0 .*rib-2x2"))).to_be_visible()
    knittable = page.get_by_test_id("knittable")
    page.get_by_role("button", name="Complete for me").click()
    expect(knittable).to_contain_text("Knittable")
    # completing keeps what the knitter chose
    expect(page.get_by_role("button", name=re.compile(r"^Patch 0 .*rib-2x2"))).to_be_visible()
    expect(page.get_by_role("button", name=re.compile(r"^Patch 1 .*increases . decreases"))).to_be_visible()
    shot(page, "knit-labels-desktop.png")

    # graded sizes are checked at their field against the server's bounds (2 to 5 sizes, each 5–300 cm)
    graded, graded_error = page.get_by_label("Sizes (cm around)"), page.get_by_test_id("sizes-error")
    graded.fill("54")
    expect(graded_error).to_have_text("The sizes must be from 2 to 5 numbers (or none, for one size); 1 given.")
    expect(page.get_by_role("button", name="Generate the pattern")).to_be_disabled()
    graded.fill("54, 4")
    expect(graded_error).to_have_text("Each of the sizes must be from 5 to 300 cm; 4 is not.")
    graded.fill("")
    expect(graded_error).to_be_hidden()
    t0 = time.perf_counter()
    page.get_by_role("button", name="Generate the pattern").click()
    result = page.get_by_test_id("pattern-result")
    result.wait_for(timeout=JOB_WAIT_MS)
    print(f"[knit] hat pattern job, click → pattern shown: {time.perf_counter() - t0:.1f} s")
    expect(page.get_by_test_id("machine-badge")).to_contain_text("✓")
    expect(page.get_by_test_id("graph-badge")).to_contain_text("✓ every stitch as the pattern says")
    # the crown is knit on from the brim: one program for the hat, its two parts named
    expect(page.get_by_test_id("program")).to_have_count(1)
    # parts counted from 1, as the notes and the hand text count them
    expect(page.get_by_test_id("program")).to_contain_text("knitout of parts 1, 2")
    # before any download: what to buy (yarn weight, metres and grams of the chosen yarn, needle size) and the
    # schematic of the pieces
    materials = page.get_by_test_id("materials")
    yarn = r"yarn weight \d: about [\d,]+ m / [\d,]+ yd = [\d,.]+ g of a yarn of 200 m per 100 g"
    expect(materials).to_contain_text(re.compile(yarn))
    expect(materials).to_contain_text(re.compile(r"Needles\s*[\d.]+ mm \(US"))
    schematic = page.get_by_test_id("schematic").locator("img")
    expect(schematic).to_be_visible()
    assert schematic.evaluate("i => i.naturalWidth") > 0
    # the chart opens at twice its drawn size (its 8 px stitches and legend 16 px), and zooms in steps
    chart = page.get_by_role("img", name="Chart of part 1")
    zoom = page.get_by_role("group", name="Zoom of the chart of part 1").get_by_test_id("chart-zoom")
    expect(zoom).to_have_text("200 %")
    assert chart.evaluate("i => i.naturalWidth > 0 && Math.abs(i.width / i.naturalWidth - 2) < 0.01")
    materials.scroll_into_view_if_needed()
    shot(page, "knit-materials-desktop.png", full_page=False)
    page.get_by_role("button", name="Zoom into the chart of part 1").click()
    expect(zoom).to_have_text("300 %")
    with page.expect_download() as dl:
        page.get_by_role("link", name=re.compile(r"^knitout of part")).first.click()
    knitout = dl.value.path().read_text()
    assert knitout.startswith(";!knitout-2") and "\nknit " in knitout
    with page.expect_download() as dl:
        page.get_by_role("link", name="Download the instructions (PDF)").click()
    assert dl.value.path().read_bytes()[:5] == b"%PDF-"
    page.get_by_text("Hand instructions").click()
    hand = page.get_by_test_id("hand-text").inner_text()
    # rows or rounds, and the shaping asked for (decreases, or increases where the rows run the other way)
    assert re.search(r"\b(Rnd|Row) 1\b", hand) and re.search(r"k2tog|ssk|p2tog|kfb|pfb", hand), hand[:400]
    shot(page, "knit-pattern-desktop.png")

    page.get_by_label("Design name").fill("Rib hat")
    page.get_by_role("button", name="Save").click()
    page.get_by_text("Saved (version 1)").wait_for()
    assert "?design=" in page.url
    page.reload()
    expect(page.get_by_label("Design name")).to_have_value("Rib hat")
    expect(page.get_by_label("Start from a shape")).to_have_value("hat")
    page.get_by_test_id("layout-summary").wait_for(timeout=JOB_WAIT_MS)
    expect(page.get_by_role("button", name=re.compile(r"^Patch 0 .*rib-2x2"))).to_be_visible()

    with mode_page(browser, request, viewport={"width": 390, "height": 844}) as phone:
        # a first visit on a phone: the view is on the first screen, and what a first mesh needs is within reach
        phone.goto("/knit/")
        phone.get_by_label("Start from a shape").select_option("hat")
        expect(phone.get_by_test_id("budget")).to_contain_text("the rules add up (C3)")
        view = phone.get_by_test_id("knit-view").bounding_box()
        assert view["y"] < 844 * 0.6 and view["x"] >= 0 and view["x"] + view["width"] <= 390, view
        shot(phone, "knit-hat-phone.png", full_page=False)
        phone.get_by_role("button", name="Close with a flat patch (a crown) (C3)").click()
        for control in (phone.get_by_role("group", name="Places for C3").get_by_role("button").first,
                        phone.get_by_label("Stitch-patch size (cm)"), phone.get_by_role("button", name="Mesh it")):
            control.scroll_into_view_if_needed()
            box = control.bounding_box()
            assert box["x"] >= 0 and box["x"] + box["width"] <= 390, box
        expect(phone.get_by_role("button", name="Mesh it")).to_be_enabled()
        phone.goto(page.url)
        phone.get_by_test_id("layout-summary").wait_for(timeout=JOB_WAIT_MS)
        width = phone.evaluate("document.documentElement.scrollWidth")
        assert width <= 392, f"the page is {width} px wide at 390"
        shot(phone, "knit-layout-phone.png")
        phone.get_by_role("button", name=re.compile(r"^Patch 0 ")).click()
        shot(phone, "knit-labels-phone.png")
        # three graded sizes by head circumference: every size with its numbers, and a schematic each
        phone.get_by_label("Sizes (cm around)").fill("50, 54, 58")
        t0 = time.perf_counter()
        phone.get_by_role("button", name="Generate the pattern").click()
        phone.get_by_test_id("pattern-result").wait_for(timeout=JOB_WAIT_MS)
        print(f"[knit] hat pattern in 3 sizes, click → pattern shown: {time.perf_counter() - t0:.1f} s")
        rows = phone.get_by_test_id("sizes-table").locator("tbody tr")
        expect(rows).to_have_count(3)
        for row, asked in zip(rows.all(), (50, 54, 58), strict=True):
            # each size as wide around as asked, to within a stitch (10 cm / 22 stitches at 22x30) and the page's
            # rounding to 0.1 cm
            around = float(re.search(rf"^{asked} cm\s+([\d.]+) cm around", row.inner_text()).group(1))
            assert abs(around - asked) <= 10 / 22 + 0.05, row.inner_text()
        # the materials give every size's yarn, smallest first, as the table does: one estimate, growing with the size
        materials = phone.get_by_test_id("materials")
        expect(materials).to_contain_text("Materials for sizes 50 cm (54 cm, 58 cm)")
        grams = re.search(r"= ([\d.]+) \(([\d.]+), ([\d.]+)\) g of a yarn", materials.inner_text()).groups()
        table = [re.search(r"\(([\d.]+) g\)", r.inner_text()).group(1) for r in rows.all()]
        assert list(grams) == table and float(grams[0]) < float(grams[1]) < float(grams[2]), (grams, table)
        expect(phone.get_by_test_id("schematic").locator("img")).to_have_count(3)
        last = phone.get_by_role("img", name="Schematic, size 58 cm: the pieces with their measurements")
        expect(last).to_be_visible()
        materials.scroll_into_view_if_needed()
        shot(phone, "knit-sizes-phone.png", full_page=False)
        assert phone.evaluate("document.documentElement.scrollWidth") <= 392
        shot(phone, "knit-pattern-phone.png")


@both_modes("knit")
def test_upload_spot_place_two_line_seams_by_clicking_and_mesh_it(knit, tmp_path):
    page = knit
    spot = tmp_path / "spot.obj"
    spot.write_bytes(gzip.decompress((FIXTURES / "meshes" / "spot.obj.gz").read_bytes()))
    page.get_by_label("Upload a mesh").set_input_files(str(spot))
    summary = page.get_by_test_id("mesh-summary")
    expect(summary).to_contain_text("closed")
    expect(summary).to_contain_text("merged")  # its UV seams split vertices: the clean-up says so in words
    # Spot is about 2 units long: make it a 40 cm toy
    page.get_by_label("Real size (cm)").fill("40")
    page.get_by_role("button", name="Scale to this size").click()
    expect(summary).to_contain_text(re.compile(r"× 40\.0 cm|40\.0 ×"))
    budget = page.get_by_test_id("budget")
    expect(budget).to_have_text("χ = 2: add 2 more contractions")
    # a line seam at each end of the body (its long axis is z: top and bottom of the front view)
    page.get_by_role("button", name="Close a tube with a slit seam (C1)").click()
    page.get_by_role("group", name="View from").get_by_role("button", name="front").click()
    t0 = time.perf_counter()
    _click_view(page, 0.5, 0.28)
    _click_view(page, 0.5, 0.72)
    expect(budget).to_have_text(re.compile(r"χ = 2: the rules add up \(2 × C1\)"))
    print(f"\n[knit] two C1 placed on Spot: {time.perf_counter() - t0:.2f} s")
    for i in (1, 2):
        page.get_by_label(f"Axis of rule {i}").select_option("x")
    page.get_by_role("button", name="Turn the view").click()
    expect(page.get_by_label("Start from a shape")).to_have_value("(own mesh)")
    page.get_by_label("Stitch-patch size (cm)").fill("1.5")
    t0 = time.perf_counter()
    page.get_by_role("button", name="Mesh it").click()
    layout = page.get_by_test_id("layout-summary")
    layout.wait_for(timeout=JOB_WAIT_MS)
    print(f"[knit] Spot meshing job, click → layout drawn: {time.perf_counter() - t0:.1f} s")
    # meshed at the size typed (1.5 cm), not the 2 cm the field started with
    text = layout.inner_text()
    assert re.search(r"^\d+ patch(es)? of [\d,]+ stitch patches \(1\.5 cm each\)", text), text
    shot(page, "knit-spot-desktop.png")
    # forbid every seam: a closed body cannot be knit without one, and the page says why, naming patches
    expect(page.get_by_test_id("knittable")).to_contain_text("Knittable")
    for head in page.get_by_role("button", name=re.compile(r"^Patch \d+ ")).all():
        head.click()
        for seam in page.get_by_role("combobox", name=re.compile(r"^Seam on side")).all():
            seam.select_option("no")
        head.click()
    verdict = page.get_by_test_id("knittable")
    expect(verdict).to_contain_text("Not knittable as labelled")
    assert re.search(r"patch(es)? \d", verdict.inner_text()), verdict.inner_text()
    # its pattern anyway: the request is taken at once (the layout and the labels read), and the job's first step,
    # completing the labelling, fails saying why
    page.get_by_role("button", name="Generate the pattern").click()
    panel = page.get_by_label("Pattern", exact=True)
    expect(panel.locator(".job-status")).to_have_text("Failed", timeout=JOB_WAIT_MS)
    expect(panel.locator(".job-message")).to_contain_text("not knittable")
    expect(panel.get_by_test_id("pattern-result")).to_have_count(0)
    shot(page, "knit-unsat-desktop.png")


def test_a_hat_in_three_sizes_is_one_template_and_its_rule_can_be_dragged(knit):
    page = knit
    page.get_by_label("Start from a shape").select_option("hat")
    budget = page.get_by_test_id("budget")
    expect(budget).to_contain_text("the rules add up (C3)")
    mesh_it = page.get_by_role("button", name="Mesh it")
    # a stitch-patch size out of the server's bounds (0.01–1000 cm, its OpenAPI document) is refused at the field,
    # in the label's words, and nothing can be meshed until it is corrected
    size, error = page.get_by_label("Stitch-patch size (cm)"), page.get_by_test_id("grid-error")
    for bad in ("0", "-1", "1e9"):
        size.fill(bad)
        expect(error).to_have_text(f"The stitch-patch size must be from 0.01 to 1,000 cm; {bad} is not.")
        expect(size).to_have_attribute("aria-invalid", "true")
        expect(mesh_it).to_be_disabled()
    page.mouse.wheel(0, 300)  # the field, its error and the button on the screen together
    expect(error).to_be_in_viewport()
    shot(page, "knit-size-error-desktop.png", full_page=False)
    size.fill("")
    expect(error).to_contain_text("The stitch-patch size must be a number")
    size.fill("2")
    expect(error).to_be_hidden()
    expect(mesh_it).to_be_enabled()
    # without a pointer: the suggested rule taken away, then the crown rule chosen and placed from the list of places
    page.get_by_role("button", name="Remove rule 1").focus()
    page.keyboard.press("Enter")
    expect(budget).to_have_text("χ = 1: add 1 more contraction")
    expect(mesh_it).to_be_disabled()
    page.get_by_role("button", name="Close with a flat patch (a crown) (C3)").focus()
    page.keyboard.press("Enter")
    places = page.get_by_role("group", name="Places for C3")
    expect(places.get_by_role("button").first).to_contain_text("where this shape suggests")
    expect(places).to_contain_text("the left end")
    expect(places).not_to_contain_text("the top")  # the hat's top is its crown, the suggestion: offered once
    places.get_by_role("button").first.focus()  # after the rules in the tab order
    page.keyboard.press("Enter")  # the first place: the one the shape suggests
    expect(budget).to_contain_text("the rules add up (C3)")
    expect(page.get_by_role("list", name="Placed rules")).to_contain_text("at (0.0, 0.0, 10.0) cm")
    shot(page, "knit-places-desktop.png", full_page=False)
    page.get_by_role("button", name="Turn the view").click()
    # drag the placed crown rule a little: it follows the pointer over the surface
    page.get_by_role("group", name="View from").get_by_role("button", name="top").click()
    before = page.get_by_role("list", name="Placed rules").inner_text()
    marker = page.get_by_role("button", name="C3: rule 1").bounding_box()
    x, y = marker["x"] + marker["width"] / 2, marker["y"] + marker["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 8, y + 4, steps=4)
    page.mouse.move(x + 16, y + 8, steps=4)
    page.mouse.up()
    expect(page.get_by_role("list", name="Placed rules")).not_to_have_text(before)
    moved = page.get_by_role("list", name="Placed rules").inner_text()
    mx, my, mz = (float(v) for v in re.search(r"at \(([-\d.]+), ([-\d.]+), ([-\d.]+)\) cm", moved).groups())
    assert 0.2 < math.hypot(mx, my) < 4 and mz > 9, moved  # still on the crown's cap, moved off its centre
    # its axis by a handle: along x, then dragged round (the direction from the rule to the handle)
    page.get_by_label("Axis of rule 1", exact=True).select_option("x")
    handle = page.get_by_role("button", name="↗: axis of rule 1").bounding_box()
    hx, hy = handle["x"] + handle["width"] / 2, handle["y"] + handle["height"] / 2
    page.mouse.move(hx, hy)
    page.mouse.down()
    page.mouse.move(hx - 10, hy - 30, steps=5)
    page.mouse.move(hx - 20, hy - 60, steps=5)
    page.mouse.up()
    # no longer one of x, y, z: its own direction
    expect(page.get_by_label("Axis of rule 1", exact=True)).to_have_value("")
    page.get_by_label("Axis of rule 1", exact=True).select_option("")
    expect(page.get_by_role("button", name="↗: axis of rule 1")).to_have_count(0)
    # a course stroke drawn across the side of the hat with the mouse, listed, then taken back
    page.get_by_role("button", name="Draw a course stroke").click()
    view = page.get_by_test_id("knit-view").bounding_box()
    page.mouse.move(view["x"] + 0.35 * view["width"], view["y"] + 0.5 * view["height"])
    page.mouse.down()
    for k in range(1, 11):
        page.mouse.move(view["x"] + (0.35 + 0.03 * k) * view["width"], view["y"] + (0.5 + 0.01 * k) * view["height"])
    page.mouse.up()
    strokes = page.get_by_role("list", name="Strokes, seams and feature lines")
    expect(strokes).to_contain_text(re.compile(r"course stroke, \d+ points"))
    shot(page, "knit-stroke-desktop.png")
    strokes.get_by_role("button", name="remove").click()
    page.get_by_role("button", name="Turn the view").click()
    # the hat at 17 and 24 cm besides its own 20: one template, previewed with the slider
    for size in ("17", "24"):
        page.get_by_label("Another size (cm)").fill(size)
        page.get_by_role("button", name="Add this size").click()
        expect(page.get_by_test_id("sizes")).to_contain_text(f"{size} cm")
    expect(page.get_by_test_id("sizes")).to_contain_text("17 cm, 20 cm, 24 cm")
    slider = page.get_by_label("Morph between sizes")
    slider.fill("0.5")
    expect(page.get_by_text(re.compile(r"size 18\.5 cm \(between 17 and 20\)"))).to_be_visible()
    t0 = time.perf_counter()
    page.get_by_role("button", name="Mesh all 3 sizes as one template").click()
    summary = page.get_by_test_id("template-summary")
    summary.wait_for(timeout=JOB_WAIT_MS)
    print(f"\n[knit] three hat sizes meshed as one template: {time.perf_counter() - t0:.1f} s")
    assert re.search(r"One layout for 3 sizes: \d+ stitch patches in every size, \d+ corners", summary.inner_text())
    slider.fill("2")
    expect(page.get_by_text("size 24 cm")).to_be_visible()
    shot(page, "knit-template-desktop.png")
    # another shape: nothing made from the hat stays on the page
    page.get_by_label("Start from a shape").select_option("tube")
    expect(page.get_by_test_id("mesh-summary")).to_contain_text("tube.obj")
    expect(page.get_by_test_id("template-summary")).to_have_count(0)
    expect(page.get_by_test_id("sizes")).to_have_count(0)
    expect(page.get_by_test_id("budget")).to_contain_text("χ = 0")
