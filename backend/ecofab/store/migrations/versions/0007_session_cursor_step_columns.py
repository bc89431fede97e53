"""a packing session's cursor and current step as columns

Revision ID: 0007
Revises: 0006
Create Date: 2026-12-17 20:15:00

Filled from the documents: the cursor, and the step of the state it points at (a whole state, or a delta as
session.to_dict stores later states).
"""
import sqlalchemy as sa
from alembic import op

revision = '0007'
down_revision = '0006'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.add_column('packing_sessions', sa.Column('cursor', sa.Integer(), server_default='0', nullable=False))
    op.add_column('packing_sessions', sa.Column('step', sa.Integer(), server_default='0', nullable=False))
    table = sa.table('packing_sessions', sa.column('id', sa.String), sa.column('data', sa.JSON),
                     sa.column('cursor', sa.Integer), sa.column('step', sa.Integer))
    conn = op.get_bind()
    for row in conn.execute(sa.select(table.c.id, table.c.data)).all():
        data = row.data or {}
        cursor = int(data.get("cursor", 0))
        states = data.get("states") or [{}]
        state = states[min(cursor, len(states) - 1)]
        step = int((state.get("delta") or state).get("step", 0))
        conn.execute(table.update().where(table.c.id == row.id).values(cursor=cursor, step=step))


def downgrade() -> None:
    op.drop_column('packing_sessions', 'step')
    op.drop_column('packing_sessions', 'cursor')
