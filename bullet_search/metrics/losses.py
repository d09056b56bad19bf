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

from bullet_search.metrics.cellcrescent import CellCrescents, crescent_window, disk_window
from bullet_search.metrics.coverage import RobotSensed, SensedBits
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


def _cell_centred(centre: tuple[float, float] | None) -> bool:
    """Whether a sensing centre (x, y in cells) is a cell centre (None: no centre, true)."""
    if centre is None:
        return True
    return abs(centre[0] % 1.0 - 0.5) < 1e-9 and abs(centre[1] % 1.0 - 0.5) < 1e-9


def interruption_bucket(reason: str) -> str:
    """The loss bucket of an interruption reason (the loop's breakdown keys)."""
    if reason == "meeting":
        return "meeting"
    if reason.startswith("rendezvous"):
        return "rendezvous"
    return "interrupted"


def sensing_centre_cells(x_m: float, y_m: float, cell_m: float, snap: bool) -> tuple[float, float]:
    """The sensing centre in cell units: its cell centre when ``snap`` (grid), else exact."""
    cx, cy = x_m / cell_m, y_m / cell_m
    if snap:
        return (math.floor(cx) + 0.5, math.floor(cy) + 0.5)
    return (cx, cy)


def crescent_counts(
    centre: tuple[float, float],
    previous: tuple[float, float] | None,
    r_cells: float,
    grid_shape: tuple[int, int],
    sensed_before: np.ndarray | RobotSensed,
    footprint: Footprint,
    cache: dict[tuple, tuple[np.ndarray, int]] | None = None,
) -> tuple[int, int, int, int, int]:
    """(|C|, outside, own, unsensed, new) of the crescent C = D(centre) \\ D(previous).

    ``sensed_before`` is the robot's own (rows, cols) set of cells sensed before this step (a
    bool array, or the tracker's bits of that robot: only a window of it is read);
    ``unsensed`` counts crescent cells in the world neither sensed before nor now, ``new`` the
    crescent cells sensed now for the first time. ``previous`` None: C is the whole disk.
    ``cache`` (optional) keeps crescent masks and their sizes by the centres' offsets in their
    window: on the grid the centres are cell centres, so a run needs only a handful of them.
    """
    row0, row1, col0, col1 = crescent_window(centre, previous, r_cells)
    shape = (row1 - row0, col1 - col0)
    key = (
        round(centre[0] - col0, 9),
        round(centre[1] - row0, 9),
        None if previous is None else (round(previous[0] - col0, 9), round(previous[1] - row0, 9)),
        shape,
    )
    cached = None if cache is None else cache.get(key)
    if cached is None:
        crescent = disk_window(centre, r_cells, row0, col0, shape)
        if previous is not None:
            crescent &= ~disk_window(previous, r_cells, row0, col0, shape)
        cached = (crescent, int(np.count_nonzero(crescent)))
        if cache is not None:
            cache[key] = cached
    crescent, total = cached
    return _split(crescent, total, (row0, row1, col0, col1), grid_shape, sensed_before, footprint)


