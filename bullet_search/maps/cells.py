"""Cell states of a robot's occupancy map."""

UNKNOWN, FREE, OCCUPIED = 0, 1, 2
