"""Whose data a unit of work may see: the owner of the request (or job) being served.

Every stored thing carries an ``owner`` (``models.DEFAULT_OWNER``, "local", on one machine). The web layer sets
the owner of each request (``acting_as``) — "local" in local mode, the signed-in user in accounts mode — and a
worker sets the owner of the job it runs; repositories then read, change and delete only that owner's rows, so
another user's id is simply not found (404). ``None`` — scripts, tests, migrations, the worker between jobs — is
the system's view: every row.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar, Token

__all__ = ["acting_as", "current_owner", "reset_owner", "set_owner", "visible"]

_owner: ContextVar[str | None] = ContextVar("ecofab_owner", default=None)


def current_owner() -> str | None:
    return _owner.get()


def set_owner(owner: str | None) -> Token[str | None]:
    """Act as ``owner`` until :func:`reset_owner` with the token returned (a request's before/teardown pair)."""
    return _owner.set(owner)


def reset_owner(token: Token[str | None]) -> None:
    _owner.reset(token)


@contextmanager
def acting_as(owner: str | None) -> Iterator[None]:
    token = _owner.set(owner)
    try:
        yield
    finally:
        _owner.reset(token)


def visible(row_owner: str | None) -> bool:
    """May the current owner see a row of ``row_owner``?"""
    owner = _owner.get()
    return owner is None or row_owner == owner
