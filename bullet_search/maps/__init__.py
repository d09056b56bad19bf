"""A robot's own occupancy map: the cell states and the map it builds from what it senses."""
