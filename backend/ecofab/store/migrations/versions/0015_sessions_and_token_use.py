"""Server-side sessions and token use (issue 34): sign-out ends a session for every copy of its cookie

Revision ID: 0015
Revises: 0014
Create Date: 2026-12-25 09:40:00

A session cookie was Flask's signed cookie alone: a copy kept working after sign-out for its 14 days. Sessions now
have rows (the SHA-256 of a random id the cookie carries), looked up on every request and deleted at sign-out,
password change and user removal. Cookies made before this revision carry no id and are signed out once. API
tokens get ``last_used_at``, so their list says which are in use before one is revoked.
"""
import sqlalchemy as sa
from alembic import op

revision = '0015'
down_revision = '0014'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        'user_sessions',
        sa.Column('sid_sha256', sa.String(64), primary_key=True),
        sa.Column('user', sa.String(64), sa.ForeignKey('users.name', ondelete='CASCADE'), nullable=False),
        sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
        sa.Column('last_seen_at', sa.DateTime(timezone=True), nullable=False),
    )
    op.create_index('ix_user_sessions_user', 'user_sessions', ['user'])
    with op.batch_alter_table('api_tokens') as batch:
        batch.add_column(sa.Column('last_used_at', sa.DateTime(timezone=True), nullable=True))


def downgrade() -> None:
    with op.batch_alter_table('api_tokens') as batch:
        batch.drop_column('last_used_at')
    op.drop_index('ix_user_sessions_user', table_name='user_sessions')
    op.drop_table('user_sessions')
