import pytest

from ecofab.scraps.inventory import load_image_folder, parse_size_csv
from ecofab.scraps.session import PackingError, PackingSession, SessionSettings
from tests.scraps.helpers import FABSCRAP, WORK, validate_hole_free


def _ledger_closes(session):
    m = session.metrics()
    assert m["reused_in2"] + m["wasted_in2"] + m["unused_in2"] == pytest.approx(m["total_in2"], abs=1e-6)
    assert m["reused_pct"] + m["wasted_pct"] + m["unused_pct"] == pytest.approx(100, abs=0.01)


@pytest.fixture(scope="module")
def fabscrap():
    return load_image_folder(FABSCRAP)


@pytest.mark.parametrize("strategy", ["log-cabin", "courthouse-steps"])
def test_automatic_mode_builds_a_hole_free_block_and_the_ledger_closes_at_every_step(fabscrap, strategy):
    session = PackingSession(fabscrap, SessionSettings(strategy=strategy))
    _ledger_closes(session)
    for _ in range(30):
        options = session.options(max_options=10, **WORK).options
        if not options:
            break
        session.place(min(options, key=lambda o: o.wasted_in2))
        _ledger_closes(session)
        validate_hole_free(session.state)
    m = session.metrics()
    assert m["strips"] >= 4
    assert m["reused_pct"] > 50
    assert m["width_in"] == pytest.approx(session.state.width_in + 0.5)


def test_sides_follow_the_log_cabin_spiral(fabscrap):
    session = PackingSession(fabscrap, SessionSettings(strategy="log-cabin"))
    sides = []
    for _ in range(4):
        side = session.next_side()
        sides.append(side.side)
        expected = session.state.height_in if side.side in ("left", "right") else session.state.width_in
        assert side.target_in == pytest.approx(expected)
        session.place(session.options(max_options=1).options[0])
    assert sides == ["left", "top", "right", "bottom"]


def test_leftovers_return_to_the_inventory_linked_to_their_parent():
    scraps = parse_size_csv("name,width_in,height_in\ncentre,6,6\nwide,3.25,4\nnarrow,3.25,2\n")
    session = PackingSession(scraps, SessionSettings(strategy="log-cabin"))
    side = session.next_side()
    assert side.target_in == pytest.approx(5.5)
    option = next(o for o in session.options().options
                  if {(p.scrap_id, p.rotated) for p in o.pieces} == {("s1", False), ("s2", False)})
    state = session.place(option)
    leftover = [s for s in state.inventory if s.parent_id]
    # "wide" (4 in across) is cut to "narrow"'s 2 in: a 3.25 x 2 in cut-off, both sides >= 1 in, comes back
    assert len(leftover) == 1 and leftover[0].parent_id == "s1"
    assert sorted((leftover[0].width_in, leftover[0].height_in)) == [2.0, 3.25]
    _ledger_closes(session)


def test_undo_restores_the_state_exactly_and_redo_reapplies_it(fabscrap):
    session = PackingSession(fabscrap, SessionSettings(strategy="courthouse-steps"))
    before = session.to_dict()["states"][0]
    session.place(session.options(max_options=1).options[0])
    after = session.state
    session.undo()
    assert session.to_dict()["states"][session.cursor] == before
    assert session.redo() == after
    with pytest.raises(PackingError, match="nothing to redo"):
        session.redo()
    session.undo()
    session.place(session.options(max_options=3).options[-1])  # a new step drops the redo branch
    with pytest.raises(PackingError):
        session.redo()


def test_reordering_an_option_changes_the_piece_order_and_is_checked(fabscrap):
    session = PackingSession(fabscrap, SessionSettings(strategy="log-cabin"))
    option = next(o for o in session.options(max_options=30).options if len(o.pieces) >= 2)
    ids = [p.scrap_id for p in option.pieces]
    with pytest.raises(PackingError, match="exactly once"):
        session.place(option, order=ids[:-1])
    longest_last = sorted(ids, key=lambda i: next(p.along_in for p in option.pieces if p.scrap_id == i))
    state = session.place(option, order=list(reversed(longest_last[:-1])) + [longest_last[-1]])
    placed_ids = [p.scrap_id for p in state.placed if p.step == 0]
    assert placed_ids == list(reversed(longest_last[:-1])) + [longest_last[-1]]


def test_a_session_survives_a_round_trip_through_json(fabscrap):
    import json

    session = PackingSession(fabscrap, SessionSettings(strategy="log-cabin"), bins={"reds": ["s0", "s1"]})
    session.place(session.options(max_options=1).options[0])
    again = PackingSession.from_dict(json.loads(json.dumps(session.to_dict())))
    assert again.state == session.state and again.metrics() == session.metrics()
    assert again.bins == {"reds": ["s0", "s1"]}


def test_bin_filter_limits_the_pieces(fabscrap):
    session = PackingSession(fabscrap, SessionSettings(strategy="log-cabin"),
                             bins={"some": [s.id for s in fabscrap[:8]]})
    allowed = {s.id for s in fabscrap[:8]}
    for option in session.options(bins=["some"]).options:
        assert {p.scrap_id for p in option.pieces} <= allowed
    with pytest.raises(PackingError, match="no bin named"):
        session.options(bins=["nope"])


