"""The job REST resource, with jobs run inline (immediate mode): shapes, errors and end states."""

import json

import pytest

PROBLEM = "application/problem+json"


def submit(client, tool="lca", **body):
    body.setdefault("kind", "demo")
    return client.post(f"/api/{tool}/jobs", json=body)


def test_submit_answers_202_with_location_and_the_result_is_readable(client):
    resp = submit(client, params={"limit": 10_000, "steps": 4})
    assert resp.status_code == 202
    job = resp.get_json()
    assert resp.headers["Location"] == f"/api/jobs/{job['id']}"
    got = client.get(resp.headers["Location"]).get_json()
    assert (got["status"], got["progress"], got["tool"], got["attempts"]) == ("succeeded", 1.0, "lca", 1)
    result = client.get(f"/api/jobs/{job['id']}/result").get_json()
    assert result["result"]["primes"] == 1229


def test_each_tool_lists_its_own_jobs(client):
    submit(client, "knit", params={"limit": 100})
    submit(client, "scraps", params={"limit": 100})
    kinds = [(j["tool"], j["kind"]) for j in client.get("/api/knit/jobs").get_json()]
    assert kinds == [("knit", "demo")]


@pytest.mark.parametrize("body,field", [
    ({"kind": "demo", "params": {"limit": 1}}, "params"),
    ({"kind": "demo", "params": {"limit": "many"}}, "params"),
    ({"kind": "no-such-kind"}, "kind"),
    ({"params": {}}, "kind"),
    ({"kind": "demo", "time_limit_s": -1}, "time_limit_s"),
])
def test_invalid_submissions_get_422_problem_with_field_errors(client, body, field):
    resp = client.post("/api/hacks/jobs", json=body)
    assert resp.status_code == 422
    assert resp.mimetype == PROBLEM
    problem = resp.get_json()
    assert problem["status"] == 422 and problem["detail"]
    assert field in problem["errors"]


def test_a_job_that_raises_is_failed_with_its_message(client):
    job = submit(client, params={"limit": 1000, "steps": 4, "fail_at": 0.5}).get_json()
    got = client.get(f"/api/jobs/{job['id']}").get_json()
    assert got["status"] == "failed"
    assert got["error"]["code"] == "invalid_input"
    assert "50%" in got["error"]["message"]
    resp = client.get(f"/api/jobs/{job['id']}/result")
    assert resp.status_code == 409 and "failed" in resp.get_json()["detail"]


def test_a_job_over_its_time_limit_is_stopped_and_failed(client):
    job = submit(client, params={"limit": 1000, "steps": 50, "step_delay_s": 0.1}, time_limit_s=0.5).get_json()
    got = client.get(f"/api/jobs/{job['id']}").get_json()
    assert got["status"] == "failed"
    assert got["error"]["code"] == "time_limit"
    assert "0.5 s" in got["error"]["message"]
    assert got["progress"] < 1.0


def test_a_time_limit_cannot_be_lengthened_past_the_kind(client):
    job = submit(client, params={"limit": 100}, time_limit_s=10_000).get_json()
    assert job["time_limit_s"] == 120.0


def test_cancelling_an_ended_job_is_a_conflict(client):
    job = submit(client, params={"limit": 100}).get_json()
    resp = client.delete(f"/api/jobs/{job['id']}")
    assert resp.status_code == 409
    assert "already ended" in resp.get_json()["detail"]


@pytest.mark.parametrize("path", ["/api/jobs/nope", "/api/jobs/nope/result", "/api/jobs/nope/events",
                                  "/api/jobs/nope/files/x.pdf", "/api/files/nope"])
def test_unknown_ids_are_404_problems(client, path):
    resp = client.get(path)
    assert resp.status_code == 404
    assert resp.mimetype == PROBLEM
    assert "nope" in resp.get_json()["detail"]


def test_event_stream_ends_with_the_final_state(client):
    job = submit(client, params={"limit": 100}).get_json()
    resp = client.get(f"/api/jobs/{job['id']}/events")
    assert resp.mimetype == "text/event-stream"
    text = resp.get_data(as_text=True)
    assert text.startswith("retry: 1000")
    event, data = [block for block in text.split("\n\n") if block.startswith("event:")][-1].split("\n")[0::2]
    assert event == "event: end"
    assert json.loads(data.removeprefix("data: "))["status"] == "succeeded"


def test_long_poll_returns_at_once_for_an_ended_job(client):
    job = submit(client, params={"limit": 100}).get_json()
    resp = client.get(f"/api/jobs/{job['id']}?wait=20&after_version=999")
    assert resp.get_json()["status"] == "succeeded"


def test_405_keeps_its_allow_header(client):
    resp = client.put("/api/health")
    assert resp.status_code == 405
    assert "GET" in resp.headers["Allow"]
    assert resp.mimetype == PROBLEM


def test_without_developer_mode_there_is_no_demo_and_no_generic_job_route(tmp_path):
    from ecofab.app import create_app
    from ecofab.runtime import build_runtime
    from ecofab.store.migrate import upgrade
    from tests.conftest import make_settings

    rt = build_runtime(make_settings(tmp_path, debug=False))
    upgrade(rt.db)
    client = create_app(runtime=rt).test_client()
    assert client.get("/api/health").get_json()["debug"] is False
    assert "demo" not in client.get("/api/lca/health").get_json()["job_kinds"]
    resp = client.post("/api/lca/jobs", json={"kind": "compare", "params": {"comparison_id": "x"}})
    assert resp.status_code == 404 and "own resources" in resp.get_json()["detail"]
    assert client.get("/api/lca/jobs").status_code == 200  # listing a tool's jobs stays


def test_events_after_the_first_carry_only_what_changed():
    from ecofab.api.jobs import job_delta

    first = {"id": "j", "version": 1, "status": "running", "progress": 0.1, "params": {"big": [1] * 100},
             "partial": {"options": [1, 2]}, "message": "a"}
    assert job_delta(None, first) == first
    later = {**first, "version": 2, "progress": 0.4, "message": "b"}
    assert job_delta(first, later) == {"id": "j", "version": 2, "status": "running", "progress": 0.4, "message": "b"}
    # merging the deltas onto the first view, as the page does, gives the latest view
    assert {**first, **job_delta(first, later)} == later
