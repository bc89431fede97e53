"""Progress streams and long-polls never take every web thread: past the per-process limit they are a 503 with
Retry-After (the pages fall back to polling) while plain reads and health keep answering (issue 17 item 2)."""

from __future__ import annotations

import pytest

from ecofab.app import create_app
from ecofab.jobs import service
from ecofab.runtime import build_runtime
from ecofab.store.migrate import upgrade
from tests.conftest import make_settings


@pytest.fixture
def waiting(tmp_path):
    """One watcher slot, and a job that stays queued (no worker): a stream on it stays open."""
    rt = build_runtime(make_settings(tmp_path, max_watchers=1))  # the SQLite queue: nothing runs it
    upgrade(rt.db)
    job = service.submit_job(rt, "lca", "demo", {"limit": 100}, owner="local")
    yield create_app(runtime=rt).test_client(), job
    rt.queue.flush()
    rt.close()


def test_watchers_past_the_limit_are_told_to_poll_and_the_api_keeps_answering(waiting):
    client, job = waiting
    first = client.get(f"/api/jobs/{job.id}/events", buffered=False)
    assert first.status_code == 200
    assert next(first.response).startswith(b"retry:")  # the stream is open and holds the slot
    second = client.get(f"/api/jobs/{job.id}/events")
    assert second.status_code == 503 and second.headers["Retry-After"] == "2"
    assert "poll" in second.get_json()["detail"]
    poll = client.get(f"/api/jobs/{job.id}?wait=5&after_version={job.version}")
    assert poll.status_code == 503
    # reads without waiting, and health, are never limited
    assert client.get(f"/api/jobs/{job.id}").get_json()["status"] == "queued"
    assert client.get("/api/health").status_code == 200
    first.close()  # the watcher leaves: its slot is free again
    again = client.get(f"/api/jobs/{job.id}/events", buffered=False)
    assert again.status_code == 200
    again.close()
