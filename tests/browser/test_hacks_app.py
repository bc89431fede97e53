"""The FabHacks page in real Chromium, clicked as a person would (issues 19 and 32): build the demo hack by
clicking, see a refused connection with its reason, solve and see the rest pose, edit the program and see the scene
follow, open the charger holder from the gallery, search ring sizes, reload and find the design; on every gallery
program the Target z field re-solves and changes the verdict, which is in view at 1280×800. Screenshots of each
screen (desktop and 390 px) go to the test artifacts; the times the tests measure are printed."""

from __future__ import annotations

import json
import math
import re
import time

import pytest
from playwright.sync_api import expect

from ecofab.hacks.limits import SOLVE_TIME_LIMIT_S

from .conftest import both_modes, mode_page, shot

MY_HOOK = {"name": "MyHook", "mass_mm3": 2000.0, "com": [0, 0, 0], "attach_length": 40.0,
           "prims": [{"var": "hook", "type": "Hook", "params": {"arc_radius": 15, "arc_angle": 200, "thickness": 2},
                      "pos": [0, 0, 0], "rot": [0, 0, 0], "is_open": True, "is_open_for_connect": True}]}
# a wait for a solve is bounded by the solve job's own time limit, not by a guess at how fast a shared machine is:
# an escalating solve is 12 s idle and was over 120 s on a loaded CI machine (test_gallery_… failed there)
SOLVE_WAIT_MS = (SOLVE_TIME_LIMIT_S + 30) * 1000


@pytest.fixture
def hacks(browser, request):
    with mode_page(browser, request, viewport={"width": 1280, "height": 900}) as pg:
        pg.goto("/hacks/")
        pg.evaluate("localStorage.clear()")
        pg.reload()
        yield pg


def _verdict(page, contains: str | None = None, after: str | None = None) -> str:
    """The verdict for the program on the page now (not the dimmed one of the version before an edit), once it
    contains ``contains``; ``after`` is the job of an earlier verdict that this one must not be. A solve that fails
    (its time limit, an error) fails the test with what the page says."""
    page.wait_for_function(
        """([text, before]) => {
             if (document.querySelector('.hacks-solve [role=alert]')) return true
             const v = document.querySelector('[data-testid=verdict]')
             return v && v.dataset.current === 'true' && v.dataset.job !== before
               && (!text || v.innerText.includes(text))
           }""", arg=[contains, after], timeout=SOLVE_WAIT_MS)
    failed = page.locator(".hacks-solve [role=alert]")
    assert failed.count() == 0, f"the solve failed: {failed.all_inner_texts()}"
    return page.inner_text("[data-testid=verdict]")


def _verdict_job(page) -> str | None:
    return page.get_attribute("[data-testid=verdict]", "data-job")


def _drawn(page, part: str) -> None:
    """Wait until the scene draws ``part`` (the primitives' handles show only while connecting)."""
    page.wait_for_selector(f'[data-testid=workspace][data-parts~="{part}"]', timeout=SOLVE_WAIT_MS)


def _gone(page, part: str) -> None:
    page.wait_for_function("p => !document.querySelector('[data-testid=workspace]').dataset.parts.split(' ')"
                           ".includes(p)", arg=part, timeout=SOLVE_WAIT_MS)


def _handle(page, prim: str):
    sel = f'.handle[data-prim="{prim}"]'
    page.wait_for_selector(sel, timeout=SOLVE_WAIT_MS)
    return page.locator(sel)


def _attach(page, part: str, prim: str, to: str) -> float:
    """Choose ``part`` in the library, connect it by ``prim``, click the scene primitive ``to``; returns the seconds
    from the click until the new part's handles are on screen."""
    page.get_by_label("Search parts").fill(part)
    page.get_by_role("button", name=part, exact=True).click()
    page.get_by_role("button", name=f"Connect by {prim} (", exact=False).click()
    target = _handle(page, to)
    assert target.is_enabled()
    t0 = time.perf_counter()
    target.click()
    return t0


