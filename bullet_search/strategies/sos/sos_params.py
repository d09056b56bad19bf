"""The soft obstacle strategy's parameters, declared (``--param KEY=VALUE``; docs/paper-map.md).

The defaults are the paper's SOS (section III, rule by rule in ``docs/paper-map.md``); each
departure this code once made is a named *variant* that a run switches on with ``--param``:

- ``world_extent``: paper ``sensed``; variant ``map`` (the world's rectangle known at once)
- ``reassign``: paper ``fresh``; variant ``keep`` (a member busy on its region keeps it)
- ``travel``: paper ``bug``; variant ``dijkstra`` (global shortest path with Z costs)
- ``fresh_reach_share``: paper ``1.0``; variant ``0.5`` (refuse a fresh region beyond half
  the time left)
- ``margin_layout``: paper ``own``; variant ``shared`` (neighbours share one margin: m apart)
- ``sizing``: paper ``eq7`` (eq. 7's pi r^2 + 2 gamma r (tau - t - Delta T) with t the time
  already spent -- the meeting's time, which the - Delta T term implies; for a fresh region the
  time it is planned, eq. 10 adding the margin's tau0 on top; issue 34); variants ``travel``
  (t the time the robot reaches its region: each meeting region trimmed to its robot's own way,
  a fresh region sized after its margin and way; the default of issue #15) and ``mean`` (one
  area for all, after the mean way)
- ``edges``: paper ``sensed`` (robots know the boundary only where they sensed it: a region
  counts as partly inaccessible for reaching beyond a side, and lane points are clipped at a
  side, only once that side was sensed); variant ``grid`` (both read the grid's size, as before
  issue 34; the waypoints of every action stay clipped into the world, the backend's contract)
- ``margin_sweep``: paper ``ring`` (a robot in its margin "explores it entirely", III-E: the
  whole ring M_i, piece by piece, ending with the side facing its fresh region); variant
  ``strip`` (only that side)
- ``meeting_accept``: ``any`` (a meeting region may be any share explored, obstacle or beyond a
  sensed side; the leader's cost only weighs that share); variant ``worth`` (none more than
  1 - ``min_fraction`` of it, the test its robot applies on the way: measured neutral,
  docs/paper-map.md, "Where `others` comes from")

Where the paper is silent the choice is written down here and in ``docs/paper-map.md``:
``world_extent="sensed"`` follows "boundaries can be detected when encountered" (a side is known
once any cell of it was sensed); ``reassign="fresh"`` is Algorithm 2 ("gets the exploration
region X_j" for every member); ``travel="bug"`` is "straight lines ... avoiding obstacles or
soft obstacles" with Distance Bug, B = C U Z crossed "only if it would otherwise be trapped" (no
path that avoids B exists within ``travel_bug_steps``); ``fresh_reach_share=1.0`` refuses a
fresh region only when merely reaching it would take all the time left ("based on the remaining
search time"); ``margin_layout="own"``: every region X_i has its own margin M_i of width m (eq.
10's M_i U X_i), so two neighbours are 2m apart; ``way_overlap=1``: the leader's greedy
placement prices, in the driving metres of its cost, the stretch of each region's straight way
from the meeting point that runs in the swath of an already placed region's way, so the members
do not leave in convoy (``candidates.shared_way_m``; 0 is the placement by distance alone).
Roaming (no fresh region can be placed, or too little time is left; a phase the paper does not
describe) is frontier exploration with Z counted as explored, its goals chosen by information
gain and re-planned every 4 steps as ARS's are (``selection="gain"``, ``replan_steps=4``;
nearest-frontier roaming, ``selection="nearest"``, ``replan_steps=30``, covered about one point
less at N = 8 and 10, docs/paper-map.md).

Validated by ``strategies.params.parse_params``; ``margin_cells`` is checked against the run's
sensing range by ``sos_params`` (m >= 2r, paper section III-E).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from bullet_search.errors import InputError
from bullet_search.strategies.base import StrategyContext
from bullet_search.strategies.frontier import MeetingFrontierParams
from bullet_search.strategies.params import param


@dataclass(frozen=True)
class SOSParams(MeetingFrontierParams):
    """Parameters of the soft obstacle strategy (besides the frontier ones it shares)."""

    paper_sections = {  # "": the paper is silent (roaming, the code's own limits, variants)
        **{f.name: "" for f in fields(MeetingFrontierParams)},  # roaming: the frontier rules
        "map_reply": "III-D, Alg. 1-2 (the reply)",
        "margin_sweep": "III-E (margins)",
        "edges": "II (boundaries unknown)",
        "world_extent": "III, eq. 1",
        "reassign": "III-D, Alg. 2",
        "travel": "III-C/D (Distance Bug)",
        "fresh_reach_share": "III-D (fresh region)",
        "margin_layout": "III-E, eq. 10",
        "sizing": "III-D, eq. 7",
        "margin_cells": "III-E, eq. 9",
        "aspects": "Alg. 3 (shape left open)",
        "initial_aspect": "Alg. 3 (shape left open)",
        "seeds": "III-B (seeds)",
        "seed_rounds": "III-B (seeds)",
        "min_fraction": "III-B (seeds)",
        "fresh_cone_deg": "III-D (fresh region)",
        "fresh_clearance_m": "III-D (fresh region)",
        "fresh_range_m": "III-D (fresh region)",
        "fresh_min_steps": "III-D (fresh region)",
        "way_overlap": "III-D, Alg. 2 (placement)",
        "meeting_accept": "III-D, Alg. 2 (placement)",
        "bug_max_steps": "III-F (zigzag round obstacles)",
        "travel_bug_steps": "III-C/D (trapped)",
        "stuck_steps": "",
        "keep_share": "",
        "max_plans": "",
        "soft_cost": "",
        "trap_factor": "",
        "trap_slack_m": "",
        "trap_cost": "",
    }

    # --- roaming: the frontier explorer's rules (the paper does not describe this phase) ---
    replan: str = param(
        "periodic",
        choices=("events", "periodic"),
        doc='roam: "periodic" every replan_steps (and on events), or on the events only',
    )
    replan_steps: int = param(
        4, ge=1, le=10_000_000, doc="roam: re-plan the frontier goal at least this often"
    )
    selection: str = param(
        "gain",
        choices=("nearest", "gain"),
        doc="roam: frontier goals by information gain (as ARS) or the nearest frontier",
    )
    # --- the paper's rules and their variants ---------------------------------------------
    world_extent: str = param(
        "sensed",
        choices=("sensed", "map"),
        doc='"sensed": a side is known once seen (paper); "map": the map\'s rectangle',
    )
    reassign: str = param(
        "fresh",
        choices=("fresh", "keep"),
        doc='"fresh": every member a fresh region (Alg. 2); "keep": a busy member keeps its own',
    )
    travel: str = param(
        "bug",
        choices=("bug", "dijkstra"),
        doc='"bug": straight lines, Distance Bug round obstacles and B (paper); "dijkstra"',
    )
    fresh_reach_share: float = param(
        1.0, gt=0, le=1, doc="a fresh region farther than this share of the time left is refused"
    )
    margin_layout: str = param(
        "own",
        choices=("own", "shared"),
        doc='"own": each region its own margin, 2m apart (eq. 10); "shared": m apart',
    )
    sizing: str = param(
        "eq7",
        choices=("eq7", "travel", "mean"),
        doc='eq. 7 with t "eq7": the time spent (paper); after "travel": each robot\'s own way'
        ' (and a margin); "mean": the mean way',
    )
    edges: str = param(
        "sensed",
        choices=("sensed", "grid"),
        doc='"sensed": a region beyond / a lane point clipped at a world side only once sensed;'
        ' "grid": the grid\'s size (before issue 34)',
    )
    margin_sweep: str = param(
        "ring",
        choices=("ring", "strip"),
        doc='a margin explored entirely ("ring", III-E) or only its side facing the fresh region',
    )
    # --- sizes and rules the paper leaves open ---------------------------------------------
    margin_cells: float | None = param(None, gt=0, le=2000, doc="margin width m, cells; None: 2r")
    aspects: tuple[float, ...] = param(
        (1.0, 2.0), ge=1, le=100, doc="region shapes tried at meetings and for fresh regions"
    )
    initial_aspect: float = param(1.0, ge=1, le=100, doc="shape of each robot's first region")
    seeds: int = param(
        64, ge=1, le=100_000, doc="seeds sampled over a region when its pattern ends"
    )
    seed_rounds: int = param(2, ge=0, le=1000, doc="at most this many remnant rounds per region")
    min_fraction: float = param(
        0.1, ge=0, le=1, doc="worth covering: remnants >= this share of what a fresh region gives"
    )
    fresh_cone_deg: float = param(
        45.0, gt=0, le=180, doc="cone of directions a fresh region heads in"
    )
    fresh_clearance_m: float = param(
        1.5, ge=0, le=100, doc="the open area a fresh region heads for is this clear of B"
    )
    fresh_range_m: float = param(
        15.0, gt=0, le=60, doc="how far around the robot that area is looked for"
    )
    fresh_min_steps: int = param(
        40, ge=0, le=10_000_000, doc="less time left than this: no fresh region, roam"
    )
    way_overlap: float = param(
        1.0,
        ge=0,
        le=100,
        doc="meeting regions: cost per metre of a way in the swath of another's way (0: none)",
    )
    meeting_accept: str = param(
        "any",
        choices=("any", "worth"),
        doc='meeting regions: "worth": none more than 1 - min_fraction explored/outside/obstacle',
    )
    stuck_steps: int = param(
        30, ge=1, le=10_000_000, doc="no progress for this many steps: give up the target"
    )
    keep_share: float = param(
        0.5, ge=0, le=1, doc='reassign="keep": a member keeps its region if this much is left'
    )
    max_plans: int = param(
        40, ge=1, le=1_000_000, doc="re-plans of one travel goal before it is given up"
    )
    bug_max_steps: int = param(
        3_000, ge=1, le=200_000, doc="Distance Bug cell moves per zigzag detour (150 m of boundary)"
    )
    travel_bug_steps: int = param(
        12_000, ge=1, le=200_000, doc='travel="bug": cell moves before the robot counts as trapped'
    )
    # --- travel="dijkstra" only ------------------------------------------------------------
    soft_cost: float = param(
        40.0, ge=0, le=10_000, doc="extra metres per metre inside Z on a path avoiding Z"
    )
    trap_factor: float = param(
        1.5, gt=0, le=100, doc="trapped: the Z-avoiding path is longer than this x the shortest ..."
    )
    trap_slack_m: float = param(5.0, ge=0, le=1000, doc="... plus this: then cross Z, at trap_cost")
    trap_cost: float = param(
        3.0, ge=0, le=10_000, doc="extra metres per metre inside Z when trapped"
    )


def sos_params(ctx: StrategyContext) -> tuple[SOSParams, float]:
    """The run's parameters (parsed once, ``ctx.params``) and the margin width m in metres
    (InputError when m < 2r)."""
    params = ctx.params_as(SOSParams)
    m_cells = params.margin_cells
    if m_cells is None:
        m_cells = 2.0 * ctx.r_cells
    if m_cells < 2.0 * ctx.r_cells - 1e-9:
        raise InputError(
            f"margin_cells m = {m_cells:g} must be >= 2r = {2.0 * ctx.r_cells:g} cells "
            "(paper section III-E)"
        )
    return params, float(m_cells) * ctx.cell_m
