"""The repositories of accounts and jobs (issue 35, part 1): they answer with dataclasses that outlive their
transaction, ``load`` is the 404 (another owner's job as much as a missing one), and a use case stores only what
it committed."""

from __future__ import annotations

import dataclasses

import pytest

from ecofab import users
from ecofab.errors import Conflict, NotFound
from ecofab.jobs import service
from ecofab.store.found import existing
from ecofab.store.job_repository import Job
from ecofab.store.owner import SYSTEM
from ecofab.store.users import User


def test_existing_is_the_found_thing_or_a_404_naming_it():
    class Repo:
        def get(self, key):
            return {"a": 1}.get(key)

    assert existing(Repo(), "a", "thing") == 1
    with pytest.raises(NotFound, match="there is no thing with id 'b'"):
        existing(Repo(), "b", "thing")
    with pytest.raises(NotFound, match="^nobody called b$"):
        existing(Repo(), "b", "thing", "nobody called b")


def test_a_job_is_a_frozen_copy_usable_after_its_unit_of_work_and_only_its_owner_loads_it(rt):
    with rt.uow("ann") as uow:
        made = uow.jobs.add(tool="lca", kind="demo", params={"n": 1}, time_limit_s=60)
        uow.commit()
    assert isinstance(made, Job) and made.owner == "ann" and made.status == "queued" and made.version == 1
    with pytest.raises(dataclasses.FrozenInstanceError):
        made.status = "running"  # type: ignore[misc]
    with rt.uow("ann") as uow:
        job = uow.jobs.load(made.id)
    # the unit of work is closed: every field was copied out of the row, none is loaded lazily now
    assert (job.params, job.created_at.tzinfo is not None) == ({"n": 1}, True)
    with rt.uow("bob") as uow, pytest.raises(NotFound, match=made.id):
        uow.jobs.load(made.id)  # another user's job is not found
    with pytest.raises(NotFound):
        service.get_job(rt, made.id, owner="bob")
    assert service.get_job(rt, made.id, owner=SYSTEM).id == made.id


def test_a_job_recorded_in_a_unit_of_work_that_does_not_commit_is_not_stored(rt):
    order = service.JobOrder(rt, "lca", "demo", "ann")
    with rt.uow("ann") as uow:
        job_id = order.record(uow, {})
        assert uow.jobs.get(job_id) is not None  # seen inside its own transaction …
    assert service.list_jobs(rt, owner="ann") == []  # … and gone with it: never sent, never stored


def test_an_accounts_use_case_answers_dataclasses_and_a_refusal_stores_nothing(rt):
    users.add_user(rt.uow(SYSTEM), "ann", "a long enough password")
    user = users.authenticate(rt.uow(SYSTEM), "ann", "a long enough password")
    assert isinstance(user, User) and (user.name, user.is_admin) == ("ann", False)
    assert "password" not in repr(user)  # its hash is not printed with it
    with pytest.raises(Conflict):
        users.add_user(rt.uow(SYSTEM), "ann", "another long password")
    assert users.authenticate(rt.uow(SYSTEM), "ann", "another long password") is None  # the first one stands
    token = users.create_token(rt.uow(SYSTEM), "ann", "ci")
    with pytest.raises(NotFound):
        users.revoke_tokens(rt.uow(SYSTEM), "ann", ["0000", users.token_digest(token)[:users.TOKEN_ID_LENGTH]])
    # one id named none of hers: the other was not revoked either
    assert users.user_of_token(rt.uow(SYSTEM), token) == user
    with pytest.raises(NotFound, match="there is no user 'nobody'"):
        users.list_tokens(rt.uow(SYSTEM), "nobody")
