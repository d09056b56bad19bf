"""Robot dimensions that world geometry depends on (docs/physics.md: chassis r = 0.15 m)."""

from __future__ import annotations

ROBOT_RADIUS_M = 0.15
"""Radius of a robot's chassis; the start area must clear every obstacle by this much."""

START_SPACING_M = 0.45
"""Least distance between two robot centres in the start lattice (3 radii: a 0.15 m gap)."""

START_MARGIN_M = 0.2
"""Least distance from a robot centre to the border of the start area."""
