"""Pure meeting functions (Algorithms 1 and 2): detect, elect, fuse, assign, sectors."""
