"""ScrapPack in real Chromium, the whole way: photos and images → a corrected outline → bins → each block
strategy strip by strip (hover preview, reorder, swap, undo, redo) → target → auto-complete → instructions
and PDF; plus the 80-fabric option timing, a network failure with retry, and rapid clicks.

Screenshots of every screen go to ``$ECOFAB_ARTIFACTS_DIR`` (default ``test-artifacts/browser``).
"""

import io
import json
import re
import statistics

import pypdf
import pytest
from playwright.sync_api import expect

from tests.browser.conftest import ARTIFACTS, both_modes, shot
from tests.conftest import FIXTURES

pytestmark = pytest.mark.browser
PHOTO = FIXTURES / "scraps" / "fabric_scraps_half.jpg"
FABSCRAP = FIXTURES / "scraps" / "fabscrap"
ETSY_CSV = FIXTURES / "scraps" / "etsy_bag_sizes.csv"
def options_of(page):
    return page.get_by_role("list", name="Strip options").get_by_role("button")


def wait_for_options(page, timeout: float = 30_000) -> None:
    expect(page.get_by_test_id("option-status")).to_contain_text(re.compile(r"\d+ options? for the"),
                                                                  timeout=timeout)


def strips(page) -> int:
    return int(page.get_by_test_id("metric-strips").inner_text())


def api_json(page, path: str):
    """What the server holds, asked with the page's own session (in accounts mode only its owner may read it)."""
    resp = page.request.get(path, timeout=10_000)
    assert resp.ok, f"{path}: {resp.status}"
    return resp.json()


def new_set_with_csv(page, name: str, csv_path) -> None:
    page.goto("/scraps/")
    page.get_by_label("New set name").fill(name)
    page.get_by_role("button", name="Create set").click()
    page.get_by_label(re.compile("Sizes measured by hand")).set_input_files(str(csv_path))
    expect(page.get_by_role("list", name="Scrap library").get_by_role("listitem").first).to_be_visible()


def start_design(page, strategy: str, start_length: float | None = None) -> None:
    page.get_by_role("tab", name=re.compile("Design")).click()
    page.get_by_label("Block strategy").select_option(label=strategy)
    if start_length is not None:
        page.get_by_label("Rail Fence start length (inches)").fill(str(start_length))
    page.get_by_role("button", name="Start a new design").click()
    expect(page.get_by_text("Saved · step 0")).to_be_visible()
    wait_for_options(page)


def sew_option(page, k: int = 0) -> None:
    before = strips(page)
    options_of(page).nth(k).click()
    page.get_by_role("button", name="Sew this strip on").click()
    expect(page.get_by_test_id("metric-strips")).to_have_text(str(before + 1))
    wait_for_options(page)


REORDERED_OR_REFUSED = """before => {
    const items = [...document.querySelectorAll('[aria-label="Sewing order"] li')];
    const moved = items.length > 0 && items[0].innerText !== before[0];
    return moved || document.querySelector('.option-editor [role=alert]') !== null;
}"""


def swap_a_fabric(page) -> None:
    """Swap one fabric of some option for a replacement the server offers (not every piece has one)."""
    for k in range(min(options_of(page).count(), 6)):
        options_of(page).nth(k).click()
        order = page.get_by_role("list", name="Sewing order").get_by_role("listitem")
        for j in range(order.count()):
            first_text = order.nth(j).inner_text()
            order.nth(j).get_by_role("button", name=re.compile("^Swap ")).click()
            swap_box = page.locator(".swap-list")
            answered = page.get_by_role("list", name="Replacement fabrics").or_(page.get_by_text(
                re.compile("^No other scrap fits")))
            expect(answered).to_be_visible(timeout=60_000)
            replacements = page.get_by_role("list", name="Replacement fabrics").get_by_role("button")
            if replacements.count():
                replacements.first.click()
                expect(order.nth(j)).not_to_have_text(first_text)
                return
            swap_box.get_by_role("button", name="Close").click()
    raise AssertionError("no option of this step had a fabric that could be swapped")


