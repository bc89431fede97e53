"""scrap sets and packing sessions

Revision ID: 0002
Revises: 0001
Create Date: 2026-12-13 15:49:54.921227
"""
import sqlalchemy as sa
from alembic import op

revision = '0002'
down_revision = '0001'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table('scrap_sets',
    sa.Column('id', sa.String(length=32), nullable=False),
    sa.Column('owner', sa.String(length=64), nullable=False),
    sa.Column('name', sa.String(length=200), nullable=False),
    sa.Column('data', sa.JSON(), nullable=False),
    sa.Column('version', sa.Integer(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('updated_at', sa.DateTime(timezone=True), nullable=False),
    sa.PrimaryKeyConstraint('id')
    )
    op.create_table('packing_sessions',
    sa.Column('id', sa.String(length=32), nullable=False),
    sa.Column('owner', sa.String(length=64), nullable=False),
    sa.Column('scrap_set_id', sa.String(length=32), nullable=False),
    sa.Column('data', sa.JSON(), nullable=False),
    sa.Column('version', sa.Integer(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('updated_at', sa.DateTime(timezone=True), nullable=False),
    sa.ForeignKeyConstraint(['scrap_set_id'], ['scrap_sets.id'], ondelete='CASCADE'),
    sa.PrimaryKeyConstraint('id')
    )
    with op.batch_alter_table('packing_sessions', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_packing_sessions_scrap_set_id'), ['scrap_set_id'], unique=False)



def downgrade() -> None:
    with op.batch_alter_table('packing_sessions', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_packing_sessions_scrap_set_id'))

    op.drop_table('packing_sessions')
    op.drop_table('scrap_sets')
