"""Shared builders for strategy unit tests (hand-built contexts, no simulation)."""

from __future__ import annotations

from bullet_search.strategies.base import Strategy, StrategyContext


def make_context(
    shape: tuple[int, int],
    n_robots: int,
    tau: int,
    area_max_cells: int,
    cell_m: float = 0.05,
    strategy: type[Strategy] | None = None,
    **params,
) -> StrategyContext:
    """The paper's r = 20 cells, γ = 1, 0.1 s steps; point robots (no inflation).

    ``params`` are parsed by ``strategy.parse_params`` (as the simulation does, once), so the
    context holds that strategy's parameters; without a strategy they stay a plain dict."""
    return StrategyContext(
        n_robots=n_robots,
        cell_m=cell_m,
        grid_shape=shape,
        r_cells=20.0,
        gamma=1.0,
        tau_steps=tau,
        area_max_cells=area_max_cells,
        dt_s=0.1,
        max_speed_mps=0.5,
        robot_radius_m=0.15,
        inflate_cells=0,
        waypoint_tolerance_m=0.025,
        meeting_steps=10,
        comm_range_m=1.0,
        params=params if strategy is None else strategy.parse_params(params),
    )
