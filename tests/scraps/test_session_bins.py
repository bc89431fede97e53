"""An open design can be re-binned (issue 21, item 4): a design copied its set's bins when it started, and
re-binning the set later never reached it."""

import io

from tests.conftest import FIXTURES

CSV = (FIXTURES / "scraps" / "etsy_bag_sizes.csv").read_bytes()


def _options(client, sid, **body):
    job = client.post(f"/api/scraps/sessions/{sid}/options", json={"max_options": 30, **body})
    assert job.status_code == 202, job.get_json()
    return client.get(job.headers["Location"] + "/result").get_json()["result"]


def test_a_design_takes_the_sets_new_bins_or_its_own_and_its_options_follow(client):
    set_id = client.post("/api/scraps/sets", json={"name": "bag"}).get_json()["id"]
    assert client.post(f"/api/scraps/sets/{set_id}/csv", data={"file": (io.BytesIO(CSV), "sizes.csv")},
                       content_type="multipart/form-data").status_code == 201
    scraps = client.get(f"/api/scraps/sets/{set_id}").get_json()["scraps"]
    ids = [s["id"] for s in scraps]
    light, dark = ids[: len(ids) // 2], ids[len(ids) // 2:]
    assert client.put(f"/api/scraps/sets/{set_id}/bins", json={"bins": {"light": light}}).status_code == 200
    sid = client.post("/api/scraps/sessions", json={"set_id": set_id}).get_json()["id"]
    url = f"/api/scraps/sessions/{sid}/bins"
    # the set is re-binned after the design started: the design still has its copy …
    assert client.put(f"/api/scraps/sets/{set_id}/bins",
                      json={"bins": {"light": light, "dark": dark}}).status_code == 200
    assert set(client.get(f"/api/scraps/sessions/{sid}").get_json()["bins"]) == {"light"}
    job = client.post(f"/api/scraps/sessions/{sid}/options", json={"bins": ["dark"]})
    refused = client.get(job.headers["Location"]).get_json()  # no bin "dark" in the design yet: the job says so
    assert refused["status"] == "failed" and "no bin named dark" in refused["error"]["message"]
    # … until it takes the set's bins as they are now
    taken = client.put(url, json={"from_set": True})
    assert taken.status_code == 200 and set(taken.get_json()["bins"]) == {"light", "dark"}
    dark_only = _options(client, sid, bins=["dark"])
    used = {p["scrap_id"] for o in dark_only["options"] for p in o["pieces"]}
    assert dark_only["options"] and used <= set(dark)
    # bins of its own, with a meta-bin, checked like the set's
    own = client.put(url, json={"bins": {"a": dark[:10], "b": dark[10:20]}, "meta_bins": {"a+b": ["a", "b"]}})
    assert own.status_code == 200
    assert sorted(own.get_json()["bins"]["a+b"]) == sorted(dark[:20])
    picked = _options(client, sid, bins=["a+b"])
    assert {p["scrap_id"] for o in picked["options"] for p in o["pieces"]} <= set(dark[:20])
    for bad in ({"bins": {"x": ["nope"]}}, {"bins": {"x": dark[:2], "y": dark[:1]}}, {},
                {"bins": {"a": dark[:2]}, "meta_bins": {"m": ["zzz"]}}):
        answer = client.put(url, json=bad)
        assert answer.status_code == 422, (bad, answer.get_json())
    assert client.put("/api/scraps/sessions/nope/bins", json={"from_set": True}).status_code == 404
