"""The strategy interface: one Agent (a robot's mind) per robot, one Strategy per run.

Per-agent dict API in the style of PettingZoo: each step the simulation asks every active
robot's agent for an action from a ``RobotView`` holding only what that robot knows (its pose,
its own map, the step). A strategy that coordinates implements ``coordinate``, called by the
simulation for each meeting after the shared machinery has elected the leader and fused the
maps (docs/design.md, "The tick"). Agents never see the simulator's ground truth.
"""

from __future__ import annotations

import dataclasses
from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, TypeVar

import numpy as np

from bullet_search.coordination.fusion import History
from bullet_search.maps.occupancy import OccupancyMap
from bullet_search.strategies.params import StrategyParams, parse_params

P = TypeVar("P", bound=StrategyParams)


@dataclass(frozen=True)
class StrategyContext:
    """Run-wide constants every robot knows (the paper's model; docs/design.md, "Units")."""

    n_robots: int
    cell_m: float
    grid_shape: tuple[int, int]
    r_cells: float
    gamma: float
    tau_steps: int
    area_max_cells: int
    dt_s: float
    max_speed_mps: float
    robot_radius_m: float
    inflate_cells: int
    waypoint_tolerance_m: float
    meeting_steps: int
    comm_range_m: float
    # The strategy's parameters, parsed once (``Strategy.parse_params``): its ``params_type``
    # dataclass, or the plain dict a strategy without one (``params_type = None``) was given.
    params: StrategyParams | dict[str, Any] = field(default_factory=dict)

    @property
    def r_m(self) -> float:
        return self.r_cells * self.cell_m

    def params_as(self, params_type: type[P]) -> P:
        """``params``, which must be a ``params_type`` (a TypeError names what it is instead)."""
        if not isinstance(self.params, params_type):
            raise TypeError(
                f"the context's strategy parameters are a {type(self.params).__name__}, not a "
                f"{params_type.__name__}: make them with the strategy's parse_params"
            )
        return self.params


@dataclass
class RobotView:
    """What one robot knows when it decides."""

    robot_id: int
    step: int
    pose: np.ndarray  # x_m, y_m, yaw_rad
    map: OccupancyMap

    @property
    def xy_m(self) -> np.ndarray:
        return self.pose[:2]


@dataclass(frozen=True)
class Idle:
    """Stand still this step; ``interrupted`` counts the step as coordination time."""

    interrupted: bool = False
    reason: str = "strategy"  # the interruptibility breakdown key when interrupted


@dataclass(frozen=True)
class FollowPath:
    """Drive along these waypoints (metres, world frame)."""

    waypoints_m: np.ndarray
    interrupted: bool = False
    reason: str = "strategy"  # e.g. "rendezvous_travel" (PRS); used when interrupted


Action = Idle | FollowPath


class Agent(ABC):
    """One robot's decision making; holds that robot's own memory only."""

    def __init__(self, robot_id: int, ctx: StrategyContext, rng: np.random.Generator) -> None:
        self.robot_id = robot_id
        self.ctx = ctx
        self.rng = rng
        self.history = History()  # H_i: what this robot knows of others' assignments (eq. 8)

    @abstractmethod
    def act(self, view: RobotView) -> Action:
        """Choose this step's action."""

    def on_map_replaced(self) -> None:  # noqa: B027 - optional hook
        """Called after a meeting replaced this robot's map with the fused one."""

    def snapshot(self) -> dict[str, Any]:
        """Strategy state worth drawing or saving (e.g. the current sector or region)."""
        return {}


class Strategy(ABC):
    """A coordination strategy: makes agents and, if it coordinates, plans at meetings."""

    name: ClassVar[str] = ""
    coordinates: ClassVar[bool] = False
    description: ClassVar[str] = ""
    # The declared parameters (a StrategyParams dataclass). None: undeclared, ``ctx.params``
    # is the plain dict given, unchecked (plug-ins written before parameters were declared).
    params_type: ClassVar[type[StrategyParams] | None] = None
    # The paper's section the strategy follows ("" when not the paper's, e.g. a baseline),
    # and parameters whose default a bundle such as sos-plus sets first (listed by
    # ``bullet-search strategies``).
    paper_section: ClassVar[str] = ""
    variant_defaults: ClassVar[tuple[tuple[str, Any], ...]] = ()

    def __init__(self, ctx: StrategyContext, rng: np.random.Generator) -> None:
        self.ctx = ctx
        self.rng = rng

    @classmethod
    def parse_params(cls, raw: Mapping[str, Any] | None) -> StrategyParams | dict[str, Any]:
        """This strategy's validated parameters (``params_type``), InputError on a bad entry.

        ``variant_defaults`` are set first, for the keys ``raw`` does not give. The simulation
        calls this once per run and puts the result in ``StrategyContext.params``.
        """
        if cls.params_type is None:
            return dict(raw or {})
        params = parse_params(cls.params_type, raw, cls.name)
        given = set(raw or {})
        bundle = {k: v for k, v in cls.variant_defaults if k not in given}
        return dataclasses.replace(params, **bundle) if bundle else params

    @abstractmethod
    def make_agent(self, robot_id: int) -> Agent:
        """A fresh agent for robot ``robot_id``."""

    def coordinate(  # noqa: B027 - optional hook
        self,
        meeting: Any,
        agents: dict[int, Agent],
        views: dict[int, RobotView],
        fused_map: np.ndarray,
        fused_history: History,
    ) -> None:
        """The leader's planning at a meeting (Algorithm 2), on the group's fused knowledge.

        Write each member's new assignment into ``fused_history`` (it is then replied to every
        member) and set the members' agents' plans. Default: nothing.
        """

    def replies_fused_map(self) -> bool:
        """Does the leader's reply (Algorithm 2) carry its fused map to every member?

        Default False: the paper's reply carries H, the frame and X_j, and each member keeps
        the map Algorithm 1 left it (fused along the tree towards the leader). A strategy with
        the variant ``map_reply="broadcast"`` returns True.
        """
        return False

    def scheduled_meetings(
        self, step: int, agents: dict[int, Agent], positions_m: np.ndarray, active: np.ndarray
    ) -> Sequence[Sequence[int]]:
        """Groups of robots to coordinate at ``step`` besides the detected meetings.

        Called every step before meeting detection, with every robot's position (N, 2) and
        whether it is free to meet. A strategy that schedules meetings (PRS's rendezvous)
        overrides this; the default schedules none.
        """
        return ()

    def outputs(self, agents: dict[int, Agent]) -> dict[str, Any]:
        """Strategy-specific entries for result.json."""
        return {}