@both_modes("hacks")
def test_build_the_demo_by_clicking_then_solve_edit_and_reload(hacks, browser, request):
    page = hacks
    shot(page, "hacks-empty-desktop.png")
    page.get_by_role("button", name="Start on this rod").click()
    _drawn(page, "rod")
    # the primitives are not drawn over the parts until the person connects
    assert page.locator(".handle").count() == 0
    timings = {}

    t0 = _attach(page, "Hanger", "hook1", "rod.rod")
    _drawn(page, "PART_hanger")
    timings["hanger added → on screen (s)"] = time.perf_counter() - t0
    assert page.locator(".handle").count() == 0  # connected: the handles go again
    t0 = _attach(page, "DoubleHook", "hook1", "PART_hanger.rod")
    _drawn(page, "PART_doublehook")
    timings["double hook added → on screen (s)"] = time.perf_counter() - t0

    # a ring cannot be threaded onto the hanger's bar: both its ends are joined to the hooks
    page.get_by_label("Search parts").fill("RingXS")
    page.get_by_role("button", name="RingXS", exact=True).click()
    page.get_by_role("button", name="Connect by ring (", exact=False).click()
    page.locator('.handle[data-prim="PART_hanger.rod"]').click()
    refusal = page.get_by_role("alert").filter(has_text="refused")
    refusal.wait_for(timeout=60_000)
    assert "closed" in refusal.inner_text() and "PART_hanger" in refusal.inner_text()
    shot(page, "hacks-refused-desktop.png")
    assert "RingXS" not in page.get_by_label("FabHaL program").input_value()  # nothing changed
    page.get_by_role("button", name="Cancel").click()

    t0 = _attach(page, "CurtainRing", "hook", "PART_doublehook.hook2")
    _drawn(page, "PART_curtainring")
    timings["curtain ring added → on screen (s)"] = time.perf_counter() - t0
    verdict = _verdict(page, "Stands")
    assert page.get_attribute("[data-testid=verdict]", "data-verdict") == "stands", verdict
    program = page.get_by_label("FabHaL program").input_value()
    for line in ("PART_hanger = Hanger()", "ASSEMBLY.connect(PART_hanger.hook1, ENV_start.rod)",
                 "ASSEMBLY.connect(PART_doublehook.hook1, PART_hanger.rod)",
                 "ASSEMBLY.connect(PART_curtainring.hook, PART_doublehook.hook2)"):
        assert line in program
    tree = page.get_by_label("Connections")
    assert "PART_curtainring" in tree.inner_text() and "PART_doublehook.hook1 ↔ PART_hanger.rod" in tree.inner_text()
    shot(page, "hacks-demo-built-desktop.png")
    print("\nFabHacks page timings:", {k: round(v, 2) for k, v in timings.items()})
    assert not re.search(r"\(ms\)|\bms\b", page.inner_text("body")), "developer timings on the page"

    # the text drives the scene too: delete the curtain ring's two lines and it goes from the scene
    kept = "\n".join(x for x in program.splitlines() if "curtainring" not in x.lower()) + "\n"
    page.get_by_label("FabHaL program").fill(kept)
    _gone(page, "PART_curtainring")
    _drawn(page, "PART_doublehook")
    # an error is underlined at its line and named in the engine's words
    page.get_by_label("FabHaL program").fill(kept + "ASSEMBLY.connect(PART_nothing.hook, ENV_start.rod)\n")
    problems = page.get_by_label("Problems")
    problems.wait_for(timeout=60_000)
    assert "line" in problems.inner_text() and "PART_nothing" in problems.inner_text()
    assert page.locator(".gutter-error").count() >= 1
    page.get_by_role("button", name="Undo").click()
    page.wait_for_selector("[aria-label=Problems]", state="detached", timeout=60_000)

    # undo / redo / delete
    page.get_by_role("button", name="Undo").click()  # back to the program with the curtain ring
    _drawn(page, "PART_curtainring")
    page.get_by_label("Connections").get_by_role("button", name="PART_curtainring").click()
    page.get_by_role("button", name="Delete PART_curtainring").click()
    _gone(page, "PART_curtainring")

    # the design survives a reload, and once saved it opens in another browser
    before = page.get_by_label("FabHaL program").input_value()
    page.reload()
    assert page.get_by_label("FabHaL program").input_value() == before
    _drawn(page, "PART_doublehook")
    page.get_by_label("Design name").fill("Rod, hanger, double hook")
    page.get_by_role("button", name="Save", exact=True).click()
    page.get_by_text("Saved (version 1)").wait_for(timeout=60_000)
    address = page.url
    assert "design=" in address
    with mode_page(browser, request, viewport={"width": 1280, "height": 900}) as other:
        other.goto(address)
        other.wait_for_function("t => document.querySelector('[aria-label=\"FabHaL program\"]')?.value === t",
                                arg=before, timeout=60_000)
        assert other.get_by_label("Design name").input_value() == "Rod, hanger, double hook"
        _drawn(other, "PART_doublehook")
        other.get_by_label("My designs").select_option(label="Rod, hanger, double hook (v1)")


