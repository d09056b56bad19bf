"""Leader election by closeness centrality on a meeting group's graph (docs/coordination.md).

After Kim et al. (2013): the local leader is the robot closest, in hops, to all the others.
All functions take a square boolean adjacency matrix (the diagonal is ignored) whose rows follow
the order of ``members``.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from fractions import Fraction

import numpy as np


def as_adjacency(adjacency: np.ndarray) -> np.ndarray:
    """Validate a square symmetric adjacency and return it as bool with a False diagonal."""
    adj = np.asarray(adjacency)
    if adj.ndim != 2 or adj.shape[0] != adj.shape[1]:
        raise ValueError(f"adjacency must be a square matrix, got shape {adj.shape}")
    adj = adj.astype(bool, copy=True)
    np.fill_diagonal(adj, False)
    if not np.array_equal(adj, adj.T):
        raise ValueError("adjacency must be symmetric")
    return adj


def degrees(adjacency: np.ndarray) -> np.ndarray:
    """Number of neighbours of each node (self-loops ignored), int array (n,)."""
    return as_adjacency(adjacency).sum(axis=1).astype(int)


def hop_distances(adjacency: np.ndarray) -> np.ndarray:
    """All-pairs hop counts by breadth-first search: int matrix (n, n), -1 where unreachable."""
    adj = as_adjacency(adjacency)
    n = adj.shape[0]
    neighbours = [np.flatnonzero(adj[i]).tolist() for i in range(n)]
    dist = np.full((n, n), -1, dtype=int)
    for source in range(n):
        dist[source, source] = 0
        queue = deque([source])
        while queue:
            node = queue.popleft()
            for nxt in neighbours[node]:
                if dist[source, nxt] < 0:
                    dist[source, nxt] = dist[source, node] + 1
                    queue.append(nxt)
    return dist


def _closeness_fractions(adjacency: np.ndarray) -> list[Fraction]:
    """Exact closeness (reachable others / sum of their hop distances); 0 for isolated nodes."""
    dist = hop_distances(adjacency)
    out = []
    for i in range(dist.shape[0]):
        others = [d for j, d in enumerate(dist[i]) if j != i and d > 0]
        out.append(Fraction(len(others), sum(others)) if others else Fraction(0))
    return out


def closeness_centrality(adjacency: np.ndarray) -> np.ndarray:
    """Closeness of each node: reciprocal of its mean hop distance to the others (Kim et al. 2013).

    Only reachable nodes count (a meeting group is connected, so that is all of them); an
    isolated node has closeness 0.
    """
    return np.array([float(c) for c in _closeness_fractions(adjacency)], dtype=float)


def elect_leader(members: Sequence[int], adjacency: np.ndarray) -> int:
    """Robot id with the highest closeness centrality; ties go to the lowest robot id.

    Closeness is compared exactly (as fractions), so ties are real ties, not float noise.
    """
    ids = [int(m) for m in members]
    if not ids:
        raise ValueError("cannot elect a leader of an empty group")
    if len(set(ids)) != len(ids):
        raise ValueError(f"members must be distinct, got {ids}")
    adj = as_adjacency(adjacency)
    if adj.shape[0] != len(ids):
        raise ValueError(
            f"adjacency is {adj.shape[0]}x{adj.shape[0]} but there are {len(ids)} members"
        )
    closeness = _closeness_fractions(adj)
    best = max(range(len(ids)), key=lambda k: (closeness[k], -ids[k]))
    return ids[best]
