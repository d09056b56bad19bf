"""Closeness-centrality leader election and hop distances."""

import numpy as np
import pytest

from bullet_search.coordination.leader import (
    closeness_centrality,
    degrees,
    elect_leader,
    hop_distances,
)


def graph(n, edges):
    adj = np.zeros((n, n), dtype=bool)
    for i, j in edges:
        adj[i, j] = adj[j, i] = True
    return adj


CHAIN5 = graph(5, [(0, 1), (1, 2), (2, 3), (3, 4)])
STAR5 = graph(5, [(3, 0), (3, 1), (3, 2), (3, 4)])


def test_hop_distances_chain():
    expected = np.abs(np.arange(5)[:, None] - np.arange(5)[None, :])
    np.testing.assert_array_equal(hop_distances(CHAIN5), expected)


def test_hop_distances_unreachable_is_minus_one():
    dist = hop_distances(graph(3, [(0, 1)]))
    assert dist[0, 1] == 1 and dist[0, 2] == -1 and dist[2, 2] == 0


def test_degrees():
    np.testing.assert_array_equal(degrees(STAR5), [1, 1, 1, 4, 1])


def test_closeness_values_chain():
    # node 0: distances 1+2+3+4 = 10 -> 4/10; node 2: 2+1+1+2 = 6 -> 4/6
    np.testing.assert_allclose(closeness_centrality(CHAIN5), [0.4, 4 / 7, 4 / 6, 4 / 7, 0.4])


def test_chain_of_five_middle_wins():
    assert elect_leader([10, 11, 12, 13, 14], CHAIN5) == 12


def test_star_centre_wins():
    assert elect_leader([0, 1, 2, 3, 4], STAR5) == 3


def test_tie_two_robots_lowest_id():
    assert elect_leader([7, 4], graph(2, [(0, 1)])) == 4


def test_tie_chain_of_four_lowest_of_the_two_middles():
    assert elect_leader([5, 6, 7, 8], graph(4, [(0, 1), (1, 2), (2, 3)])) == 6


def test_bad_adjacency_rejected():
    with pytest.raises(ValueError):
        elect_leader([0, 1], np.array([[0, 1], [0, 0]], dtype=bool))
    with pytest.raises(ValueError):
        elect_leader([0, 1, 2], graph(2, [(0, 1)]))
