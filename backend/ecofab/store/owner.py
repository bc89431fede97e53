"""Whose data a unit of work may see: an owner named explicitly by whoever builds it.

Every stored thing carries an ``owner`` (``models.DEFAULT_OWNER``, "local", on one machine). A unit of work and each
repository are built with an owner — a user name, or :data:`SYSTEM` — and read, change and delete only that owner's
rows, so another user's id is simply not found (404). There is no default: an owner left out is a ``TypeError``, not
"every row" (issue 34: an ambient owner whose unset value meant every row let open routes count every user's jobs).

:data:`SYSTEM` is the view of every row, and is asked for by name: the workers and the reaper (which act on jobs by
id, for whoever submitted them), migrations, and the operator's command line on the machine itself.

The web layer records who is calling (:func:`set_owner`, by ``api.accounts`` before each request); routes read it
with ``api.context.caller()`` and pass it on. Nothing in the store reads it.
"""

from __future__ import annotations

from contextvars import ContextVar, Token
from typing import Any, Final

__all__ = ["SYSTEM", "Owner", "System", "check_owner", "new_row_owner", "owner_filter", "request_owner",
           "reset_owner", "sees", "set_owner"]


class System:
    """The type of :data:`SYSTEM`: one instance, never equal to a user name."""

    _instance: System | None = None

    def __new__(cls) -> System:
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "SYSTEM"


#: every row: the workers, the reaper, migrations and the operator's CLI, each saying so
SYSTEM: Final = System()

#: a user name (only that user's rows) or SYSTEM (every row)
Owner = str | System


def check_owner(owner: Any) -> Owner:
    """``owner`` if it names an owner; ``TypeError`` for None, "" or anything else (no silent "everyone")."""
    if owner is SYSTEM or (isinstance(owner, str) and owner):
        return owner
    raise TypeError(f"an owner must be a user name or store.owner.SYSTEM, not {owner!r}")


def owner_filter(column: Any, owner: Owner) -> list[Any]:
    """The WHERE terms that keep a query to ``owner``'s rows (none for SYSTEM)."""
    return [] if owner is SYSTEM else [column == owner]


def sees(owner: Owner, row_owner: str | None) -> bool:
    """May ``owner`` see a row owned by ``row_owner``?"""
    return owner is SYSTEM or row_owner == owner


def new_row_owner(owner: Owner, explicit: str | None = None) -> str:
    """Who owns a row ``owner`` creates: ``explicit`` if given, else ``owner`` itself; the system's rows without a
    named owner belong to the machine's one user (``DEFAULT_OWNER``), as everything made from the command line."""
    from .models import DEFAULT_OWNER

    if explicit:
        return explicit
    return DEFAULT_OWNER if owner is SYSTEM else str(owner)


# -- who is calling, in a web request ---------------------------------------------------------------------------

_caller: ContextVar[str | None] = ContextVar("ecofab_caller", default=None)


def set_owner(owner: str) -> Token[str | None]:
    """Record the signed-in caller of this request until :func:`reset_owner` (a request's before/teardown pair)."""
    if not isinstance(owner, str) or not owner:
        raise TypeError(f"a request's caller is a user name, not {owner!r}")
    return _caller.set(owner)


def reset_owner(token: Token[str | None]) -> None:
    _caller.reset(token)


def request_owner() -> str | None:
    """The caller of this request, or None when nobody is signed in (an open route, anonymously)."""
    return _caller.get()
