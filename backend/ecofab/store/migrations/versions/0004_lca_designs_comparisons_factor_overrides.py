"""lca designs, comparisons, factor overrides

Revision ID: 0004
Revises: 0003
Create Date: 2026-12-13 18:08:36.732541
"""
import sqlalchemy as sa
from alembic import op

revision = '0004'
down_revision = '0003'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table('lca_designs',
    sa.Column('id', sa.String(length=32), nullable=False),
    sa.Column('owner', sa.String(length=64), nullable=False),
    sa.Column('name', sa.String(length=200), nullable=False),
    sa.Column('data', sa.JSON(), nullable=False),
    sa.Column('version', sa.Integer(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('updated_at', sa.DateTime(timezone=True), nullable=False),
    sa.PrimaryKeyConstraint('id')
    )
    op.create_table('lca_factor_overrides',
    sa.Column('id', sa.String(length=32), nullable=False),
    sa.Column('owner', sa.String(length=64), nullable=False),
    sa.Column('data', sa.JSON(), nullable=False),
    sa.Column('version', sa.Integer(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('updated_at', sa.DateTime(timezone=True), nullable=False),
    sa.PrimaryKeyConstraint('id')
    )
    op.create_table('lca_comparisons',
    sa.Column('id', sa.String(length=32), nullable=False),
    sa.Column('owner', sa.String(length=64), nullable=False),
    sa.Column('design_a_id', sa.String(length=32), nullable=False),
    sa.Column('design_b_id', sa.String(length=32), nullable=False),
    sa.Column('data', sa.JSON(), nullable=False),
    sa.Column('version', sa.Integer(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('updated_at', sa.DateTime(timezone=True), nullable=False),
    sa.ForeignKeyConstraint(['design_a_id'], ['lca_designs.id'], ondelete='CASCADE'),
    sa.ForeignKeyConstraint(['design_b_id'], ['lca_designs.id'], ondelete='CASCADE'),
    sa.PrimaryKeyConstraint('id')
    )
    with op.batch_alter_table('lca_comparisons', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_lca_comparisons_design_a_id'), ['design_a_id'], unique=False)
        batch_op.create_index(batch_op.f('ix_lca_comparisons_design_b_id'), ['design_b_id'], unique=False)



def downgrade() -> None:
    with op.batch_alter_table('lca_comparisons', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_lca_comparisons_design_b_id'))
        batch_op.drop_index(batch_op.f('ix_lca_comparisons_design_a_id'))

    op.drop_table('lca_comparisons')
    op.drop_table('lca_factor_overrides')
    op.drop_table('lca_designs')
