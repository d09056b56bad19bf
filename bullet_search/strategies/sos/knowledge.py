"""What an SOS robot knows of the others: its interference region Z (eq. 6) and its excuses.

Z_i is every region the robot knows to be assigned to another robot, learnt from its
interaction history H_i (eq. 8) after each meeting's reply. It only grows: "a region assigned
to a robot stays forbidden to the others whatever becomes of it", even after H_i's entry for
that robot is replaced by a newer one.

The robot must not stand inside a region of Z, except with an excuse: it stood there when it
learnt of the region (it is leaving), or the path it follows had to cross the region because it
was trapped (``dijkstra_travel.Traveller``'s rule). ``Interference`` keeps those excuses and
counts the steps spent inside Z with and without one.
"""

from __future__ import annotations

import numpy as np

from bullet_search.coordination.fusion import History
from bullet_search.navigation.cell_walks import polyline_blocked_m, xy_to_cell
from bullet_search.strategies.sos.planning import AgentMasks
from bullet_search.strategies.sos.region import Region, region_from_entry, region_key


class Interference:
    """Z_i, its masks' version, the regions the robot is excused to stand in, and counters."""

    def __init__(self, robot_id: int, masks: AgentMasks, cell_m: float) -> None:
        self.robot_id = robot_id
        self.masks = masks
        self.cell_m = cell_m
        self.regions: dict[tuple, Region] = {}
        self.version = 0
        self._dirty = False
        self.excused: set[tuple] = set()
        self.crossings = 0  # planned paths that entered others' regions (trapped)
        self.intrusion_steps = 0  # steps inside Z without an excuse
        self.excused_steps = 0  # steps inside Z with one

    def learn(self, history: History) -> None:
        """Eq. 6 after a reply: add the others' regions of H to Z."""
        for entry in history.entries():
            if entry.robot_id == self.robot_id:
                continue
            region = region_from_entry(entry)
            if region is not None and region_key(region) not in self.regions:
                self.regions[region_key(region)] = region
                self._dirty = True

    def refresh(self, xy_m: np.ndarray) -> None:
        """Rebuild Z's masks if it grew; the robot is excused in the regions it stands in."""
        if not self._dirty:
            return
        self._dirty = False
        self.version += 1
        self.masks.set_interference(list(self.regions.values()), self.version)
        self.excused = self.inside(xy_m)

    def inside(self, xy_m: np.ndarray) -> set[tuple]:
        """Keys of the regions of Z whose cells hold a point."""
        row, col = xy_to_cell(xy_m, self.cell_m)
        z = self.masks.z
        if not (0 <= row < z.shape[0] and 0 <= col < z.shape[1] and z[row, col]):
            return set()
        return {k for k, reg in self.regions.items() if reg.contains(xy_m)}

    def count(self, xy_m: np.ndarray) -> None:
        """One step at ``xy_m``: inside Z with or without an excuse?"""
        inside = self.inside(xy_m)
        if inside and inside <= self.excused:
            self.excused_steps += 1
        elif inside:
            self.intrusion_steps += 1

    def note_path(self, start_m: np.ndarray, path_m: np.ndarray) -> None:
        """A path was just planned: the regions of Z it enters (it does only when trapped)
        become excused, with those the robot already stands in with an excuse."""
        near = self.cell_m * 1.5  # a robot on a region's edge stands in it (cell rounding)
        here = {k for k in self.excused if self.regions[k].contains(start_m, tol_m=near)}
        crossed: set[tuple] = set()
        if self.masks.z.any() and len(path_m):
            poly = np.vstack([start_m, path_m])
            for key, reg in self.regions.items():
                if key not in here and polyline_blocked_m(
                    poly, reg.mask(self.masks.shape, self.cell_m), self.cell_m
                ):
                    crossed.add(key)
        if crossed:
            self.crossings += 1
        self.excused = here | crossed
