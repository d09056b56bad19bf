"""Meeting detection: who coordinates with whom, and when (docs/coordination.md).

Robots meet when within communication range; the connected component of the proximity graph
coordinates together. ``MeetingDetector`` remembers who has coordinated with whom so that a
group that stays together after a coordination does not coordinate again in a loop.

Pairs in range come from a k-d tree (``scipy.spatial.cKDTree``), so a step costs about
O(N log N + E) for N robots and E pairs in range, never all N² distances. Teams smaller than
``KD_TREE_MIN_ROBOTS`` check their few pairs directly (same verdicts; no tree to build and no
scipy.spatial to import for the usual three robots).
"""

from __future__ import annotations

import functools
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from bullet_search.coordination.leader import as_adjacency, elect_leader

COOLDOWN_STEPS = 100
"""Rule (c) of ``MeetingDetector``: a pair may meet again this many steps after its last meeting."""

KD_TREE_MIN_ROBOTS = 12
"""From this many active robots on, candidate pairs come from the k-d tree."""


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


def proximity_pairs(
    positions_m: np.ndarray, comm_range_m: float, active: np.ndarray | None = None
) -> np.ndarray:
    """(E, 2) int pairs (i < j), both active, at distance <= comm_range_m, sorted by (i, j).

    A k-d tree proposes the candidates (with a hair of slack) and the exact distance
    ``hypot(dx, dy) <= comm_range_m`` decides, so the verdict at the boundary is exact.
    """
    if not comm_range_m > 0:
        raise ValueError(f"comm_range_m must be positive, got {comm_range_m}")
    pos = _positions(positions_m)
    mask = _active_mask(active, pos.shape[0])
    idx = np.flatnonzero(mask)
    if idx.size < 2:
        return np.empty((0, 2), dtype=np.int64)
    sub = pos[idx]
    if idx.size < KD_TREE_MIN_ROBOTS:  # at most 55 pairs: all of them
        cand = _all_pairs(int(idx.size))
    else:
        from scipy.spatial import cKDTree  # lazy: only teams this large need it

        slack_m = comm_range_m * (1.0 + 1e-9) + 1e-12
        cand = cKDTree(sub).query_pairs(slack_m, output_type="ndarray")
        if cand.size == 0:
            return np.empty((0, 2), dtype=np.int64)
    d = sub[cand[:, 0]] - sub[cand[:, 1]]
    cand = cand[np.hypot(d[:, 0], d[:, 1]) <= comm_range_m]
    pairs = idx[cand].astype(np.int64)  # idx ascends: the direct pairs are already in order
    if idx.size >= KD_TREE_MIN_ROBOTS:  # the tree's are not
        pairs.sort(axis=1)
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
    return pairs


@functools.lru_cache(maxsize=KD_TREE_MIN_ROBOTS)
def _all_pairs(n: int) -> np.ndarray:
    """(n(n-1)/2, 2) index pairs i < j in (i, j) order (read-only, cached per n)."""
    pairs = np.argwhere(np.triu(np.ones((n, n), dtype=bool), 1))
    pairs.setflags(write=False)
    return pairs


def proximity_graph(
    positions_m: np.ndarray, comm_range_m: float, active: np.ndarray | None = None
) -> np.ndarray:
    """Adjacency (N, N) bool: robots i != j, both active, at distance <= comm_range_m.

    Inactive robots (e.g. frozen in a coordination) have no edges. Built from
    ``proximity_pairs`` (a k-d tree, not all pairs).
    """
    pairs = proximity_pairs(positions_m, comm_range_m, active)
    n = np.asarray(positions_m).shape[0]
    adj = np.zeros((n, n), dtype=bool)
    adj[pairs[:, 0], pairs[:, 1]] = True
    adj[pairs[:, 1], pairs[:, 0]] = True
    return adj


def pair_components(n: int, pairs: np.ndarray) -> list[list[int]]:
    """Connected components of two or more of the graph on n nodes with edge list ``pairs``.

    Union-find over the edges (O(E) for E edges): each component sorted, listed in order of
    its lowest index, as ``connected_components`` lists them.
    """
    parent = list(range(n))

    def root(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for i, j in pairs.tolist():
        ri, rj = root(i), root(j)
        if ri != rj:
            parent[max(ri, rj)] = min(ri, rj)
    groups: dict[int, list[int]] = {}
    for node in sorted(set(pairs.ravel().tolist())):
        groups.setdefault(root(node), []).append(node)
    return list(groups.values())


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
    """Finds meetings each step and holds the anti-loop memory (docs/coordination.md).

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
        keys = [k for k in self._blocked if k[0] < n and k[1] < n]
        if not keys:
            return
        ij = np.asarray(keys, dtype=np.int64)
        d = pos[ij[:, 0]] - pos[ij[:, 1]]
        for k in np.flatnonzero(np.hypot(d[:, 0], d[:, 1]) > limit_m).tolist():
            del self._blocked[keys[k]]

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
        pairs = proximity_pairs(pos, self.comm_range_m, active)
        meetings = []
        for comp in pair_components(pos.shape[0], pairs):
            edges = pairs[np.isin(pairs[:, 0], comp)].tolist()
            if not any(self.is_eligible(i, j, step) for i, j in edges):
                continue
            local = {node: k for k, node in enumerate(comp)}
            sub = np.zeros((len(comp), len(comp)), dtype=bool)
            for i, j in edges:
                sub[local[i], local[j]] = sub[local[j], local[i]] = True
            members = tuple(int(m) for m in comp)
            meeting = Meeting(step=int(step), members=members, adjacency=sub)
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
