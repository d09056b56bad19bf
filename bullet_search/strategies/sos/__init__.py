"""Soft obstacle strategy (SOS), the paper's section III.

Each robot owns a rectangular exploration region whose area is what it can still sense in the
time left (eqs. 7 and 10); at a meeting the leader places fresh regions separated by margins
(eq. 9) away from the group's soft obstacles B = C U Z (eq. 5) and assigns them with the
Hungarian algorithm. ``regions`` holds the pure geometry of all that; the navigation pieces
(zigzag coverage, Distance Bug) live in ``bullet_search.navigation``. The strategy class that
wires them into the simulation comes later.
"""
