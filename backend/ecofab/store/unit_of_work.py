"""A unit of work per use case (Cosmic Python, ch. 6): repositories over one transaction, committed once.

A service function does ``with uow: …; uow.commit()``. Leaving the block without ``commit()`` — a refused rule,
a stale document, any error — rolls everything back, so a request answered 4xx stores nothing. The same
instance can be entered again: each ``with`` is a new transaction (a job that computes between a read and a
write uses two).
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable
from typing import Any, BinaryIO, Protocol, TypeVar

from sqlalchemy.orm import Session

from ..errors import Conflict, NotFound
from .blobs import BlobStore, StoredFile
from .database import Database
from .document_repository import ComparisonRepository, DocumentRepository, StaleDocument
from .found import existing
from .job_repository import JobRepository, WorkerRepository
from .models import (
    BlobRecord,
    HackDesignRecord,
    KnitDesignRecord,
    KnitLayoutRecord,
    KnitMeshRecord,
    LcaComparisonRecord,
    LcaDesignRecord,
    LcaFactorOverridesRecord,
    PackingSessionRecord,
    ScrapSetRecord,
)
from .owner import Owner, check_owner, new_row_owner, sees
from .users import LoginFailureRepository, OwnedRows, UserRepository

__all__ = ["CONFLICT_ATTEMPTS", "BlobRepository", "SqlUnitOfWork", "UnitOfWork", "retry_on_conflict"]

#: how often a use case that lost an optimistic-concurrency race is run again before the caller hears 409
CONFLICT_ATTEMPTS = 5

T = TypeVar("T")


class BlobRepository:
    """Uploaded and generated files: the bytes in the content-addressed store, the row in this transaction."""

    def __init__(self, session: Session, store: BlobStore | None, owner: Owner) -> None:
        self.session, self.store, self.owner = session, store, check_owner(owner)

    def _store(self) -> BlobStore:
        if self.store is None:
            raise RuntimeError("this unit of work was built without a blob store")
        return self.store

    def put(self, data: bytes | BinaryIO, *, filename: str, media_type: str, owner: str | None = None,
            limit: int | None = None) -> BlobRecord:
        """Store ``data`` (bytes or a stream, at most ``limit`` bytes: ``BlobTooLarge``) as ``owner``'s (by default
        this unit of work's owner's)."""
        return self._store().put(self.session, data, filename=filename, media_type=media_type,
                                 owner=new_row_owner(self.owner, owner), limit=limit)

    def get(self, blob_id: str) -> BlobRecord | None:
        record = self.session.get(BlobRecord, blob_id)
        return record if record is not None and sees(self.owner, record.owner) else None

    def load(self, blob_id: str) -> StoredFile:
        """A stored file's metadata, or a 404 (another owner's file is not found)."""
        return StoredFile.of(existing(self, blob_id, "file"))

    def read(self, record: BlobRecord | StoredFile | None) -> bytes:
        """The bytes of a stored file (None, as ``get`` answers for a file gone or another owner's: a 404)."""
        if record is None:
            raise NotFound("a file this refers to is no longer stored")
        return self._store().read(record)

    def sweep(self) -> dict[str, int]:
        """Left-over temporary uploads and files no row names, deleted (``BlobStore.sweep``)."""
        return self._store().sweep(self.session)


class UnitOfWork(Protocol):
    """What a use case sees: one repository per stored resource, and commit."""

    lca_designs: DocumentRepository[LcaDesignRecord]
    lca_comparisons: ComparisonRepository
    lca_factor_overrides: DocumentRepository[LcaFactorOverridesRecord]
    scrap_sets: DocumentRepository[ScrapSetRecord]
    #: not yet DocumentRepository[PackingSessionRecord]: scraps/services.py reads a column of a ``get`` without its
    #: None check (``rebin``), which the type would refuse
    packing_sessions: Any
    knit_meshes: DocumentRepository[KnitMeshRecord]
    knit_layouts: DocumentRepository[KnitLayoutRecord]
    knit_designs: DocumentRepository[KnitDesignRecord]
    hack_designs: DocumentRepository[HackDesignRecord]
    blobs: BlobRepository
    jobs: JobRepository
    workers: WorkerRepository
    users: UserRepository
    login_failures: LoginFailureRepository
    owned_rows: OwnedRows

    def __enter__(self) -> UnitOfWork: ...

    def __exit__(self, *exc: object) -> None: ...

    def commit(self) -> None: ...

    def rollback(self) -> None: ...


class SqlUnitOfWork:
    """The unit of work over the SQL database (SQLite or PostgreSQL) and the blob store, as ``owner``.

    ``owner`` is required: a user name (that user's rows only) or ``store.owner.SYSTEM`` (every row, asked for by
    name). Nothing defaults to "everyone".
    """

    def __init__(self, db: Database, blobs: BlobStore | None = None, *, owner: Owner) -> None:
        self.db, self.blob_store, self.owner = db, blobs, check_owner(owner)
        self._session: Session | None = None

    def __enter__(self) -> SqlUnitOfWork:
        if self._session is not None:
            raise RuntimeError("a unit of work is not re-entrant: finish the outer use case first")
        s = self._session = self.db.new_session()
        owner = self.owner
        self.lca_designs = DocumentRepository(s, LcaDesignRecord, owner)
        self.lca_comparisons = ComparisonRepository(s, LcaComparisonRecord, owner)
        self.lca_factor_overrides = DocumentRepository(s, LcaFactorOverridesRecord, owner, shared=True)
        self.scrap_sets = DocumentRepository(s, ScrapSetRecord, owner)
        self.packing_sessions = DocumentRepository(s, PackingSessionRecord, owner)
        self.knit_meshes = DocumentRepository(s, KnitMeshRecord, owner)
        self.knit_layouts = DocumentRepository(s, KnitLayoutRecord, owner)
        self.knit_designs = DocumentRepository(s, KnitDesignRecord, owner)
        self.hack_designs = DocumentRepository(s, HackDesignRecord, owner)
        self.blobs = BlobRepository(s, self.blob_store, owner)
        self.jobs = JobRepository(s, owner)
        self.workers = WorkerRepository(s)
        # accounts are nobody's rows: their use cases run as SYSTEM (users.py)
        self.users = UserRepository(s)
        self.login_failures = LoginFailureRepository(s)
        self.owned_rows = OwnedRows(s)
        return self

    def __exit__(self, *exc: object) -> None:
        session, self._session = self._session, None
        if session is not None:
            # close() ends the transaction, dropping whatever was not committed, and detaches the objects with what
            # they had loaded (an explicit rollback would expire them, and a view built from one would fail)
            session.close()

    @property
    def session(self) -> Session:
        if self._session is None:
            raise RuntimeError("use the unit of work inside `with uow:`")
        return self._session

    def commit(self) -> None:
        self.session.commit()

    def rollback(self) -> None:
        self.session.rollback()


def retry_on_conflict(use_case: Callable[[], T], what: str, attempts: int = CONFLICT_ATTEMPTS) -> T:
    """Run ``use_case`` (which opens its own unit of work) again while it loses a version race; after
    ``attempts`` losses raise :class:`Conflict` naming ``what`` — never a silent drop."""
    for attempt in range(1, attempts + 1):
        try:
            return use_case()
        except StaleDocument:
            if attempt == attempts:
                raise Conflict(f"{what} kept changing elsewhere ({attempts} tries); reload it and try again") from None
            # a short random pause, growing with the losses: racers that lost together do not race again in step
            time.sleep(random.uniform(0, 0.002 * min(attempt, 10)))
    raise AssertionError("unreachable: attempts must be at least 1")
