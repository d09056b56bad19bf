"""SOS end to end on the grid backend: the invariants of the leader's plans and of travel.

Small worlds and short budgets keep each run around a second. Every meeting's plan is recorded
through a thin subclass that sees the fused history the leader planned with.
"""

from __future__ import annotations

import itertools
from dataclasses import replace

import numpy as np
import pytest

from bullet_search.config import RunConfig
from bullet_search.simulation.run import run
from bullet_search.strategies.registry import StrategyRegistry
from bullet_search.strategies.sos import SOSStrategy
from bullet_search.strategies.sos.knowledge import region_from_entry
from bullet_search.world.model import Box, Cylinder, StartArea, Wall, World

M = 2.0  # the default margin m = 2r with r = 20 cells of 5 cm


def _world(start=(8.0, 6.0)) -> World:
    """16 m x 12 m: a few boxes, a cylinder and a wall around a central start area."""
    return World(
        name="sos-test",
        width_m=16.0,
        height_m=12.0,
        cell_m=0.05,
        start_area=StartArea(start, (2.0, 2.0)),
        boxes=(
            Box((4.0, 9.0), (1.5, 1.0), 0.4),
            Box((12.5, 3.0), (1.0, 2.0), 0.0),
            Box((11.0, 9.5), (2.0, 0.8), 1.1),
        ),
        cylinders=(Cylinder((3.5, 3.0), 0.5),),
        walls=(Wall((6.0, 1.0), (6.0, 3.5), 0.1),),
    )


class RecordingSOS(SOSStrategy):
    """SOS that keeps, per meeting, the regions of H before the plan and the plan itself."""

    name = "sos-recording"
    log: list = []

    def coordinate(self, meeting, agents, views, fused_map, fused_history):
        before = [region_from_entry(e) for e in fused_history.entries()]
        super().coordinate(meeting, agents, views, fused_map, fused_history)
        after = {i: region_from_entry(fused_history.get(i)) for i in meeting.members}
        self.log.append((int(meeting.step), tuple(meeting.members), before, after))


def _run(robots: int, seed: int, k: float, world: World | None = None, **params):
    registry = StrategyRegistry()
    registry.register(RecordingSOS)
    RecordingSOS.log = []
    config = RunConfig(
        world="sos-test",
        strategy="sos-recording",
        robots=robots,
        seed=seed,
        k=k,
        backend="grid",
        strategy_params=params,
    )
    result = run(config, world=world or _world(), registry=registry)
    return result, list(RecordingSOS.log)


@pytest.mark.parametrize(("robots", "seed"), [(4, 0), (4, 1), (6, 2), (8, 3)])
def test_regions_of_a_meeting_never_overlap_each_other_or_the_leaders_history(robots, seed):
    result, log = _run(robots, seed, k=0.5)
    assert log and log[0][0] == 1 and len(log[0][1]) == robots  # everyone meets at the start
    for step, _members, before, after in log:
        new = [r for r in after.values() if r.assigned_step == step]
        for a, b in itertools.combinations(new, 2):  # each has its own margin: 2m apart
            assert a.separation_m(b) >= 2 * M - 1e-9, (step, a, b)
        for a in new:
            for old in before:
                if old.owner == a.owner and old.assigned_step == a.assigned_step:
                    continue
                assert a.separation_m(old) >= M - 1e-9, (step, a, old)
    out = result.strategy_outputs
    assert {r["kind"] for r in out["regions"]} >= {"initial", "meeting"}


@pytest.mark.parametrize(("robots", "seed"), [(4, 0), (6, 1), (8, 2)])
def test_robots_stay_out_of_others_regions_unless_trapped(robots, seed):
    result, _ = _run(robots, seed, k=0.5)
    out = result.strategy_outputs
    assert out["intrusion_steps"] == 0  # never inside a known region of another without excuse
    assert out["soft_crossings"] <= robots  # trapped crossings: rare (counted, reported)
    assert sum(r["intrusion_steps"] for r in out["robots"]) == 0


def test_a_team_covers_more_than_it_overlaps():
    result, _ = _run(4, 0, k=0.5)
    cov = np.array([r.coverage_pct for r in result.robots])
    sensed = np.array([r.sensed_pct for r in result.robots])
    assert cov.mean() > 50.0  # measured ~75 % of A(τ) on this world
    assert (sensed - cov).mean() < 20.0  # little overlap between robots