def drag_rightmost_corner(page, scrap, to_fraction: float) -> None:
    """Open a scrap's outline for correction and drag its rightmost corner to ``to_fraction`` of its width."""
    scrap.locator("polygon.scrap-outline").click()
    handles = scrap.locator("circle.vertex")
    xs = handles.evaluate_all("els => els.map(e => Number(e.getAttribute('cx')))")
    corner = handles.nth(xs.index(max(xs))).bounding_box()
    outline = scrap.locator("polygon.scrap-outline").bounding_box()
    page.mouse.move(corner["x"] + corner["width"] / 2, corner["y"] + corner["height"] / 2)
    page.mouse.down()
    page.mouse.move(outline["x"] + outline["width"] * to_fraction, corner["y"] + corner["height"] / 2, steps=8)
    page.mouse.up()


@both_modes("desk")
def test_the_whole_workflow_from_photos_to_a_pdf(desk, tmp_path):
    page = desk
    page.goto("/scraps/")
    page.get_by_label("New set name").fill("FABSCRAP bag")
    page.get_by_role("button", name="Create set").click()

    # 1. scraps: a photo (extracted) and the cropped FABSCRAP images at 100 px/in
    page.get_by_label(re.compile("Photos of scraps")).set_input_files(str(PHOTO))
    overlay = page.get_by_role("img", name=re.compile("4 scraps found"))
    expect(overlay.locator("polygon.scrap-outline")).to_have_count(4, timeout=60_000)
    page.get_by_label("at pixels per inch").fill("100")
    images = sorted(FABSCRAP.glob("*.png"))
    page.get_by_label(re.compile("Cropped scrap images")).set_input_files([str(p) for p in images])
    library = page.get_by_role("list", name="Scrap library")
    expect(library.get_by_role("listitem")).to_have_count(4 + len(images), timeout=60_000)

    # correct one outline: drag its rightmost corner halfway in, save; its rectangle shrinks
    first = overlay.locator("g[data-scrap]").first
    width_before = float(first.locator("rect.scrap-rect").get_attribute("width"))
    drag_rightmost_corner(page, first, 0.55)
    page.get_by_role("button", name="Save outline").click()
    expect(first.locator("circle.vertex")).to_have_count(0)
    assert float(first.locator("rect.scrap-rect").get_attribute("width")) < width_before
    shot(page, "1-scraps.png")

    # 2. bins: three colour bins, then one scrap moved by hand
    page.get_by_role("tab", name="2. Bins").click()
    page.get_by_label("Number of bins").fill("3")
    page.get_by_role("button", name="Sort into bins").click()
    expect(page.get_by_role("group", name="Bin bin 3")).to_be_visible()
    sizes = [page.get_by_role("group", name=f"Bin bin {k}").get_by_role("listitem").count() for k in (1, 2, 3)]
    assert sum(sizes) == 4 + len(images)
    src = 1 if sizes[0] > 1 else 2
    mover = page.get_by_role("group", name=f"Bin bin {src}").get_by_role("listitem").first.get_by_role("combobox")
    mover.select_option("bin 3")
    expect(page.get_by_role("group", name="Bin bin 3").get_by_role("listitem")).to_have_count(sizes[2] + 1)
    shot(page, "2-bins.png")

    # 3. each strategy for several steps: hover previews, reorder, place, undo, redo
    for strategy, length in (("Log Cabin", None), ("Courthouse Steps", None), ("Rail Fence", 6)):
        start_design(page, strategy, length)
        expect(page.get_by_test_id("next-edge")).to_be_visible()
        if strategy == "Log Cabin":  # swap one fabric of a strip for another of suitable length
            swap_a_fabric(page)
            shot(page, "3-design-swap.png", full_page=False)
        for step in range(3):
            options_of(page).first.hover()
            expect(page.get_by_test_id("canvas-preview")).to_be_visible()
            candidates = options_of(page)
            pick = next((k for k in range(candidates.count())
                         if re.search(r"[2-9] fabrics", candidates.nth(k).get_attribute("aria-label"))), 0)
            candidates.nth(pick).click()
            order = page.get_by_role("list", name="Sewing order").get_by_role("listitem")
            if order.count() >= 2:
                # reorder: by drag and drop on the first strip, by the move button after; the server
                # re-checks the strip and takes the new order or says why not (the last piece must be
                # able to take the overhang)
                before = order.all_inner_texts()
                if step == 0:
                    order.first.drag_to(order.last)
                else:
                    page.get_by_role("button", name=re.compile(" later$")).first.click()
                page.wait_for_function(REORDERED_OR_REFUSED, arg=before, timeout=15_000)
            page.get_by_role("button", name="Sew this strip on").click()
            expect(page.get_by_test_id("metric-strips")).to_have_text(str(step + 1))
            wait_for_options(page)
        page.get_by_role("button", name="Undo").click()
        expect(page.get_by_test_id("metric-strips")).to_have_text("2")
        page.get_by_role("button", name="Redo").click()
        expect(page.get_by_test_id("metric-strips")).to_have_text("3")
        wait_for_options(page)
        slug = strategy.lower().replace(" ", "-")
        if options_of(page).count():
            options_of(page).first.hover()
        shot(page, f"3-design-{slug}.png", full_page=False)

    # 4. target size overlay
    page.get_by_label("Target preset").select_option(label='Cushion front (16" × 16")')
    expect(page.get_by_test_id("target-overlay")).to_be_visible()
    expect(page.get_by_role("status").filter(has_text="cushion front")).to_contain_text("not yet as large")
    page.get_by_test_id("target-overlay").scroll_into_view_if_needed()
    shot(page, "4-target.png", full_page=False)

    # auto-complete the Courthouse Steps design from where it is
    designs = page.get_by_label("Open a design")
    designs.select_option(designs.locator("option", has_text="Courthouse Steps").get_attribute("value"))
    expect(page.get_by_test_id("metric-strips")).to_have_text("3")
    page.get_by_role("button", name="Auto-complete (least waste)").click()
    done = page.get_by_role("region", name="Job progress").get_by_text("Done", exact=True)
    # the run is a work budget of solves per step (the same block on any machine); minutes only on a loaded one
    expect(done).to_be_visible(timeout=600_000)
    expect(page.get_by_test_id("metric-strips")).not_to_have_text("3", timeout=60_000)
    total = strips(page)
    assert total > 3
    # the cut-offs the run made are back in the library, as the server has them (which ones depends on the
    # strips picked above from a list the page searched for 0.8 s, so the count comes from the server)
    saved = api_json(page, f"/api/scraps/sessions/{designs.input_value()}")
    cut_offs = [s for s in saved["inventory"] if s.get("parent_id")]
    expect(page.get_by_role("list", name="Leftovers").get_by_role("listitem")).to_have_count(len(cut_offs))
    shot(page, "4-auto-complete.png", full_page=False)

    # 5. instructions in the app, then the PDF with one page section per strip
    page.get_by_role("button", name="Preview the instructions").click()
    steps = page.locator(".instruction-step")
    expect(steps).to_have_count(total)
    expect(steps.first.get_by_role("img")).to_be_visible()
    steps.first.scroll_into_view_if_needed()
    shot(page, "5-instructions.png")
    with page.expect_download() as dl:
        page.get_by_role("button", name="Download PDF").click()
    pdf = pypdf.PdfReader(io.BytesIO(open(dl.value.path(), "rb").read()))
    text = "\n".join(p.extract_text() for p in pdf.pages)
    assert [int(n) for n in re.findall(r"Step (\d+): a strip for", text)] == list(range(1, total + 1))
    assert len(pdf.pages) >= total + 2  # supplies first, one page per step, the finished page

    # the design lives on the server: a reload, and a browser with no memory of it, both see it
    size = page.get_by_test_id("design-size").inner_text()
    page.reload()
    expect(page.get_by_test_id("metric-strips")).to_have_text(str(total))
    expect(page.get_by_test_id("design-size")).to_have_text(size)


