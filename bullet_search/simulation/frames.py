"""A ``Result`` as pandas DataFrames and as HTML (a notebook's rich display).

``robots_frame``: one row per robot (result.json's per-robot metrics; the loss buckets as
``loss_<bucket>_pct`` columns, docs/metrics.md). ``team_frame``: one row, the team's metrics
(the mean loss buckets as ``losses_mean_<bucket>_pct``). pandas is optional: without it they
raise one ``ModuleNotFoundError`` line saying what to install.
"""

from __future__ import annotations

import html
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from bullet_search.simulation.result import Result


def _pandas(what: str) -> Any:
    try:
        import pandas
    except ImportError:
        raise ModuleNotFoundError(
            f"{what} needs pandas: pip install pandas (result.to_dict() needs nothing)"
        ) from None
    return pandas


def robot_records(result: Result) -> list[dict[str, Any]]:
    """Flat per-robot mappings: scalars as they are, losses and interruptions as columns."""
    out = []
    for robot in result.robots:
        row: dict[str, Any] = {}
        for key, value in robot.to_dict().items():
            if key == "losses":
                row.update({f"loss_{b}_pct": v for b, v in value["pct"].items()})
            elif key == "interrupted_breakdown_steps":
                row.update({f"interrupted_{k}_steps": v for k, v in value.items()})
            elif not isinstance(value, dict | list):
                row[key] = value
        out.append(row)
    return out


def team_record(result: Result) -> dict[str, Any]:
    row: dict[str, Any] = {
        "world": result.world,
        "strategy": result.strategy,
        "backend": result.backend,
        "n_robots": len(result.robots),
        "seed": result.config.get("seed"),
        "tau": result.tau,
        "steps_run": result.steps_run,
        "area_max_cells": result.area_max_cells,
    }
    for key, value in result.team.to_dict().items():
        if isinstance(value, dict):
            row.update({f"losses_mean_{b}_pct": v for b, v in value.items()})
        else:
            row[key] = value
    return row


def robots_frame(result: Result) -> Any:
    """One row per robot, indexed by robot id (a pandas DataFrame)."""
    pd = _pandas("robots_frame()")
    return pd.DataFrame(robot_records(result)).set_index("id")


def team_frame(result: Result) -> Any:
    """The team's metrics as a one-row pandas DataFrame."""
    pd = _pandas("team_frame()")
    return pd.DataFrame([team_record(result)])


COLUMNS = (
    ("coverage_pct", "coverage %"),
    ("explored_pct", "explored %"),
    ("sensed_pct", "sensed %"),
    ("interrupted_pct", "interrupted %"),
    ("distance_m", "distance m"),
)


def _or_nan(value: float | None) -> float:
    return float("nan") if value is None else value


def result_html(result: Result) -> str:
    """A small HTML table: the run's heading, a row per robot and the team's mean ± std."""
    t = result.team
    head = (
        f"{result.strategy} on {result.world} ({result.backend}), N = {len(result.robots)}, "
        f"seed {result.config.get('seed')}: τ = {result.tau} steps, A(τ) = "
        f"{result.area_max_cells} cells, {result.steps_run} steps run"
    )
    cells = "".join(f"<th>{html.escape(label)}</th>" for _, label in COLUMNS)
    rows = [f"<tr><th>robot</th>{cells}</tr>"]
    for robot in result.robots:
        values = "".join(
            f"<td>{_or_nan(getattr(robot, key)):.{1 if key == 'distance_m' else 2}f}</td>"
            for key, _ in COLUMNS
        )
        rows.append(f"<tr><td>R{robot.id}</td>{values}</tr>")
    team = [
        f"{t.coverage_mean_pct:.2f} ± {t.coverage_std_pct:.2f}",
        f"{_or_nan(t.explored_mean_pct):.2f} ± {_or_nan(t.explored_std_pct):.2f}",
        "",
        f"{t.interrupted_mean_pct:.2f}",
        f"{t.distance_total_m:.1f}",
    ]
    rows.append("<tr><th>team</th>" + "".join(f"<th>{v}</th>" for v in team) + "</tr>")
    style = ' style="text-align:right; white-space:nowrap"'
    return (
        f"<div><p>{html.escape(head)}</p><table{style}>"
        + "".join(rows)
        + "</table><p>coverage: % of A(τ) first sensed, free cells; team: mean ± std "
        "(the std is the paper's sustainability)</p></div>"
    )
