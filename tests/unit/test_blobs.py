import io
from pathlib import Path

import pytest

from ecofab.store.blobs import BlobStore, BlobTooLarge
from ecofab.store.database import Database
from ecofab.store.migrate import upgrade
from ecofab.store.owner import SYSTEM


@pytest.fixture
def store_and_db(tmp_path: Path):
    db = Database(f"sqlite:///{tmp_path / 'db.sqlite'}")
    upgrade(db)
    yield BlobStore(tmp_path / "blobs"), db
    db.dispose()


def test_same_content_is_stored_once_but_recorded_per_upload(store_and_db):
    store, db = store_and_db
    with db.session() as s:
        a = store.put(s, b"scrap photo bytes", filename="a.png", media_type="image/png", owner="local")
        b = store.put(s, io.BytesIO(b"scrap photo bytes"), filename="b.png", media_type="image/png", owner="local")
    assert a.id != b.id and a.sha256 == b.sha256
    files = [p for p in store.root.rglob("*") if p.is_file()]
    assert len(files) == 1
    assert store.read(a) == b"scrap photo bytes"
    assert a.owner == "local"


def test_a_stream_over_the_cap_leaves_nothing_behind(store_and_db):
    store, db = store_and_db
    with pytest.raises(BlobTooLarge), db.session() as s:
        store.put(s, b"x" * 1000, filename="big.stl", media_type="model/stl", owner="local", limit=999)
    assert [p for p in store.root.rglob("*") if p.is_file()] == []


def test_a_unit_of_work_keeps_only_what_it_committed(tmp_path):
    from ecofab.store.database import Database
    from ecofab.store.migrate import upgrade
    from ecofab.store.unit_of_work import SqlUnitOfWork

    db = Database(f"sqlite:///{tmp_path / 'uow.db'}")
    upgrade(db)
    uow = SqlUnitOfWork(db, owner=SYSTEM)
    with uow:
        kept = uow.scrap_sets.add({"scraps": []}, name="kept")
        uow.commit()
    with uow:
        uow.scrap_sets.add({"scraps": []}, name="dropped")  # no commit: an error, or a refused request
    with uow:
        assert [r.name for r in uow.scrap_sets.list()] == ["kept"]
        rec = uow.scrap_sets.get(kept.id)
    assert rec.name == "kept" and rec.data == {"scraps": []}  # still readable after the block
    db.dispose()
