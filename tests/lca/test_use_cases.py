"""DeltaLCA use cases as units of work: against the in-memory unit of work (each use case alone), and through
the REST resource on SQL (what a refused request leaves behind)."""

from __future__ import annotations

import io

import pytest

from ecofab.errors import Conflict, ValidationFailed
from ecofab.lca import services
from tests.fake_uow import FakeUnitOfWork
from tests.lca.helpers import LEONARDO, UNO_WIFI, board_bytes

GOOD_RULE = {"a": [{"part": "JDIGITAL"}, {"part": "JANALOG"}], "b": [{"part": p} for p in ("J2", "J3", "J4", "J5")],
             "op": "=", "note": "headers"}
BAD_RULE = {"a": [{"part": "U999"}], "b": [{"part": "J1"}], "op": ">="}


@pytest.fixture
def uow():
    return FakeUnitOfWork()


@pytest.fixture
def two(uow):
    a = services.create_design(uow, board_bytes(UNO_WIFI), UNO_WIFI).id
    b = services.create_design(uow, board_bytes(LEONARDO), LEONARDO).id
    return a, b


def test_a_comparison_with_a_rule_that_does_not_fit_is_not_stored(uow, two):
    before = uow.committed
    with pytest.raises(ValidationFailed, match="U999"):
        services.create_comparison(uow, *two, "both", [GOOD_RULE, BAD_RULE])
    assert uow.committed == before and services.list_comparisons(uow) == []
    made = services.create_comparison(uow, *two, "both", [GOOD_RULE])
    assert [r["note"] for r in made.rules] == ["headers"] and made.stale
    assert [c.id for c in services.list_comparisons(uow)] == [made.id]


class _JobStart:
    """A stand-in for ``jobs.service.JobOrder``: records its job in the use case's unit of work (noting how many
    commits that unit of work had made by then), and sends it with the queue up or down."""

    def __init__(self, uow, queue_up=True):
        self.uow, self.queue_up = uow, queue_up
        self.recorded, self.sent = [], []

    def record(self, uow, params):
        assert uow is self.uow
        self.recorded.append((params, uow.committed))
        return f"job-{len(self.recorded)}"

    def send_view(self, job_id):
        from ecofab.errors import ServiceUnavailable

        if not self.queue_up:
            raise ServiceUnavailable("The job queue (redis://) cannot be reached")
        self.sent.append((job_id, self.uow.committed))
        return {"id": job_id}


def test_a_comparison_and_its_job_are_one_commit_and_the_job_is_sent_after_it(uow, two):
    before = uow.committed
    start = _JobStart(uow)
    made = services.create_comparison(uow, *two, "both", [GOOD_RULE], start=start)
    # recorded inside the transaction (no commit yet), one commit for both, sent once that commit was made
    assert start.recorded == [({"comparison_id": made.id}, before)] and uow.committed == before + 1
    assert start.sent == [("job-1", before + 1)] and made.job == {"id": "job-1"}


def test_a_comparison_whose_job_cannot_be_queued_stays_and_the_answer_says_how_to_run_it(uow, two):
    from ecofab.errors import ServiceUnavailable

    start = _JobStart(uow, queue_up=False)
    with pytest.raises(ServiceUnavailable) as refused:
        services.create_comparison(uow, *two, "both", [GOOD_RULE], start=start)
    [stored] = services.list_comparisons(uow)  # nothing deleted behind the caller's back
    assert refused.value.extra["comparison_id"] == stored.id and f"/comparisons/{stored.id}/run" in refused.value.detail
    assert len(start.recorded) == 1


def test_a_part_edit_and_the_stale_marks_are_one_transaction(uow, two, monkeypatch):
    cid = services.create_comparison(uow, *two).id
    services.run_comparison(uow, cid, lambda f, m: None)
    assert not services.get_comparison(uow, cid).stale

    # marking the comparisons stale fails after the design was saved: the edit must not be kept without it
    def broken(design_id=None):
        raise RuntimeError("the database went away")

    monkeypatch.setattr(uow.lca_comparisons, "mark_stale", broken)
    with pytest.raises(RuntimeError):
        services.edit_part(uow, two[1], "U4", {"node_nm": 250})
    monkeypatch.undo()
    assert "node_nm" not in next(c for c in services.get_design(uow, two[1]).components
                                 if c["ref"] == "U4")["sources"]
    services.edit_part(uow, two[1], "U4", {"node_nm": 250})
    assert services.get_comparison(uow, cid).stale
    # a comparison of other designs is not marked
    other = services.create_design(uow, board_bytes(UNO_WIFI), UNO_WIFI).id
    third = services.create_comparison(uow, two[0], other).id
    services.run_comparison(uow, third, lambda f, m: None)
    services.edit_part(uow, two[1], "U4", {"node_nm": 180})
    assert not services.get_comparison(uow, third).stale


def test_a_result_that_meets_a_concurrent_edit_is_retried_and_kept(uow, two):
    cid = services.create_comparison(uow, *two).id
    uow.lca_comparisons.stale_saves = 2  # two writers get in first
    out = services.run_comparison(uow, cid, lambda f, m: None, job_id="j1")
    stored = services.get_comparison(uow, cid)
    assert stored.result["verdict"] == out["verdict"] and stored.last_job == "j1"


def test_a_result_that_cannot_be_stored_fails_the_job_instead_of_vanishing(uow, two):
    cid = services.create_comparison(uow, *two).id
    uow.lca_comparisons.stale_saves = 10 ** 6
    with pytest.raises(Conflict, match="tries"):
        services.run_comparison(uow, cid, lambda f, m: None, job_id="j1")
    uow.lca_comparisons.stale_saves = 0
    assert services.get_comparison(uow, cid).result is None


def test_over_rest_a_refused_create_leaves_no_comparison(client):
    ids = []
    for name in (UNO_WIFI, LEONARDO):
        resp = client.post("/api/lca/designs", data={"file": (io.BytesIO(board_bytes(name)), name)},
                           content_type="multipart/form-data")
        ids.append(resp.get_json()["id"])
    resp = client.post("/api/lca/comparisons", json={"design_a": ids[0], "design_b": ids[1],
                                                     "rules": [GOOD_RULE, BAD_RULE]})
    assert resp.status_code == 422 and "U999" in resp.get_json()["detail"]
    assert client.get("/api/lca/comparisons").get_json() == []
