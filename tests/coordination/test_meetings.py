"""Proximity graph, components and the meeting detector's anti-loop rule."""

import numpy as np
import pytest

from bullet_search.coordination.meetings import (
    MeetingDetector,
    connected_components,
    proximity_graph,
)

R = 1.0


def test_proximity_graph_range_and_inactive():
    pos = np.array([[0.0, 0.0], [1.0, 0.0], [2.5, 0.0], [0.0, 0.5]])
    adj = proximity_graph(pos, R)
    assert adj[0, 1] and adj[0, 3] and not adj[1, 2] and not adj[0, 0]
    adj = proximity_graph(pos, R, active=np.array([True, False, True, True]))
    assert not adj[0, 1] and not adj[1].any() and adj[0, 3]


def test_connected_components_sorted():
    pos = np.array([[5.0, 0.0], [0.0, 0.0], [5.5, 0.0], [0.5, 0.0], [9.0, 9.0]])
    assert connected_components(proximity_graph(pos, R)) == [[0, 2], [1, 3], [4]]


def test_two_robots_meet_once_and_not_again_while_close():
    det = MeetingDetector(R, cooldown_steps=100)
    pos = np.array([[0.0, 0.0], [0.5, 0.0]])
    meetings = det.detect(0, pos)
    assert len(meetings) == 1
    m = meetings[0]
    assert (
        m.members == (0, 1)
        and m.leader == 0
        and m.to_dict()
        == {
            "step": 0,
            "members": [0, 1],
            "leader": 0,
        }
    )
    # stay close (and even drift just out of range, below the 1.2 hysteresis)
    for step in range(1, 50):
        assert det.detect(step, pos) == []
    assert det.detect(50, np.array([[0.0, 0.0], [1.1, 0.0]])) == []
    assert det.detect(51, pos) == []


def test_re_meet_after_cooldown():
    det = MeetingDetector(R, cooldown_steps=100)
    pos = np.array([[0.0, 0.0], [0.5, 0.0]])
    det.detect(3, pos)
    assert det.detect(102, pos) == []
    assert [m.members for m in det.detect(103, pos)] == [(0, 1)]


def test_re_meet_after_separating():
    det = MeetingDetector(R, cooldown_steps=100)
    det.detect(0, np.array([[0.0, 0.0], [0.5, 0.0]]))
    assert det.detect(1, np.array([[0.0, 0.0], [1.21, 0.0]])) == []  # beyond 1.2 r: released
    assert [m.members for m in det.detect(2, np.array([[0.0, 0.0], [0.9, 0.0]]))] == [(0, 1)]


def test_re_meet_after_one_met_a_third_robot():
    det = MeetingDetector(R, cooldown_steps=100)
    far = [50.0, 50.0]
    assert len(det.detect(0, np.array([[0.0, 0.0], [0.5, 0.0], far]))) == 1
    # robot 1 drives off (staying within 1.2 r of robot 0) and meets robot 2; 0 is out of 1-2 range
    pos = np.array([[0.0, 0.0], [1.1, 0.0], [2.0, 0.0]])
    assert [m.members for m in det.detect(1, pos)] == [(1, 2)]
    assert (0, 1) not in det.blocked_pairs()
    # back together with robot 0 (robot 2 gone): (0, 1) may coordinate again
    pos = np.array([[0.0, 0.0], [0.5, 0.0], far])
    assert [m.members for m in det.detect(2, pos)] == [(0, 1)]


def test_inactive_robots_do_not_meet():
    det = MeetingDetector(R)
    pos = np.array([[0.0, 0.0], [0.5, 0.0]])
    assert det.detect(0, pos, active=np.array([True, False])) == []
    assert len(det.detect(1, pos)) == 1


def test_chain_of_three_forms_one_meeting_with_middle_leader():
    det = MeetingDetector(R)
    pos = np.array([[0.0, 0.0], [0.9, 0.0], [1.8, 0.0]])  # 0 and 2 are out of range of each other
    meetings = det.detect(0, pos)
    assert len(meetings) == 1
    m = meetings[0]
    assert m.members == (0, 1, 2) and m.leader == 1
    np.testing.assert_array_equal(
        m.adjacency, [[False, True, False], [True, False, True], [False, True, False]]
    )
    assert det.detect(1, pos) == []


def test_newcomer_reopens_group_and_all_join():
    det = MeetingDetector(R)
    det.detect(0, np.array([[0.0, 0.0], [0.5, 0.0], [9.0, 9.0]]))
    pos = np.array([[0.0, 0.0], [0.5, 0.0], [1.2, 0.0]])  # 2 reaches 1 only
    assert [m.members for m in det.detect(1, pos)] == [(0, 1, 2)]
    assert det.detect(2, pos) == []


def test_group_meetings_skips_a_lone_robot_and_keeps_the_later_group():
    from bullet_search.coordination.leader import elect_leader
    from bullet_search.coordination.meetings import group_meetings

    # robot 4 stands alone first; 6-7-8 form a chain 1 m apart (range 1.2 m): 7 is the centre
    pos = np.array([[0.0, 0.0], [10.0, 0.0], [11.0, 0.0], [12.0, 0.0]])
    (meeting,) = group_meetings(17, [4, 6, 7, 8], pos, 1.2)
    assert meeting.step == 17 and meeting.members == (6, 7, 8)
    chain = np.array([[0, 1, 0], [1, 0, 1], [0, 1, 0]], dtype=bool)
    np.testing.assert_array_equal(meeting.adjacency, chain)
    assert meeting.leader == 7 == elect_leader((6, 7, 8), chain)
    assert group_meetings(3, [1], pos[:1], 1.2) == []


def test_positions_must_have_two_columns():
    from bullet_search.coordination.meetings import proximity_graph

    with pytest.raises(ValueError, match=r"\(N, 2\) array of metres, got shape \(2, 3\)"):
        proximity_graph(np.zeros((2, 3)), 1.0)
