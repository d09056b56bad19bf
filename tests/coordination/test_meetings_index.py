"""Meeting detection through the k-d tree equals the all-pairs definition."""

from __future__ import annotations

import numpy as np
import pytest

from bullet_search.coordination.leader import elect_leader
from bullet_search.coordination.meetings import (
    MeetingDetector,
    connected_components,
    pair_components,
    proximity_graph,
    proximity_pairs,
)


def brute_adjacency(pos: np.ndarray, r: float, active: np.ndarray) -> np.ndarray:
    diff = pos[:, None, :] - pos[None, :, :]
    adj = np.hypot(diff[..., 0], diff[..., 1]) <= r
    adj &= active[:, None] & active[None, :]
    np.fill_diagonal(adj, False)
    return adj


@pytest.mark.parametrize(("seed", "n"), [(0, 40), (1, 40), (2, 5), (3, 11), (4, 12), (5, 64)])
def test_proximity_graph_equals_all_pairs(seed: int, n: int) -> None:
    """Both paths (direct pairs below KD_TREE_MIN_ROBOTS, the k-d tree from there on)."""
    rng = np.random.default_rng(seed)
    r = 2.0
    pos = rng.uniform(0.0, 12.0, (n, 2))
    pos[1] = pos[0] + [r, 0.0]  # exactly at range: in
    pos[3] = pos[2] + [0.0, r + 1e-9]  # a hair beyond: out
    active = rng.random(n) > 0.2
    want = brute_adjacency(pos, r, active)
    np.testing.assert_array_equal(proximity_graph(pos, r, active), want)
    pairs = proximity_pairs(pos, r, active)
    assert pairs.tolist() == np.argwhere(np.triu(want)).tolist()
    assert [c for c in connected_components(want) if len(c) > 1] == pair_components(n, pairs)


def reference_detect(det_blocked: dict, pos: np.ndarray, r: float, step: int, cooldown: int):
    """The all-pairs rule: components with an eligible edge (anti-loop memory given)."""
    adj = brute_adjacency(pos, r, np.ones(len(pos), dtype=bool))
    out = []
    for comp in connected_components(adj):
        if len(comp) < 2:
            continue
        sub = adj[np.ix_(comp, comp)]
        rows, cols = np.nonzero(np.triu(sub))
        ok = any(
            det_blocked.get((comp[a], comp[b])) is None
            or step - det_blocked[(comp[a], comp[b])] >= cooldown
            for a, b in zip(rows.tolist(), cols.tolist(), strict=True)
        )
        if ok:
            out.append((tuple(comp), elect_leader(tuple(comp), sub), sub))
    return out


@pytest.mark.parametrize("n", [6, 16])  # both sides of KD_TREE_MIN_ROBOTS
def test_detector_matches_all_pairs_rule_on_random_walks(n: int) -> None:
    rng = np.random.default_rng(7)
    r, cooldown = 1.5 * np.sqrt(16 / n), 30
    det = MeetingDetector(r, cooldown_steps=cooldown)
    pos = rng.uniform(0.0, 10.0, (n, 2))
    held = 0
    for step in range(300):
        pos = np.clip(pos + rng.normal(0.0, 0.3, (n, 2)), 0.0, 10.0)
        det._release_separated(pos)  # the reference sees the memory after rule (b)
        want = reference_detect(det.blocked_pairs(), pos, r, step, cooldown)
        got = det.detect(step, pos)
        assert [(m.members, m.leader) for m in got] == [(w[0], w[1]) for w in want]
        for m, w in zip(got, want, strict=True):
            np.testing.assert_array_equal(m.adjacency, w[2])
        held += len(got)
    assert held > 10  # the walk really produced meetings
