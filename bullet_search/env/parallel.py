"""``parallel_env``: a PettingZoo ParallelEnv that drives the simulator's own ``Simulation``.

One ``env.step(actions)`` is one control step of the same tick loop as ``bullet-search run``
(decide with the supplied actions, drive, sense, update, coordinate): the actions enter the
decide phase through ``Simulation.step(external)``, everything after it is unchanged, so the
maps, meetings, coverage and metrics are the CLI's. Spaces: ``bullet_search.env.spaces``;
reward, episodes and the StrategyPolicy equivalence: docs/env.md.
"""

from __future__ import annotations

import copy
import time
from pathlib import Path
from typing import Any

import numpy as np
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec, parallel_to_aec_wrapper

from bullet_search.backends import make_backend
from bullet_search.backends.base import WindowBackend
from bullet_search.config import RunConfig, did_you_mean
from bullet_search.env.episode import (
    EpisodeClock,
    EpisodeVideo,
    episode_result,
    record_episode,
    write_episode,
)
from bullet_search.env.flat import FlatView, image_space, to_images
from bullet_search.env.global_state import state_space, state_vector
from bullet_search.env.observe import Observer
from bullet_search.env.options import EnvOptions, split_options
from bullet_search.env.policy_strategy import PolicyStrategy, policy_strategy_class
from bullet_search.env.render_modes import RENDER_MODES, EpisodeRenderer
from bullet_search.env.rewards import StepRewards
from bullet_search.env.seeding import SeedStream, check_seed
from bullet_search.env.spaces import ActionConverter, action_space, observation_space
from bullet_search.errors import InputError
from bullet_search.simulation.loop import Simulation
from bullet_search.simulation.prepare import CheckedRun, check_run
from bullet_search.simulation.result import Result
from bullet_search.strategies.base import RobotView
from bullet_search.strategies.registry import default_registry
from bullet_search.world.model import World


