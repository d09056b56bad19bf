"""What RL libraries take: Box observations, action masks, seeds, rewards, infos, state()."""

from __future__ import annotations

import copy
import math
import pickle

import numpy as np
import pytest

from bullet_search.env import StepCounts, parallel_env
from bullet_search.env.flat import MAP_LEVELS
from bullet_search.errors import InputError
from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.world.model import StartArea, World

from .helpers import small_world


def make(**kw):
    kw.setdefault("steps", 30)
    return parallel_env(world=small_world(), robots=3, backend="grid", seed=4, **kw)


def random_episode(env, seed: int = 0):
    for i, a in enumerate(env.possible_agents):
        env.action_space(a).seed(seed + i)
    trace = [env.reset(seed=seed)]
    while env.agents:
        trace.append(env.step({a: env.action_space(a).sample() for a in env.agents}))
    return trace


# --- flat and image observations -----------------------------------------------------------
def test_flat_observation_is_the_dict_scaled_to_0_255() -> None:
    flat, plain = make(observation="flat", covered_channel=True), make(covered_channel=True)
    f_trace, d_trace = random_episode(flat, 2), random_episode(plain, 2)
    space = flat.observation_space("robot_0")
    assert space.shape == (2 * 64 * 64 + 6 + 2 * 3,) and space.dtype == np.float32
    w, h = flat.world.width_m, flat.world.height_m
    for f_step, d_step in zip(f_trace, d_trace, strict=True):
        for agent in flat.possible_agents:
            f, d = f_step[0][agent], d_step[0][agent]
            assert space.contains(f)
            maps = f[: 2 * 64 * 64].reshape(2, 64, 64)
            assert np.array_equal(maps[0], MAP_LEVELS[d["map"][0]])  # unknown 0, free 128, occ 255
            assert np.array_equal(maps[1], 255 * d["map"][1].astype(int))
            x, y, yaw = d["pose"].astype(np.float64)
            rest = f[2 * 64 * 64 :]
            expected = [x / w * 255, y / h * 255, (yaw + math.pi) / (2 * math.pi) * 255]
            expected += [d["steps_left"][0] / 30 * 255, d["time_left"][0] * 255]
            expected += [255 * int(m) for m in d["meeting"]]
            expected += [d["meeting_steps_left"][0] / 10 * 255]
            expected += [255 * int(m) for m in d["neighbours"]]
            assert rest == pytest.approx(expected, rel=1e-5, abs=1e-3)
    assert isinstance(f_trace[0][0]["robot_0"], np.ndarray)
    assert "action_mask" in f_trace[0][1]["robot_0"]  # the mask is in the infos instead


def test_image_observation_is_channels_last_uint8() -> None:
    image, plain = make(observation="image", crop_cells=40), make(crop_cells=40)
    i_trace, d_trace = random_episode(image, 1), random_episode(plain, 1)
    space = image.observation_space("robot_1")
    assert space.shape == (40, 40, 2) and space.dtype == np.uint8
    for i_step, d_step in zip(i_trace, d_trace, strict=True):
        got, want = i_step[0]["robot_1"], d_step[0]["robot_1"]
        assert space.contains(got)
        assert np.array_equal(got[..., 0], MAP_LEVELS[want["map"][0]])
        assert np.all(got[..., 1] == round(255 * float(want["time_left"][0])))
    sb3 = pytest.importorskip("stable_baselines3", reason="the [rl] extra is not installed")
    from stable_baselines3.common.preprocessing import is_image_space

    assert sb3 is not None and is_image_space(space)  # SB3's CnnPolicy takes it as an image


