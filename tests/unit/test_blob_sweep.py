"""Left-over uploads are swept: temporary files of killed uploads — at once, when no process holds them any more —
and stored files whose metadata row never committed, once they are older than the configured age (issue 17 item 7,
issue 34 item 6)."""

from __future__ import annotations

import fcntl
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ecofab.config import load_settings
from ecofab.store import blobs
from ecofab.store.blobs import ORPHAN_AGE_S, BlobStore
from ecofab.store.database import Database
from ecofab.store.migrate import upgrade


def _aged(path, seconds):
    t = time.time() - seconds
    os.utime(path, (t, t))


@pytest.fixture
def db(tmp_path):
    database = Database(f"sqlite:///{tmp_path / 'db.sqlite'}")
    upgrade(database)
    yield database
    database.dispose()


def test_leftovers_go_and_everything_in_use_stays(tmp_path, db):
    store = BlobStore(tmp_path / "blobs")
    with db.session() as s:
        kept = store.put(s, b"a photo", filename="kept.jpg", media_type="image/jpeg", owner="local")
        kept_path = store.path_for(kept.sha256)
    _aged(kept_path, 10 * ORPHAN_AGE_S)  # old, but a row names it
    sha_old, _ = store.write_stream(iter([b"rolled back long ago"]))
    sha_new, _ = store.write_stream(iter([b"an upload committing right now"]))
    _aged(store.path_for(sha_old), 2 * ORPHAN_AGE_S)
    killed = store.root / ".upload-killed"  # its writer is gone: nothing holds it, however young
    killed.write_bytes(b"x" * 1000)
    in_flight = store.root / ".upload-in-flight"  # held by its writer, however old
    in_flight.write_bytes(b"y")
    _aged(in_flight, 10 * ORPHAN_AGE_S)
    writer = os.open(in_flight, os.O_RDWR)
    fcntl.flock(writer, fcntl.LOCK_EX)
    try:
        with db.session() as s:
            out = store.sweep(s)
        assert out["temporary"] == 1 and out["orphans"] == 1 and out["bytes"] == 1000 + len(b"rolled back long ago")
        assert kept_path.exists() and store.path_for(sha_new).exists() and in_flight.exists()
        assert not killed.exists() and not store.path_for(sha_old).exists()
        with db.session() as s:
            assert store.sweep(s) == {"temporary": 0, "orphans": 0, "bytes": 0}  # idempotent
    finally:
        os.close(writer)
    with db.session() as s:  # the writer let go (it ended): now it is a leftover
        assert store.sweep(s)["temporary"] == 1
    assert not in_flight.exists()


_WRITER = """
import sys, time
from ecofab.store.blobs import BlobStore

def body():
    yield b"the first part of a long upload"
    print("writing", flush=True)
    time.sleep(600)  # the client stalls: the process is killed here
    yield b"never"

BlobStore(sys.argv[1]).write_stream(body())
"""


def test_a_killed_uploads_temporary_file_is_swept_at_once_and_a_live_ones_is_not(tmp_path, db):
    root = tmp_path / "blobs"
    child = subprocess.Popen([sys.executable, "-c", _WRITER, str(root)], stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline().strip() == "writing"
        (temp,) = root.glob(".upload-*")
        store = BlobStore(root)
        with db.session() as s:
            assert store.sweep(s)["temporary"] == 0  # the upload is alive
        assert temp.exists()
        child.send_signal(signal.SIGKILL)
        child.wait(timeout=60)
        size = temp.stat().st_size  # what reached the disk before the kill (the writer's buffer was lost)
        with db.session() as s:  # as the sweep at a worker's start: young, but no process holds it
            assert store.sweep(s) == {"temporary": 1, "orphans": 0, "bytes": size}
        assert not temp.exists()
    finally:
        if child.poll() is None:
            child.kill()
            child.wait(timeout=60)


def test_a_temporary_file_swept_before_its_writer_locked_it_is_replaced(tmp_path, monkeypatch):
    # a sweeper may take a file between mkstemp and the writer's lock: the writer must not write into an unlinked
    # file (its blob would then be renamed from nowhere) but make another
    made: list[str] = []
    real = blobs.tempfile.mkstemp

    def mkstemp(**kw):
        fd, path = real(**kw)
        made.append(path)
        if len(made) == 1:
            os.unlink(path)  # the sweeper was first
        return fd, path

    monkeypatch.setattr(blobs.tempfile, "mkstemp", mkstemp)
    store = BlobStore(tmp_path / "blobs")
    sha, size = store.write_stream(iter([b"content"]))
    assert len(made) == 2 and size == 7 and store.path_for(sha).read_bytes() == b"content"


def test_the_sweep_age_of_stored_leftovers_is_configurable(tmp_path, db):
    settings = load_settings({"data_dir": tmp_path}, environ={"ECOFAB_UPLOAD_SWEEP_AGE": "60"})
    assert settings.upload_sweep_age_s == 60.0
    assert load_settings({"data_dir": tmp_path}, environ={}).upload_sweep_age_s == ORPHAN_AGE_S
    from ecofab.runtime import build_runtime

    rt = build_runtime(settings)
    assert rt.blobs.sweep_age_s == 60.0  # the store every process sweeps with (a worker's start, its heartbeat)
    rt.close()
    store = BlobStore(tmp_path / "blobs", sweep_age_s=settings.upload_sweep_age_s)
    older, _ = store.write_stream(iter([b"rolled back 90 s ago"]))
    younger, _ = store.write_stream(iter([b"rolled back 30 s ago"]))
    _aged(store.path_for(older), 90)
    _aged(store.path_for(younger), 30)
    with db.session() as s:
        assert store.sweep(s)["orphans"] == 1
    assert not store.path_for(older).exists() and Path(store.path_for(younger)).exists()
