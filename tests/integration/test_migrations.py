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
