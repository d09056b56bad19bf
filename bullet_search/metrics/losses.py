"""Where each robot's A(τ) goes: an exact, per-step loss accounting (docs/metrics.md).

A(τ) = π r² + 2 γ r τ (Table II) is a budget of *potential* cells: the first sensing of a run
can reveal at most π r² cells and every later step at most 2 γ r (the leading edge of the
sensing disk moved by γ cells). Each step, for each robot, the potential ``P`` of that step is
split into buckets that say what it became:

- the cells the robot sensed for the first time itself (``gained``) are credited by the team's
  ground truth to ``covered`` (free, first of the team), ``obstacle`` (occupied, first of the
  team) or ``others`` (another robot sensed it earlier, or in the same step with a lower id);
- the shortfall ``P - gained`` is explained by *why* the step did not gain it:

  * an interrupted step (the strategy or a meeting stopped the robot): ``meeting``,
    ``rendezvous`` (PRS travel and wait) or ``interrupted`` (any other reason);
  * a step without progress (moved less than ``PROGRESS_SHARE`` of γ): ``yielding`` when the
    backend held the robot back for another robot (bullet's avoidance filter), else
    ``turning`` when the heading changed by at least half the turn rate allows, else ``idle``;
  * a moving step: the *crescent* ``C`` (the cells whose centre is within r of the new sensing
    centre and not of the previous one) is split into ``outside`` (beyond the world), ``own``
    (cells the robot had sensed before), ``shadow`` (inside the world, never sensed by it and
    not sensed now: behind obstacles, lidar occlusion; minus any new cells sensed outside the
    crescent, e.g. a shadow seen from a new angle), and the newly sensed crescent cells (part of
    ``gained``). What remains, ``P - |C|``, is ``slow`` = 2 r (γ - d) for a move of d < γ cells
    (arriving, being blocked, turning on the way; ``yielding`` instead when the backend slowed
    or turned the robot for another robot) and ``slack`` = 2 r d - |C|, the difference
    between the continuous crescent and its cells (rasterisation; slightly negative on the grid,
    whose disk is 2r + 1 cells wide).

Over the run, ``unrun`` = 2 γ r (τ - T) holds the budget of steps not simulated (``--steps``)
and ``slack`` also takes A(τ) - (π r² + 2 γ r τ) (A(τ) is truncated to whole cells), so the
buckets add up exactly to A(τ) (to rounding of the float sums; tested on both backends).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bullet_search.metrics.cellcrescent import CellCrescents
from bullet_search.metrics.coverage import SensedBits
from bullet_search.metrics.crescent import (
    cell_centred,
    crescent_counts,
    crescent_counts_many,
    sensing_centre_cells,
)
from bullet_search.world.footprint import Footprint

BUCKETS = (
    "covered",
    "obstacle",
    "others",
    "own",
    "outside",
    "shadow",
    "slow",
    "turning",
    "idle",
    "yielding",
    "meeting",
    "rendezvous",
    "interrupted",
    "unrun",
    "slack",
)
"""The loss buckets, in the order tables and stacked bars show them."""

PROGRESS_SHARE = 0.05
"""A step moving less than this share of γ cells counts as a step without progress."""


@dataclass(frozen=True)
class StepMotion:
    """One robot's step as the accounting sees it.

    ``centre_cells`` is the sensing centre (x, y) in cell units (column, row; cell (r, c) has
    its centre at (c + 0.5, r + 0.5)); ``moved_cells`` the distance the robot moved this step;
    ``turn_rad`` the absolute heading change; ``reason`` the interruption reason or None;
    ``yielded`` whether the backend held the robot back for another robot (slowed, turned or
    stopped it against its follower's command).
    """

    centre_cells: tuple[float, float]
    moved_cells: float
    turn_rad: float
    reason: str | None
    yielded: bool = False


def interruption_bucket(reason: str) -> str:
    """The loss bucket of an interruption reason (the loop's breakdown keys)."""
    if reason == "meeting":
        return "meeting"
    if reason.startswith("rendezvous"):
        return "rendezvous"
    return "interrupted"


class LossLedger:
    """Accumulates every robot's buckets over a run (see the module docstring)."""

    def __init__(self, n_robots: int, r_cells: float, gamma: float, grid_shape: tuple[int, int]):
        self.r = float(r_cells)
        self.gamma = float(gamma)
        self.grid_shape = grid_shape
        # per robot, per bucket: Python floats (the same double additions as a float64
        # array, without a numpy scalar round trip per booking)
        self._books = [[0.0] * len(BUCKETS) for _ in range(n_robots)]
        self._index = {name: k for k, name in enumerate(BUCKETS)}
        self._previous: list[tuple[float, float] | None] = [None] * n_robots
        self._pending_new_in_crescent = [0] * n_robots
        self._pending_shortfall_bucket: list[str | None] = [None] * n_robots
        self._pending_potential = [0.0] * n_robots
        self._masks: dict[
            tuple, tuple[np.ndarray, int]
        ] = {}  # crescents of cell-centred disks (grid)
        self._cells = CellCrescents(self.r, grid_shape)  # the same, as cell offsets
        self.steps = 0

    @property
    def step_potential(self) -> float:
        """2 γ r: what a robot moving γ cells can newly sense per step."""
        return 2.0 * self.gamma * self.r

    @property
    def buckets(self) -> np.ndarray:
        """(N, len(BUCKETS)) float: the books so far (a new array)."""
        return np.array(self._books, dtype=float)

    def _add(self, i: int, name: str, value: float) -> None:
        self._books[i][self._index[name]] += value

    def observe(
        self,
        motions: list[StepMotion],
        footprints: list[Footprint],
        sensed_before: np.ndarray | SensedBits,
        max_turn_rad: float,
        initial: bool = False,
    ) -> None:
        """Account this step's geometry; call before the tracker adds ``footprints``.

        ``sensed_before`` is each robot's own cells sensed so far (free or occupied): an
        (N, rows, cols) bool array or the tracker's ``SensedBits``. The credit of the gained
        cells follows in ``credit``.
        """
        if not initial:
            self.steps += 1
        if len(footprints) != len(motions):
            raise ValueError(f"{len(motions)} motions but {len(footprints)} footprints")
        exact = []  # off-centre sensing centres (bullet): all their disks in one numpy pass
        for i, motion in enumerate(motions):
            potential = math.pi * self.r**2 if initial else self.step_potential
            self._pending_potential[i] = potential
            self._pending_new_in_crescent[i] = 0
            previous = None if initial else self._previous[i]
            self._previous[i] = motion.centre_cells
            no_progress = motion.moved_cells < PROGRESS_SHARE * self.gamma
            if motion.reason is not None and not initial:
                self._pending_shortfall_bucket[i] = interruption_bucket(motion.reason)
                continue
            if no_progress and not initial:
                turning = motion.turn_rad >= 0.5 * max_turn_rad
                self._pending_shortfall_bucket[i] = (
                    "yielding" if motion.yielded else "turning" if turning else "idle"
                )
                continue
            self._pending_shortfall_bucket[i] = None
            before = (
                sensed_before.robot(i)
                if isinstance(sensed_before, SensedBits)
                else sensed_before[i]
            )
            if not (cell_centred(motion.centre_cells) and cell_centred(previous)):
                exact.append((i, previous, before))
                continue
            if isinstance(before, np.ndarray) and before.flags.c_contiguous:
                # flat gathers of the crescent's cells (metrics/cellcrescent.py), same counts
                counts = self._cells.counts(motion.centre_cells, previous, before, footprints[i])
                self._book(i, motion, counts, initial)
                continue
            counts = crescent_counts(
                motion.centre_cells,
                previous,
                self.r,
                self.grid_shape,
                before,
                footprints[i],
                self._masks,  # grid: cell-centred disks, a handful of distinct crescents
            )
            self._book(i, motion, counts, initial)
        many = crescent_counts_many(
            [motions[i].centre_cells for i, _, _ in exact],
            [previous for _, previous, _ in exact],
            self.r,
            self.grid_shape,
            [before for _, _, before in exact],
            [footprints[i] for i, _, _ in exact],
        )
        for (i, _, _), counts in zip(exact, many, strict=True):
            self._book(i, motions[i], counts, initial)

    def _book(
        self,
        i: int,
        motion: StepMotion,
        counts: tuple[int, int, int, int, int],
        initial: bool,
    ) -> None:
        """Book one robot's crescent counts (``observe``)."""
        total, outside, own, unsensed, new = counts
        self._add(i, "outside", outside)
        self._add(i, "own", own)
        self._add(i, "shadow", unsensed)
        self._pending_new_in_crescent[i] = new
        if initial:
            self._add(i, "slack", math.pi * self.r**2 - total)
        else:
            d = min(motion.moved_cells, self.gamma)
            self._add(i, "yielding" if motion.yielded else "slow", 2.0 * self.r * (self.gamma - d))
            self._add(i, "slack", 2.0 * self.r * d - total)

    def credit(self, split: np.ndarray) -> None:
        """Add the gained cells: ``split`` (N, 3) = new-to-self covered, obstacle, others."""
        k = self._index
        covered_k, obstacle_k, others_k, shadow_k = (
            k["covered"],
            k["obstacle"],
            k["others"],
            k["shadow"],
        )
        rows = np.asarray(split, dtype=np.int64).tolist()
        for i, (covered, obstacle, others) in enumerate(rows):
            books = self._books[i]
            gained = covered + obstacle + others
            books[covered_k] += covered
            books[obstacle_k] += obstacle
            books[others_k] += others
            bucket = self._pending_shortfall_bucket[i]
            if bucket is not None:
                books[k[bucket]] += self._pending_potential[i] - gained
            else:
                # gains outside the crescent (e.g. an earlier shadow now in view) net off shadow
                books[shadow_k] += -(gained - self._pending_new_in_crescent[i])

    def finish(self, tau: int, area_max_cells: int) -> list[dict[str, float]]:
        """Close the books: ``unrun`` steps and the truncation of A(τ); per-robot bucket dicts."""
        out = []
        continuous = math.pi * self.r**2 + self.step_potential * tau
        books = self.buckets
        for i in range(books.shape[0]):
            row = books[i].copy()
            row[self._index["unrun"]] += self.step_potential * (tau - self.steps)
            row[self._index["slack"]] += area_max_cells - continuous
            out.append({name: round(float(row[k]), 6) for k, name in enumerate(BUCKETS)})
        return out


def step_motions(
    previous_poses: np.ndarray | None,
    poses: np.ndarray,
    reasons: dict[int, str],
    cell_m: float,
    snap_to_cell: bool,
    yielded: np.ndarray | None = None,
) -> list[StepMotion]:
    """Each robot's ``StepMotion`` from its poses before and after the step (x_m, y_m, yaw).

    ``yielded``: per robot, whether the backend held it back for another robot this step.
    """
    out = []
    pose_rows = np.asarray(poses, dtype=float).tolist()  # floats: the same arithmetic, faster
    if previous_poses is None:
        for x, y, _ in pose_rows:
            out.append(StepMotion(sensing_centre_cells(x, y, cell_m, snap_to_cell), 0.0, 0.0, None))
        return out
    prev_rows = np.asarray(previous_poses, dtype=float).tolist()
    for i, ((x, y, yaw), (px, py, pyaw)) in enumerate(zip(pose_rows, prev_rows, strict=True)):
        centre = sensing_centre_cells(x, y, cell_m, snap_to_cell)
        moved = float(np.hypot(x - px, y - py)) / cell_m
        turn = abs((yaw - pyaw + math.pi) % (2 * math.pi) - math.pi)
        held = bool(yielded[i]) if yielded is not None else False
        out.append(StepMotion(centre, moved, turn, reasons.get(i), held))
    return out