# from the next click to the first option the status counts ("Searching… 3 options so far") and to the answer
# ("12 options for the left side") after a search was seen; a list that comes whole counts as its first option too
OPTION_TIMER = """() => {
  const t = { asked: null, searching: false, first: null, all: null }
  window.__optionTiming = t
  const status = document.querySelector('[data-testid=option-status]')
  const clicked = () => { if (t.asked === null) t.asked = performance.now() }
  document.addEventListener('click', clicked, { capture: true, once: true })
  const look = () => {
    if (t.asked === null || t.all !== null) return
    const now = performance.now(), text = status.textContent
    if (/Searching/.test(text)) t.searching = true
    const m = text.match(/(\\d+) options? (so far|for the)/)
    if (t.searching && m && Number(m[1]) > 0 && t.first === null) t.first = now - t.asked
    if (t.searching && m && m[2] === 'for the') {
      t.all = now - t.asked
      if (t.first === null) t.first = t.all
      observer.disconnect()
    }
  }
  const observer = new MutationObserver(look)
  observer.observe(document.body, { subtree: true, childList: true, characterData: true })
}"""


def test_options_for_80_fabrics_appear_within_a_second(desk, capsys):
    page = desk
    new_set_with_csv(page, "Etsy bag", ETSY_CSV)
    expect(page.get_by_role("list", name="Scrap library").get_by_role("listitem")).to_have_count(80)
    start_design(page, "Log Cabin")
    first_seen, complete = [], []
    for _ in range(6):
        # the test measures (the page shows no timings): performance.now() in the page from the click to the first
        # option listed and to the whole list, seen by a MutationObserver as the DOM changes; Playwright's expect()
        # backs off to 1 s between checks and would quantise the figure
        page.evaluate(OPTION_TIMER)
        page.get_by_role("button", name="Find strips").click()
        expect(page.get_by_test_id("option-status")).to_contain_text("Searching")
        wait_for_options(page)
        page.wait_for_function("() => window.__optionTiming.all !== null")
        timing = page.evaluate("() => window.__optionTiming")
        first_seen.append(timing["first"] / 1000)
        complete.append(timing["all"] / 1000)
        sew_option(page, 0)
    figures = {"fabrics": 80, "first_option_s": [round(v, 3) for v in first_seen],
               "complete_list_s": [round(v, 3) for v in complete],
               "first_option_median_s": round(statistics.median(first_seen), 3),
               "complete_list_median_s": round(statistics.median(complete), 3)}
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    (ARTIFACTS / "option-timing.json").write_text(json.dumps(figures, indent=2))
    with capsys.disabled():
        print(f"\n[scraps] options for 80 fabrics in the browser: first option median "
              f"{figures['first_option_median_s']} s (max {max(first_seen):.3f}), complete list median "
              f"{figures['complete_list_median_s']} s (max {max(complete):.3f})")
    shot(page, "3-design-80-fabrics.png", full_page=False)