class SearchParallelEnv(ParallelEnv):
    """N searching robots ("robot_0".."robot_{N-1}") acting simultaneously each control step."""

    metadata = {
        "name": "bullet_search_v0",
        "render_modes": RENDER_MODES,
        "render_fps": 10,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        checked: CheckedRun,
        options: EnvOptions,
        video: Path | None = None,
        render_mode: str | None = None,
    ) -> None:
        self.checked = checked  # every episode is this run with its own seed
        self.world = world = checked.world
        self.config = config = checked.config
        self.options = options
        self.registry = checked.registry
        self.video_path = video
        self.render_mode = render_mode
        n = config.robots
        self.possible_agents = [f"robot_{i}" for i in range(n)]
        self.agent_index = {a: i for i, a in enumerate(self.possible_agents)}
        self.agents: list[str] = []
        self.tau = checked.tau
        self.steps_total = self.tau if config.steps is None else min(config.steps, self.tau)
        max_speed = config.motion_scale * world.cell_m / config.dt_s
        masked = options.action_mask and options.action_mode == "heading"
        self.n_actions = options.n_headings + 1 if masked else None
        dict_space = observation_space(
            world.width_m,
            world.height_m,
            n,
            self.steps_total,
            config.meeting_steps,
            options.crop_cells,
            options.covered_channel,
            self.n_actions if options.observation == "dict" else None,
        )
        self.dict_space = dict_space
        space: Any = dict_space
        self.flat: FlatView | None = None
        if options.observation == "flat":
            self.flat = FlatView(dict_space)
            space = self.flat.space
        elif options.observation == "image":
            space = image_space(dict_space)
        # one space object per agent: seeding one agent's space leaves the others' alone
        self.observation_spaces = {a: copy.deepcopy(space) for a in self.possible_agents}
        self.state_space = state_space(world.width_m, world.height_m, n, options.state_cells)
        self.action_spaces = {
            a: action_space(options.action_mode, options.n_headings, max_speed, config.max_turn_rps)
            for a in self.possible_agents
        }
        self.converter = ActionConverter(
            options.action_mode,
            options.n_headings,
            options.waypoint_m,
            options.velocity_horizon_s,
            world.width_m,
            world.height_m,
            margin_m=0.5 * world.cell_m,
        )
        gui = render_mode == "human"
        self.backend = make_backend(config.backend, gui=gui)
        self.renderer = EpisodeRenderer(
            render_mode, live_window=gui and isinstance(self.backend, WindowBackend)
        )
        self.simulation: Simulation | None = None
        self.seeds = SeedStream(config.seed)
        self.observer: Observer | None = None
        self.rewarder: StepRewards | None = None
        self.clock = EpisodeClock()
        self.video: EpisodeVideo | None = None

    # --- PettingZoo API ---------------------------------------------------------------------
    def observation_space(self, agent: str) -> Any:
        return self.observation_spaces[agent]

    def action_space(self, agent: str) -> Any:
        return self.action_spaces[agent]

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        """Start an episode: a fresh ``Simulation`` seeded with ``seed``.

        Without ``seed`` the first episode uses the constructor's seed and each later one the
        previous seed + 1 (so episodes differ but a run of resets is reproducible); a copy of
        the env draws its own seeds (``bullet_search.env.seeding``). A seed that is not an
        integer in 0..2**63 - 1 is an InputError, and the env stays as it was. ``options``
        is accepted for the API and ignored.
        """
        if seed is not None:
            episode_seed = self.seeds.explicit(check_seed(seed))
        else:
            episode_seed = self.seeds.next()
        if self.video is not None:
            self.video.finish(abort=True)
        checked = self.checked.with_seed(episode_seed)
        config = checked.config
        self.clock = EpisodeClock()
        self.simulation = checked.build(self.backend)
        sim = self.simulation
        self.observer = Observer(sim, self.options, self.agent_index, self.n_actions)
        self.rewarder = StepRewards(sim, self.options)
        self.agents = list(self.possible_agents)
        if self.video_path is not None:
            self.video = EpisodeVideo(self.video_path, self.world, config)
            self.video.observe(sim)
        self.renderer.start(sim, self.backend)
        infos = self.observer.infos(full=self.options.infos == "step")
        return self._observations(self.observer), infos

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        """One control step of the tick loop with these actions (see the module docstring)."""
        if not self.agents or self.simulation is None:
            raise RuntimeError("step() after the episode ended: call reset()")
        t0 = time.perf_counter()
        sim = self.simulation
        external = {}
        for agent, action in actions.items():
            if agent not in self.agent_index:
                raise ValueError(f"unknown agent {agent!r}; agents are {self.possible_agents}")
            i = self.agent_index[agent]
            external[i] = self.converter.convert(action, sim.robots[i].pose)
        sim.step(external)
        observer = self._observer()
        observer.after_step()
        assert self.rewarder is not None
        values = self.rewarder.step()
        rewards = {a: values[i] for a, i in self.agent_index.items()}
        done = sim.step_index >= sim.steps_total
        at_tau = done and sim.steps_total == sim.tau
        terminations = dict.fromkeys(self.agents, at_tau)
        truncations = dict.fromkeys(self.agents, done and not at_tau)
        observations = self._observations(observer)
        infos = observer.infos(full=done or self.options.infos == "step")
        if self.video is not None:
            self.video.observe(sim)
            if done:
                self.video.finish()
        self.renderer.after_step()
        self.clock.add_step(time.perf_counter() - t0)
        if done:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def render(self) -> np.ndarray | None:
        """``rgb_array``: the video's frame of the current step; ``human``: draw the window."""
        if self.simulation is None:
            raise RuntimeError("render() before reset()")
        return self.renderer.render()

    def state(self) -> np.ndarray:
        """The global state (``bullet_search.env.global_state``): team map, all poses, time left."""
        sim = self._sim()
        t = sim.step_index
        return state_vector(
            sim.tracker.first_any,
            sim.truth_occupied,
            [r.pose for r in sim.robots],
            self.world.width_m,
            self.world.height_m,
            (sim.tau - t) / sim.tau,
            self.options.state_cells,
        )

    def close(self) -> None:
        if self.video is not None:
            self.video.finish(abort=True)
        self.renderer.close()
        self.backend.close()

    def __getstate__(self) -> dict[str, Any]:
        """A copy (deepcopy, pickle) draws its own episode seeds (``env.seeding``)."""
        state = self.__dict__.copy()
        state["seeds"] = self.seeds.spawn()
        return state

    # --- the episode as a run ---------------------------------------------------------------
    def result(self) -> Result:
        """The episode so far as the ``Result`` behind result.json (same as ``run()``'s)."""
        return episode_result(self._sim(), self.world, self.clock)

    def write_run_folder(self, out: str | Path | None = None, plots: bool = True) -> Path:
        """Write the episode as a run folder (default: a new one under runs/); return it."""
        env_json = {"env_options": self.options.to_dict()}
        return write_episode(
            self.result(), self._sim(), self.world, env_json, Path(out) if out else None, plots
        )

    def record(self, db: str | Path) -> str:
        """Store the episode in a sweep database (``bullet-search report --db``); its hash."""
        return record_episode(self.result(), self._sim(), self.world, Path(db))

    # --- what a StrategyPolicy may see ------------------------------------------------------
    def robot_view(self, agent: str) -> RobotView | None:
        """The ``RobotView`` the tick loop would give ``agent``'s strategy agent; None if frozen."""
        sim = self._sim()
        robot = sim.robots[self.agent_index[agent]]
        if robot.frozen(sim.step_index):
            return None
        return RobotView(robot.robot_id, sim.step_index, robot.pose.copy(), robot.map)

    # --- internals --------------------------------------------------------------------------
    def _observations(self, observer: Observer) -> dict[str, Any]:
        if self.flat is not None:
            rows = self.flat.rows(observer.arrays())
            return {agent: rows[i] for agent, i in self.agent_index.items()}
        obs = observer.observations()
        if self.options.observation == "image":
            return to_images(obs)
        return obs

    def _sim(self) -> Simulation:
        if self.simulation is None:
            raise RuntimeError("reset() has not been called")
        return self.simulation

    def _observer(self) -> Observer:
        if self.observer is None:
            raise RuntimeError("reset() has not been called")
        return self.observer


