"""JSON documents with optimistic concurrency: scrap sets and packing sessions.

``save`` is a conditional UPDATE on the version it loaded, so two tabs (or a tab and an automatic-run job)
cannot silently overwrite each other: the loser gets :class:`StaleDocument` and reloads.
"""

from __future__ import annotations

import builtins
import uuid
from typing import Any, Generic, TypeVar, cast

from sqlalchemy import CursorResult, delete, select, update
from sqlalchemy.orm import Session, defer

from .models import (
    HackDesignRecord,
    KnitDesignRecord,
    KnitLayoutRecord,
    KnitMeshRecord,
    LcaComparisonRecord,
    LcaDesignRecord,
    LcaFactorOverridesRecord,
    PackingSessionRecord,
    ScrapSetRecord,
    utcnow,
)
from .owner import SYSTEM, Owner, check_owner, new_row_owner, owner_filter, sees

__all__ = ["ComparisonRepository", "DocumentRepository", "StaleDocument"]

R = TypeVar("R", ScrapSetRecord, PackingSessionRecord, LcaDesignRecord, LcaComparisonRecord, LcaFactorOverridesRecord,
            KnitMeshRecord, KnitLayoutRecord, KnitDesignRecord, HackDesignRecord)


class StaleDocument(Exception):
    """The document changed since it was loaded."""


class DocumentRepository(Generic[R]):
    """One kind of document, as ``owner`` (a user, or SYSTEM: every row) may see it: another owner's document is not
    found, listed, changed or deleted. ``shared``: documents every user reads (the LCA factor database, which only
    an admin changes)."""

    def __init__(self, session: Session, model: type[R], owner: Owner, shared: bool = False) -> None:
        self.session = session
        self.model: type[R] = model
        self.owner = check_owner(owner)
        self.shared = shared

    def _mine(self) -> builtins.list[Any]:
        return owner_filter(self.model.owner, SYSTEM if self.shared else self.owner)

    def add(self, data: dict[str, Any], owner: str | None = None, doc_id: str | None = None, **columns: Any) -> R:
        record = self.model(id=doc_id or uuid.uuid4().hex, owner=new_row_owner(self.owner, owner),
                            data=data, version=1, **columns)
        self.session.add(record)
        self.session.flush()
        return record

    def get(self, doc_id: str) -> R | None:
        record = self.session.get(self.model, doc_id)
        return record if record is not None and (self.shared or sees(self.owner, record.owner)) else None

    def list(self, limit: int = 100, **where: Any) -> builtins.list[R]:
        q = select(self.model).where(*self._mine()).order_by(self.model.updated_at.desc()).limit(limit)
        for key, value in where.items():
            q = q.where(getattr(self.model, key) == value)
        return list(self.session.scalars(q))

    def summaries(self, limit: int = 100, **where: Any) -> builtins.list[R]:
        """Like :meth:`list`, without loading the documents: for lists that show columns only (reading ``data``
        of what this returns would load each document one by one)."""
        q = (select(self.model).where(*self._mine()).options(defer(self.model.data))
             .order_by(self.model.updated_at.desc()).limit(limit))
        for key, value in where.items():
            q = q.where(getattr(self.model, key) == value)
        return list(self.session.scalars(q))

    def save(self, doc_id: str, version: int, data: dict[str, Any], **columns: Any) -> int:
        """Store ``data`` if the document is still at ``version``; returns the new version."""
        stmt = (update(self.model).where(self.model.id == doc_id, self.model.version == version, *self._mine())
                .values(data=data, version=version + 1, updated_at=utcnow(), **columns))
        if cast(CursorResult, self.session.execute(stmt)).rowcount != 1:
            raise StaleDocument(doc_id)
        return version + 1

    def delete(self, doc_id: str) -> bool:
        stmt = delete(self.model).where(self.model.id == doc_id, *self._mine())
        return cast(CursorResult, self.session.execute(stmt)).rowcount == 1


class ComparisonRepository(DocumentRepository[LcaComparisonRecord]):
    """DeltaLCA comparisons: documents with their ``stale`` flag as a column."""

    def mark_stale(self, design_id: str | None = None) -> int:
        """Mark every comparison (of ``design_id``, if given) stale in one statement, bumping the versions of those
        that were not (an edit racing them then reloads); returns how many changed."""
        model = LcaComparisonRecord
        stmt = update(model).where(model.stale.is_(False))
        if design_id is not None:
            stmt = stmt.where((model.design_a_id == design_id) | (model.design_b_id == design_id))
        stmt = stmt.values(stale=True, version=model.version + 1, updated_at=utcnow())
        return cast(CursorResult, self.session.execute(stmt)).rowcount