def test_a_region_beyond_the_wall_leads_to_a_margin_and_a_fresh_region():
    # a 30 m x 12 m corridor-like world, start area against its west wall: at the first
    # meeting the leader does not know where the world ends ("sensed"), so regions lie partly
    # outside; their robots find that out, take fresh regions and explore a margin strip on
    # the way (paper section III-E)
    world = replace(_world(start=(1.4, 6.0)), width_m=30.0)
    result, _ = _run(3, 0, k=0.5, world=world, world_extent="sensed")
    out = result.strategy_outputs
    kinds = [r["kind"] for r in out["regions"]]
    assert "fresh" in kinds and out["margins"]
    for margin in out["margins"]:
        assert margin["budget_steps"] <= margin["tau0_steps"] + 1e-9  # eq. 9 caps the budget
        assert min(margin["width_m"], margin["height_m"]) == pytest.approx(M)
    assert out["intrusion_steps"] == 0


def test_fresh_regions_occur_at_n8_with_the_papers_rules():
    # world3, N = 8, the paper's defaults: regions given at meetings that turn out partly
    # outside the world (edges learnt by sensing) or explored lead to fresh regions (X_3)
    result = run(RunConfig(world="world3", strategy="sos", robots=8, seed=0, backend="grid"))
    counts = result.strategy_outputs["counts"]
    assert counts["fresh_regions"] > 0
    assert counts["regions_kept"] == 0 and counts["regions_reassigned"] >= 8  # Algorithm 2
    assert counts["intrusion_steps"] == 0


def test_a_travelling_robot_does_not_stand_still_at_the_end_of_a_wall():
    """Issue #15: on the grid backend robot 6 (world2, N = 8, seed 7) stood still 28 steps at a
    time at the north end of a wall (steps 182-209): its travel path's corner round the wall's
    end was dropped as passed and the leg left ran into the wall, re-planned to the same path.
    Before the fix: ``idle`` 2,200 cells (10.0 % of A(tau)) in the first 240 steps; after: 0."""
    config = RunConfig(world="world2", strategy="sos", robots=8, seed=7, backend="grid", steps=240)
    result = run(config).to_dict()
    assert result["robots"][6]["losses"]["pct"]["idle"] < 1.0
    assert max(r["losses"]["pct"]["idle"] for r in result["robots"]) < 1.0


def test_a_travelling_robot_does_not_drive_a_dead_end_again_at_every_replan():
    """Issue #15: robot 4 (world1, N = 8, seed 31, grid) drove in and out of the wedge
    between a box and another robot's region from step 105 on: every newly sensed cell of the
    box's far corner made it plan again from scratch, and motion-to-goal led into the wedge
    again. Before the path repair: ``own`` 35.5 % of A(tau) in the first 300 steps (69 % over
    the whole run); after: 5.2 %."""
    config = RunConfig(world="world1", strategy="sos", robots=8, seed=31, backend="grid", steps=300)
    result = run(config).to_dict()
    assert result["robots"][4]["losses"]["pct"]["own"] < 10.0
    assert result["strategy_outputs"]["counts"]["path_repairs"] > 0


def test_a_remnant_pocket_behind_a_wall_is_weighed_by_the_way_round_the_wall():
    """Issue #15: robot 1 (world1, N = 2, seed 0, grid; the paper's one-shot run) finished
    its zigzag at step 1735 beside the wall x = 18.7 m, which splits its region; the 1.7 m strip
    east of the wall (3,900 unknown cells) was 2.4 m off in a straight line but 15 m by the
    way round the wall's north end. Weighed by the straight line, the trip was taken: 306
    remnant steps, ``own`` 23.3 % of A(tau), coverage 73.0 %; by the way: 186, 20.5, 75.8.
    Run with the rules of the time (issue 34 made them variants: the case is theirs)."""
    before_34 = {"sizing": "travel", "margin_sweep": "strip", "edges": "grid"}
    config = RunConfig(
        world="world1",
        strategy="sos",
        robots=2,
        seed=0,
        backend="grid",
        strategy_params={**before_34, "map_reply": "broadcast"},
    )
    result = run(config).to_dict()
    robot = result["strategy_outputs"]["robots"][1]
    assert robot["phase_steps"]["remnants"] < 250
    assert result["robots"][1]["losses"]["pct"]["own"] < 22.0


def test_a_robot_travelling_round_another_robots_region_does_not_cut_its_corner():
    """Issue #15: robot 7 (world3, N = 8, seed 31, grid) travelled round the south-west corner
    of robot 1's region; 0.25 m short of it the corner was dropped as passed, and the cut ran
    0.2 m inside the region along its west side: 73 ``intrusion_steps`` (steps inside Z with no
    excuse, which the paper forbids). With the corner kept while the cut enters Z: 0."""
    config = RunConfig(world="world3", strategy="sos", robots=8, seed=31, backend="grid", steps=120)
    result = run(config)
    assert result.strategy_outputs["counts"]["intrusion_steps"] == 0
