"""FabHacks designs saved on the server (issue 19): the program, owned-part limits and user parts

Revision ID: 0009
Revises: 0008
Create Date: 2026-12-18 01:00:00
"""
import sqlalchemy as sa
from alembic import op

revision = '0009'
down_revision = '0008'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        'hack_designs',
        sa.Column('id', sa.String(32), primary_key=True),
        sa.Column('owner', sa.String(64), nullable=False),
        sa.Column('data', sa.JSON(), nullable=False),
        sa.Column('version', sa.Integer(), nullable=False),
        sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
        sa.Column('updated_at', sa.DateTime(timezone=True), nullable=False),
        sa.Column('name', sa.String(200), nullable=False),
    )


def downgrade() -> None:
    op.drop_table('hack_designs')
