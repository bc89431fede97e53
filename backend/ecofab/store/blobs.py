"""Content-addressed blob storage on the filesystem.

Bytes are stored once per SHA-256 under ``<root>/<aa>/<bb>/<hash>``; each upload gets its own
metadata row (:class:`~ecofab.store.models.BlobRecord`) with its filename, type and owner.
"""

from __future__ import annotations

import errno
import hashlib
import io
import os
import tempfile
import time
import uuid
from collections.abc import Iterable
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import BinaryIO

from sqlalchemy.orm import Session

from .models import BlobRecord

__all__ = ["ORPHAN_AGE_S", "BlobStore", "BlobTooLarge", "StoredFile"]

try:
    import fcntl
except ImportError:  # not POSIX: temporary files are told apart by their age alone
    fcntl = None  # type: ignore[assignment]

_CHUNK = 1 << 16
#: a stored file without a metadata row older than this is left over (a use case rolled back after writing its
#: bytes); younger ones may belong to an upload committing now. The default of ``Settings.upload_sweep_age_s``
#: (ECOFAB_UPLOAD_SWEEP_AGE). A temporary upload file is told apart by its lock, not its age (see ``write_stream``)
ORPHAN_AGE_S = 3600.0


@dataclass(frozen=True)
class StoredFile:
    """A stored file's metadata (its bytes: ``BlobStore.path_for(sha256)``), detached from any transaction."""

    id: str
    sha256: str
    size: int
    media_type: str
    filename: str
    owner: str
    created_at: datetime | None

    @classmethod
    def of(cls, record: BlobRecord) -> StoredFile:
        created = record.created_at
        if created is not None and created.tzinfo is None:  # SQLite: stored in UTC, read back naive
            created = created.replace(tzinfo=UTC)
        return cls(id=record.id, sha256=record.sha256, size=record.size, media_type=record.media_type,
                   filename=record.filename, owner=record.owner, created_at=created)


class BlobTooLarge(Exception):
    """The stream went past the size cap; nothing was kept."""

    def __init__(self, limit: int) -> None:
        super().__init__(f"file is larger than the limit of {limit} bytes")
        self.limit = limit


class BlobStore:
    def __init__(self, root: Path, sweep_age_s: float = ORPHAN_AGE_S) -> None:
        self.root = Path(root)
        self.sweep_age_s = sweep_age_s

    def path_for(self, sha256: str) -> Path:
        return self.root / sha256[:2] / sha256[2:4] / sha256

    def write_stream(self, stream: BinaryIO | Iterable[bytes], limit: int | None = None) -> tuple[str, int]:
        """Copy ``stream`` into the store; return ``(sha256 hex, size in bytes)``.

        The bytes go to a temporary file first and are renamed into place, so a reader never
        sees a partial blob and concurrent writers of the same content cannot clash. The temporary file is
        locked (``flock``) while it is written: the lock ends with the process, so a sweep can tell the file of
        a killed upload (no lock) from one in flight (locked) whatever their ages.
        """
        self.root.mkdir(parents=True, exist_ok=True)
        digest = hashlib.sha256()
        size = 0
        fd, tmp = _locked_temp(self.root)
        try:
            with os.fdopen(fd, "wb") as out:
                chunks = iter(lambda: stream.read(_CHUNK), b"") if hasattr(stream, "read") else stream
                for chunk in chunks:
                    size += len(chunk)
                    if limit is not None and size > limit:
                        raise BlobTooLarge(limit)
                    digest.update(chunk)
                    out.write(chunk)
            sha = digest.hexdigest()
            final = self.path_for(sha)
            final.parent.mkdir(parents=True, exist_ok=True)
            os.replace(tmp, final)
            return sha, size
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)

    def put(self, session: Session, data: bytes | BinaryIO, *, filename: str, media_type: str,
            owner: str, limit: int | None = None) -> BlobRecord:
        """Store bytes (or a stream) and add its metadata row to ``session``, owned by ``owner`` (named by the
        caller: there is no default owner, ``store.owner``)."""
        stream = io.BytesIO(data) if isinstance(data, bytes | bytearray) else data
        sha, size = self.write_stream(stream, limit=limit)
        record = BlobRecord(id=uuid.uuid4().hex, sha256=sha, size=size, media_type=media_type,
                            filename=filename[:255] or "file", owner=owner)
        session.add(record)
        session.flush()
        return record

    def sweep(self, session: Session, older_than_s: float | None = None, now: float | None = None
              ) -> dict[str, int]:
        """Delete left-over temporary uploads — every one no process holds (its writer was killed), whatever its
        age — and stored files no metadata row names, older than ``older_than_s`` (by default this store's
        ``sweep_age_s``); returns how many of each and the bytes freed. Where locks cannot be tested, a temporary
        file is taken by age too."""
        from sqlalchemy import select

        if not self.root.is_dir():
            return {"temporary": 0, "orphans": 0, "bytes": 0}
        cutoff = (now if now is not None else time.time()) - (self.sweep_age_s if older_than_s is None
                                                               else older_than_s)
        known = set(session.scalars(select(BlobRecord.sha256).distinct()))
        out = {"temporary": 0, "orphans": 0, "bytes": 0}
        for path in self.root.glob(".upload-*"):
            freed = _unlink_if_unheld(path, cutoff)
            if freed is not None:
                out["bytes"] += freed
                out["temporary"] += 1
        for path in self.root.glob("??/??/*"):
            if len(path.name) == 64 and path.name not in known and _older(path, cutoff):
                out["bytes"] += _unlink(path)
                out["orphans"] += 1
        return out

    def open(self, record: BlobRecord | StoredFile) -> BinaryIO:
        return open(self.path_for(record.sha256), "rb")

    def read(self, record: BlobRecord | StoredFile) -> bytes:
        return self.path_for(record.sha256).read_bytes()



def _locked_temp(root: Path) -> tuple[int, str]:
    """A new temporary upload file in ``root``, open and locked by this process."""
    while True:
        fd, tmp = tempfile.mkstemp(dir=root, prefix=".upload-")
        if fcntl is None:
            return fd, tmp
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)  # waits only if a sweeper holds it this instant
        except OSError:
            return fd, tmp  # a file system without locks: the sweep goes by age there
        if os.fstat(fd).st_nlink > 0:
            return fd, tmp
        os.close(fd)  # a sweeper took it between its creation and the lock: make another


def _unlink_if_unheld(path: Path, cutoff: float) -> int | None:
    """Delete a temporary upload file that no process holds (bytes freed); None when it is held, gone, or —
    locks not available — younger than ``cutoff``."""
    if fcntl is None:
        return _unlink(path) if _older(path, cutoff) else None
    try:
        fd = os.open(path, os.O_RDONLY)
    except FileNotFoundError:
        return None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN):
                return None  # an upload in flight
            return _unlink(path) if _older(path, cutoff) else None
        try:
            same = os.fstat(fd).st_ino == os.stat(path).st_ino  # still the file that was locked
        except FileNotFoundError:
            return None
        return _unlink(path) if same else None
    finally:
        os.close(fd)


def _older(path: Path, cutoff: float) -> bool:
    try:
        return path.stat().st_mtime < cutoff
    except FileNotFoundError:  # another sweeper was first
        return False


def _unlink(path: Path) -> int:
    try:
        size = path.stat().st_size
        path.unlink()
        return size
    except FileNotFoundError:
        return 0
