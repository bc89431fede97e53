"""SQLAlchemy tables of the shared platform: jobs, their files, uploaded blobs and workers.

Every stored object carries an ``owner`` so accounts can be added without a data migration;
until then the owner is ``"local"``.
"""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any

from sqlalchemy import JSON, Boolean, DateTime, Float, ForeignKey, Index, Integer, String, Text, false, true
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column

__all__ = ["ApiTokenRecord", "Base", "BlobRecord", "JobFile", "JobRecord", "PackingSessionRecord", "ScrapSetRecord",
           "UserRecord", "UserSessionRecord", "WorkerRecord", "LoginFailureRecord",
           "utcnow", "JOB_STATUSES",
           "TERMINAL_STATUSES", "DEFAULT_OWNER"]

DEFAULT_OWNER = "local"
JOB_STATUSES = ("queued", "running", "succeeded", "failed", "cancelled")
TERMINAL_STATUSES = frozenset({"succeeded", "failed", "cancelled"})


def utcnow() -> datetime:
    return datetime.now(UTC)


class Base(DeclarativeBase):
    type_annotation_map = {dict[str, Any]: JSON, datetime: DateTime(timezone=True)}


class JobRecord(Base):
    __tablename__ = "jobs"

    id: Mapped[str] = mapped_column(String(32), primary_key=True)
    tool: Mapped[str] = mapped_column(String(32))
    kind: Mapped[str] = mapped_column(String(64))
    owner: Mapped[str] = mapped_column(String(64), default=DEFAULT_OWNER)
    params: Mapped[dict[str, Any]] = mapped_column(JSON, default=dict)
    status: Mapped[str] = mapped_column(String(16), default="queued")
    progress: Mapped[float] = mapped_column(Float, default=0.0)
    message: Mapped[str] = mapped_column(Text, default="")
    result: Mapped[dict[str, Any] | None] = mapped_column(JSON, nullable=True)
    #: results so far of a job that streams them (the strip options found yet), shown before it ends
    partial: Mapped[dict[str, Any] | None] = mapped_column(JSON, nullable=True)
    error: Mapped[dict[str, Any] | None] = mapped_column(JSON, nullable=True)
    attempts: Mapped[int] = mapped_column(Integer, default=0)
    max_attempts: Mapped[int] = mapped_column(Integer, default=1)
    time_limit_s: Mapped[float] = mapped_column(Float)
    cancel_requested: Mapped[bool] = mapped_column(Boolean, default=False)
    worker_id: Mapped[str | None] = mapped_column(String(128), nullable=True)
    #: a fresh token per claim (attempt): every write of a running job names it, so a process whose attempt was
    #: handed on (its worker stopped, then resumed) cannot record progress or a result over the new attempt's
    attempt_id: Mapped[str | None] = mapped_column(String(32), nullable=True)
    #: bumped on every change, so pollers and event streams can ask "anything newer than v?"
    version: Mapped[int] = mapped_column(Integer, default=1)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    started_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)
    finished_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)
    heartbeat_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)
    updated_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)

    __table_args__ = (
        Index("ix_jobs_status_heartbeat", "status", "heartbeat_at"),
        Index("ix_jobs_tool_created", "tool", "created_at"),
    )


class BlobRecord(Base):
    """One stored file: its bytes live once per content hash in the blob directory."""

    __tablename__ = "blobs"

    id: Mapped[str] = mapped_column(String(32), primary_key=True)
    sha256: Mapped[str] = mapped_column(String(64), index=True)
    size: Mapped[int] = mapped_column(Integer)
    media_type: Mapped[str] = mapped_column(String(128))
    filename: Mapped[str] = mapped_column(String(255))
    owner: Mapped[str] = mapped_column(String(64), default=DEFAULT_OWNER)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class JobFile(Base):
    """A file a job produced (a PDF, a mesh …), named within its job."""

    __tablename__ = "job_files"

    job_id: Mapped[str] = mapped_column(ForeignKey("jobs.id", ondelete="CASCADE"), primary_key=True)
    name: Mapped[str] = mapped_column(String(128), primary_key=True)
    blob_id: Mapped[str] = mapped_column(ForeignKey("blobs.id"))


class WorkerRecord(Base):
    """A live (or recently live) job worker process, kept fresh by its heartbeat."""

    __tablename__ = "workers"

    id: Mapped[str] = mapped_column(String(128), primary_key=True)
    hostname: Mapped[str] = mapped_column(String(255))
    pid: Mapped[int] = mapped_column(Integer)
    queue: Mapped[str] = mapped_column(String(255))
    started_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    heartbeat_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    current_job_id: Mapped[str | None] = mapped_column(String(32), nullable=True)


class _Document:
    """The columns of every JSON document with optimistic versions (see ``document_repository``)."""

    id: Mapped[str] = mapped_column(String(32), primary_key=True)
    owner: Mapped[str] = mapped_column(String(64), default=DEFAULT_OWNER)
    data: Mapped[dict[str, Any]] = mapped_column(JSON)
    version: Mapped[int] = mapped_column(Integer, default=1)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    updated_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class ScrapSetRecord(_Document, Base):
    """A ScrapPack scrap set (``ecofab.scraps.scrap_set.ScrapSet`` as JSON)."""

    __tablename__ = "scrap_sets"

    name: Mapped[str] = mapped_column(String(200))
    #: how many scraps it holds: a column, so a list of sets does not read every set's scraps
    scraps: Mapped[int] = mapped_column(Integer, default=0, server_default="0")


