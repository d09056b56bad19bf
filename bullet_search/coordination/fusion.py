"""Data fusion and mission replies inside a meeting (paper section III-D, Algorithms 1-2, eq. 8).

Each robot sends (H_i, C_i) — its interaction history and its map — towards the leader; the
leader plans and replies outwards. All robots of a run share the simulator's world frame, so the
paper's unification of coordinate systems (Konolige et al. 2003; the ``(XY)_j <- (XY)_i`` line of
Algorithm 2) is the identity here and maps are fused cell by cell.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from bullet_search.coordination.leader import as_adjacency
from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN

# ---------------------------------------------------------------------------------------------
# Schedules (Algorithms 1 and 2)


def _check_group(members: Sequence[int], adjacency: np.ndarray, leader: int) -> list[int]:
    ids = [int(m) for m in members]
    if len(set(ids)) != len(ids):
        raise ValueError(f"members must be distinct, got {ids}")
    if leader not in ids:
        raise ValueError(f"leader {leader} is not a member of {ids}")
    if as_adjacency(adjacency).shape[0] != len(ids):
        raise ValueError(f"adjacency does not match the {len(ids)} members")
    return ids


def fusion_tree(
    members: Sequence[int], adjacency: np.ndarray, leader: int
) -> tuple[dict[int, int], dict[int, int]]:
    """BFS spanning tree rooted at the leader: (parent of each non-leader, hop depth of each).

    A node's parent is, among its neighbours one hop closer to the leader, the one with the
    highest degree (data flows towards higher degree, as in Algorithm 1); ties -> lowest id.
    Raises ValueError if the group's graph is not connected.
    """
    ids = _check_group(members, adjacency, leader)
    adj = as_adjacency(adjacency)
    deg = adj.sum(axis=1)
    root = ids.index(leader)
    depth = {root: 0}
    queue = deque([root])
    while queue:
        node = queue.popleft()
        for nxt in np.flatnonzero(adj[node]).tolist():
            if nxt not in depth:
                depth[nxt] = depth[node] + 1
                queue.append(nxt)
    if len(depth) != len(ids):
        raise ValueError(f"meeting graph of {ids} is not connected")
    parents = {}
    for k, d in depth.items():
        if k == root:
            continue
        closer = [j for j in np.flatnonzero(adj[k]).tolist() if depth[j] == d - 1]
        best = min(closer, key=lambda j: (-deg[j], ids[j]))
        parents[ids[k]] = ids[best]
    return parents, {ids[k]: d for k, d in depth.items()}


def fusion_schedule(
    members: Sequence[int], adjacency: np.ndarray, leader: int
) -> list[tuple[int, int]]:
    """Ordered (sender, receiver) transfers that bring every member's data to the leader.

    Algorithm 1 fuses from lower-degree neighbours, but that rule alone can strand data (in a
    chain all inner robots have degree 2; the closeness leader may have a lower degree than a
    neighbour). So each non-leader sends once, to its parent in ``fusion_tree``, in the order:
    deepest first (a robot sends only after all its subtree has reached it), then lowest degree
    first (the paper's "starts from robots with lower degrees"), then lowest id. Transfers into
    the leader come from depth 1, hence last: "the leader must be the last to receive".
    """
    parents, depth = fusion_tree(members, adjacency, leader)
    ids = [int(m) for m in members]
    deg = dict(zip(ids, as_adjacency(adjacency).sum(axis=1).tolist(), strict=True))
    order = sorted(parents, key=lambda r: (-depth[r], deg[r], r))
    return [(r, parents[r]) for r in order]


def reply_schedule(
    members: Sequence[int], adjacency: np.ndarray, leader: int
) -> list[tuple[int, int]]:
    """Algorithm 2: the fusion schedule reversed, each transfer turned round (leader outwards).

    A robot receives the plan from its tree parent before passing it to its own children.
    """
    return [
        (receiver, sender)
        for sender, receiver in reversed(fusion_schedule(members, adjacency, leader))
    ]


# ---------------------------------------------------------------------------------------------
# Maps


def merge_maps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cell-wise union of two maps (C_i ∪ C_j of Algorithm 1), a new uint8 array.

    Known beats unknown; where one says FREE and the other OCCUPIED the result is OCCUPIED
    (conservative: never drive into a possible obstacle). With UNKNOWN < FREE < OCCUPIED this is
    the element-wise maximum, so fusion is commutative and associative.
    """
    a = np.asarray(a)
    b = np.asarray(b)
    if a.shape != b.shape:
        raise ValueError(f"cannot merge maps of shapes {a.shape} and {b.shape}")
    if a.dtype != np.uint8 or b.dtype != np.uint8:
        raise ValueError(f"maps must be uint8, got {a.dtype} and {b.dtype}")
    assert UNKNOWN < FREE < OCCUPIED  # the encoding the maximum relies on
    return np.maximum(a, b)


# ---------------------------------------------------------------------------------------------
# Interaction history (equation 8)

HistoryKind = Literal["region", "sector"]


def _jsonable(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (np.integer, np.floating, np.bool_)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


@dataclass(frozen=True)
class HistoryEntry:
    """(R_j, l_j, h_j, a_j) of equation 8: the last exploration region or sector given to R_j.

    ``length_m`` is along x, ``height_m`` along y (``math.inf`` for an unbounded sector);
    ``centroid_m`` is the region's centre (a sector's apex); ``step`` is when it was assigned;
    ``data`` carries the rest (a region's ``lower_left_m``, a sector's apex and angles) and is to
    be treated as read-only.
    """

    robot_id: int
    kind: HistoryKind
    length_m: float
    height_m: float
    centroid_m: tuple[float, float]
    step: int
    data: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.kind not in ("region", "sector"):
            raise ValueError(f"history entry kind must be 'region' or 'sector', got {self.kind!r}")
        if not (self.length_m >= 0 and self.height_m >= 0):
            raise ValueError(
                f"history entry sizes must be >= 0, got {self.length_m}, {self.height_m}"
            )
        centroid = tuple(float(c) for c in self.centroid_m)
        if len(centroid) != 2:
            raise ValueError(f"centroid_m must be (x, y), got {self.centroid_m}")
        object.__setattr__(self, "robot_id", int(self.robot_id))
        object.__setattr__(self, "length_m", float(self.length_m))
        object.__setattr__(self, "height_m", float(self.height_m))
        object.__setattr__(self, "centroid_m", centroid)
        object.__setattr__(self, "step", int(self.step))

    @classmethod
    def region(
        cls,
        robot_id: int,
        lower_left_m: tuple[float, float],
        length_m: float,
        height_m: float,
        step: int,
        **extra: Any,
    ) -> HistoryEntry:
        """Entry for an axis-aligned rectangular region given by its lower-left corner."""
        x0, y0 = (float(v) for v in lower_left_m)
        centroid = (x0 + length_m / 2.0, y0 + height_m / 2.0)
        data = {"lower_left_m": (x0, y0), **extra}
        return cls(robot_id, "region", length_m, height_m, centroid, step, data)

    def sort_key(self) -> tuple:
        """Total order used to break ties between entries of the same step (deterministic)."""
        return (
            self.step,
            self.kind,
            self.length_m,
            self.height_m,
            self.centroid_m,
            repr(sorted(_jsonable(self.data).items())),
        )

    def to_dict(self) -> dict:
        """JSON-ready dict (non-finite sizes become None)."""
        return _jsonable(
            {
                "robot_id": self.robot_id,
                "kind": self.kind,
                "length_m": self.length_m,
                "height_m": self.height_m,
                "centroid_m": self.centroid_m,
                "step": self.step,
                "data": self.data,
            }
        )


class History:
    """H_i of equation 8: per known robot id, the newest HistoryEntry."""

    def __init__(self, entries: Iterable[HistoryEntry] = ()) -> None:
        self._entries: dict[int, HistoryEntry] = {}
        for entry in entries:
            self.set(entry)

    def set(self, entry: HistoryEntry) -> None:
        """Record ``entry`` for its robot, replacing what was there (the leader's new plan)."""
        if not isinstance(entry, HistoryEntry):
            raise ValueError(f"expected a HistoryEntry, got {type(entry).__name__}")
        self._entries[entry.robot_id] = entry

    def get(self, robot_id: int) -> HistoryEntry | None:
        return self._entries.get(int(robot_id))

    def entries(self) -> list[HistoryEntry]:
        """All entries, in order of robot id."""
        return [self._entries[k] for k in sorted(self._entries)]

    def merge(self, other: History) -> History:
        """H_i <- H_i ∪ H_j (Algorithm 1), in place; returns self.

        Per robot the newest entry (highest ``step``) wins; on equal steps the entry with the
        greater ``HistoryEntry.sort_key`` wins, so merging is commutative.
        """
        for robot_id, theirs in other._entries.items():
            mine = self._entries.get(robot_id)
            if mine is None or theirs.sort_key() > mine.sort_key():
                self._entries[robot_id] = theirs
        return self

    def assign(self, other: History) -> None:
        """Make self an exact copy of ``other`` (H_j <- H_i of Algorithm 2), in place."""
        self._entries = dict(other._entries)

    def copy(self) -> History:
        return History(self._entries.values())

    def __len__(self) -> int:
        return len(self._entries)

    def __contains__(self, robot_id: object) -> bool:
        return robot_id in self._entries

    def __eq__(self, other: object) -> bool:
        return isinstance(other, History) and self._entries == other._entries

    def __repr__(self) -> str:
        return f"History({self.entries()!r})"

    def to_dict(self) -> dict:
        return {"entries": [e.to_dict() for e in self.entries()]}


# ---------------------------------------------------------------------------------------------
# Running a group's fusion and reply


def _check_members_have(
    ids: Sequence[int], maps: Mapping[int, np.ndarray], histories: Mapping[int, History]
) -> None:
    missing = [i for i in ids if i not in maps or i not in histories]
    if missing:
        raise ValueError(f"no map or history for robots {missing}")


def fuse_along_tree(
    members: Sequence[int],
    adjacency: np.ndarray,
    leader: int,
    maps: Mapping[int, np.ndarray],
    histories: Mapping[int, History],
) -> tuple[dict[int, np.ndarray], History]:
    """Run Algorithm 1 along ``fusion_schedule``: every member's map after it, and the
    leader's fused history.

    Works on copies: the inputs are not modified. Each transfer (s, r) sets
    C_r <- C_r ∪ C_s and H_r <- H_r ∪ H_s, so the leader ends with the union of all members',
    a robot inside the tree with the union of its subtree, and a leaf with its own map.
    """
    ids = _check_group(members, adjacency, leader)
    _check_members_have(ids, maps, histories)
    work_maps = {i: np.array(maps[i], copy=True) for i in ids}
    work_hist = {i: histories[i].copy() for i in ids}
    for sender, receiver in fusion_schedule(ids, adjacency, leader):
        work_maps[receiver] = merge_maps(work_maps[receiver], work_maps[sender])
        work_hist[receiver].merge(work_hist[sender])
    return work_maps, work_hist[leader]


def fuse_group(
    members: Sequence[int],
    adjacency: np.ndarray,
    leader: int,
    maps: Mapping[int, np.ndarray],
    histories: Mapping[int, History],
) -> tuple[np.ndarray, History]:
    """Run Algorithm 1 along ``fusion_schedule`` and return the leader's fused map and history.

    Works on copies: the inputs are not modified (``fuse_along_tree``)."""
    work_maps, history = fuse_along_tree(members, adjacency, leader, maps, histories)
    return work_maps[int(leader)], history


def reply(
    members: Sequence[int],
    tree_maps: Mapping[int, np.ndarray],
    fused_history: History,
    maps: Mapping[int, np.ndarray],
    histories: Mapping[int, History],
) -> None:
    """Algorithm 2's reply as the paper writes it: H, the frame and X_j -- not the map.

    Every member gets the leader's (planned) history; its map is what Algorithm 1 left it
    (``tree_maps`` from ``fuse_along_tree``: a leaf keeps its own, a robot inside the tree has
    its subtree's, the leader all). Written in place as ``broadcast`` does; the frame is the
    identity (all robots share the world frame).
    """
    ids = [int(m) for m in members]
    _check_members_have(ids, maps, histories)
    for i in ids:
        if maps[i].shape != tree_maps[i].shape:
            raise ValueError(
                f"map of robot {i} has shape {maps[i].shape}, fused {tree_maps[i].shape}"
            )
        np.copyto(maps[i], tree_maps[i])
        histories[i].assign(fused_history)


def broadcast(
    members: Sequence[int],
    fused_map: np.ndarray,
    fused_history: History,
    maps: Mapping[int, np.ndarray],
    histories: Mapping[int, History],
) -> None:
    """Every member gets the leader's fused map and (planned) history (the variant
    ``map_reply="broadcast"``; the paper's reply, ``reply``, carries no map).

    Writes in place — ``np.copyto`` into each member's existing map array and
    ``History.assign`` on each member's existing History — so references held elsewhere (e.g.
    a robot's ``OccupancyMap.cells``) see the result. The leader should ``set`` each member's new
    region or sector in ``fused_history`` before calling this ("gets the exploration region X_j").
    Frame unification ``(XY)_j <- (XY)_i`` is the identity: all robots share the world frame.
    """
    ids = [int(m) for m in members]
    _check_members_have(ids, maps, histories)
    for i in ids:
        if maps[i].shape != fused_map.shape:
            raise ValueError(f"map of robot {i} has shape {maps[i].shape}, fused {fused_map.shape}")
        np.copyto(maps[i], fused_map)
        histories[i].assign(fused_history)
