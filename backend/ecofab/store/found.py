"""The one load-or-404 of the repositories: a stored thing looked up by its key, or :class:`NotFound` saying there
is none (another owner's thing is not found either: the repositories only ever see their owner's rows)."""

from __future__ import annotations

from typing import Protocol, TypeVar

from ..errors import NotFound

__all__ = ["Gettable", "existing"]

T = TypeVar("T")
T_co = TypeVar("T_co", covariant=True)


class Gettable(Protocol[T_co]):
    """A repository that finds one stored thing by its key (None: none this owner may see)."""

    def get(self, key: str, /) -> T_co | None: ...


def existing(repo: Gettable[T], key: str, what: str, message: str | None = None) -> T:
    """What ``repo`` stores under ``key``, or a 404: ``message``, else "there is no ``what`` with id ``key``"."""
    found = repo.get(key)
    if found is None:
        raise NotFound(message or f"there is no {what} with id {key!r}")
    return found