def parallel_env(
    world: str | Path | World = "world2",
    robots: int = 3,
    backend: str = "grid",
    k: float = 0.6,
    seed: int = 0,
    video: str | Path | None = None,
    render_mode: str | None = None,
    max_cycles: int | None = None,
    **options: Any,
) -> SearchParallelEnv:
    """A PettingZoo ParallelEnv over a world (a name, a YAML path or a ``World``).

    ``options``: the ``EnvOptions`` fields (action_mode, crop_cells, strategy, ...) and any
    ``RunConfig`` field (steps, sensing_range_cells, meeting_steps, strategy_params, ...).
    ``video``: write each episode's video there (.mp4/.webm, as ``bullet-search run --video``).
    ``render_mode``: None, "rgb_array" or "human" (``bullet_search.env.render_modes``).
    ``max_cycles``: PettingZoo's name for ``steps`` (the episode ends after that many steps,
    or at τ if sooner). Bad values raise ``InputError`` before anything is built.
    """
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise InputError(
            f"render_mode must be None or one of {', '.join(RENDER_MODES)}, got {render_mode!r}"
            f"{did_you_mean(str(render_mode), RENDER_MODES)}"
        )
    if max_cycles is not None:
        if "steps" in options and options["steps"] != max_cycles:
            raise InputError(
                f"max_cycles={max_cycles!r} and steps={options['steps']!r} disagree: give one"
            )
        options["steps"] = max_cycles
    env_options, run_kw = split_options(options)
    registry = default_registry()
    if env_options.strategy is not None:
        registry.get(env_options.strategy)  # unknown strategy -> InputError
        strategy_name = env_options.strategy
    else:
        strategy_name = env_options.policy_name
        if strategy_name in registry.names() and not issubclass(
            registry.get(strategy_name), PolicyStrategy
        ):  # a PolicyStrategy registered for sweep/compare (docs/env.md) is fine
            raise InputError(
                f"policy_name '{strategy_name}' is a registered strategy; pass strategy="
                f"'{strategy_name}' to run it, or choose another policy_name"
            )
        registry.register(policy_strategy_class(strategy_name, env_options.meetings), replace=True)
    config = RunConfig(
        world=world.name if isinstance(world, World) else str(world),
        strategy=strategy_name,
        robots=robots,
        seed=seed,
        k=k,
        backend=backend,
        **run_kw,
    )
    # as `bullet-search run` (simulation.prepare): config.json holds the resolved world and its
    # sha256; the strategy's parameters, the start area, τ and the run's memory checked now
    checked = check_run(config, world if isinstance(world, World) else None, registry)
    video_path = None
    if video is not None:  # a bad file name or a missing encoder fails now, not at reset
        from bullet_search.render.video import DEFAULT_FPS, check_encoder, check_video_path

        video_path = check_video_path(Path(video))
        check_encoder(video_path.suffix.lower(), DEFAULT_FPS)
    return SearchParallelEnv(checked, env_options, video_path, render_mode)


def env(**kwargs: Any) -> Any:
    """PettingZoo's ``env()``: the AEC env (``parallel_to_aec``, order enforced)."""
    return parallel_to_aec(parallel_env(**kwargs))


def raw_env(**kwargs: Any) -> Any:
    """PettingZoo's ``raw_env()``: the AEC env without PettingZoo's order-enforcing wrapper."""
    return parallel_to_aec_wrapper(parallel_env(**kwargs))


aec_env = env  # the name docs/env.md used first
