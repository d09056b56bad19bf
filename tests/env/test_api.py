"""PettingZoo's own API, seed, max_cycles and state tests on both backends (its render_test:
test_render.py), the AEC conversion, spaces, seeds."""

from __future__ import annotations

import functools
import types

import numpy as np
import pytest
from gymnasium.utils.env_checker import data_equivalence
from pettingzoo.test import (
    api_test,
    max_cycles_test,
    parallel_api_test,
    parallel_seed_test,
    seed_test,
    state_test,
)
from pettingzoo.utils.conversions import parallel_to_aec_wrapper
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

import bullet_search.env as env_module
from bullet_search.env import aec_env, parallel_env
from bullet_search.errors import InputError

from .helpers import small_world

BACKENDS = ["grid", "bullet"]
STEPS = {"grid": 40, "bullet": 25}


def make(backend: str, **kw):
    kw.setdefault("steps", STEPS[backend])
    return parallel_env(world=small_world(), robots=3, backend=backend, seed=5, **kw)


@pytest.mark.parametrize("backend", BACKENDS)
def test_parallel_api_test_passes(backend: str) -> None:
    env = make(backend)
    try:
        parallel_api_test(env, num_cycles=1000)
        assert env.agents == []  # the episode ended (at the step cap) within the cycles
    finally:
        env.close()


@pytest.mark.parametrize("backend", BACKENDS)
def test_parallel_seed_test_passes(backend: str) -> None:
    parallel_seed_test(lambda: make(backend), num_cycles=500)


@pytest.mark.parametrize("backend", BACKENDS)
def test_aec_env_passes_api_and_seed_tests(backend: str) -> None:
    env = env_module.env(world=small_world(), robots=3, backend=backend, seed=1, steps=15)
    api_test(env, num_cycles=100)
    env.close()
    seed_test(
        lambda: env_module.env(world=small_world(), backend=backend, steps=15), num_cycles=100
    )


@pytest.mark.parametrize("backend", BACKENDS)
def test_max_cycles_test_passes(backend: str) -> None:
    """The module conventions: ``env``, ``parallel_env`` taking ``max_cycles``."""
    module = types.SimpleNamespace(
        env=functools.partial(env_module.env, world=small_world(), backend=backend),
        parallel_env=functools.partial(
            env_module.parallel_env, world=small_world(), backend=backend
        ),
    )
    max_cycles_test(module)
    par = parallel_env(world=small_world(), backend="grid", max_cycles=7)
    assert par.steps_total == 7 and par.config.steps == 7
    with pytest.raises(InputError, match="max_cycles=7 and steps=8 disagree"):
        parallel_env(world=small_world(), backend="grid", max_cycles=7, steps=8)


def test_the_package_is_a_pettingzoo_module() -> None:
    """``env`` is order-enforced AEC, ``raw_env`` the bare AEC, ``aec_env`` an alias of env."""
    kw = {"world": small_world(), "backend": "grid", "steps": 5}
    assert isinstance(env_module.env(**kw), OrderEnforcingWrapper)
    raw = env_module.raw_env(**kw)
    assert isinstance(raw, parallel_to_aec_wrapper) and not isinstance(raw, OrderEnforcingWrapper)
    assert aec_env is env_module.env
    assert parallel_env(**kw).metadata["render_modes"] == ["human", "rgb_array"]


@pytest.mark.parametrize("backend", BACKENDS)
def test_state_test_passes(backend: str) -> None:
    aec = env_module.env(world=small_world(), backend=backend, seed=2, steps=12)
    state_test(aec, make(backend, steps=12), num_cycles=10)


@pytest.mark.parametrize(
    ("backend", "kw"),
    [
        ("grid", {}),
        ("grid", {"action_mode": "velocity", "covered_channel": True, "crop_scale": 1}),
        ("grid", {"meetings": False, "crop_cells": 33, "crop_scale": 3}),
        ("bullet", {"action_mode": "velocity", "covered_channel": True}),
    ],
)
def test_spaces_contain_every_observation(backend: str, kw: dict) -> None:
    env = make(backend, **kw)
    try:
        for agent in env.possible_agents:
            env.action_space(agent).seed(3)
        obs, _ = env.reset(seed=2)
        seen_meeting = False
        while True:
            for agent in env.possible_agents:
                space = env.observation_space(agent)
                assert space.contains(obs[agent]), (agent, env.simulation.step_index)
                assert set(obs[agent]) == set(space.spaces)
                seen_meeting |= bool(obs[agent]["meeting"].any())
            if not env.agents:
                break
            actions = {a: env.action_space(a).sample() for a in env.agents}
            obs, *_ = env.step(actions)
        # robots start together: with meetings on, the first meeting shows in the observation
        assert seen_meeting == kw.get("meetings", True)
    finally:
        env.close()


def _episode(env, seed: int, action_seed: int) -> list:
    obs, infos = env.reset(seed=seed)
    for i, agent in enumerate(env.possible_agents):
        env.action_space(agent).seed(action_seed + i)
    trace = [(obs, infos)]
    while env.agents:
        trace.append(env.step({a: env.action_space(a).sample() for a in env.agents}))
    return trace


def test_same_seed_same_episode_other_seed_other_episode() -> None:
    a, b = make("grid"), make("grid")
    first, again = _episode(a, 7, 0), _episode(b, 7, 0)
    assert data_equivalence(first, again)
    other = _episode(b, 8, 0)
    start = [o["pose"] for o in first[0][0].values()]
    start_other = [o["pose"] for o in other[0][0].values()]
    assert not np.array_equal(
        np.stack(start), np.stack(start_other)
    )  # start poses come from the seed


def test_reset_without_seed_steps_through_seeds() -> None:
    env = make("grid", steps=3)
    env.reset()
    assert env.simulation.config.seed == 5  # the constructor's seed first
    env.reset()
    assert env.simulation.config.seed == 6
    env.reset(seed=40)
    env.reset()
    assert env.simulation.config.seed == 41
