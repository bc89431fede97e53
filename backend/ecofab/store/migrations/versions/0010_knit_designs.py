"""Knit designs saved on the server (issue 20): mesh, composition, layout job, labels, pattern settings

Revision ID: 0010
Revises: 0009
Create Date: 2026-12-18 04:00:00
"""
import sqlalchemy as sa
from alembic import op

revision = '0010'
down_revision = '0009'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        'knit_designs',
        sa.Column('id', sa.String(32), primary_key=True),
        sa.Column('owner', sa.String(64), nullable=False),
        sa.Column('data', sa.JSON(), nullable=False),
        sa.Column('version', sa.Integer(), nullable=False),
        sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
        sa.Column('updated_at', sa.DateTime(timezone=True), nullable=False),
        sa.Column('name', sa.String(200), nullable=False),
    )


def downgrade() -> None:
    op.drop_table('knit_designs')
