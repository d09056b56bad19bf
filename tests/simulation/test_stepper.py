"""``simulate(config)``: stepping a run by hand gives exactly ``run(config)``'s result."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from bullet_search import InputError, RunConfig, run, simulate

CONFIG = RunConfig(world="tiny", strategy="sos", backend="grid", robots=2, seed=4, steps=30)


def _plain(result):
    data = result.to_dict()
    data.pop("timing")
    return data


def test_stepping_in_uneven_chunks_gives_runs_result(tiny_world):
    expected = run(CONFIG, world=tiny_world)
    sim = simulate(CONFIG, world=tiny_world)
    assert (sim.step_index, sim.steps_total, sim.done) == (0, 30, False)
    seen = [sim.step().step, sim.step(3).step, sim.step(7).step]
    assert seen == [1, 4, 11]
    assert sim.step(1000).step == 30 and sim.done  # the last chunk stops at the end
    assert sim.step().step == 30  # a done run does not step on
    got = sim.result()
    assert _plain(got) == _plain(expected)
    np.testing.assert_array_equal(got.series.poses, expected.series.poses)
    assert sim.result() is got  # once


def test_result_finishes_the_run_and_iteration_yields_every_step(tiny_world):
    sim = simulate(CONFIG, world=tiny_world)
    sim.step(5)
    assert _plain(sim.result()) == _plain(run(CONFIG, world=tiny_world))
    with simulate(CONFIG, world=tiny_world) as again:
        assert [s.step for s in again] == list(range(1, 31))


def test_the_snapshot_cannot_change_the_run(tiny_world):
    sim = simulate(CONFIG, world=tiny_world)
    snap = sim.step(10)
    with pytest.raises(ValueError):
        snap.coverage_series[0, 0] = 99  # a read-only view
    with pytest.raises(ValueError):
        snap.owner[0, 0] = 1
    snap.poses[:] = 0.0  # a copy: the run keeps its own poses
    assert np.any(sim.snapshot.poses != 0.0)
    np.testing.assert_array_equal(snap.coverage_series[-1], snap.coverage_cells)
    assert _plain(sim.result()) == _plain(run(CONFIG, world=tiny_world))


def test_bad_input_fails_before_anything_is_built(tiny_world):
    with pytest.raises(InputError, match="unknown strategy parameter 'nope'"):
        simulate(CONFIG.replace(strategy_params={"nope": 1}), world=tiny_world)
    with pytest.raises(InputError, match="unknown strategy 'sso'"):
        simulate(CONFIG.replace(strategy="sso"), world=tiny_world)
    sim = simulate(CONFIG, world=tiny_world)
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="n must be an integer >= 1"):
            sim.step(bad)
    sim.close()
    with pytest.raises(RuntimeError, match="closed"):
        sim.step()
    with pytest.raises(RuntimeError, match="closed before it finished"):
        sim.result()


def test_frames_and_html_of_a_result(tiny_world):
    pd = pytest.importorskip("pandas")  # in the test extra: never skipped there
    result = run(CONFIG, world=tiny_world)
    robots = result.robots_frame()
    assert isinstance(robots, pd.DataFrame) and list(robots.index) == [0, 1]
    for robot in result.robots:
        row = robots.loc[robot.id]
        assert row["coverage_cells"] == robot.coverage_cells
        assert row["coverage_pct"] == robot.coverage_pct
        buckets = {k: row[f"loss_{k}_pct"] for k in robot.losses.pct}
        assert buckets == robot.losses.pct
        assert sum(buckets.values()) == pytest.approx(100.0, abs=1e-3)
    team = result.team_frame()
    assert len(team) == 1
    assert team.loc[0, "coverage_mean_pct"] == result.team.coverage_mean_pct
    assert team.loc[0, "coverage_mean_pct"] == pytest.approx(robots["coverage_pct"].mean())
    assert team.loc[0, "tau"] == result.tau and team.loc[0, "strategy"] == "sos"
    page = result._repr_html_()
    assert page.count("<tr>") == 2 + 2  # the header, two robots, the team
    mean, std = result.team.coverage_mean_pct, result.team.coverage_std_pct
    assert f"{mean:.2f} ± {std:.2f}" in page and "<td>R1</td>" in page


def test_frames_without_pandas_say_what_to_install(tiny_world, monkeypatch):
    result = run(CONFIG, world=tiny_world)
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas -> ImportError
    for frame in (result.robots_frame, result.team_frame):
        with pytest.raises(ModuleNotFoundError, match="needs pandas: pip install pandas"):
            frame()
    assert "<table" in result._repr_html_()  # needs nothing
