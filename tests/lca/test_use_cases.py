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


def test_a_comparison_whose_job_cannot_be_queued_is_not_left_behind(uow, two):
    from ecofab.errors import ServiceUnavailable

    def queue_down(cid):
        assert [c.id for c in services.list_comparisons(uow)] == [cid]  # the worker will find what the job names
        raise ServiceUnavailable("the job queue is not reachable")

    with pytest.raises(ServiceUnavailable):
        services.create_comparison(uow, *two, "both", [GOOD_RULE], start=queue_down)
    assert services.list_comparisons(uow) == []
    made = services.create_comparison(uow, *two, start=lambda cid: {"id": "job-1", "comparison": cid})
    assert made.job == {"id": "job-1", "comparison": made.id}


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
