"""The knit surface room: a mesh and what is computed on it (see ../README)."""
