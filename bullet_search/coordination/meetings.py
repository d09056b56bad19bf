"""Meeting detection: who coordinates with whom, and when (SPEC section 6).

Robots meet when within communication range; the connected component of the proximity graph
coordinates together. ``MeetingDetector`` remembers who has coordinated with whom so that a
group that stays together after a coordination does not coordinate again in a loop.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np

from bullet_search.coordination.leader import as_adjacency, elect_leader

COOLDOWN_STEPS = 100
"""Rule (c) of ``MeetingDetector``: a pair may meet again this many steps after its last meeting."""


def _positions(positions_m: np.ndarray) -> np.ndarray:
    pos = np.asarray(positions_m, dtype=float)
    if pos.ndim != 2 or pos.shape[1] != 2:
        raise ValueError(f"positions must be an (N, 2) array of metres, got shape {pos.shape}")
    if not np.all(np.isfinite(pos)):
        raise ValueError("positions must be finite")
    return pos


def _active_mask(active: np.ndarray | None, n: int) -> np.ndarray:
    if active is None:
        return np.ones(n, dtype=bool)
    mask = np.asarray(active, dtype=bool)
    if mask.shape != (n,):
        raise ValueError(f"active mask must have shape ({n},), got {mask.shape}")
    return mask


def _pairwise_distances_m(pos: np.ndarray) -> np.ndarray:
    diff = pos[:, None, :] - pos[None, :, :]
    return np.hypot(diff[..., 0], diff[..., 1])


def proximity_graph(
    positions_m: np.ndarray, comm_range_m: float, active: np.ndarray | None = None
) -> np.ndarray:
    """Adjacency (N, N) bool: robots i != j, both active, at distance <= comm_range_m.

    Inactive robots (e.g. frozen in a coordination) have no edges.
    """
    if not comm_range_m > 0:
        raise ValueError(f"comm_range_m must be positive, got {comm_range_m}")
    pos = _positions(positions_m)
    mask = _active_mask(active, pos.shape[0])
    adj = _pairwise_distances_m(pos) <= comm_range_m
    adj &= mask[:, None] & mask[None, :]
    np.fill_diagonal(adj, False)
    return adj


def connected_components(adjacency: np.ndarray) -> list[list[int]]:
    """Connected components by BFS: each sorted, listed in order of their lowest index."""
    adj = as_adjacency(adjacency)
    n = adj.shape[0]
    seen = np.zeros(n, dtype=bool)
    components = []
    for start in range(n):
        if seen[start]:
            continue
        seen[start] = True
        queue, comp = deque([start]), [start]
        while queue:
            node = queue.popleft()
            for nxt in np.flatnonzero(adj[node] & ~seen).tolist():
                seen[nxt] = True
                comp.append(nxt)
                queue.append(nxt)
        components.append(sorted(comp))
    return components


@dataclass(eq=False)
class Meeting:
    """One coordination: its start step, sorted member ids, their graph and the elected leader.

    ``adjacency`` is (len(members), len(members)) bool, rows in the order of ``members``.
    ``MeetingDetector.detect`` fills ``leader`` with ``elect_leader``.
    """

    step: int
    members: tuple[int, ...]
    adjacency: np.ndarray = field(repr=False)
    leader: int | None = None

    def to_dict(self) -> dict:
        return {"step": int(self.step), "members": list(self.members), "leader": self.leader}


class MeetingDetector:
    """Finds meetings each step and holds the anti-loop memory (SPEC section 6).

    Rule: a pair (i, j) that coordinated together (were members of the same meeting) may
    coordinate together again only once any of these holds:

    (a) at least one of them has since coordinated in a meeting that does not include the other;
    (b) both have left each other's range: their distance exceeded
        ``comm_range_m * separation_factor`` (hysteresis, default 1.2) at some ``detect`` call;
    (c) ``cooldown_steps`` steps have passed since their last meeting started
        (eligible when ``step - meeting_step >= cooldown_steps``).

    A connected component (of size >= 2) of the proximity graph of active robots becomes a
    meeting if at least one of its *edges* (two robots directly in range) is an eligible pair;
    then all its members join, and every pair of members is remembered as having coordinated
    at this step. Call ``detect`` every step: rule (b) is checked on the positions it is given
    (of all robots, active or not).
    """

    def __init__(
        self,
        comm_range_m: float,
        cooldown_steps: int = COOLDOWN_STEPS,
        separation_factor: float = 1.2,
    ) -> None:
        if not comm_range_m > 0:
            raise ValueError(f"comm_range_m must be positive, got {comm_range_m}")
        if cooldown_steps < 0:
            raise ValueError(f"cooldown_steps must be >= 0, got {cooldown_steps}")
        if not separation_factor >= 1.0:
            raise ValueError(f"separation_factor must be >= 1, got {separation_factor}")
        self.comm_range_m = float(comm_range_m)
        self.cooldown_steps = int(cooldown_steps)
        self.separation_factor = float(separation_factor)
        self._blocked: dict[tuple[int, int], int] = {}  # pair (i < j) -> step of last meeting
        self.log: list[Meeting] = []  # every meeting recorded, in order

    def blocked_pairs(self) -> dict[tuple[int, int], int]:
        """Pairs still barred by rules (a)/(b), with the step of their last meeting (a copy)."""
        return dict(self._blocked)

    def is_eligible(self, i: int, j: int, step: int) -> bool:
        """Whether robots i and j may coordinate together at ``step``."""
        key = (min(i, j), max(i, j))
        last = self._blocked.get(key)
        return last is None or step - last >= self.cooldown_steps

    def _release_separated(self, pos: np.ndarray) -> None:
        limit_m = self.comm_range_m * self.separation_factor
        n = pos.shape[0]
        for i, j in list(self._blocked):
            if i >= n or j >= n:
                continue
            if np.hypot(*(pos[i] - pos[j])) > limit_m:
                del self._blocked[(i, j)]

    def record(self, meeting: Meeting) -> None:
        """Remember ``meeting`` (anti-loop rules (a) and the pairs it joined) and log it."""
        members = set(meeting.members)
        for i, j in list(self._blocked):
            if (i in members) != (j in members):  # rule (a): one met someone without the other
                del self._blocked[(i, j)]
        ids = meeting.members
        for a, i in enumerate(ids):
            for j in ids[a + 1 :]:
                self._blocked[(i, j)] = meeting.step
        self.log.append(meeting)

    def detect(
        self, step: int, positions_m: np.ndarray, active: np.ndarray | None = None
    ) -> list[Meeting]:
        """Meetings starting at ``step`` (components in order of lowest id), already recorded."""
        pos = _positions(positions_m)
        self._release_separated(pos)
        adj = proximity_graph(pos, self.comm_range_m, active)
        meetings = []
        for comp in connected_components(adj):
            if len(comp) < 2:
                continue
            sub = adj[np.ix_(comp, comp)]
            rows, cols = np.nonzero(np.triu(sub))
            edges = zip(rows.tolist(), cols.tolist(), strict=True)
            if not any(self.is_eligible(comp[r], comp[c], step) for r, c in edges):
                continue
            members = tuple(int(m) for m in comp)
            meeting = Meeting(step=int(step), members=members, adjacency=sub.copy())
            meeting.leader = elect_leader(members, sub)
            meetings.append(meeting)
        for meeting in meetings:  # components are disjoint: recording order does not matter
            self.record(meeting)
        return meetings


def group_meetings(
    step: int, ids: list[int], positions_m: np.ndarray, comm_range_m: float
) -> list[Meeting]:
    """The meetings a scheduled group forms at ``step`` (e.g. a PRS rendezvous).

    ``ids`` are the robots that attend (sorted) and ``positions_m`` their (len(ids), 2)
    positions. They meet as the connected components (of two or more) of their proximity
    graph, each with its closeness leader, exactly like a detected meeting. Nothing is recorded:
    the caller records each one with ``MeetingDetector.record``.
    """
    if len(ids) < 2:
        return []
    adj = proximity_graph(positions_m, comm_range_m)
    out = []
    for comp in connected_components(adj):
        if len(comp) < 2:
            continue
        sub = adj[np.ix_(comp, comp)]
        group = tuple(ids[k] for k in comp)
        meeting = Meeting(step=int(step), members=group, adjacency=sub.copy())
        meeting.leader = elect_leader(group, sub)
        out.append(meeting)
    return out
