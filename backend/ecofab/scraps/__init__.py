"""ScrapPack (seed chapter 5): quilt-block patchwork from fabric scraps with least waste."""
