"""SOS's declared parameters (``--param KEY=VALUE``; docs/paper-map.md, section III).

Validated by ``strategies.params.parse_params``; ``margin_cells`` is checked against the run's
sensing range by ``sos_params`` (m >= 2r, paper section III-E).
"""

from __future__ import annotations

from dataclasses import dataclass

from bullet_search.strategies.frontier import FrontierParams
from bullet_search.strategies.params import param


@dataclass(frozen=True)
class SOSParams(FrontierParams):
    """Parameters of the soft obstacle strategy (besides the frontier ones it shares)."""

    margin_cells: float | None = param(None, gt=0, doc="margin width m, cells; None: 2r")
    aspects: tuple[float, ...] = param(
        (1.0, 2.0), ge=1, doc="region shapes tried at meetings and for fresh regions"
    )
    initial_aspect: float = param(1.0, gt=0, doc="shape of each robot's first region")
    seeds: int = param(64, ge=1, doc="seeds sampled over a region when its pattern ends")
    seed_rounds: int = param(2, ge=0, doc="at most this many remnant rounds per region")
    min_fraction: float = param(
        0.1, ge=0, doc="worth covering: remnants >= this share of what a fresh region gives"
    )
    fresh_cone_deg: float = param(45.0, gt=0, doc="cone of directions a fresh region heads in")
    fresh_clearance_m: float = param(
        1.5, ge=0, doc="the open area a fresh region heads for is this clear of B"
    )
    fresh_range_m: float = param(15.0, gt=0, doc="how far around the robot that area is looked for")
    fresh_min_steps: int = param(40, ge=0, doc="less time left than this: no fresh region, roam")
    reach_share: float = param(
        0.5, gt=0, doc="a region farther than this share of the time left is out of reach"
    )
    stuck_steps: int = param(30, ge=1, doc="no progress for this many steps: give up the target")
    keep_share: float = param(
        0.5, ge=0, doc="a member keeps its region at a meeting if this much is left to cover"
    )
    max_plans: int = param(40, ge=1, doc="re-plans of one travel goal before it is given up")
    bug_max_steps: int = param(
        3_000, ge=1, doc="Distance Bug cell moves per zigzag detour (150 m of boundary)"
    )
    world_extent: str = param(
        "map",
        choices=("map", "sensed"),
        doc='"map": the map\'s rectangle is the world; "sensed": sides once seen',
    )
    soft_cost: float = param(40.0, ge=0, doc="extra metres per metre inside Z on a path avoiding Z")
    trap_factor: float = param(
        1.5, gt=0, doc="trapped: the Z-avoiding path is longer than this x the shortest ..."
    )
    trap_slack_m: float = param(5.0, ge=0, doc="... plus this: then cross Z, at trap_cost")
    trap_cost: float = param(3.0, ge=0, doc="extra metres per metre inside Z when trapped")