@both_modes("hacks")
def test_own_parts_from_a_json_file(hacks, tmp_path):
    page = hacks
    good = tmp_path / "my-parts.json"
    good.write_text(json.dumps([MY_HOOK]))
    page.get_by_label("Add my own parts").set_input_files(str(good))
    page.get_by_text("my objects (1)").wait_for(timeout=60_000)
    bad = tmp_path / "broken.json"
    bad.write_text(json.dumps([{**MY_HOOK, "name": "Broken", "prims": [{**MY_HOOK["prims"][0], "type": "Sprocket"}]}]))
    page.get_by_label("Add my own parts").set_input_files(str(bad))
    refusal = page.get_by_role("alert").filter(has_text="broken.json refused")
    refusal.wait_for(timeout=60_000)
    assert "Sprocket" in refusal.inner_text()
    # the part built from the file connects like a library part
    page.get_by_role("button", name="Start on this rod").click()
    _drawn(page, "rod")
    _attach(page, "MyHook", "hook", "rod.rod")
    _drawn(page, "PART_myhook")
    assert "Stands" in _verdict(page, "Stands")


def test_gallery_charger_holder_and_a_search_over_ring_sizes(hacks):
    page = hacks
    t0 = time.perf_counter()
    page.get_by_label("Open from the gallery").select_option("demo")
    _verdict(page)
    _drawn(page, "PART_hanger")
    print(f"\ndemo from the click to the rest pose on screen: {time.perf_counter() - t0:.1f} s")
    # the target is marked in the scene and placed with fields; a connection can be flipped
    assert page.get_by_test_id("target-marker").count() == 1
    page.get_by_label("Target z (mm)").fill("150")
    page.get_by_label("Target z (mm)").press("Enter")
    program = page.get_by_label("FabHaL program")
    page.wait_for_function("() => document.querySelector('[aria-label=\"FabHaL program\"]').value"
                           ".includes('end_with(ENV_end.hook, Frame([0, 2.1, 150], [87, 0, 0]))')")
    page.get_by_label("flip PART_doublehook.hook1 ↔ PART_hanger.rod").click()
    page.wait_for_function("() => document.querySelector('[aria-label=\"FabHaL program\"]').value"
                           ".includes('connect(PART_doublehook.hook1, PART_hanger.rod, alignment=\"flip\")')")
    _verdict(page)
    page.get_by_role("button", name="Undo").click()
    page.get_by_role("button", name="Undo").click()
    assert "Frame([0, 2.1, 142], [87, 0, 0])" in program.input_value()
    # the same frame moved with the gizmo: drag its centre (free move in the view plane) away from the marker
    page.get_by_label("Gizmo", exact=True).select_option("target")
    page.wait_for_selector("[data-testid=workspace][data-gizmo='target translate']")
    page.wait_for_timeout(300)
    box = page.get_by_test_id("target-marker").bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 40, y - 30, steps=6)
    page.mouse.move(x + 80, y - 60, steps=6)
    page.mouse.up()
    page.wait_for_function("() => !document.querySelector('[aria-label=\"FabHaL program\"]').value"
                           ".includes('Frame([0, 2.1, 142], [87, 0, 0])')")
    moved = re.search(r"end_with\(ENV_end\.hook, Frame\(\[([^\]]*)\], \[([^\]]*)\]\)\)", program.input_value())
    assert moved, program.input_value()
    pos, rot = ([float(v) for v in g.split(",")] for g in moved.groups())
    assert math.dist(pos, [0, 2.1, 142]) > 5  # it moved by a visible amount…
    assert rot == [87, 0, 0]  # …and a move does not turn it
    expect(page.get_by_label("Target z (mm)")).to_have_value(f"{pos[2]:g}")  # the fields follow the gizmo
    shot(page, "hacks-gizmo-desktop.png")
    page.get_by_role("button", name="Undo").click()
    page.get_by_label("Gizmo", exact=True).select_option("")
    assert "Frame([0, 2.1, 142], [87, 0, 0])" in program.input_value()
    page.get_by_label("Open from the gallery").select_option("charger_holder")
    page.wait_for_function("() => document.querySelector('[aria-label=\"FabHaL program\"]').value.includes('cable')")
    verdict = _verdict(page)
    assert "mm" in verdict
    assert page.get_by_label("fixed joint PART_binderclip.clip ↔ ENV_start.edge").is_checked()
    _drawn(page, "PART_binderclip")
    shot(page, "hacks-charger-desktop.png")

    # "I own no RingXS": the search keeps to what the user owns
    page.get_by_label("Search parts").fill("RingXS")
    page.get_by_role("button", name="RingXS", exact=True).click()
    page.get_by_label("How many RingXS I own").fill("0")
    page.get_by_label("Open from the gallery").select_option("clip_lights")
    search = page.get_by_label("Program search")
    search.get_by_text("Using no more than you own: 0 × RingXS").wait_for()
    search.get_by_label("values of N").fill("2")
    search.get_by_label("values of EXT").fill("4.57")
    search.get_by_label("values of RING").fill("RingXS, RingL")
    search.get_by_role("button", name="Search every combination").click()
    ranked = page.get_by_label("Ranked variants")
    ranked.wait_for(timeout=SOLVE_WAIT_MS)
    items = ranked.locator("li")
    assert items.count() == 2
    texts = [items.nth(i).inner_text() for i in range(2)]
    assert {"RING = RingXS" in t for t in texts} == {True, False}  # one of each ring size, ranked
    refused = next(t for t in texts if "RING = RingXS" in t)
    assert "needs 2 × RingXS; you own 0 × RingXS" in refused
    # the solved variant is previewed in the scene
    page.get_by_role("button", name="Preview EXT = 4.57, N = 2, RING = RingL").click()
    # the ceiling hook, two turnbuckles, two rings, the hanger and the light drawn
    page.wait_for_function("() => document.querySelector('[data-testid=workspace]').dataset.parts.split(' ')"
                           ".filter(Boolean).length >= 7", timeout=SOLVE_WAIT_MS)
    assert "Short of the target" in _verdict(page, "Short of the target")
    # short by 19 cm: the light is drawn as a ghost where it should hang
    page.wait_for_selector('[data-testid=workspace][data-ghost="light"]', timeout=60_000)
    shot(page, "hacks-search-desktop.png")


