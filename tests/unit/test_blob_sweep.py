"""Left-over uploads are swept: temporary files of killed uploads and stored files whose metadata row never
committed — once they are older than an upload in flight could be (issue 17 item 7)."""

from __future__ import annotations

import os
import time

from ecofab.store.blobs import ORPHAN_AGE_S, BlobStore
from ecofab.store.database import Database
from ecofab.store.migrate import upgrade


def _aged(path, seconds):
    t = time.time() - seconds
    os.utime(path, (t, t))


def test_old_leftovers_go_and_everything_else_stays(tmp_path):
    db = Database(f"sqlite:///{tmp_path / 'db.sqlite'}")
    upgrade(db)
    store = BlobStore(tmp_path / "blobs")
    with db.session() as s:
        kept = store.put(s, b"a photo", filename="kept.jpg", media_type="image/jpeg")
        kept_path = store.path_for(kept.sha256)
    _aged(kept_path, 10 * ORPHAN_AGE_S)  # old, but a row names it
    sha_old, _ = store.write_stream(iter([b"rolled back long ago"]))
    sha_new, _ = store.write_stream(iter([b"an upload committing right now"]))
    _aged(store.path_for(sha_old), 2 * ORPHAN_AGE_S)
    temp_old = store.root / ".upload-killed"
    temp_old.write_bytes(b"x" * 1000)
    _aged(temp_old, 2 * ORPHAN_AGE_S)
    temp_new = store.root / ".upload-in-flight"
    temp_new.write_bytes(b"y")
    with db.session() as s:
        out = store.sweep(s)
    assert out["temporary"] == 1 and out["orphans"] == 1 and out["bytes"] == 1000 + len(b"rolled back long ago")
    assert kept_path.exists() and store.path_for(sha_new).exists() and temp_new.exists()
    assert not temp_old.exists() and not store.path_for(sha_old).exists()
    with db.session() as s:
        assert store.sweep(s) == {"temporary": 0, "orphans": 0, "bytes": 0}  # idempotent
    db.dispose()
