"""The soft obstacle strategy's parameters, declared: one frozen dataclass, types and ranges.

The defaults are the paper's SOS (section III, rule by rule in ``docs/paper-map.md``); each
departure this code once made is a named *variant* that a run switches on with ``--param``:

- ``world_extent``: paper ``sensed``; variant ``map`` (the world's rectangle known at once)
- ``reassign``: paper ``fresh``; variant ``keep`` (a member busy on its region keeps it)
- ``travel``: paper ``bug``; variant ``dijkstra`` (global shortest path with Z costs)
- ``fresh_reach_share``: paper ``1.0``; variant ``0.5`` (refuse a fresh region beyond half
  the time left)
- ``margin_layout``: paper ``own``; variant ``shared`` (neighbours share one margin: m apart)
- ``sizing``: paper ``eq7`` (area pi r^2 + 2 gamma r (tau - t - Delta T)); variant ``travel``
  (the time to reach the region taken off first, so a far region is smaller)

Where the paper is silent the choice is written down here and in ``docs/paper-map.md``:
``world_extent="sensed"`` follows "boundaries can be detected when encountered" (a side is known
once any cell of it was sensed); ``reassign="fresh"`` is Algorithm 2 ("gets the exploration
region X_j" for every member); ``travel="bug"`` is "straight lines ... avoiding obstacles or soft
obstacles" with Distance Bug, B = C U Z crossed "only if it would otherwise be trapped" (no path
that avoids B exists within ``bug_max_steps``); ``fresh_reach_share=1.0`` refuses a fresh region
only when merely reaching it would take all the time left ("based on the remaining search time");
``margin_layout="own"``: every region X_i has its own margin M_i of width m (eq. 10's M_i U X_i),
so two neighbours are 2m apart.

This module is the typed declaration other code slots into; ``sos_params`` turns a run's
``--param`` mapping into the validated parameter dict the agents read.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from bullet_search.errors import InputError
from bullet_search.strategies.base import StrategyContext
from bullet_search.strategies.frontier import DEFAULTS as FRONTIER_DEFAULTS
from bullet_search.strategies.frontier import frontier_params


def _num(lo: float, hi: float = math.inf, doc: str = "") -> dict[str, Any]:
    return {"range": (lo, hi), "doc": doc}


def _choice(*options: str, doc: str = "") -> dict[str, Any]:
    return {"choices": options, "doc": doc}


@dataclass(frozen=True)
class SOSParams:
    """SOS parameters (module docstring for the paper / variant values)."""

    # --- the paper's rules and their variants ---------------------------------------------
    world_extent: str = field(default="sensed", metadata=_choice("sensed", "map"))
    reassign: str = field(default="fresh", metadata=_choice("fresh", "keep"))
    travel: str = field(default="bug", metadata=_choice("bug", "dijkstra"))
    fresh_reach_share: float = field(default=1.0, metadata=_num(0.0, 1.0))
    margin_layout: str = field(default="own", metadata=_choice("own", "shared"))
    sizing: str = field(default="eq7", metadata=_choice("eq7", "travel"))
    # --- sizes and rules the paper leaves open ---------------------------------------------
    margin_cells: float | None = field(default=None, metadata=_num(0.0, doc="m; None: 2r"))
    aspects: tuple[float, ...] = (1.0, 2.0)
    initial_aspect: float = field(default=1.0, metadata=_num(1.0))
    seeds: int = field(default=64, metadata=_num(1))
    seed_rounds: int = field(default=2, metadata=_num(0))
    min_fraction: float = field(default=0.1, metadata=_num(0.0, 1.0))
    fresh_cone_deg: float = field(default=45.0, metadata=_num(0.0, 180.0))
    fresh_clearance_m: float = field(default=1.5, metadata=_num(0.0))
    fresh_range_m: float = field(default=15.0, metadata=_num(0.0))
    fresh_min_steps: int = field(default=40, metadata=_num(0))
    stuck_steps: int = field(default=30, metadata=_num(1))
    keep_share: float = field(default=0.5, metadata=_num(0.0, 1.0, "reassign=keep only"))
    max_plans: int = field(default=40, metadata=_num(1))
    bug_max_steps: int = field(default=3_000, metadata=_num(1, doc="zigzag detours"))
    travel_bug_steps: int = field(default=12_000, metadata=_num(1, doc="travel=bug"))
    # --- travel="dijkstra" only ------------------------------------------------------------
    soft_cost: float = field(default=40.0, metadata=_num(0.0))
    trap_factor: float = field(default=1.5, metadata=_num(1.0))
    trap_slack_m: float = field(default=5.0, metadata=_num(0.0))
    trap_cost: float = field(default=3.0, metadata=_num(0.0))


SOS_DEFAULTS: dict[str, Any] = {
    f.name: (list(f.default) if isinstance(f.default, tuple) else f.default)
    for f in dataclasses.fields(SOSParams)
}
DEFAULTS: dict[str, Any] = {**FRONTIER_DEFAULTS, **SOS_DEFAULTS}


def _check(name: str, value: Any, meta: Any, kind: Any) -> None:
    if "choices" in meta:
        if value not in meta["choices"]:
            raise InputError(
                f"{name} must be one of {', '.join(map(repr, meta['choices']))}, got {value!r}"
            )
        return
    if value is None and name == "margin_cells":
        return
    is_int = kind in (int, "int")
    ok_type = isinstance(value, int) if is_int else isinstance(value, int | float)
    if isinstance(value, bool) or not ok_type or not math.isfinite(value):
        what = "an integer" if is_int else "a number"
        raise InputError(f"{name} must be {what}, got {value!r}")
    lo, hi = meta.get("range", (-math.inf, math.inf))
    if not lo <= value <= hi:
        raise InputError(f"{name} must be in [{lo:g}, {hi:g}], got {value!r}")


def validate(params: dict[str, Any]) -> None:
    """InputError naming the first SOS parameter outside its type or range."""
    for f in dataclasses.fields(SOSParams):
        if f.name == "aspects":
            a = params["aspects"]
            if (
                not isinstance(a, list | tuple)
                or not a
                or not all(isinstance(x, int | float) and not isinstance(x, bool) for x in a)
                or not all(x >= 1 for x in a)
            ):
                raise InputError(f"aspects must be a non-empty list of numbers >= 1, got {a!r}")
            continue
        _check(f.name, params[f.name], f.metadata, f.type)


def sos_params(
    ctx: StrategyContext, base: dict[str, Any] | None = None
) -> tuple[dict[str, Any], float]:
    """Validated parameters and the margin width m in metres (InputError when m < 2r).

    ``base`` overrides the defaults before the run's own ``--param`` values (a bundle such as
    ``sos-plus``)."""
    params = frontier_params(ctx, {**DEFAULTS, **(base or {})})
    validate(params)
    m_cells = params["margin_cells"]
    if m_cells is None:
        m_cells = 2.0 * ctx.r_cells
    if m_cells < 2.0 * ctx.r_cells - 1e-9:
        raise InputError(
            f"margin_cells m = {m_cells:g} must be >= 2r = {2.0 * ctx.r_cells:g} cells "
            "(paper section III-E)"
        )
    return params, float(m_cells) * ctx.cell_m
