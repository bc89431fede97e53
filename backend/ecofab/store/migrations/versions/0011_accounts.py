"""Accounts (issue 23): users with hashed passwords and their personal API tokens

Revision ID: 0011
Revises: 0010
Create Date: 2026-12-22 08:40:00
"""
import sqlalchemy as sa
from alembic import op

revision = '0011'
down_revision = '0010'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        'users',
        sa.Column('name', sa.String(64), primary_key=True),
        sa.Column('password_hash', sa.String(256), nullable=False),
        sa.Column('is_admin', sa.Boolean(), nullable=False, server_default=sa.false()),
        sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
        sa.Column('password_changed_at', sa.DateTime(timezone=True), nullable=False),
    )
    op.create_table(
        'api_tokens',
        sa.Column('token_sha256', sa.String(64), primary_key=True),
        sa.Column('user', sa.String(64), sa.ForeignKey('users.name', ondelete='CASCADE'), nullable=False,
                  index=True),
        sa.Column('label', sa.String(100), nullable=False),
        sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    )


def downgrade() -> None:
    op.drop_table('api_tokens')
    op.drop_table('users')
