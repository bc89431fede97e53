"""The printed sizes add up (issue 21, item 3): each value used to be rounded to 1/8 in on its own, so pieces were
printed 1 7/8 in wide and the block's size then computed from 1.92 in. The printed plan cuts every strip on the
ruler's 1/8-inch grid and derives each later size from the printed ones; these tests re-derive every printed size
by hand from the block's rules (the spiral of sides, the Rail Fence's four groups)."""

import pytest

from ecofab.scraps.blocks import RAIL_FENCE_STRIPS
from ecofab.scraps.instructions import instruction_steps
from ecofab.scraps.inventory import parse_size_csv
from ecofab.scraps.printed import printed_plan
from ecofab.scraps.session import PackingSession, SessionSettings
from ecofab.scraps.units import fraction_in

SA = 0.25
# sizes off the 1/8 grid, as a photo measures them: every strip's exact cut width is too
ROWS = ["name,width_in,height_in"] + [f"s{i},{2.03 + (i * 0.37) % 3.1:.2f},{4.11 + (i * 0.53) % 4.3:.2f}"
                                      for i in range(40)]
SCRAPS = parse_size_csv("\n".join(ROWS) + "\n")
SPIRAL = {"log-cabin": ("left", "top", "right", "bottom"), "courthouse-steps": ("top", "bottom", "left", "right")}


def _on_eighths(value: float) -> bool:
    return abs(value * 8 - round(value * 8)) < 1e-9


@pytest.fixture(scope="module", params=["log-cabin", "courthouse-steps"])
def spiral_session(request):
    session = PackingSession(SCRAPS, SessionSettings(strategy=request.param))
    session.auto_complete(max_steps=8)
    assert len(session.state.strips) == 8
    return session


def test_log_cabin_and_courthouse_sizes_follow_from_the_printed_ones(spiral_session):
    session = spiral_session
    plan = printed_plan(session)
    centre = next(s for s in SCRAPS if s.id == session.states[0].placed[0].scrap_id)
    cw, ch = plan.centre_cut_in
    assert _on_eighths(cw) and _on_eighths(ch) and cw <= centre.width_in and ch <= centre.height_in
    assert centre.width_in - cw < 0.125 and centre.height_in - ch < 0.125
    w, h = cw - 2 * SA, ch - 2 * SA
    off_grid = 0
    for strip, printed in zip(session.state.strips, plan.strips, strict=True):
        side = SPIRAL[session.settings.strategy][strip.step % 4]
        assert strip.side == side
        # cut on the grid, never wider than the narrowest piece, less than 1/8 below the design's width
        assert _on_eighths(printed.cut_width_in)
        assert printed.cut_width_in <= min(p.across_in for p in strip.pieces) + 1e-9
        assert strip.cut_width_in - printed.cut_width_in < 0.125
        off_grid += not _on_eighths(strip.cut_width_in)
        assert printed.thickness_in == pytest.approx(printed.cut_width_in - 2 * SA)
        # sewn to the printed block's side, and the pieces reach it
        assert printed.side_in == pytest.approx(h if side in ("left", "right") else w)
        assert sum(p.along_in - 2 * SA for p in strip.pieces) >= printed.side_in - 1e-9
        if side in ("left", "right"):
            w += printed.thickness_in
        else:
            h += printed.thickness_in
        assert printed.size_after_in == pytest.approx((w, h))
        assert _on_eighths(w) and _on_eighths(h)
    assert off_grid, "the case: the design's exact cut widths are off the grid"
    assert plan.size_in == pytest.approx((w, h))


def test_the_instructions_print_the_plan(spiral_session):
    session = spiral_session
    plan = printed_plan(session)
    data = instruction_steps(session)
    w, h = plan.size_in
    assert f"Finished size {fraction_in(w)} × {fraction_in(h)}" in data["summary"][0]
    assert any(f"{fraction_in(w + 2 * SA)} × {fraction_in(h + 2 * SA)}" in line for line in data["finished"])
    for step, printed in zip(data["steps"], plan.strips, strict=True):
        text = "\n".join(step["lines"])
        assert f"Cut each piece {fraction_in(printed.cut_width_in)} wide" in text
        assert f"trimmed to {fraction_in(printed.side_in + 2 * SA)} long" in text
        after = printed.size_after_in
        assert f"It now measures {fraction_in(after[0])} × {fraction_in(after[1])} finished" in text
        assert step["size_after"] == pytest.approx(list(after))
    cut_list = {row["label"]: row["cut_size"] for row in data["supplies"]}
    assert cut_list["centre"] == f"{fraction_in(plan.centre_cut_in[0])} × {fraction_in(plan.centre_cut_in[1])}"


def test_rail_fence_sizes_follow_from_the_printed_ones():
    session = PackingSession(SCRAPS, SessionSettings(strategy="rail-fence", start_length_in=8.0))
    session.auto_complete()
    assert len(session.state.strips) == RAIL_FENCE_STRIPS
    plan = printed_plan(session)
    t = [s.thickness_in for s in plan.strips]
    assert all(_on_eighths(s.cut_width_in) for s in plan.strips)
    h1, w2, h3 = sum(t[0:3]), sum(t[3:6]), sum(t[6:9])
    # group 1: 8 in long; group 2: as long as group 1 is high; group 3: as long as group 2 is wide; group 4: as long
    # as group 3 is high
    expected_sides = [8.0] * 3 + [h1] * 3 + [w2] * 3 + [h3] * 3
    assert [s.side_in for s in plan.strips] == pytest.approx(expected_sides)
    assert plan.crop_in == pytest.approx(8.0 - sum(t[9:12]))
    assert plan.size_in == pytest.approx((sum(t[9:12]) + w2, h1 + h3))
    for strip, printed in zip(session.state.strips, plan.strips, strict=True):
        assert printed.cut_width_in <= min(p.across_in for p in strip.pieces) + 1e-9
        assert sum(p.along_in - 2 * SA for p in strip.pieces) >= printed.side_in - 1e-9
