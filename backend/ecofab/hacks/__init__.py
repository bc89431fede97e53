"""FabHacks (seed chapter 4.2): fixtures from everyday objects, solved as kinematic chains."""
