"""DeltaLCA (seed chapter 3): which of two PCB designs has the larger carbon footprint."""
