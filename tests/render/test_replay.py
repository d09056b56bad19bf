"""render.replay: re-deriving when each cell was explored from a run folder's saved poses."""

from __future__ import annotations

import numpy as np
import pytest

from bullet_search.backends.base import BackendParams
from bullet_search.backends.grid import GridBackend
from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.metrics.coverage import CoverageTracker
from bullet_search.render.replay import (
    explored_steps,
    first_sensed,
    load_saved_run,
    replay_states,
)
from bullet_search.render.runfolder import write_run_folder
from bullet_search.simulation.run import run
from bullet_search.world.raster import rasterize_obstacles


def test_first_sensed_is_the_grid_backends_rule(tiny_world):
    """Replaying disk sensing reproduces GridBackend.sense + CoverageTracker cell for cell:
    same disk, same clipping, earliest step first and lowest robot id within a step."""
    truth = rasterize_obstacles(tiny_world)
    rng = np.random.default_rng(3)
    cell = tiny_world.cell_m
    T, N = 25, 3
    # cell centres (+ a little) so that no pose sits on a cell boundary
    cols = rng.integers(0, tiny_world.cols, (T, N))
    rows = rng.integers(0, tiny_world.rows, (T, N))
    poses = np.zeros((T, N, 3))
    poses[..., 0] = (cols + 0.5 + rng.uniform(-0.3, 0.3, (T, N))) * cell
    poses[..., 1] = (rows + 0.5 + rng.uniform(-0.3, 0.3, (T, N))) * cell
    poses[3, 1] = poses[3, 0]  # two robots on one spot in one step: the lower id is credited
    backend = GridBackend()
    params = BackendParams(
        dt_s=0.1, max_speed_mps=0.5, max_turn_rps=2.0, sensing_range_m=1.0, robot_radius_m=0.15
    )
    backend.reset(tiny_world, truth, poses[0], params)
    tracker = CoverageTracker(~truth, N)
    for t in range(T):
        backend._poses = poses[t].copy()
        tracker.update(backend.sense())
    steps, owner = first_sensed(poses, ~truth, cell, 20.0)
    np.testing.assert_array_equal(owner, tracker.first_by)
    assert steps.min() == -1 and steps.max() <= T - 1
    assert np.all((steps >= 0) == (owner >= 0))


@pytest.fixture
def grid_run_folder(tmp_path, tiny_world):
    config = RunConfig(world="tiny", backend="grid", steps=60)
    result = run(config, world=tiny_world)
    write_run_folder(
        result, tmp_path, rasterize_obstacles(tiny_world), tiny_world.cell_m, plots=False
    )
    return tmp_path, result


def test_replay_of_a_grid_run_matches_its_saved_maps(grid_run_folder):
    folder, result = grid_run_folder
    saved = load_saved_run(folder)
    assert saved.steps_total == 60 and saved.n_robots == 3
    _, owner = first_sensed(saved.poses, ~saved.obstacles, saved.cell_m, saved.r_cells)
    # Saved poses have 0.1 mm resolution and grid robots often stand exactly on a cell
    # boundary, so a few cells may change hands; nearly all agree.
    agree = np.count_nonzero(owner == saved.owner) / owner.size
    assert agree > 0.98
    states = list(replay_states(saved, 5))
    assert [s.step for s in states] == list(range(0, 61, 5))
    np.testing.assert_array_equal(states[-1].owner, saved.owner)  # the last frame is exact
    explored = [np.count_nonzero(s.owner >= 0) for s in states]
    assert explored == sorted(explored) and explored[0] > 0 and explored[-1] > explored[0]
    assert explored[-1] == result.team.union_cells
    np.testing.assert_allclose(
        states[-1].coverage_pct, [r.coverage_pct for r in result.robots], atol=1e-6
    )
    # cells appear no later than the step the run's own series says they were counted
    appear = explored_steps(saved)
    assert appear[saved.owner >= 0].min() == 0 and appear.max() <= 60


def test_load_saved_run_names_what_is_missing(tmp_path, grid_run_folder):
    folder, _ = grid_run_folder
    (folder / "series.csv").unlink()
    with pytest.raises(InputError, match="missing series.csv"):
        load_saved_run(folder)
    with pytest.raises(InputError, match="not a directory"):
        load_saved_run(tmp_path / "nope")
    (folder / "series.csv").write_text("garbage")
    with pytest.raises(InputError, match="series.csv: header must be"):
        load_saved_run(folder)
