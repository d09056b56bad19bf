"""A custom strategy: written against the public API, registered, checked by the conformance
kit on the grid backend, then run.

    python examples/custom_strategy.py [--steps 200] [--backend grid]

``LaneStrategy`` gives robot i the i-th horizontal band of the world and sweeps it lane by lane,
lanes 2 r apart so that the sensing disks just touch (a lawnmower, no coordination and no
obstacle avoidance: a robot blocked by an obstacle on its lane gives up that waypoint and heads
for the next, as the conformance kit's progress rule asks). It shows the interface --
``make_agent``, ``Agent.act`` returning ``FollowPath``/``Idle``, ``snapshot`` and ``outputs`` --
not a good strategy.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from bullet_search import (
    Agent,
    FollowPath,
    Idle,
    RobotView,
    RunConfig,
    Strategy,
    register_strategy,
    run,
)
from bullet_search.testing import check_strategy

REACHED_M = 0.3  # a waypoint this close counts as reached


class LaneAgent(Agent):
    """Sweeps its band of the world lane by lane."""

    def __init__(self, robot_id: int, ctx: Any, rng: np.random.Generator) -> None:
        super().__init__(robot_id, ctx, rng)
        rows, cols = ctx.grid_shape
        width_m, height_m = cols * ctx.cell_m, rows * ctx.cell_m
        band_m = height_m / ctx.n_robots
        margin_m = ctx.robot_radius_m + ctx.cell_m
        low, high = robot_id * band_m, (robot_id + 1) * band_m
        lanes = np.arange(low + min(ctx.r_m, band_m / 2), high, 2 * ctx.r_m)
        route = []
        for k, y in enumerate(np.clip(lanes, margin_m, height_m - margin_m)):
            ends = (margin_m, width_m - margin_m)
            route += [(x, y) for x in (ends if k % 2 == 0 else ends[::-1])]
        self.route = np.array(route, dtype=float)
        self.next = 0
        self.last_xy: np.ndarray | None = None

    def blocked(self, view: RobotView) -> bool:
        """No progress since the last step (an obstacle in the way)."""
        stuck = self.last_xy is not None and np.hypot(*(view.xy_m - self.last_xy)) < 1e-3
        self.last_xy = view.xy_m.copy()
        return bool(stuck)

    def act(self, view: RobotView) -> FollowPath | Idle:
        while self.next < len(self.route) and (
            np.hypot(*(self.route[self.next] - view.xy_m)) < REACHED_M
        ):
            self.next += 1
        if self.blocked(view) and self.next < len(self.route):
            self.next += 1  # give up a waypoint behind an obstacle
        if self.next == len(self.route):
            return Idle()  # the band is swept
        return FollowPath(self.route[self.next :])

    def snapshot(self) -> dict[str, Any]:
        return {"waypoints_done": self.next, "waypoints": len(self.route)}


class LaneStrategy(Strategy):
    name = "lanes"
    description = "one horizontal band per robot, swept lane by lane (example)"

    def make_agent(self, robot_id: int) -> LaneAgent:
        return LaneAgent(robot_id, self.ctx, self.rng.spawn(1)[0])

    def outputs(self, agents: dict[int, Agent]) -> dict[str, Any]:
        return {"waypoints_done": {i: a.snapshot()["waypoints_done"] for i, a in agents.items()}}


def main() -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--steps", type=int, default=200, help="steps of the run on world2")
    parser.add_argument("--backend", default="grid", choices=["grid", "bullet"])
    args = parser.parse_args()

    register_strategy(LaneStrategy)
    report = check_strategy("lanes", args.backend)  # raises ConformanceError if a rule breaks
    print(f"conformance: passed on {report.backend}, {report.steps} steps, tau = {report.tau}")

    config = RunConfig(world="world2", strategy="lanes", backend=args.backend, steps=args.steps)
    result = run(config)
    for robot in result.robots:
        print(f"robot {robot.id}: coverage {robot.coverage_pct:.2f} % of A(tau)")
    print("waypoints done:", result.strategy_outputs["waypoints_done"])


if __name__ == "__main__":
    main()
