"""Algorithms 1-2 schedules, map union with the conflict rule, equation-8 histories."""

import math

import numpy as np
import pytest

from bullet_search.coordination.fusion import (
    History,
    HistoryEntry,
    broadcast,
    fuse_along_tree,
    fuse_group,
    fusion_schedule,
    fusion_tree,
    merge_maps,
    reply,
    reply_schedule,
)
from bullet_search.coordination.leader import elect_leader
from bullet_search.maps.cells import FREE as F
from bullet_search.maps.cells import OCCUPIED as O
from bullet_search.maps.cells import UNKNOWN as U


def graph(n, edges):
    adj = np.zeros((n, n), dtype=bool)
    for i, j in edges:
        adj[i, j] = adj[j, i] = True
    return adj


CHAIN3 = graph(3, [(0, 1), (1, 2)])
MAPS3 = {
    0: np.array([[F, U, U], [O, U, U]], dtype=np.uint8),
    1: np.array([[U, F, U], [U, U, U]], dtype=np.uint8),
    2: np.array([[U, O, F], [F, U, U]], dtype=np.uint8),
}
FUSED3 = np.array([[F, O, F], [O, U, U]], dtype=np.uint8)  # hand-computed union


def region(robot_id, step, x0=0.0):
    return HistoryEntry.region(robot_id, (x0, 0.0), 2.0, 1.0, step)


def test_chain_schedule_leader_in_middle():
    assert fusion_schedule([0, 1, 2], CHAIN3, 1) == [(0, 1), (2, 1)]
    assert reply_schedule([0, 1, 2], CHAIN3, 1) == [(1, 2), (1, 0)]


def test_chain_of_five_deepest_first_leader_last():
    chain = graph(5, [(0, 1), (1, 2), (2, 3), (3, 4)])
    assert fusion_schedule([0, 1, 2, 3, 4], chain, 2) == [(0, 1), (4, 3), (1, 2), (3, 2)]


def test_kite_parent_has_highest_degree_and_low_degree_sends_first():
    # 0-1, 0-2, 1-3, 1-4, 2-4; leader 0. Node 4 can reach 0 via 1 (deg 3) or 2 (deg 2).
    kite = graph(5, [(0, 1), (0, 2), (1, 3), (1, 4), (2, 4)])
    assert fusion_schedule(range(5), kite, 0) == [(3, 1), (4, 1), (2, 0), (1, 0)]
    assert reply_schedule(range(5), kite, 0) == [(0, 1), (0, 2), (1, 4), (1, 3)]


def test_schedules_reach_everyone_on_random_graphs():
    rng = np.random.default_rng(7)
    for _ in range(50):
        n = int(rng.integers(2, 9))
        adj = rng.random((n, n)) < 0.35
        adj = np.triu(adj, 1)
        adj = adj | adj.T
        for k in range(1, n):  # make it connected with a random tree
            j = int(rng.integers(0, k))
            adj[k, j] = adj[j, k] = True
        ids = sorted(rng.choice(100, size=n, replace=False).tolist())
        leader = elect_leader(ids, adj)
        knows = {i: {i} for i in ids}
        sched = fusion_schedule(ids, adj, leader)
        assert len(sched) == n - 1
        for s, r in sched:
            assert adj[ids.index(s), ids.index(r)]  # only neighbours talk
            knows[r] |= knows[s]
        assert knows[leader] == set(ids)
        firsts = [k for k, (_, r) in enumerate(sched) if r == leader]
        assert firsts == list(range(len(sched) - len(firsts), len(sched)))  # leader last
        plan = {leader}
        for s, r in reply_schedule(ids, adj, leader):
            assert s in plan
            plan.add(r)
        assert plan == set(ids)


def test_disconnected_group_rejected():
    with pytest.raises(ValueError):
        fusion_schedule([0, 1, 2], graph(3, [(0, 1)]), 0)


def test_merge_maps_rules():
    a = np.array([U, U, F, F, O, O, U, F, O], dtype=np.uint8)
    b = np.array([F, O, U, O, U, F, U, F, O], dtype=np.uint8)
    np.testing.assert_array_equal(merge_maps(a, b), [F, O, F, O, O, O, U, F, O])
    np.testing.assert_array_equal(merge_maps(b, a), merge_maps(a, b))
    with pytest.raises(ValueError):
        merge_maps(a, b[:3])


def test_fuse_group_three_maps_union_and_inputs_untouched():
    before = {k: v.copy() for k, v in MAPS3.items()}
    histories = {0: History([region(0, 5)]), 1: History([region(1, 3)]), 2: History()}
    fused, hist = fuse_group([0, 1, 2], CHAIN3, 1, MAPS3, histories)
    np.testing.assert_array_equal(fused, FUSED3)
    assert fused.dtype == np.uint8
    for k in MAPS3:
        np.testing.assert_array_equal(MAPS3[k], before[k])
    assert [e.robot_id for e in hist.entries()] == [0, 1]
    assert len(histories[1]) == 1 and len(histories[2]) == 0


