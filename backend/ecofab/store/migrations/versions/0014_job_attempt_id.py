"""jobs.attempt_id: a token per attempt that fences every write of a running job (issue 34)

Revision ID: 0014
Revises: 0013
Create Date: 2026-12-25 09:50:00

A worker whose heartbeat went stale (stopped, or on a machine cut off) may resume after its job was handed to
another worker; its late writes must not land. Each claim draws a fresh ``attempt_id``, and progress, partial
results, the result and the status are written only where the row still names it. Rows of jobs that are not
running need none (NULL).
"""
import sqlalchemy as sa
from alembic import op

revision = '0014'
down_revision = '0013'
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table('jobs') as batch:
        batch.add_column(sa.Column('attempt_id', sa.String(32), nullable=True))


def downgrade() -> None:
    with op.batch_alter_table('jobs') as batch:
        batch.drop_column('attempt_id')