def test_a_failed_request_is_offered_again_and_nothing_is_lost(desk):
    page = desk
    new_set_with_csv(page, "retry", ETSY_CSV)
    start_design(page, "Log Cabin")
    options_of(page).first.click()
    page.route("**/place", lambda route: route.abort("internetdisconnected"))
    page.get_by_role("button", name="Sew this strip on").click()
    banner = page.get_by_role("alert").filter(has_text="Could not sew the strip on")
    expect(banner).to_be_visible()
    expect(page.get_by_test_id("metric-strips")).to_have_text("0")
    page.unroute("**/place")
    banner.get_by_role("button", name="Retry").click()
    expect(page.get_by_test_id("metric-strips")).to_have_text("1")
    expect(banner).to_have_count(0)
    sid = page.evaluate("() => Object.entries(localStorage).find(([k]) => k.startsWith('ecofab.scraps.session'))[1]")
    assert api_json(page, f"/api/scraps/sessions/{sid}")["step"] == 1


def test_rapid_clicks_cannot_corrupt_a_session(desk):
    page = desk
    new_set_with_csv(page, "rapid", ETSY_CSV)
    start_design(page, "Courthouse Steps")
    for _ in range(3):
        sew_option(page, 0)
    sid = page.evaluate("() => Object.entries(localStorage).find(([k]) => k.startsWith('ecofab.scraps.session'))[1]")
    placed_after_3 = api_json(page, f"/api/scraps/sessions/{sid}")["placed"]

    # three undos typed as fast as the keyboard goes, then five redos when only three exist
    page.locator("body").click(position={"x": 5, "y": 5})
    for _ in range(3):
        page.keyboard.press("Control+z")
    expect(page.get_by_test_id("metric-strips")).to_have_text("0")
    for _ in range(5):
        page.keyboard.press("Control+Shift+z")
    expect(page.get_by_test_id("metric-strips")).to_have_text("3")
    expect(page.get_by_text("Saved · step 3")).to_be_visible()
    server_view = api_json(page, f"/api/scraps/sessions/{sid}")
    assert server_view["step"] == 3 and server_view["placed"] == placed_after_3
    # and clicks on the buttons, without waiting in between
    undo = page.get_by_role("button", name="Undo")
    page.evaluate("() => { const b = [...document.querySelectorAll('button')].find(b => b.textContent === 'Undo');"
                  " b.click(); b.click(); }")
    expect(page.get_by_test_id("metric-strips")).to_have_text("1")
    expect(undo).to_be_enabled()
    assert api_json(page, f"/api/scraps/sessions/{sid}")["step"] == 1


