"""The knit layout room: patches, templates and labels (see ../README)."""