def test_supersuit_observation_wrappers_take_the_flat_box() -> None:
    ss = pytest.importorskip("supersuit", reason="supersuit (the [rl] extra) is not installed")
    from pettingzoo.test import parallel_api_test

    def flat():
        return make(observation="flat", crop_cells=16, crop_scale=4, steps=12)

    n = 16 * 16 + 6 + 6
    wrapped = {
        "flatten": ss.flatten_v0(flat()),
        "dtype": ss.dtype_v0(flat(), np.float64),
        "normalize": ss.normalize_obs_v0(ss.dtype_v0(flat(), np.float32)),
        "frame_stack": ss.frame_stack_v1(flat(), 3),
        "agent_indicator": ss.agent_indicator_v0(flat()),
        "black_death": ss.black_death_v3(flat()),
    }
    shapes = {"frame_stack": (3 * n,), "agent_indicator": (n + 3,)}
    for name, env in wrapped.items():
        space = env.observation_space("robot_2")
        assert space.shape == shapes.get(name, (n,)), name
        obs, _ = env.reset(seed=0)
        first = obs["robot_2"]
        assert space.contains(first), name
        if name == "normalize":
            assert first.min() >= 0 and first.max() <= 1 and first.max() == 1.0
        if name == "dtype":
            assert first.dtype == np.float64
        if name == "agent_indicator":
            assert first[-3:].tolist() == [0, 0, 255]
        if name == "frame_stack":  # zeros, then the first observation, at the end
            assert np.all(first[: 2 * n] == 0) and first[2 * n :].max() == 255
        for _ in range(3):
            obs, *_ = env.step({a: 0 for a in env.agents})
            assert space.contains(obs["robot_2"]), name
        if name != "black_death":  # black_death_v3 3.11 ends an episode only when terminated
            parallel_api_test(env, num_cycles=20)  # *and* truncated: see docs/env.md


# --- vectorised copies -----------------------------------------------------------------------
def test_copies_draw_their_own_seeds() -> None:
    env = make(steps=3)
    copies = [copy.deepcopy(env) for _ in range(3)]
    firsts = [c.reset()[0]["robot_0"]["pose"] for c in copies]
    assert len({tuple(p.tolist()) for p in firsts}) == 3  # three different start poses
    env.reset()
    assert env.simulation.config.seed == 4  # the original keeps its documented seeds
    again = copy.deepcopy(make(steps=3))
    assert np.array_equal(again.reset()[0]["robot_0"]["pose"], firsts[0])  # reproducible
    seeds = [c.simulation.config.seed for c in copies]
    for c in copies:
        c.reset()
    assert len({c.simulation.config.seed for c in copies} | set(seeds)) == 6
    copies[0].reset(seed=9)
    assert copies[0].simulation.config.seed == 9


def test_standard_pickle_copies_work_and_diverge() -> None:
    """multiprocessing pickles with the standard pickle: the policy strategy class too."""
    env = make(steps=3, meetings=False, policy_name="pg")
    copies = [pickle.loads(pickle.dumps(env)) for _ in range(2)]
    starts = [c.reset()[0]["robot_0"]["pose"].tolist() for c in copies]
    assert starts[0] != starts[1]
    assert copies[0].simulation.strategy.name == "pg"
    assert type(copies[0].simulation.strategy).__name__ == "SoloPolicyStrategy_pg"


def test_concat_vec_env_copies_diverge_through_auto_resets() -> None:
    ss = pytest.importorskip("supersuit", reason="supersuit (the [rl] extra) is not installed")

    def vec():
        env = make(observation="flat", crop_cells=8, crop_scale=8, steps=4)
        return ss.concat_vec_envs_v1(ss.pettingzoo_env_to_vec_env_v1(env), 3, num_cpus=0)

    def starts(v):
        return [e.par_env.simulation.robots[0].pose.copy() for e in v.vec_envs]

    a, b = vec(), vec()
    obs_a, _ = a.reset()
    obs_b, _ = b.reset()
    assert np.array_equal(obs_a, obs_b)  # the same vectorised run from the same seed
    first = starts(a)
    assert len({tuple(p.tolist()) for p in first}) == 3
    for _ in range(4):  # the episodes end: every copy auto-resets
        a.step(np.full(9, 8))
    second = starts(a)
    assert len({tuple(p.tolist()) for p in first + second}) == 6