def test_the_page_works_at_phone_width(browser, request):
    with mode_page(browser, request, viewport={"width": 390, "height": 844}) as page:
        page.goto("/hacks/")
        page.get_by_label("Open from the gallery").select_option("demo")
        _verdict(page)
        _drawn(page, "PART_hanger")
        width = page.evaluate("document.documentElement.scrollWidth")
        assert width <= 390, f"the page scrolls sideways at 390 px ({width} px wide)"
        verdict = page.get_by_test_id("verdict").bounding_box()
        assert verdict["x"] >= 0 and verdict["x"] + verdict["width"] <= 390  # readable without scrolling sideways
        assert verdict["y"] + verdict["height"] <= 844, "the verdict is below the first screen at 390×844"
        box = page.get_by_test_id("workspace").bounding_box()
        library = page.get_by_label("Library").bounding_box()
        assert box["y"] < library["y"]  # the scene above, the panels below
        shot(page, "hacks-demo-phone.png")


@both_modes("hacks")
def test_tag_my_own_object_on_its_mesh_and_build_with_it(hacks, tmp_path):
    import trimesh

    page = hacks
    # a broom handle: a cylinder 8 mm in radius, 300 mm long, with vertices all along it
    broom = trimesh.creation.cylinder(radius=8, height=300, sections=32).subdivide_to_size(max_edge=12)
    path = tmp_path / "broom.obj"
    broom.export(path)
    page.get_by_role("button", name="Tag my own object…").click()
    page.get_by_label("Object mesh").set_input_files(str(path))
    page.get_by_text("broom.obj:").wait_for(timeout=60_000)
    page.get_by_label("Primitive kind to tag").select_option("Rod")
    page.get_by_test_id("tagger-view").click()  # the middle of the view: the middle of the handle
    radius = float(page.get_by_label("Tagged primitives").get_by_label("rod radius").input_value())
    assert 6.5 < radius < 9.5, radius  # measured from the mesh: 8 mm
    length = float(page.get_by_label("Tagged primitives").get_by_label("rod length").input_value())
    assert 290 < length < 310, length  # the whole handle: 300 mm
    shot(page, "hacks-tagging-desktop.png")
    page.get_by_label("Object name").fill("MyBroom")
    solves = []
    page.on("request", lambda r: solves.append(r.post_data_json)
            if r.method == "POST" and r.url.endswith("/api/hacks/solves") else None)
    page.get_by_role("button", name="Save to my parts").click()
    page.get_by_text("my objects (1)").wait_for(timeout=60_000)
    page.get_by_label("Search parts").fill("MyBroom")
    tile = page.get_by_role("button", name="MyBroom", exact=True)
    tile.locator("img").wait_for(timeout=60_000)  # its thumbnail is drawn from its own mesh
    tile.click()
    page.get_by_role("button", name="Start a new design in MyBroom").click()
    _drawn(page, "mybroom")
    _attach(page, "Hanger", "hook1", "mybroom.rod")
    _drawn(page, "PART_hanger")
    assert "Stands" in _verdict(page, "Stands")
    # the broom itself (simplified by the server) travels with the part, and so is what the scene draws
    [broom_part] = [p for p in solves[-1]["parts"] if p["name"] == "MyBroom"]
    faces = broom_part["mesh"]["faces"]
    assert 0 < len(faces) <= min(len(broom.faces), 4000)
    zs = [v[2] for v in broom_part["mesh"]["vertices"]]
    assert 295 < max(zs) - min(zs) < 305  # the 300 mm handle, in millimetres, in the axes it was tagged in
    shot(page, "hacks-own-object-desktop.png")