def test_rail_fence_places_twelve_strips_into_a_rectangle():
    rows = ["name,width_in,height_in"] + [f"r{i},{4.5 + (i % 3) * 0.5},{2.5 + (i % 4) * 0.25}" for i in range(60)]
    session = PackingSession(parse_size_csv("\n".join(rows) + "\n"),
                             SessionSettings(strategy="rail-fence", start_length_in=8.0))
    state = session.auto_complete(**WORK)
    assert len(state.strips) == 12 and state.finished
    assert session.next_side() is None
    validate_hole_free(state)
    _ledger_closes(session)
    # block 4's strips together never exceed the start length (steps 10-12 constraints)
    assert sum(state.rail_sizes[9:12]) <= 8.0 + 1e-6


def test_bad_settings_are_refused():
    with pytest.raises(PackingError, match="strategy"):
        SessionSettings(strategy="crazy-quilt")
    with pytest.raises(PackingError, match="nothing can be sewn"):
        PackingSession(parse_size_csv("name,width_in,height_in\ntiny,0.4,0.4\n"))


def test_rail_fence_start_length_search_returns_a_complete_block():
    from ecofab.scraps.session import best_rail_fence, rail_fence_start_lengths

    rows = ["name,width_in,height_in"] + [f"r{i},{4.5 + (i % 3) * 0.5},{2.5 + (i % 4) * 0.25}" for i in range(60)]
    scraps = parse_size_csv("\n".join(rows) + "\n")
    lengths = rail_fence_start_lengths(scraps)
    assert 4.0 in lengths and all(v > 0 for v in lengths)
    session = best_rail_fence(scraps, SessionSettings(strategy="rail-fence"), lengths=[6.0, 8.0], **WORK)
    assert session.state.finished and session.settings.start_length_in in (6.0, 8.0)
    _ledger_closes(session)


@pytest.mark.parametrize("strategy", ["log-cabin", "courthouse-steps", "rail-fence"])
def test_each_strip_is_sewn_along_the_edge_announced_before_it(fabscrap, strategy):
    session = PackingSession(fabscrap, SessionSettings(strategy=strategy, start_length_in=6.0))
    for _ in range(12):
        edge = session.next_edge()
        options = session.options(max_options=3, **WORK).options
        if edge is None or not options:
            break
        x0, y0, x1, y1 = edge
        assert (x1 - x0) + (y1 - y0) == pytest.approx(session.next_side().target_in)
        session.place(options[0])
        strip = [p for p in session.state.placed if p.step == session.state.step - 1]
        if session.state.finished and strategy == "rail-fence":
            break  # the final crop may trim block 1 pieces
        if y0 == y1:  # horizontal edge: pieces sit on it from above or below and cover x0..x1
            assert all(p.y_in == pytest.approx(y0) or p.y_in + p.height_in == pytest.approx(y0) for p in strip)
            assert min(p.x_in for p in strip) == pytest.approx(x0)
            assert max(p.x_in + p.width_in for p in strip) == pytest.approx(x1)
        else:
            assert all(p.x_in == pytest.approx(x0) or p.x_in + p.width_in == pytest.approx(x0) for p in strip)
            assert min(p.y_in for p in strip) == pytest.approx(y0)
            assert max(p.y_in + p.height_in for p in strip) == pytest.approx(y1)


def test_a_cut_off_of_a_cut_off_is_named_once_as_a_leftover():
    from ecofab.scraps.model import Piece, Scrap, StripOption

    session = PackingSession([Scrap("c", "centre", 4.5, 4.5), Scrap("x", "stripe", 12.5, 3.0)])

    def sew(scrap_id):
        src = next(s for s in session.state.inventory if s.id == scrap_id)
        side = session.next_side()
        session.place(StripOption((Piece(src.id, src.width_in, src.height_in, False),), 0, 0, side.target_in, 0))
        return [s for s in session.state.inventory if s.parent_id]

    child = sew("x")  # 12 in finished on a 4 in side: an 8 × 3 in cut-off
    assert [s.name for s in child] == ["stripe (leftover)"]
    grandchild = sew(child[0].id)  # 7.5 in on the 6.5 in top side: another 1 in cut-off
    assert grandchild and grandchild[0].id.count("~") == 2 and grandchild[0].name == "stripe (leftover)"


def test_a_block_stops_at_the_strip_cap_and_its_stored_history_is_its_sewing_sequence(fabscrap, monkeypatch):
    import ecofab.scraps.session as session_module

    monkeypatch.setattr(session_module, "MAX_STRIPS", 3)
    session = PackingSession(fabscrap, SessionSettings(strategy="log-cabin"))
    session.auto_complete(max_options=5, **WORK)
    assert session.state.step == 3  # the automatic run stops at the cap although options remain
    assert session.options(max_options=1).options
    with pytest.raises(PackingError, match="at most 3 strips"):
        session.place(session.options(max_options=1).options[0])
    stored = session.to_dict()["states"]
    assert len(stored) == 4  # the start and one change per strip, nothing more
    assert "inventory" in stored[0] and all("delta" in s for s in stored[1:])
    restored = PackingSession.from_dict(session.to_dict())
    assert restored.states == session.states
