"""a comparison's stale flag as a column

Revision ID: 0006
Revises: 0005
Create Date: 2026-12-17 19:58:00

The flag lived in the JSON document; an edit of a design read and rewrote every comparison to set it. The
column is filled from the documents (a comparison without the key was stale), and the key is left in old
documents, where the code no longer reads it.
"""
import sqlalchemy as sa
from alembic import op

revision = '0006'
down_revision = '0005'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.add_column('lca_comparisons', sa.Column('stale', sa.Boolean(), server_default=sa.true(), nullable=False))
    table = sa.table('lca_comparisons', sa.column('id', sa.String), sa.column('data', sa.JSON),
                     sa.column('stale', sa.Boolean))
    conn = op.get_bind()
    for row in conn.execute(sa.select(table.c.id, table.c.data)).all():
        stale = bool((row.data or {}).get("stale", True))
        if not stale:
            conn.execute(table.update().where(table.c.id == row.id).values(stale=False))


def downgrade() -> None:
    op.drop_column('lca_comparisons', 'stale')
