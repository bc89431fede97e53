"""Failed sign-ins counted in the database (issue 23): one limit for every web process

Revision ID: 0012
Revises: 0011
Create Date: 2026-12-22 09:30:00
"""
import sqlalchemy as sa
from alembic import op

revision = '0012'
down_revision = '0011'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        'login_failures',
        sa.Column('id', sa.Integer(), primary_key=True, autoincrement=True),
        sa.Column('key', sa.String(200), nullable=False, index=True),
        sa.Column('at', sa.Float(), nullable=False),
    )


def downgrade() -> None:
    op.drop_table('login_failures')
