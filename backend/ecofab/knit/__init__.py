"""Knit templates (seed chapter 4.1): from a 3D mesh and composition rules to a knittable pattern."""
