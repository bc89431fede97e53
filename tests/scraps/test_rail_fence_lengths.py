"""Rail Fence from a start length that completes the block (issue 21, item 6): the survey tries several start
lengths, says for each how far the automatic run got, and the design form starts from the best — a fixed 8 in
left FABSCRAP's block at 11 of 12 strips."""

import io

import pytest

from ecofab.scraps.blocks import RAIL_FENCE_STRIPS
from ecofab.scraps.constants import WASTE_SHARE_GOAL
from ecofab.scraps.inventory import parse_size_csv
from ecofab.scraps.model import StripOption
from ecofab.scraps.session import PackingSession, SessionSettings, rail_fence_pick, rail_fence_survey

# 24 scraps of 4 1/2–5 1/2 × 2 1/2–3 1/4 in
ROWS = ["name,width_in,height_in"] + [f"r{i},{4.5 + (i % 3) * 0.5},{2.5 + (i % 4) * 0.25}" for i in range(24)]
CSV = "\n".join(ROWS) + "\n"
LENGTHS = [6.0, 8.0]


def test_the_survey_reports_each_length_and_picks_a_whole_block_first():
    scraps = parse_size_csv(CSV)
    settings = SessionSettings(strategy="rail-fence")
    tries, best = rail_fence_survey(scraps, settings, lengths=LENGTHS)
    assert [t.start_length_in for t in tries] == LENGTHS
    for t in tries:  # each figure is what a design started at that length gets from the automatic run
        alone = PackingSession(scraps, SessionSettings(strategy="rail-fence", start_length_in=t.start_length_in))
        alone.auto_complete()
        assert (t.strips, t.complete) == (len(alone.state.strips), alone.state.finished)
        assert t.complete == (t.strips == RAIL_FENCE_STRIPS)
        assert t.reused_pct == pytest.approx(alone.metrics()["reused_pct"], abs=0.01)
    whole = [t for t in tries if t.complete]
    assert whole, "a start length of this set completes the block"
    assert best.state.finished
    # among whole blocks, one within the waste goal first, then the most reuse
    thrifty = [t for t in whole if t.wasted_pct <= 100 * WASTE_SHARE_GOAL] or whole
    assert best.settings.start_length_in == max(thrifty, key=lambda t: t.reused_pct).start_length_in


def _option(thickness_in: float, wasted_in2: float, target_in: float = 10.0) -> StripOption:
    return StripOption(pieces=(), thickness_in=thickness_in, length_in=target_in, target_in=target_in,
                       wasted_in2=wasted_in2)


def test_the_automatic_rail_fence_takes_the_thickest_strip_within_the_waste_goal():
    # twelve strips whatever their width: a thicker strip reuses more, as long as it wastes little. The goal is
    # 2 % of the strip's finished area: 3 in × 10 in → 0.6 in², 2 in × 10 in → 0.4 in²
    thick_wasteful, thick_thrifty = _option(3.0, 0.61), _option(2.0, 0.39)
    thin_clean = _option(1.0, 0.0)
    assert rail_fence_pick([thin_clean, thick_wasteful, thick_thrifty]) is thick_thrifty
    assert rail_fence_pick([thin_clean, _option(3.0, 0.59)]).thickness_in == 3.0
    # equal thickness: the less wasteful
    assert rail_fence_pick([_option(2.0, 0.3), _option(2.0, 0.1)]).wasted_in2 == 0.1
    # none within the goal: still the thickest (a thin strip there leaves a larger crop at the end)
    assert rail_fence_pick([_option(1.0, 0.5), _option(2.0, 0.9)]).thickness_in == 2.0


def test_the_survey_is_a_job_of_the_set(client):
    set_id = client.post("/api/scraps/sets", json={"name": "strips"}).get_json()["id"]
    assert client.post(f"/api/scraps/sets/{set_id}/csv", data={"file": (io.BytesIO(CSV.encode()), "sizes.csv")},
                       content_type="multipart/form-data").status_code == 201
    job = client.post(f"/api/scraps/sets/{set_id}/rail-fence-lengths", json={"lengths": LENGTHS})
    assert job.status_code == 202
    result = client.get(job.headers["Location"] + "/result").get_json()["result"]
    assert [t["start_length_in"] for t in result["tries"]] == LENGTHS
    best = next(t for t in result["tries"] if t["start_length_in"] == result["best_in"])
    assert best["complete"] and best["strips"] == RAIL_FENCE_STRIPS
    # the design started from it is whole after the automatic run
    sid = client.post("/api/scraps/sessions", json={"set_id": set_id, "strategy": "rail-fence",
                                                    "start_length_in": result["best_in"]}).get_json()["id"]
    auto = client.post(f"/api/scraps/sessions/{sid}/auto", json={})
    done = client.get(auto.headers["Location"] + "/result").get_json()["result"]
    assert done["metrics"]["complete"] is True
    # bad requests say what is wrong
    missing = client.post("/api/scraps/sets/nope/rail-fence-lengths", json={})
    assert missing.status_code == 404 and missing.content_type == "application/problem+json"
    for body in ({"lengths": []}, {"lengths": [0.5]}, {"lengths": [8.0] * 9}, {"seam_allowance_in": 2}):
        bad = client.post(f"/api/scraps/sets/{set_id}/rail-fence-lengths", json=body)
        assert bad.status_code == 422 and bad.content_type == "application/problem+json", body