# --- action masks, seeds and actions that are refused ----------------------------------------
def test_action_mask_is_stay_only_while_meeting() -> None:
    env = make()
    obs, infos = env.reset(seed=0)
    assert obs["robot_0"]["action_mask"].tolist() == [1] * 9
    assert np.array_equal(infos["robot_0"]["action_mask"], obs["robot_0"]["action_mask"])
    obs, _, _, _, infos = env.step({a: 0 for a in env.agents})  # all three meet at step 1
    for agent in env.possible_agents:
        assert obs[agent]["action_mask"].tolist() == [0] * 8 + [1]
        assert infos[agent]["action_mask"].tolist() == [0] * 8 + [1]
        assert env.action_space(agent).sample(obs[agent]["action_mask"]) == 8
    for _ in range(10):  # ΔT = 10 steps later they are free again
        obs, *_ = env.step({a: 8 for a in env.agents})
    assert obs["robot_0"]["action_mask"].tolist() == [1] * 9
    assert "action_mask" not in make(action_mode="velocity").reset()[0]["robot_0"]
    assert "action_mask" not in make(action_mask=False).reset()[1]["robot_0"]


@pytest.mark.parametrize("bad", [3.7, "7", 2**70, True, -1, 2.0])
def test_bad_reset_seeds_are_refused_and_later_resets_work(bad) -> None:
    env = make(steps=3)
    env.reset(seed=2)
    with pytest.raises(InputError, match=r"reset\(seed=\.\.\.\) must be"):
        env.reset(seed=bad)
    assert env.simulation.config.seed == 2  # untouched
    env.reset()
    assert env.simulation.config.seed == 3
    env.reset(seed=np.int64(11))
    assert env.simulation.config.seed == 11


def test_discrete_actions_must_be_whole_numbers() -> None:
    env = parallel_env(world=open_world(), robots=1, steps=5, meetings=False)
    env.reset(seed=0)
    for bad in (1.5, "1", np.array([1, 2]), float("nan")):
        with pytest.raises(ValueError, match="heading action must be an integer"):
            env.step({"robot_0": bad})
    p0 = env.simulation.robots[0].pose.copy()
    env.step({"robot_0": np.float32(2.0)})  # a whole number: heading 2, north
    assert np.allclose(env.simulation.robots[0].pose[:2] - p0[:2], [0.0, 0.05])


# --- rewards and infos ------------------------------------------------------------------------
def open_world() -> World:
    return World("open12", 12.0, 8.0, 0.05, StartArea((6.0, 4.0), (1.0, 1.0)))


def test_team_weight_step_cost_and_overlap_penalty() -> None:
    kw = {"team_weight": 0.25, "step_cost": 0.5, "overlap_penalty": 0.2, "meetings": False}
    env = make(**kw)
    trace = random_episode(env, 3)
    overlap_seen = 0
    for prev, now in zip(trace, trace[1:], strict=False):
        infos0, (_, rewards, _, _, infos) = prev[-1], now
        gained = {a: infos[a]["coverage_cells"] - infos0[a]["coverage_cells"] for a in rewards}
        sensed = {a: infos[a]["sensed_cells"] - infos0[a]["sensed_cells"] for a in rewards}
        team = sum(gained.values())
        for a, r in rewards.items():
            overlap = sensed[a] - gained[a]
            overlap_seen += overlap
            assert r == pytest.approx(0.75 * gained[a] + 0.25 * team - 0.2 * overlap - 0.5)
    assert overlap_seen > 0


