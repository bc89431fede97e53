"""Engine and session set-up, for SQLite (embedded default) and PostgreSQL (scale-out)."""

from __future__ import annotations

import os
import weakref
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import UTC, datetime
from pathlib import Path

from sqlalchemy import Engine, create_engine, event, text
from sqlalchemy.exc import SQLAlchemyError
from sqlalchemy.orm import Session, sessionmaker

__all__ = ["Database", "StorageError", "as_utc", "iso_utc"]

#: what the database driver raises (unreachable, a schema never created …): callers outside the store catch this
#: name, and never import SQLAlchemy themselves (``.importlinter``: SQL stays in storage)
StorageError = SQLAlchemyError


def as_utc(value: datetime | None) -> datetime | None:
    """SQLite hands back naive datetimes; everything ecofab stores is UTC."""
    if value is None or value.tzinfo is not None:
        return value
    return value.replace(tzinfo=UTC)


def _normalise_url(url: str) -> str:
    # psycopg 3 is the driver we ship; plain postgresql:// would ask for psycopg2
    if url.startswith("postgresql://") or url.startswith("postgres://"):
        return "postgresql+psycopg://" + url.split("://", 1)[1]
    return url


class Database:
    """One engine and its session factory.

    Use cases run in a unit of work (``store.unit_of_work``), which takes its sessions from :meth:`new_session`.
    ``with db.session() as s:`` (the block commits on success and rolls back on error) is for the store itself and
    for tests: ``make lint`` refuses a call of it anywhere else in ``backend/ecofab``.
    """

    def __init__(self, url: str) -> None:
        self.url = _normalise_url(url)
        self.engine: Engine = self._make_engine(self.url)
        self._sessions = sessionmaker(self.engine, expire_on_commit=False)
        self._parents_pools: list[object] = []
        # a forked process (gunicorn --preload, the worker pool) must never use a connection its parent opened:
        # two processes on one socket or one SQLite handle corrupt each other's state. close=False leaves the
        # parent's connections alone; the child opens its own.
        ref = weakref.ref(self)

        def forget_parents_connections() -> None:
            db = ref()
            if db is not None:
                # the parent's pool is kept, never collected here: collecting it would close its connections from
                # this process (psycopg says goodbye on the parent's socket; SQLite unlocks and unmaps the parent's
                # files), and a job's process forks from a worker that holds pooled connections
                db._parents_pools.append(db.engine.pool)
                db.engine.dispose(close=False)

        os.register_at_fork(after_in_child=forget_parents_connections)

    @staticmethod
    def _make_engine(url: str) -> Engine:
        if url.startswith("sqlite"):
            path = url.split("sqlite:///", 1)[-1]
            if path and path != ":memory:":
                Path(path).parent.mkdir(parents=True, exist_ok=True)
            engine = create_engine(url, connect_args={"timeout": 30, "check_same_thread": False})

            @event.listens_for(engine, "connect")
            def _sqlite_pragmas(dbapi_conn, _record):  # noqa: ANN001
                cur = dbapi_conn.cursor()
                # WAL lets the web process read while workers write; the busy timeout turns
                # a momentary lock into a short wait instead of an error
                cur.execute("PRAGMA journal_mode=WAL")
                cur.execute("PRAGMA busy_timeout=30000")
                cur.execute("PRAGMA foreign_keys=ON")
                cur.execute("PRAGMA synchronous=NORMAL")
                cur.close()

            return engine
        return create_engine(url, pool_pre_ping=True, pool_size=5, max_overflow=10)

    def new_session(self) -> Session:
        """A session the caller commits and closes (the unit of work does)."""
        return self._sessions()

    @contextmanager
    def session(self) -> Iterator[Session]:
        s = self._sessions()
        try:
            yield s
            s.commit()
        except BaseException:
            s.rollback()
            raise
        finally:
            s.close()

    def ping(self) -> None:
        """Raise if the database cannot be reached."""
        with self.engine.connect() as conn:
            conn.execute(text("SELECT 1"))

    def dispose(self) -> None:
        self.engine.dispose()


def iso_utc(value: datetime | None) -> str | None:
    """ISO 8601 text of a stored timestamp, always with its UTC offset."""
    value = as_utc(value)
    return value.isoformat() if value is not None else None
