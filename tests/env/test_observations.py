"""Observations, actions and rewards on known geometry (grid backend: exact kinematics)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bullet_search.env import StrategyPolicy, parallel_env
from bullet_search.env.crops import PooledMap, window
from bullet_search.env.spaces import arc_displacement
from bullet_search.errors import InputError
from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.world.model import StartArea, World

from .helpers import small_world


def open_world(start=(6.0, 4.0)) -> World:
    return World("open12", 12.0, 8.0, 0.05, StartArea(start, (1.0, 1.0)))


def test_window_fills_outside_the_grid() -> None:
    cells = np.arange(25, dtype=np.int16).reshape(5, 5)
    out = window(cells, -2, -2, 4, 4, -1)  # rows -2..1, cols -2..1
    expected = np.full((4, 4), -1)
    expected[2:, 2:] = [[0, 1], [5, 6]]
    assert np.array_equal(out, expected)
    assert np.array_equal(window(cells, 0, 0, 5, 5, -1), cells)


def test_pooled_pixels_are_occupied_over_unknown_over_free() -> None:
    cells = np.full((4, 6), FREE, dtype=np.uint8)  # 6 columns: the third pixel column is half out
    cells[0, 1] = UNKNOWN  # pixel (0, 0): free + unknown
    cells[1, 2] = UNKNOWN  # pixel (0, 1): unknown + occupied
    cells[0, 3] = OCCUPIED
    pooled = PooledMap(cells.shape, scale=2, reach_cells=1)
    pooled.rebuild(cells)
    crop = pooled.crop(2, 2, 4)  # 4 x 4 pixels centred on pixel (1, 1): starts at pixel (-1, -1)
    assert crop[1:3, 1:4].tolist() == [[UNKNOWN, OCCUPIED, FREE], [FREE, FREE, FREE]]
    assert np.all(crop[0] == OCCUPIED) and np.all(crop[:, 0] == OCCUPIED)  # outside the world
    cells[3, 5] = UNKNOWN
    pooled.refresh_near(cells, 3, 5)
    assert pooled.crop(2, 2, 4)[2, 3] == UNKNOWN


def test_arc_displacement_is_the_unicycle() -> None:
    assert np.allclose(arc_displacement(0.0, 1.0, 0.0, 2.0), [2.0, 0.0])
    # a quarter circle of radius 1 turning left from heading east ends at (1, 1)
    assert np.allclose(arc_displacement(0.0, 1.0, 1.0, math.pi / 2), [1.0, 1.0])


def test_map_observation_is_the_robot_own_sensed_disk() -> None:
    env = parallel_env(
        world=open_world(), robots=1, backend="grid", steps=5, crop_cells=45, crop_scale=1
    )
    obs, _ = env.reset(seed=0)
    crop = obs["robot_0"]["map"][0]
    d = np.arange(45) - 22
    inside = (d[:, None] ** 2 + d[None, :] ** 2) <= 20**2  # the grid's sensing disk, r = 20
    assert crop.shape == (45, 45)
    assert np.all(crop[inside] == FREE)  # an open world: the whole disk is free
    assert np.all(crop[~inside] == UNKNOWN)
    robot = env.simulation.robots[0]
    row, col = robot.map.cell_of(robot.pose[:2])
    assert np.array_equal(crop, robot.map.cells[row - 22 : row + 23, col - 22 : col + 23])


def test_outside_the_world_is_occupied_in_the_crop() -> None:
    env = parallel_env(
        world=open_world(start=(0.6, 0.6)),
        robots=1,
        backend="grid",
        steps=5,
        crop_cells=64,
        crop_scale=1,
    )
    obs, _ = env.reset(seed=0)
    robot = env.simulation.robots[0]
    row, col = robot.map.cell_of(robot.pose[:2])
    crop = obs["robot_0"]["map"][0]
    assert np.all(crop[: 32 - row, :] == OCCUPIED)  # rows below y = 0
    assert np.all(crop[:, : 32 - col] == OCCUPIED)  # columns left of x = 0
    assert np.all(crop[32 - row :, 32 - col :] != OCCUPIED)  # the world itself is open


def test_heading_stay_and_velocity_actions_move_by_the_grid_kinematics() -> None:
    env = parallel_env(world=open_world(), robots=1, backend="grid", steps=10, meetings=False)
    env.reset(seed=0)
    p0 = env.simulation.robots[0].pose.copy()
    env.step({"robot_0": 2})  # heading 2 of 8: north
    p1 = env.simulation.robots[0].pose.copy()
    assert np.allclose(p1[:2] - p0[:2], [0.0, 0.05])  # γ = 1 cell of 5 cm per step
    env.step({"robot_0": 8})  # the last action: stay
    assert np.array_equal(env.simulation.robots[0].pose, p1)
    venv = parallel_env(
        world=open_world(),
        robots=1,
        backend="grid",
        steps=10,
        meetings=False,
        action_mode="velocity",
    )
    venv.reset(seed=0)
    q0 = venv.simulation.robots[0].pose.copy()
    venv.step({"robot_0": np.array([0.5, 0.0], dtype=np.float32)})
    q1 = venv.simulation.robots[0].pose
    step = 0.05 * np.array([math.cos(q0[2]), math.sin(q0[2])])
    assert np.allclose(q1[:2] - q0[:2], step)


def test_time_left_and_meetings_in_the_observation() -> None:
    env = parallel_env(world=small_world(), robots=3, backend="grid", steps=30)
    obs, _ = env.reset(seed=0)
    tau = env.tau
    assert obs["robot_0"]["steps_left"][0] == 30 and obs["robot_0"]["time_left"][0] == 1.0
    assert not obs["robot_0"]["meeting"].any()
    assert obs["robot_0"]["neighbours"].tolist() == [0, 1, 1]  # they start within range
    obs, *_ = env.step({a: 0 for a in env.agents})
    # all three start together: they meet at step 1 and stand for ΔT = 10 steps
    assert env.simulation.coordinator.meetings[0][0].members == (0, 1, 2)
    assert obs["robot_1"]["meeting"].tolist() == [1, 0, 1]
    assert obs["robot_1"]["meeting_steps_left"][0] == 10
    assert obs["robot_1"]["steps_left"][0] == 29
    assert obs["robot_1"]["time_left"][0] == np.float32((tau - 1) / tau)
    frozen = env.simulation.robots[1].pose.copy()
    obs, *_ = env.step({a: 0 for a in env.agents})  # ignored: the robots are meeting
    assert np.array_equal(env.simulation.robots[1].pose, frozen)
    assert obs["robot_1"]["meeting_steps_left"][0] == 9


@pytest.mark.parametrize("penalty", [0.0, 0.5])
def test_rewards_are_coverage_increments_minus_the_overlap_penalty(penalty: float) -> None:
    env = parallel_env(
        world=small_world(),
        robots=3,
        backend="grid",
        steps=60,
        seed=4,
        overlap_penalty=penalty,
        meetings=False,
    )
    for a in env.possible_agents:
        env.action_space(a).seed(1)
    obs, infos0 = env.reset()
    total = dict.fromkeys(env.possible_agents, 0.0)
    while env.agents:
        obs, rew, term, trunc, infos = env.step(
            {a: env.action_space(a).sample() for a in env.agents}
        )
        for a, r in rew.items():
            total[a] += r
    assert all(trunc.values()) and not any(term.values())  # stopped by the cap, before τ
    result = env.result().to_dict()
    overlap_seen = 0
    for i, a in enumerate(env.possible_agents):
        d_cov = infos[a]["coverage_cells"] - infos0[a]["coverage_cells"]
        d_sensed = infos[a]["sensed_cells"] - infos0[a]["sensed_cells"]
        overlap_seen += d_sensed - d_cov
        assert total[a] == pytest.approx(d_cov - penalty * (d_sensed - d_cov))
        info = {k: v for k, v in infos[a].items() if k not in ("step", "action_mask")}
        assert info == result["robots"][i]  # infos carry the robots' result.json entries
    assert overlap_seen > 0  # the robots started together: they sensed each other's cells
    assert result["meetings"] == [] and result["team"]["interrupted_mean_pct"] == 0.0


def test_terminations_at_tau() -> None:
    env = parallel_env(world=small_world(), robots=3, backend="grid", k=0.02, meetings=False)
    env.reset(seed=0)
    steps = 0
    while env.agents:
        _, _, term, trunc, _ = env.step({a: 8 for a in env.agents})
        steps += 1
    assert steps == env.tau and all(term.values()) and not any(trunc.values())


def test_bad_options_and_actions_are_named() -> None:
    with pytest.raises(InputError, match="did you mean 'crop_cells'"):
        parallel_env(world=small_world(), crop_cell=3)
    with pytest.raises(InputError, match="action_mode"):
        parallel_env(world=small_world(), action_mode="joystick")
    with pytest.raises(InputError, match="registered strategy"):
        parallel_env(world=small_world(), policy_name="ars")
    with pytest.raises(InputError, match="meetings=False"):
        parallel_env(world=small_world(), strategy="ars", meetings=False)
    with pytest.raises(InputError, match="unknown strategy"):
        parallel_env(world=small_world(), strategy="arz")
    with pytest.raises(InputError, match="--robots"):
        parallel_env(world=small_world(), robots=0)
    env = parallel_env(world=small_world(), backend="grid", steps=5)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="0..8"):
        env.step({a: 9 for a in env.agents})
    with pytest.raises(ValueError, match="robot_2 got no action"):
        env.step({"robot_0": 1, "robot_1": 1})


@pytest.mark.parametrize(("backend", "steps"), [("grid", 173), ("bullet", 60)])
def test_incremental_map_crops_equal_a_full_rebuild_every_step(backend: str, steps: int) -> None:
    """Sensing changes a map only within reach of the robot; meetings rebuild the whole crop."""
    env = parallel_env(
        world=small_world(),
        robots=3,
        backend=backend,
        steps=steps,
        seed=3,
        strategy="ars",
        crop_cells=40,
        crop_scale=3,
    )
    policy = StrategyPolicy(env)
    obs, _ = env.reset()
    checked = 0
    while True:
        for agent, i in env.agent_index.items():
            robot = env.simulation.robots[i]
            fresh = PooledMap(robot.map.shape, 3, reach_cells=0)
            fresh.rebuild(robot.map.cells)
            row, col = robot.map.cell_of(robot.pose[:2])
            assert np.array_equal(obs[agent]["map"][0], fresh.crop(row, col, 40)), (agent, checked)
        checked += 1
        if not env.agents:
            break
        obs, *_ = env.step(policy(obs))
    assert checked == steps + 1 and len(env.simulation.coordinator.meetings) >= 1
    env.close()


def test_bullet_robots_drive_where_the_actions_point() -> None:
    world = open_world()
    env = parallel_env(world=world, robots=1, backend="bullet", steps=30, meetings=False)
    env.reset(seed=0)
    start = env.simulation.robots[0].pose.copy()
    for _ in range(30):
        env.step({"robot_0": 0})  # east: the robot turns in place, then drives
    east = env.simulation.robots[0].pose
    assert east[0] - start[0] > 0.7 and abs(east[1] - start[1]) < 0.2  # measured 0.90, 0.09
    env.close()
    venv = parallel_env(
        world=world, robots=1, backend="bullet", steps=20, meetings=False, action_mode="velocity"
    )
    venv.reset(seed=0)
    start = venv.simulation.robots[0].pose.copy()
    for _ in range(20):
        venv.step({"robot_0": np.array([0.5, 0.0], dtype=np.float32)})  # straight ahead
    moved = venv.simulation.robots[0].pose[:2] - start[:2]
    heading = np.array([math.cos(start[2]), math.sin(start[2])])
    assert moved @ heading > 0.85  # 2 s at up to 0.5 m/s (measured 0.98)
    assert abs(moved[0] * heading[1] - moved[1] * heading[0]) < 0.1  # and not sideways
    venv.close()


def test_pose_observation_clips_and_wraps_into_its_space() -> None:
    from bullet_search.env.spaces import pose_observation

    assert pose_observation(np.array([1.0, 2.0, 0.5]), 4.0, 3.0).tolist() == pytest.approx(
        [1.0, 2.0, 0.5]
    )
    out = pose_observation(np.array([-0.01, 3.2, 3.5 * math.pi]), 4.0, 3.0)
    assert out.dtype == np.float32
    assert out.tolist() == pytest.approx([0.0, 3.0, -0.5 * math.pi], abs=1e-6)


def test_batched_refresh_equals_one_by_one_at_edges_and_corners() -> None:
    from bullet_search.env.crops import refresh_near_many

    rng = np.random.default_rng(0)
    shape = (101, 77)  # not multiples of the scale: partial blocks at the far edges
    where = [(0, 0), (100, 76), (50, 3), (2, 70), (60, 40)]
    cells = [rng.integers(0, 3, shape).astype(np.uint8) for _ in where]
    one = [PooledMap(shape, 4, 22) for _ in where]
    many = [PooledMap(shape, 4, 22) for _ in where]
    for m in one + many:
        m.rebuild(np.zeros(shape, dtype=np.uint8))
    for m, c, w in zip(one, cells, where, strict=True):
        m.refresh_near(c, *w)
    refresh_near_many(many, cells, where)
    for a, b, c in zip(one, many, cells, strict=True):
        assert np.array_equal(a.pooled, b.pooled)
        full = PooledMap(shape, 4, 22)
        full.rebuild(c)
        assert not np.array_equal(a.pooled, full.pooled)  # only the blocks near the robot