class PackingSessionRecord(_Document, Base):
    """A ScrapPack packing session (``ecofab.scraps.session.PackingSession`` as JSON, undo history included)."""

    __tablename__ = "packing_sessions"

    scrap_set_id: Mapped[str] = mapped_column(ForeignKey("scrap_sets.id", ondelete="CASCADE"), index=True)
    #: where the undo history stands and the step shown there: columns, so a list of sessions (and a later
    #: query of "sessions at step n") reads them without parsing the document
    cursor: Mapped[int] = mapped_column(Integer, default=0, server_default="0")
    step: Mapped[int] = mapped_column(Integer, default=0, server_default="0")
    #: the block strategy, for the list of a set's sessions (which reads no document: one holds its history)
    strategy: Mapped[str] = mapped_column(String(20), default="", server_default="")


class LcaDesignRecord(_Document, Base):
    """A DeltaLCA design (``ecofab.lca.model.Design`` as JSON, with the user's attribute edits)."""

    __tablename__ = "lca_designs"

    name: Mapped[str] = mapped_column(String(200))
    #: what the list of designs shows, as columns: it reads no document (one can hold 20 000 parts)
    parts: Mapped[int] = mapped_column(Integer, default=0, server_default="0")
    source_format: Mapped[str] = mapped_column(String(20), default="", server_default="")


class LcaComparisonRecord(_Document, Base):
    """A DeltaLCA comparison: two designs, the claim, the user's rules and the last result."""

    __tablename__ = "lca_comparisons"

    design_a_id: Mapped[str] = mapped_column(ForeignKey("lca_designs.id", ondelete="CASCADE"), index=True)
    design_b_id: Mapped[str] = mapped_column(ForeignKey("lca_designs.id", ondelete="CASCADE"), index=True)
    #: the designs, rules or factors changed since its result: a column, so an edit marks every comparison of a
    #: design in one UPDATE (it read and rewrote each document) and a list shows it without parsing documents
    stale: Mapped[bool] = mapped_column(Boolean, default=True, server_default=true())


class LcaFactorOverridesRecord(_Document, Base):
    """The user's overrides of the DeltaLCA factor database (one document per owner)."""

    __tablename__ = "lca_factor_overrides"


class KnitMeshRecord(_Document, Base):
    """A knit-tool mesh upload, cleaned (``ecofab.knit.mesh.surface.Surface``: V in cm, F, and its summary)."""

    __tablename__ = "knit_meshes"

    name: Mapped[str] = mapped_column(String(200))


class KnitLayoutRecord(_Document, Base):
    """A knit layout (``ecofab.knit.pipeline.Layout``): the row keeps the mesh it was made from, the annotations
    and grid, a summary and the id of the ``.npz`` blob with the arrays (a layout is megabytes: no row parses it)."""

    __tablename__ = "knit_layouts"

    name: Mapped[str] = mapped_column(String(200))


class KnitDesignRecord(_Document, Base):
    """A knit design: the mesh, its composition, the layout made from it (its id), the labels and the pattern
    settings."""

    __tablename__ = "knit_designs"

    name: Mapped[str] = mapped_column(String(200))


class HackDesignRecord(_Document, Base):
    """A FabHacks design: its FabHaL program, the parts the user owns, and the user's own parts."""

    __tablename__ = "hack_designs"

    name: Mapped[str] = mapped_column(String(200))


class UserRecord(Base):
    """An account (accounts mode): its name is the ``owner`` of everything it stores."""

    __tablename__ = "users"

    name: Mapped[str] = mapped_column(String(64), primary_key=True)
    #: Werkzeug's scrypt hash (salted; the password itself is never stored)
    password_hash: Mapped[str] = mapped_column(String(256))
    is_admin: Mapped[bool] = mapped_column(Boolean, default=False, server_default=false())
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    #: a password change signs out every session made before it (sessions carry the time they were made)
    password_changed_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class ApiTokenRecord(Base):
    """A personal API token for scripts and the CLI: only its SHA-256 is kept."""

    __tablename__ = "api_tokens"

    token_sha256: Mapped[str] = mapped_column(String(64), primary_key=True)
    user: Mapped[str] = mapped_column(ForeignKey("users.name", ondelete="CASCADE"), index=True)
    label: Mapped[str] = mapped_column(String(100), default="")
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    #: when it last signed a request in (written at most every few minutes), so a user sees which are in use
    last_used_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)


class UserSessionRecord(Base):
    """A signed-in browser session: the cookie carries a random id, only its SHA-256 is kept. Every request looks
    its row up, so signing out (or a password change, or removing the user) ends the session on the server: a
    copy of the cookie stops working with it."""

    __tablename__ = "user_sessions"

    sid_sha256: Mapped[str] = mapped_column(String(64), primary_key=True)
    user: Mapped[str] = mapped_column(ForeignKey("users.name", ondelete="CASCADE"), index=True)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    #: the last request it made (written at most every few minutes): an idle session expires from it
    last_seen_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class LoginFailureRecord(Base):
    """One failed sign-in, under each key it counts against (``user:<name>@<address>``, ``addr:<address>``). Kept
    in the database, not in a web process, so every gunicorn worker and every instance counts the same attempts."""

    __tablename__ = "login_failures"

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    key: Mapped[str] = mapped_column(String(200), index=True)
    at: Mapped[float] = mapped_column(Float)  # seconds since the epoch: compared across processes