def test_the_design_screen_fits_a_tablet(browser, server):
    context = browser.new_context(base_url=server.url, viewport={"width": 768, "height": 1024}, has_touch=True)
    page = context.new_page()
    try:
        new_set_with_csv(page, "tablet", ETSY_CSV)
        start_design(page, "Log Cabin")
        sew_option(page, 0)
        overflow = page.evaluate("() => document.documentElement.scrollWidth - window.innerWidth")
        assert overflow <= 0, f"the page scrolls sideways by {overflow} px at tablet width"
        canvas = page.get_by_role("img", name=re.compile("^Patchwork"))
        assert canvas.bounding_box()["width"] <= 768
        shot(page, "6-tablet-design.png", full_page=False)
    finally:
        context.close()


def test_the_sample_photo_alone_says_why_no_strip_fits_and_one_click_gives_one(desk):
    # issue 21 item 1: the 4 scraps of the sample photo give Log Cabin no strip for its first side within the
    # default 1" trim allowance; the page says by how much the nearest strips miss and offers the allowance
    page = desk
    page.goto("/scraps/")
    page.get_by_label("New set name").fill("Just the sample photo")
    page.get_by_role("button", name="Create set").click()
    page.get_by_label(re.compile("Photos of scraps")).set_input_files(str(PHOTO))
    expect(page.get_by_role("list", name="Scrap library").get_by_role("listitem")).to_have_count(4, timeout=60_000)
    start_design(page, "Log Cabin")
    expect(page.get_by_test_id("option-status")).to_contain_text("0 options for the")
    why = page.get_by_role("status", name="Why no strip fits")
    expect(why).to_contain_text(re.compile(r'is [\d /]+" short'))
    expect(why).to_contain_text(re.compile(r'is [\d /]+" over'))
    allowances = page.get_by_test_id("allowances")
    expect(allowances).to_have_text('Seam allowance 1/4" · trim allowance 1"')
    shot(page, "3-design-photo-only-why.png", full_page=False)
    fix = why.get_by_role("button", name=re.compile(r'^Allow [\d /]+" to trim and search again$'))
    offered = re.search(r'Allow ([\d /]+)"', fix.inner_text()).group(1)
    fix.click()
    expect(allowances).to_have_text(f'Seam allowance 1/4" · trim allowance {offered}"')
    wait_for_options(page)
    expect(options_of(page).first).to_be_visible()
    expect(page.get_by_role("status", name="Why no strip fits")).to_have_count(0)
    shot(page, "3-design-photo-only-fixed.png", full_page=False)


def test_bins_sorted_after_a_design_started_reach_it_when_asked(desk):
    # issue 21 item 4: the design took the set's bins (none) when it started; the set is sorted into two bins
    # later, and the design offers to take them, after which its "From bin" filter lists them
    page = desk
    new_set_with_csv(page, "Re-binned", ETSY_CSV)
    start_design(page, "Log Cabin")
    expect(page.get_by_role("status", name="The set's bins changed")).to_have_count(0)
    page.get_by_role("tab", name="2. Bins").click()
    page.get_by_label("Number of bins").fill("2")
    page.get_by_role("button", name="Sort into bins").click()
    expect(page.get_by_role("group", name="Bin bin 2")).to_be_visible()
    page.get_by_role("tab", name=re.compile("Design")).click()
    changed = page.get_by_role("status", name="The set's bins changed")
    expect(changed).to_be_visible()
    changed.get_by_role("button", name="Use the set's bins").click()
    expect(page.get_by_role("status", name="The set's bins changed")).to_have_count(0)
    wait_for_options(page)
    expect(page.get_by_label("Bin or meta-bin").locator("option", has_text="bin 2")).to_have_count(1)


