"""what list endpoints show as columns: a design's parts and format, a scrap set's scrap count, a packing
session's strategy

Revision ID: 0008
Revises: 0007
Create Date: 2026-12-17 22:00:00

A list read every whole document to count its parts (a stored 100 000-part design made GET /api/lca/designs
take ~3 s for everyone); now lists read these columns only. Filled from the documents.
"""
import sqlalchemy as sa
from alembic import op

revision = '0008'
down_revision = '0007'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.add_column('lca_designs', sa.Column('parts', sa.Integer(), server_default='0', nullable=False))
    op.add_column('lca_designs', sa.Column('source_format', sa.String(20), server_default='', nullable=False))
    op.add_column('scrap_sets', sa.Column('scraps', sa.Integer(), server_default='0', nullable=False))
    op.add_column('packing_sessions', sa.Column('strategy', sa.String(20), server_default='', nullable=False))
    conn = op.get_bind()
    designs = sa.table('lca_designs', sa.column('id', sa.String), sa.column('data', sa.JSON),
                       sa.column('parts', sa.Integer), sa.column('source_format', sa.String))
    for row in conn.execute(sa.select(designs.c.id, designs.c.data)).all():
        data = row.data or {}
        parts = sum(1 for c in data.get("components", []) if not c.get("excluded"))
        conn.execute(designs.update().where(designs.c.id == row.id)
                     .values(parts=parts, source_format=str(data.get("source_format", ""))[:20]))
    sets = sa.table('scrap_sets', sa.column('id', sa.String), sa.column('data', sa.JSON),
                    sa.column('scraps', sa.Integer))
    for row in conn.execute(sa.select(sets.c.id, sets.c.data)).all():
        conn.execute(sets.update().where(sets.c.id == row.id).values(scraps=len((row.data or {}).get("scraps", []))))
    sessions = sa.table('packing_sessions', sa.column('id', sa.String), sa.column('data', sa.JSON),
                        sa.column('strategy', sa.String))
    for row in conn.execute(sa.select(sessions.c.id, sessions.c.data)).all():
        strategy = str(((row.data or {}).get("settings") or {}).get("strategy", ""))[:20]
        conn.execute(sessions.update().where(sessions.c.id == row.id).values(strategy=strategy))


def downgrade() -> None:
    op.drop_column('packing_sessions', 'strategy')
    op.drop_column('scrap_sets', 'scraps')
    op.drop_column('lca_designs', 'source_format')
    op.drop_column('lca_designs', 'parts')