def crescent_counts_many(
    centres: list[tuple[float, float]],
    previous: list[tuple[float, float] | None],
    r_cells: float,
    grid_shape: tuple[int, int],
    sensed_before: list[np.ndarray | RobotSensed],
    footprints: list[Footprint],
) -> list[tuple[int, int, int, int, int]]:
    """``crescent_counts`` of several robots (no cache), the disks of all of them in one pass.

    Each robot's window is padded to the largest one; the padding lies outside both of its
    disks (the window has a one-cell margin round them), so it adds no crescent cell, and
    every cell's distance is computed as ``disk_window`` computes it: the same counts, with
    one set of numpy calls for the N disks instead of N (the per-step cost of the bullet
    backend's exact sensing centres, which the mask cache cannot serve).
    """
    if not centres:
        return []
    windows = [crescent_window(c, p, r_cells) for c, p in zip(centres, previous, strict=True)]
    bounds = np.array(windows, dtype=np.int64)  # (K, 4): row0, row1, col0, col1
    h = int((bounds[:, 1] - bounds[:, 0]).max())
    w = int((bounds[:, 3] - bounds[:, 2]).max())
    limit = r_cells**2 + 1e-9
    base_r = bounds[:, 0, None] + np.arange(h) + 0.5
    base_c = bounds[:, 2, None] + np.arange(w) + 0.5
    c = np.asarray(centres, dtype=float).reshape(-1, 2)

    def disks(xy: np.ndarray, rows0: np.ndarray, cols0: np.ndarray) -> np.ndarray:
        rows = rows0 - xy[:, 1, None]
        cols = cols0 - xy[:, 0, None]
        out: np.ndarray = (rows[:, :, None] ** 2 + cols[:, None, :] ** 2) <= limit
        return out

    crescent = disks(c, base_r, base_c)
    has_prev = np.array([p is not None for p in previous])
    if has_prev.all():
        crescent &= ~disks(np.asarray(previous, dtype=float), base_r, base_c)
    elif has_prev.any():
        p = np.array([q for q in previous if q is not None], dtype=float)
        crescent[has_prev] &= ~disks(p, base_r[has_prev], base_c[has_prev])
    totals = np.count_nonzero(crescent, axis=(1, 2)).tolist()
    out = []
    for k, (row0, row1, col0, col1) in enumerate(windows):
        mask = crescent[k, : row1 - row0, : col1 - col0]
        out.append(
            _split(
                mask,
                int(totals[k]),
                (row0, row1, col0, col1),
                grid_shape,
                sensed_before[k],
                footprints[k],
            )
        )
    return out


def _split(
    crescent: np.ndarray,
    total: int,
    window: tuple[int, int, int, int],
    grid_shape: tuple[int, int],
    sensed_before: np.ndarray | RobotSensed,
    footprint: Footprint,
) -> tuple[int, int, int, int, int]:
    """(|C|, outside, own, unsensed, new) of a crescent mask on its window (row0, row1, ...)."""
    row0, row1, col0, col1 = window
    rows, cols = grid_shape
    r_lo, r_hi = max(row0, 0), min(row1, rows)
    c_lo, c_hi = max(col0, 0), min(col1, cols)
    if r_lo >= r_hi or c_lo >= c_hi:
        return total, total, 0, 0, 0
    inside = crescent[r_lo - row0 : r_hi - row0, c_lo - col0 : c_hi - col0]
    n_inside = total if inside.shape == crescent.shape else int(np.count_nonzero(inside))
    # own: sensed before; the rest of the crescent in the world (inside and not mine) is new
    # where the footprint sensed it now, else unsensed
    mine = sensed_before[r_lo:r_hi, c_lo:c_hi] & inside
    own = int(np.count_nonzero(mine))
    new = 0
    fp_r0, fp_c0 = footprint.row0, footprint.col0
    fp_h, fp_w = footprint.free.shape
    fr0, fc0 = max(fp_r0, r_lo), max(fp_c0, c_lo)
    fr1, fc1 = min(fp_r0 + fp_h, r_hi), min(fp_c0 + fp_w, c_hi)
    if fr0 < fr1 and fc0 < fc1 and own < n_inside:
        now = footprint.sensed[fr0 - fp_r0 : fr1 - fp_r0, fc0 - fp_c0 : fc1 - fp_c0]
        win = (slice(fr0 - r_lo, fr1 - r_lo), slice(fc0 - c_lo, fc1 - c_lo))
        not_mine = inside[win] > mine[win]  # inside & ~mine (mine lies inside)
        new = int(np.count_nonzero(now & not_mine))
    unsensed = n_inside - own - new
    return total, total - n_inside, own, unsensed, new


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
            if not (_cell_centred(motion.centre_cells) and _cell_centred(previous)):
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