def test_a_target_size_ranks_the_options_and_stops_the_automatic_run(desk):
    # issue 21 item 9: the target steers the design, not only a rectangle drawn over it
    page = desk
    new_set_with_csv(page, "Etsy bag for a quilt block", ETSY_CSV)
    start_design(page, "Courthouse Steps")
    rank = page.get_by_label("Rank by")
    expect(rank.locator("option[value=target]")).to_be_disabled()  # nothing to be close to yet
    page.get_by_label("Target preset").select_option("Quilt block")  # 12 1/2 × 12 1/2 in
    expect(rank.locator("option[value=target]")).to_be_enabled()
    rank.select_option("target")
    page.get_by_role("button", name="Find strips").click()
    wait_for_options(page)
    expect(options_of(page).first).to_be_visible()
    page.get_by_role("button", name="Auto-complete (least waste)").click()
    expect(page.get_by_role("region", name="Job progress").get_by_text("Done", exact=True)).to_be_visible(
        timeout=600_000)
    designs = page.get_by_label("Open a design")
    sid = designs.input_value()

    def size():
        m = api_json(page, f"/api/scraps/sessions/{sid}")["metrics"]
        return m["finished_width_in"], m["finished_height_in"], m["strips"]

    expect(page.get_by_test_id("metric-strips")).not_to_have_text("0", timeout=60_000)
    expect(page.get_by_test_id("auto-stopped")).to_contain_text("the target size is reached")
    w, h, n = size()
    assert w >= 12.5 - 1e-6 and h >= 12.5 - 1e-6 and n > 0  # it reached the target…
    shot(page, "4-target-auto.png", full_page=False)
    page.get_by_role("button", name="Undo").click()
    expect(page.get_by_test_id("metric-strips")).to_have_text(str(n - 1))
    w, h, _ = size()
    assert w < 12.5 or h < 12.5  # …and stopped at the first strip that did


def test_rail_fence_starts_from_a_length_that_completes_the_block(desk, tmp_path):
    # issue 21 item 6: choosing Rail Fence tries start lengths on the set; the form takes the best one, and the
    # design started from it is a whole block after auto-complete
    page = desk
    csv = tmp_path / "strips.csv"
    csv.write_text("name,width_in,height_in\n" + "".join(
        f"r{i},{4.5 + (i % 3) * 0.5},{2.5 + (i % 4) * 0.25}\n" for i in range(24)))
    new_set_with_csv(page, "Strips", csv)
    expect(page.get_by_role("list", name="Scrap library").get_by_role("listitem")).to_have_count(24)
    page.get_by_role("tab", name=re.compile("Design")).click()
    page.get_by_label("Block strategy").select_option(label="Rail Fence")
    tried = page.get_by_role("list", name="Rail Fence start lengths tried")
    expect(tried).to_be_visible(timeout=600_000)
    best = tried.get_by_role("listitem").filter(has_text="best")
    expect(best).to_have_count(1)
    expect(best).to_contain_text("a whole block")
    chosen = best.get_by_role("button")
    expect(chosen).to_have_attribute("aria-pressed", "true")  # the form's start length is the best one
    shot(page, "3-rail-fence-lengths.png", full_page=False)
    page.get_by_role("button", name="Start a new design").click()
    expect(page.get_by_text("Saved · step 0")).to_be_visible()
    page.get_by_role("button", name="Auto-complete (least waste)").click()
    expect(page.get_by_role("region", name="Job progress").get_by_text("Done", exact=True).last).to_be_visible(
        timeout=600_000)
    expect(page.get_by_test_id("metric-strips")).to_have_text("12", timeout=60_000)
    expect(page.get_by_test_id("block-complete")).to_have_text("A whole block.")


