"""The knit pattern room: from a labelled layout and a gauge to stitches, instructions and programs."""
