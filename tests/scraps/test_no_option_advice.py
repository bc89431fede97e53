"""When no strip fits a side, the options say why in numbers and offer the trim allowance that gives one (issue 21,
item 1): the sample photo alone (4 scraps of about 10 × 8 in) gave Log Cabin no option and the page said "try wider
filters" with no filter set."""

import itertools

import pytest

from ecofab.scraps.extract import extract_photo
from ecofab.scraps.model import Scrap
from ecofab.scraps.session import PackingSession, SessionSettings
from ecofab.scraps.strip_options import OptionRequest

from .helpers import PHOTO, validate_option


@pytest.fixture(scope="module")
def photo_scraps():
    # read at 52.2 px/in (the scale the square's contour gave before its edges were fitted: 50.8 by hand), so the
    # four scraps are 3 % smaller and none makes a Rail Fence's 8-inch side within the 1-inch trim allowance — the
    # case this test is about. The advice logic is checked against brute force whatever the sizes
    found = extract_photo(PHOTO.read_bytes(), pixels_per_inch=52.2).scraps
    return [Scrap(f"s{i}", f"scrap {i + 1}", e.width_in, e.height_in, e.avg_rgb, e.dominant_rgb)
            for i, e in enumerate(found)]


def _all_strip_lengths(scraps, sa):
    """Every strip of distinct scraps, each turned either way (brute force over all subsets), as (finished length,
    shortest piece): the independent check of the advice."""
    out = []
    for k in range(1, len(scraps) + 1):
        for combo in itertools.combinations(scraps, k):
            for sides in itertools.product(*[(s.width_in - 2 * sa, s.height_in - 2 * sa) for s in combo]):
                out.append((sum(sides), min(sides)))
    return out


@pytest.mark.parametrize("strategy", ["log-cabin", "rail-fence"])
def test_the_photo_alone_explains_its_missing_strip_and_the_suggested_trim_gives_one(photo_scraps, strategy):
    assert len(photo_scraps) == 4
    session = PackingSession(photo_scraps, SessionSettings(strategy=strategy))
    result = session.options(max_options=5, time_budget_s=600)
    assert result.options == [] and not result.budget_exhausted
    advice = result.advice
    assert advice is not None and advice.message in result.notes
    side, sa, thresh = advice.target_in, 0.25, advice.threshold_in
    # what is left to sew (Log Cabin took a scrap for its centre)
    left = list(session.state.inventory)
    strips = _all_strip_lengths(left, sa)
    # no strip at all lies in the window (the reason there is no option) …
    assert not any(side - 1e-6 <= n <= side + thresh + 1e-6 for n, _ in strips)
    # … the short one is the longest strip below the side, the over one the shortest past the window that has no
    # piece it could do without
    assert advice.short.length_in == pytest.approx(max(n for n, _ in strips if n < side))
    over = min(n for n, shortest in strips if n > side + thresh and n - shortest < side)
    assert advice.over.length_in == pytest.approx(over)
    assert advice.short.by_in == pytest.approx(side - advice.short.length_in)
    # the suggestion is the over miss rounded up to the 1/8 inch, and it is what the message offers
    assert advice.suggested_threshold_in * 8 == int(advice.suggested_threshold_in * 8)
    assert 0 <= advice.suggested_threshold_in - (over - side) < 1 / 8
    assert "short" in advice.message and "over" in advice.message and "trim allowance of" in advice.message
    # taking it gives options, each a valid strip for that allowance
    relaxed = PackingSession(photo_scraps, SessionSettings(strategy=strategy,
                                                           threshold_in=advice.suggested_threshold_in))
    again = relaxed.options(max_options=5, time_budget_s=600)
    assert again.options and again.advice is None
    req = OptionRequest(target_in=side, threshold_in=advice.suggested_threshold_in)
    for option in again.options:
        validate_option(option, list(relaxed.state.inventory), req)


def test_the_trim_allowance_of_an_open_design_changes_and_is_bounded(client):
    set_id = client.post("/api/scraps/sets", json={"name": "photo"}).get_json()["id"]
    added = client.post(f"/api/scraps/sets/{set_id}/photos", data={"file": (PHOTO.open("rb"), PHOTO.name),
                                                                   "pixels_per_inch": "52.2"},  # as photo_scraps
                        content_type="multipart/form-data")
    assert added.status_code == 201, added.get_json()
    sid = client.post("/api/scraps/sessions", json={"set_id": set_id, "strategy": "log-cabin"}).get_json()["id"]
    job = client.post(f"/api/scraps/sessions/{sid}/options", json={"max_options": 5})
    result = client.get(job.headers["Location"] + "/result").get_json()["result"]
    advice = result["advice"]
    assert result["options"] == [] and advice["suggested_threshold_in"] > 1
    names = {s["id"]: s["name"] for s in client.get(f"/api/scraps/sets/{set_id}").get_json()["scraps"]}
    for miss in (advice["short"], advice["over"]):  # the scraps named are the set's, by their names
        assert miss["scraps"] and all(names[s["id"]] == s["name"] for s in miss["scraps"])
        assert miss["by_in"] > 0
    url = f"/api/scraps/sessions/{sid}/trim-allowance"
    assert client.put(url, json={"threshold_in": 7}).status_code == 422
    assert client.put(url, json={}).status_code == 422
    changed = client.put(url, json={"threshold_in": advice["suggested_threshold_in"]})
    assert changed.status_code == 200
    assert changed.get_json()["settings"]["threshold_in"] == advice["suggested_threshold_in"]
    job = client.post(f"/api/scraps/sessions/{sid}/options", json={"max_options": 5})
    result = client.get(job.headers["Location"] + "/result").get_json()["result"]
    assert result["options"] and result["advice"] is None
    assert client.put("/api/scraps/sessions/nope/trim-allowance", json={"threshold_in": 2}).status_code == 404


def test_the_automatic_run_and_the_cli_say_why_nothing_was_sewn(photo_scraps, tmp_path, capsys):
    # issue 21 item 1: `ecofab scraps auto` says what the page says — the nearest strips and the allowance to try
    import json

    from ecofab.cli import main

    session = PackingSession(photo_scraps, SessionSettings(strategy="log-cabin"))
    advice = session.options(max_options=5, time_budget_s=600).advice
    session.auto_complete()
    assert session.state.strips == () and session.stopped_because == advice.message
    csv = tmp_path / "photo.csv"
    csv.write_text("name,width_in,height_in\n" + "".join(f"{s.name},{s.width_in},{s.height_in}\n"
                                                          for s in photo_scraps))
    assert main(["scraps", "auto", "--set", str(csv), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["strips"] == 0 and "trim allowance of" in out["stopped_because"]
    assert main(["scraps", "auto", "--set", str(csv)]) == 0
    text = capsys.readouterr().out
    assert "0 strips" in text and "stopped: " in text and "trim allowance of" in text