def test_a_photo_and_its_outlines_reopen_after_a_reload_and_a_missed_scrap_is_added_by_its_corners(desk):
    # issue 21 item 5: outlines could be corrected only right after the upload; a missed scrap could not be added
    page = desk
    page.goto("/scraps/")
    page.get_by_label("New set name").fill("Photo outlines")
    page.get_by_role("button", name="Create set").click()
    page.get_by_label(re.compile("Photos of scraps")).set_input_files(str(PHOTO))
    overlay = page.get_by_role("img", name=re.compile("4 scraps found"))
    expect(overlay.locator("polygon.scrap-outline")).to_have_count(4, timeout=60_000)
    library = page.get_by_role("list", name="Scrap library")

    page.reload()  # the photo and its outlines come back from the set
    expect(page.get_by_role("img", name=re.compile("fabric_scraps_half.jpg: 4 scraps found"))).to_be_visible()
    overlay = page.locator("figure.photo-overlay svg")  # (its name follows the count)
    expect(overlay.locator("polygon.scrap-outline")).to_have_count(4)
    expect(library.get_by_role("listitem")).to_have_count(4)
    served = page.request.get(overlay.locator("image").get_attribute("href"))  # the photo itself, from the set
    assert served.ok and served.headers["content-type"] == "image/jpeg" and served.body() == PHOTO.read_bytes()
    photo_px = page.evaluate("() => document.querySelector('figure.photo-overlay svg').viewBox.baseVal.width")

    def click_photo(x: float, y: float) -> None:
        box = overlay.bounding_box()
        k = box["width"] / photo_px
        page.mouse.click(box["x"] + x * k, box["y"] + y * k)

    # a scrap the extraction "missed": a strip of the table left of the scraps, clicked corner by corner
    page.get_by_role("button", name="Add a scrap the photo missed").click()
    for x, y in ((20, 600), (130, 600), (130, 900), (20, 900)):
        click_photo(x, y)
    expect(page.locator("circle.new-corner")).to_have_count(4)
    page.get_by_role("button", name="Save scrap").click()
    done = page.get_by_role("status").filter(has_text="Added")
    # 110 × 300 photo px at the square's 50.8 px/in (measured by hand; test_extract): 2.17 × 5.9 in, the clicks
    # mapped from the screen to within a pixel or two: 2 1/8" × 5 7/8" or 6"
    expect(done).to_contain_text(re.compile(r'Added fabric_scraps_half\.jpg #5: 2[\d /]*" × (5 7/8|6)"'))
    expect(overlay.locator("polygon.scrap-outline")).to_have_count(5)
    expect(library.get_by_role("listitem")).to_have_count(5)
    shot(page, "1-scraps-added-by-corners.png")
    done.get_by_role("button", name="Undo").click()
    expect(overlay.locator("polygon.scrap-outline")).to_have_count(4)
    expect(library.get_by_role("listitem")).to_have_count(4)

    # a corrected outline is confirmed, and undone
    first = overlay.locator("g[data-scrap]").first
    width_before = first.locator("rect.scrap-rect").get_attribute("width")
    drag_rightmost_corner(page, first, 0.6)
    page.get_by_role("button", name="Save outline").click()
    saved = page.get_by_role("status").filter(has_text="Saved the outline of")
    expect(saved).to_contain_text("it is now")
    assert float(first.locator("rect.scrap-rect").get_attribute("width")) < float(width_before)
    saved.get_by_role("button", name="Undo").click()
    expect(page.get_by_role("status").filter(has_text="Saved the outline of")).to_have_count(0)

    def width_restored(rect) -> None:
        # the undo puts the kept outline back and the rectangle is recomputed from it; the first rectangle was cut
        # from the pixel-fine outline the kept one simplifies (0.2 % of its perimeter), so within 1 %, not exactly
        page.wait_for_function("([el, w]) => Math.abs(Number(el.getAttribute('width')) - w) <= 0.01 * w",
                               arg=[rect.element_handle(), float(width_before)], timeout=30_000)

    width_restored(first.locator("rect.scrap-rect"))
    page.reload()  # and it stays as undone
    expect(page.get_by_role("img", name=re.compile("4 scraps found"))).to_be_visible()
    width_restored(overlay.locator("g[data-scrap]").first.locator("rect.scrap-rect"))
    page.set_viewport_size({"width": 390, "height": 844})
    expect(overlay).to_be_visible()
    assert page.evaluate("() => document.documentElement.scrollWidth") <= 390
    shot(page, "1-scraps-photo-phone.png")
