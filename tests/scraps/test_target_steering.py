"""A target size steers the design (issue 21, item 9): the automatic run stops once the block is as large as the
target and prefers strips that do not grow it past the target; options can be ranked by how close they bring the
block to it. Before, the target only drew a rectangle."""

import pytest

from ecofab.scraps.inventory import parse_size_csv
from ecofab.scraps.model import Scrap
from ecofab.scraps.ranking import rank_options
from ecofab.scraps.session import PackingSession, SessionSettings
from tests.conftest import FIXTURES

GREY = (0.5, 0.5, 0.5)
WORK = {"time_budget_s": 600.0, "max_solves": 40}


def _scraps():
    # a 6 × 6 in centre (5 1/2" finished) and, for its first side, a thick strip that fits exactly (3" once sewn,
    # no waste) or a thin one with 0.6 in too much length (1" once sewn, 0.6 × 1.5 = 0.9 in² wasted: the
    # overhang is too short to keep); more scraps for the sides after
    return [Scrap("c", "centre", 6.0, 6.0, GREY, GREY), Scrap("thick", "thick", 6.0, 3.5, GREY, GREY),
            Scrap("thin", "thin", 6.6, 1.5, GREY, GREY)] + [
        Scrap(f"m{i}", f"more {i}", 12.0, 2.5, GREY, GREY) for i in range(6)]


def test_the_automatic_run_stops_at_the_target_and_does_not_overshoot_it():
    plain = PackingSession(_scraps(), SessionSettings(strategy="log-cabin"))
    side = plain.next_side()
    assert side.target_in == pytest.approx(5.5)
    plain.auto_complete(**WORK)
    first = plain.state.strips[0]
    assert [p.scrap_id for p in first.pieces] == ["thick"]  # least waste without a target
    assert len(plain.state.strips) > 1

    # the target is one inch more across the first side's growth than the centre: the thin strip reaches it exactly
    grows_width = side.side in ("left", "right")
    target = (6.5, 5.5) if grows_width else (5.5, 6.5)
    aimed = PackingSession(_scraps(), SessionSettings(strategy="log-cabin"))
    aimed.target = {"label": "test panel", "width_in": target[0], "height_in": target[1]}
    aimed.auto_complete(**WORK)
    assert [[p.scrap_id for p in s.pieces] for s in aimed.state.strips] == [["thin"]]  # and then it stopped
    assert (aimed.state.width_in, aimed.state.height_in) == pytest.approx(target)
    assert aimed.target_reached() and not plain.target_reached()  # plain has no target


def test_a_run_stops_at_the_first_strip_that_reaches_the_target():
    scraps = parse_size_csv((FIXTURES / "scraps" / "etsy_bag_sizes.csv").read_text())
    session = PackingSession(scraps, SessionSettings(strategy="courthouse-steps"))
    session.target = {"label": "pot holder", "width_in": 9.0, "height_in": 9.0}
    session.auto_complete(**WORK)
    sizes = [(s.width_in, s.height_in) for s in session.states]
    assert sizes[-1][0] >= 9.0 and sizes[-1][1] >= 9.0
    assert all(w < 9.0 or h < 9.0 for w, h in sizes[:-1])  # no state before the last one was large enough


def test_options_rank_by_how_close_they_bring_the_block_to_the_target():
    scraps = parse_size_csv((FIXTURES / "scraps" / "etsy_bag_sizes.csv").read_text())
    session = PackingSession(scraps, SessionSettings(strategy="log-cabin"))
    known = {s.id: s for s in session.state.inventory}
    options = session.options(max_options=12, **WORK).options
    with pytest.raises(ValueError, match="needs a target size"):
        rank_options(options, known, by="target")
    w, h = session.state.width_in, session.state.height_in
    target = (w + 2.0, h + 1.0)
    session.target = {"label": "panel", "width_in": target[0], "height_in": target[1]}
    ranked = rank_options(options, known, by="target", target_gap=session.target_gap_in)
    # stated independently: a strip on the left or right adds its finished thickness to the width, on the top or
    # bottom to the height; the gap is |w' − W| + |h' − H|
    grows_width = session.next_side().side in ("left", "right")

    def gap(o):
        w2, h2 = (w + o.thickness_in, h) if grows_width else (w, h + o.thickness_in)
        return abs(w2 - target[0]) + abs(h2 - target[1])

    gaps = [gap(o) for o in ranked]
    assert [o.scores["target"] for o in ranked] == pytest.approx(gaps, abs=1e-6)
    assert gaps == sorted(gaps) and len({round(g, 3) for g in gaps}) > 1  # ordered, and the order says something


def test_ranking_by_the_target_without_one_is_refused_before_a_job_is_queued(client):
    import io

    set_id = client.post("/api/scraps/sets", json={"name": "bag"}).get_json()["id"]
    csv = (FIXTURES / "scraps" / "etsy_bag_sizes.csv").read_bytes()
    assert client.post(f"/api/scraps/sets/{set_id}/csv", data={"file": (io.BytesIO(csv), "sizes.csv")},
                       content_type="multipart/form-data").status_code == 201
    sid = client.post("/api/scraps/sessions", json={"set_id": set_id, "strategy": "log-cabin"}).get_json()["id"]
    refused = client.post(f"/api/scraps/sessions/{sid}/options", json={"rank_by": "target", "max_options": 3})
    assert refused.status_code == 422 and refused.content_type == "application/problem+json"
    assert "choose one first" in refused.get_json()["detail"]
    put = client.put(f"/api/scraps/sessions/{sid}/target", json={"label": "panel", "width_in": 14, "height_in": 16})
    assert put.status_code == 200
    job = client.post(f"/api/scraps/sessions/{sid}/options", json={"rank_by": "target", "max_options": 3})
    assert job.status_code == 202
    options = client.get(job.headers["Location"] + "/result").get_json()["result"]["options"]
    gaps = [o["scores"]["target"] for o in options]
    assert options and gaps == sorted(gaps)