def test_broadcast_in_place():
    maps = {k: v.copy() for k, v in MAPS3.items()}
    refs = dict(maps)
    histories = {0: History([region(0, 5)]), 1: History(), 2: History([region(2, 1)])}
    fused, hist = fuse_group([0, 1, 2], CHAIN3, 1, maps, histories)
    hist.set(region(0, 9, x0=4.0))  # the leader's new plan for robot 0
    broadcast([0, 1, 2], fused, hist, maps, histories)
    for k in (0, 1, 2):
        assert maps[k] is refs[k]
        np.testing.assert_array_equal(maps[k], FUSED3)
        assert histories[k].get(0).step == 9 and histories[k].get(2).step == 1
    histories[0].set(region(1, 20))  # members' histories are independent afterwards
    assert 1 not in histories[2]


def test_reply_carries_the_history_and_leaves_the_maps_of_algorithm_1():
    # chain 0 - 1 - 2 - 3, leader 1: 3 sends to 2, then 0 and 2 to 1. After Algorithm 1 the
    # leaf 0 and the leaf 3 hold their own maps, robot 2 its own and 3's, the leader all four
    # (its reply, Algorithm 2, carries H, the frame and X_j, not the map)
    chain = graph(4, [(0, 1), (1, 2), (2, 3)])
    maps = {
        0: np.array([[F, U, U, U]], dtype=np.uint8),
        1: np.array([[U, F, U, U]], dtype=np.uint8),
        2: np.array([[U, U, F, U]], dtype=np.uint8),
        3: np.array([[U, U, U, O]], dtype=np.uint8),
    }
    refs = {k: v for k, v in maps.items()}
    before = {k: v.copy() for k, v in maps.items()}
    histories = {k: History([region(k, k)]) for k in maps}
    tree, hist = fuse_along_tree([0, 1, 2, 3], chain, 1, maps, histories)
    for k in maps:  # the inputs untouched
        np.testing.assert_array_equal(maps[k], before[k])
    hist.set(region(3, 9, x0=4.0))  # the leader's plan for robot 3
    reply([0, 1, 2, 3], tree, hist, maps, histories)
    np.testing.assert_array_equal(maps[0], [[F, U, U, U]])
    np.testing.assert_array_equal(maps[3], [[U, U, U, O]])
    np.testing.assert_array_equal(maps[2], [[U, U, F, O]])
    np.testing.assert_array_equal(maps[1], [[F, F, F, O]])
    for k in maps:
        assert maps[k] is refs[k]  # written in place
        assert histories[k] == hist and histories[k].get(3).step == 9
    fused, _ = fuse_group([0, 1, 2, 3], chain, 1, before, histories)
    np.testing.assert_array_equal(fused, maps[1])  # the leader's map is the fused one


def test_history_merge_keeps_newest_per_robot():
    h1 = History([region(0, 5, x0=1.0), region(1, 2)])
    h2 = History([region(0, 3, x0=7.0), region(1, 8, x0=3.0), region(2, 4)])
    h1.merge(h2)
    assert [(e.robot_id, e.step) for e in h1.entries()] == [(0, 5), (1, 8), (2, 4)]
    assert h1.get(0).data["lower_left_m"] == (1.0, 0.0)
    assert h1.get(1).centroid_m == (4.0, 0.5)


def test_history_tie_is_commutative():
    a = History([region(0, 5, x0=1.0)])
    b = History([region(0, 5, x0=2.0)])
    ab = a.copy().merge(b)
    ba = b.copy().merge(a)
    assert ab == ba and ab.get(0).data["lower_left_m"] == (2.0, 0.0)


def test_history_entry_to_dict_and_validation():
    entry = HistoryEntry(3, "sector", math.inf, math.inf, (1.0, 2.0), 7, {"apex": (1.0, 2.0)})
    d = entry.to_dict()
    assert d == {
        "robot_id": 3,
        "kind": "sector",
        "length_m": None,
        "height_m": None,
        "centroid_m": [1.0, 2.0],
        "step": 7,
        "data": {"apex": [1.0, 2.0]},
    }
    assert History([entry]).to_dict() == {"entries": [d]}
    with pytest.raises(ValueError):
        HistoryEntry(0, "circle", 1.0, 1.0, (0.0, 0.0), 0)


def test_history_entry_normalises_step_and_checks_each_size():
    entry = HistoryEntry(1, "region", 2.0, 3.0, (0.0, 0.0), np.int64(5))
    assert entry.step == 5 and type(entry.step) is int
    for length_m, height_m in ((-1.0, 1.0), (1.0, -1.0)):
        with pytest.raises(ValueError, match="sizes must be >= 0"):
            HistoryEntry(0, "region", length_m, height_m, (0.0, 0.0), 0)


def test_fusion_input_errors_name_the_problem():
    with pytest.raises(ValueError, match=r"cannot merge maps of shapes \(2, 2\) and \(3, 3\)"):
        merge_maps(np.zeros((2, 2), np.uint8), np.zeros((3, 3), np.uint8))
    with pytest.raises(ValueError, match="adjacency does not match the 2 members"):
        fusion_tree([0, 1], np.zeros((3, 3), dtype=bool), 0)
