"""What every tool's saved designs share: a document repository read inside the caller's unit of work, 404 for an
unknown id, a save that only lands on the version it was loaded at (409 otherwise: another tab saved meanwhile).
The tools' design services keep their own fields and checks; these are the steps between."""

from __future__ import annotations

from typing import Any

from ..errors import Conflict
from .database import iso_utc
from .document_repository import StaleDocument
from .found import existing

__all__ = ["existing", "summaries", "versioned_save"]


def versioned_save(repo: Any, rec: Any, version: int, data: dict[str, Any], name: str) -> int:
    """Store ``data`` as the next version of ``rec`` if it is still at ``version``; the new version, or a 409."""
    try:
        return int(repo.save(rec.id, version, data, name=name))
    except StaleDocument:
        raise Conflict(f"design {name!r} was saved elsewhere since version {version}: reload it, then edit again",
                       current_version=rec.version) from None


def summaries(repo: Any) -> list[dict[str, Any]]:
    """Id, name, version and last change of each stored document, newest first (the documents are not loaded)."""
    return [{"id": r.id, "name": r.name, "version": r.version, "updated_at": iso_utc(r.updated_at)}
            for r in repo.summaries()]