#: how far the gallery test moves each target up: 10 m, far beyond the reach of any gallery fixture (the reading
#: nook's room is under 3 m high), so that the re-solve fails early instead of searching long for a near miss
TARGET_RAISE_MM = 10_000


def test_every_gallery_program_re_solves_when_its_target_z_changes(browser, request):
    """Issue 32: on 7 of the 14 gallery programs (those naming their target frame on a line of its own) the Target
    fields did nothing and the page said nothing. On every program: open it, solve, raise Target z by 10 m, and the
    program says the new height, the page solves again and the verdict changes — with the verdict in view at
    1280×800. One page, the programs in sequence."""
    with mode_page(browser, request, viewport={"width": 1280, "height": 800}) as page:
        page.goto("/hacks/")
        gallery = page.get_by_label("Open from the gallery")
        gallery.locator("option").nth(1).wait_for(state="attached")
        # the published programs (backend/ecofab/hacks/gallery/*.fabhal), not the program-search families
        names = [v for v, label in gallery.locator("option").evaluate_all("os => os.map(o => [o.value, o.text])")
                 if v and not label.endswith("(program search)")]
        assert len(names) >= 14, names
        program = page.get_by_label("FabHaL program")
        times = {}
        job = None
        for name in names:
            print(f"\n{name}:", end=" ", flush=True)  # which program a failure is on
            t0 = time.perf_counter()
            gallery.select_option(name)
            before = _verdict(page, after=job)  # this program's, not the last one's
            job, verdict = _verdict_job(page), page.get_attribute("[data-testid=verdict]", "data-verdict")
            assert program.input_value() == page.evaluate(f"fetch('/api/hacks/gallery').then(r => r.json())"
                                                          f".then(g => g.find(e => e.name === {name!r}).program)")
            box = page.get_by_test_id("verdict").bounding_box()
            assert box["y"] + box["height"] <= 800, f"{name}: the verdict is below the fold at 1280×800"
            z = float(page.get_by_label("Target z (mm)").input_value())
            raised = round(z + TARGET_RAISE_MM, 3)
            page.get_by_label("Target z (mm)").fill(f"{raised:g}")
            page.get_by_label("Target z (mm)").press("Enter")
            # the program says the new height (on the end_with line or where it names the frame), nothing refused
            page.wait_for_function("z => document.querySelector('[aria-label=\"FabHaL program\"]').value"
                                   ".includes(', ' + z + '], [')", arg=f"{raised:g}", timeout=30_000)
            assert page.get_by_role("alert").count() == 0, page.get_by_role("alert").all_inner_texts()
            after = _verdict(page, after=job)
            assert after != before, f"{name}: the verdict did not change when its target rose by 10 m: {after}"
            changed = page.get_attribute("[data-testid=verdict]", "data-verdict")
            if verdict == "reached":
                assert changed != "reached", f"{name}: still reached with its target 10 m higher: {after}"
            job = _verdict_job(page)
            times[name] = round(time.perf_counter() - t0, 1)
            print(f"{verdict} → {changed}, {times[name]} s", end="", flush=True)
        print("\ngallery: open, solve, raise the target, solve again (s):", times)
