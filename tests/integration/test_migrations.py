from alembic.autogenerate import compare_metadata
from alembic.runtime.migration import MigrationContext

from ecofab.store.database import Database
from ecofab.store.migrate import current_revision, head_revision, upgrade
from ecofab.store.models import Base


def test_upgrade_creates_a_schema_that_matches_the_models(backend):
    db = Database(backend.database_url)
    try:
        assert upgrade(db) == head_revision()
        assert upgrade(db) == head_revision()  # a second run is a no-op
        with db.engine.connect() as conn:
            diffs = compare_metadata(MigrationContext.configure(conn), Base.metadata)
        assert diffs == [], "models changed without a migration: run alembic revision --autogenerate"
        assert current_revision(db) == head_revision()
    finally:
        db.dispose()


def test_the_stale_column_is_filled_from_the_documents(tmp_path):
    import sqlalchemy as sa

    db = Database(f"sqlite:///{tmp_path / 'old.db'}")
    try:
        upgrade(db, "0005")
        now = "2026-12-01 10:00:00"
        with db.engine.begin() as conn:
            for d in ("da", "db"):
                conn.execute(sa.text("INSERT INTO lca_designs (id, owner, data, version, created_at, updated_at, name) "
                                     "VALUES (:id, 'local', '{}', 1, :t, :t, 'x')"), {"id": d, "t": now})
            for cid, doc in (("fresh", '{"stale": false}'), ("old", '{"stale": true}'), ("bare", "{}")):
                conn.execute(sa.text("INSERT INTO lca_comparisons (id, owner, data, version, created_at, updated_at, "
                                     "design_a_id, design_b_id) VALUES (:id, 'local', :doc, 1, :t, :t, 'da', 'db')"),
                             {"id": cid, "doc": doc, "t": now})
        upgrade(db)
        with db.engine.connect() as conn:
            stale = dict(conn.execute(sa.text("SELECT id, stale FROM lca_comparisons")).all())
        assert {k: bool(v) for k, v in stale.items()} == {"fresh": False, "old": True, "bare": True}
    finally:
        db.dispose()


def test_the_session_cursor_and_step_columns_are_filled_from_the_documents(tmp_path):
    import json

    import sqlalchemy as sa

    db = Database(f"sqlite:///{tmp_path / 'old.db'}")
    try:
        upgrade(db, "0006")
        now = "2026-12-01 10:00:00"
        doc = {"cursor": 1, "states": [{"step": 0}, {"delta": {"step": 1}}, {"delta": {"step": 2}}]}
        with db.engine.begin() as conn:
            conn.execute(sa.text("INSERT INTO scrap_sets (id, owner, data, version, created_at, updated_at, name) "
                                 "VALUES ('s', 'local', '{}', 1, :t, :t, 'x')"), {"t": now})
            conn.execute(sa.text("INSERT INTO packing_sessions (id, owner, data, version, created_at, updated_at, "
                                 "scrap_set_id) VALUES ('p', 'local', :doc, 1, :t, :t, 's')"),
                         {"doc": json.dumps(doc), "t": now})
        upgrade(db)
        with db.engine.connect() as conn:
            assert tuple(conn.execute(sa.text("SELECT cursor, step FROM packing_sessions")).one()) == (1, 1)
    finally:
        db.dispose()


def test_the_head_read_from_the_files_is_alembics_and_an_empty_database_has_no_revision(tmp_path):
    # head_revision reads the migration files itself so a start with nothing to do skips Alembic (issue 18)
    from alembic.script import ScriptDirectory

    from ecofab.store.migrate import alembic_config

    assert head_revision() == ScriptDirectory.from_config(alembic_config("sqlite://")).get_current_head()
    db = Database(f"sqlite:///{tmp_path / 'empty.db'}")
    try:
        assert current_revision(db) is None
        upgrade(db, "0003")
        assert current_revision(db) == "0003"  # behind the head: the next upgrade migrates
        assert upgrade(db) == head_revision()
    finally:
        db.dispose()