def test_reward_fn_gets_the_step_counts() -> None:
    seen: list[StepCounts] = []

    def reward(counts: StepCounts) -> np.ndarray:
        seen.append(counts)
        return counts.team_coverage_cells - 100.0 * counts.moved_m - counts.interrupted

    env = make(reward_fn=reward, steps=40)
    trace = random_episode(env, 5)
    result = env.result().to_dict()
    assert len(seen) == 40 and seen[-1].step == 40 and seen[-1].steps_total == 40
    total = {a: sum(step[1][a] for step in trace[1:]) for a in env.possible_agents}
    for i, a in enumerate(env.possible_agents):
        robot = result["robots"][i]
        cov0 = trace[0][1][a]["coverage_cells"]
        assert sum(int(c.coverage_cells[i]) for c in seen) == robot["coverage_cells"] - cov0
        assert sum(float(c.moved_m[i]) for c in seen) == pytest.approx(robot["distance_m"])
        assert sum(bool(c.interrupted[i]) for c in seen) == robot["interrupted_steps"] > 0
        team = sum(c.team_coverage_cells for c in seen)
        expected = team - 100.0 * robot["distance_m"] - robot["interrupted_steps"]
        assert total[a] == pytest.approx(expected)
    bad = make(reward_fn=lambda counts: [1.0, 2.0])
    bad.reset(seed=0)
    with pytest.raises(ValueError, match="reward_fn must return 3 finite numbers"):
        bad.step({a: 0 for a in bad.agents})
    with pytest.raises(InputError, match="reward_fn must be callable"):
        make(reward_fn=3)
    with pytest.raises(InputError, match="team_weight must be a number in"):
        make(team_weight=1.5)


def test_infos_at_the_end_only() -> None:
    every, end = make(steps=8), make(steps=8, infos="end")
    t_every, t_end = random_episode(every, 1), random_episode(end, 1)
    for s_every, s_end in zip(t_every[:-1], t_end[:-1], strict=True):
        for a in end.possible_agents:
            assert set(s_end[-1][a]) == {"action_mask"}
            assert np.array_equal(s_end[-1][a]["action_mask"], s_every[-1][a]["action_mask"])
    last_every, last_end = t_every[-1][-1], t_end[-1][-1]
    for i, a in enumerate(end.possible_agents):
        assert {k: v for k, v in last_end[a].items() if k != "action_mask"} == {
            **end.result().to_dict()["robots"][i],
            "step": 8,
        }
        assert last_end[a]["coverage_cells"] == last_every[a]["coverage_cells"]


# --- state() ----------------------------------------------------------------------------------
def test_state_is_the_fused_truth_map_poses_and_time_left() -> None:
    env = make(steps=25, state_cells=32)
    trace = random_episode(env, 0)
    sim = env.simulation
    state = env.state()
    assert env.state_space.contains(state) and state.shape == (32 * 32 + 9 + 1,)
    rows, cols = sim.truth_occupied.shape  # 160 x 240 cells: 8 cells a pixel, 20 x 30 pixels
    scale = 8
    explored = sim.tracker.first_any >= 0
    pixels = np.full((32, 32), 255)
    for r in range(math.ceil(rows / scale)):
        for c in range(math.ceil(cols / scale)):
            block = (slice(r * scale, (r + 1) * scale), slice(c * scale, (c + 1) * scale))
            occ, seen = sim.truth_occupied[block], explored[block]
            if (occ & seen).any() or occ.shape != (scale, scale):
                pixels[r, c] = 255  # a sensed obstacle, or beyond the world's edge
            elif not seen.all():
                pixels[r, c] = 0
            else:
                pixels[r, c] = 128
    assert np.array_equal(state[: 32 * 32].reshape(32, 32), pixels)
    assert {0, 128, 255} <= set(np.unique(pixels).tolist())
    poses = np.stack([r.pose for r in sim.robots])
    assert state[32 * 32 : -1] == pytest.approx(poses.reshape(-1), abs=1e-5)
    assert state[-1] == pytest.approx((env.tau - 25) / env.tau)
    assert len(trace) == 26
    assert (FREE, UNKNOWN, OCCUPIED) == (1, 0, 2)
