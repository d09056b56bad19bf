"""The loss accounting on known geometry (metrics/losses.py, docs/metrics.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bullet_search.backends.base import BackendParams, Footprint
from bullet_search.backends.grid import GridBackend, disk_mask
from bullet_search.metrics.budget import max_area_cells
from bullet_search.metrics.coverage import CoverageTracker, SensedBits
from bullet_search.metrics.crescent import crescent_counts, crescent_counts_many
from bullet_search.metrics.losses import (
    BUCKETS,
    LossLedger,
    StepMotion,
    interruption_bucket,
    step_motions,
)
from bullet_search.world.model import Box, StartArea, World
from bullet_search.world.raster import rasterize_obstacles

CELL = 0.05
R = 5.0  # cells
DISK = int(disk_mask(R).sum())  # 81 lattice cells for r = 5


def _world(boxes=()):
    return World(
        name="losses",
        width_m=4.0,
        height_m=2.0,
        cell_m=CELL,
        start_area=StartArea((1.0, 1.0), (0.5, 0.5)),
        boxes=tuple(boxes),
    )


class _Replay:
    """Drive the grid backend through given poses and keep the books like the loop does."""

    def __init__(self, world, starts):
        self.truth = rasterize_obstacles(world)
        self.backend = GridBackend()
        params = BackendParams(0.1, CELL / 0.1, 2.0, R * CELL, 0.15)
        self.backend.reset(world, self.truth, np.asarray(starts, float), params)
        self.tracker = CoverageTracker(~self.truth, len(starts))
        self.ledger = LossLedger(len(starts), R, 1.0, world.shape)
        self.max_turn = 2.0 * 0.1
        self._sense(None, {})

    def _sense(self, previous, reasons):
        fps = self.backend.sense()
        motions = step_motions(previous, self.backend.poses(), reasons, CELL, True)
        self.ledger.observe(motions, fps, self.tracker.sensed_any, self.max_turn, previous is None)
        self.tracker.update(fps)
        self.ledger.credit(self.tracker.last_split)

    def step(self, poses, reasons=None):
        previous = self.backend.poses()
        self.backend._poses = np.asarray(poses, float).copy()
        self._sense(previous, reasons or {})

    def books(self, tau):
        return self.ledger.finish(tau, max_area_cells(R, 1.0, tau))


def test_a_straight_sweep_then_standing_still_adds_up_exactly():
    box = Box((1.2, 1.0), (0.2, 0.2), 0.0)  # a few cells inside the swept band (rows 15-25)
    rep = _Replay(_world([box]), [[0.525, 1.025, 0.0]])
    for k in range(1, 21):  # 20 steps of exactly γ = 1 cell along +x
        rep.step([[0.525 + k * CELL, 1.025, 0.0]])
    rep.step([[0.525 + 19 * CELL, 1.025, 0.0]])  # one back: its west rim re-senses 2r + 1 cells
    for _ in range(5):  # 5 steps without progress
        rep.step([[0.525 + 19 * CELL, 1.025, 0.0]])
    for _ in range(3):  # 3 steps in a meeting
        rep.step([[0.525 + 19 * CELL, 1.025, 0.0]], {0: "meeting"})
    tau = 29
    (books,) = rep.books(tau)
    assert list(books) == list(BUCKETS)
    assert sum(books.values()) == pytest.approx(max_area_cells(R, 1.0, tau), abs=1e-9)
    swept = DISK + 20 * (2 * int(R) + 1)  # a one-cell move reveals one column: 2r + 1 cells
    occupied = int(rep.truth.sum())
    rows, cols = np.nonzero(rep.truth)
    assert occupied > 0 and rows.min() >= 15 and rows.max() <= 25 and cols.max() <= 35
    assert books["covered"] == swept - occupied and books["obstacle"] == occupied
    assert rep.tracker.explored_cells[0] == swept
    assert books["idle"] == 5 * 2 * R and books["meeting"] == 3 * 2 * R
    assert books["own"] == 2 * int(R) + 1
    assert books["outside"] == books["others"] == books["slow"] == 0
    continuous = math.pi * R**2 + 2 * R * tau
    expected_slack = (math.pi * R**2 - DISK) - 21 + (max_area_cells(R, 1.0, tau) - continuous)
    assert books["slack"] == pytest.approx(expected_slack, abs=1e-9)


def test_outside_others_slow_and_unrun():
    # both robots start in the westmost column, in the same cell: robot 1 gains nothing first
    rep = _Replay(_world(), [[0.01, 1.025, 0.0], [0.01, 1.025, 0.0]])
    rep.step([[0.035, 1.025, 0.0]] * 2)  # half a cell, still in the same cell
    rep.step([[0.085, 1.025, 0.0]] * 2)  # one cell on: a new column of 2r + 1 cells
    (b0, b1) = rep.books(tau=5)
    column = 2 * int(R) + 1
    west = (DISK - column) // 2  # the start disk's cells west of its centre column
    assert b0["outside"] == b1["outside"] == west
    assert b0["covered"] == DISK - west + column and b0["others"] == 0
    assert b1["covered"] == 0 and b1["others"] == DISK - west + column
    assert b0["slow"] == b1["slow"] == pytest.approx(2 * R * 0.5)
    assert b0["unrun"] == b1["unrun"] == pytest.approx(3 * 2 * R)
    for books in (b0, b1):
        assert sum(books.values()) == pytest.approx(max_area_cells(R, 1.0, 5), abs=1e-9)


def test_crescent_counts_own_and_unsensed_cells():
    shape = (40, 80)
    before = np.zeros(shape, bool)
    before[:, :11] = True  # everything west of column 11 was sensed before
    disk = disk_mask(R)
    d = disk.shape[0]
    free = disk.copy()
    free[: d // 2, :] = False  # the lidar saw only the northern half now (a shadow)
    fp = Footprint(20 - d // 2, 11 - d // 2, free, np.zeros_like(free))
    total, outside, own, unsensed, new = crescent_counts(
        (11.5, 20.5), (10.5, 20.5), R, shape, before, fp
    )
    # the crescent is column 16 (the disk's east rim moved one column): 11 cells, 1 + 2*5 rows
    assert (total, outside, own) == (11, 0, 0)
    assert new == int(R) + 1 and unsensed == int(R)  # rows 20..25 seen now, rows 15..19 not
    before[:, :17] = True
    assert crescent_counts((11.5, 20.5), (10.5, 20.5), R, shape, before, fp)[2] == 11


_EMPTY = Footprint(0, 0, np.zeros((1, 1), bool), np.zeros((1, 1), bool))
_BEFORE = np.zeros((1, 40, 80), bool)


def _one_robot_ledger(*motions: StepMotion) -> LossLedger:
    """A one-robot ledger after a first sensing at (10.5, 10.5) and then ``motions``, each a
    step that senses nothing."""
    ledger = LossLedger(1, R, 1.0, (40, 80))
    ledger.observe([StepMotion((10.5, 10.5), 0.0, 0.0, None)], [_EMPTY], _BEFORE, 0.2, True)
    ledger.credit(np.zeros((1, 3)))
    for motion in motions:
        ledger.observe([motion], [_EMPTY], _BEFORE, 0.2)
        ledger.credit(np.zeros((1, 3)))
    return ledger


def test_turning_in_place_and_interruption_reasons():
    ledger = _one_robot_ledger(
        *(
            StepMotion((10.5, 10.5), 0.0, turn, reason)
            for turn, reason in ((0.2, None), (0.05, None), (0.0, "rendezvous_wait"), (0.0, "x"))
        )
    )
    (books,) = ledger.finish(4, max_area_cells(R, 1.0, 4))
    step = 2 * R
    assert (books["turning"], books["idle"]) == (step, step)
    assert (books["rendezvous"], books["interrupted"]) == (step, step)
    assert [interruption_bucket(x) for x in ("meeting", "rendezvous_travel", "x")] == [
        "meeting",
        "rendezvous",
        "interrupted",
    ]


def test_steps_held_back_for_another_robot_are_yielding():
    # held on the spot turning (not ``turning``), held standing (not ``idle``), then slowed to
    # 0.4 of γ: its shortfall 2 r (γ - d) is ``yielding``, not ``slow``
    ledger = _one_robot_ledger(
        StepMotion((10.5, 10.5), 0.0, 0.2, None, True),
        StepMotion((10.5, 10.5), 0.0, 0.0, None, True),
        StepMotion((10.9, 10.5), 0.4, 0.0, None, True),
    )
    (books,) = ledger.finish(3, max_area_cells(R, 1.0, 3))
    step = 2 * R
    assert books["yielding"] == pytest.approx(2 * step + step * 0.6)
    assert books["turning"] == books["idle"] == books["slow"] == 0
    assert sum(books.values()) == pytest.approx(max_area_cells(R, 1.0, 3), abs=1e-9)
    # an interruption outranks a yield: a robot frozen in a meeting is in ``meeting``
    ledger = _one_robot_ledger(StepMotion((10.5, 10.5), 0.0, 0.0, "meeting", True))
    (books,) = ledger.finish(1, max_area_cells(R, 1.0, 1))
    assert books["meeting"] == step and books["yielding"] == 0


def test_step_motions_carry_the_backends_yields():
    prev = np.array([[1.0, 1.0, 0.0], [2.0, 1.0, 0.0]])
    now = prev + [[0.05, 0.0, 0.0], [0.0, 0.0, 0.1]]
    flags = [m.yielded for m in step_motions(prev, now, {}, CELL, False, np.array([False, True]))]
    assert flags == [False, True]
    assert [m.yielded for m in step_motions(prev, now, {}, CELL, False)] == [False, False]


def test_the_mask_cache_changes_nothing():
    shape = (40, 80)
    rng = np.random.default_rng(3)
    before = rng.random(shape) < 0.5
    disk = disk_mask(R)
    fp = Footprint(15, 15, disk, np.zeros_like(disk))
    cache: dict = {}
    for centre, previous in [((20.5, 20.5), (19.5, 20.5)), ((20.5, 20.5), (19.5, 19.5))] * 2:
        plain = crescent_counts(centre, previous, R, shape, before, fp)
        assert crescent_counts(centre, previous, R, shape, before, fp, cache) == plain
    assert len(cache) == 2  # one mask per distinct move


def test_the_batched_crescents_equal_one_at_a_time():
    """Off-centre disks (bullet), on and off the grid's edges, first steps included."""
    shape = (40, 60)
    rng = np.random.default_rng(5)
    bits = SensedBits(shape, 9, packed=True)
    for i in range(9):
        bits.add(i, slice(0, 40), slice(0, 60), rng.random(shape) < 0.4)
    for trial in range(40):
        n = int(rng.integers(1, 10))
        centres = [(float(rng.uniform(-8, 68)), float(rng.uniform(-8, 48))) for _ in range(n)]
        previous: list[tuple[float, float] | None] = []
        for k, (x, y) in enumerate(centres):
            step = rng.uniform(0.0, 1.5, 2) * rng.choice([-1, 1], 2)
            previous.append(None if (trial + k) % 5 == 0 else (x + step[0], y + step[1]))
        footprints = []
        for x, y in centres:  # footprints are clipped to the grid, as the backends clip them
            r0, c0 = min(max(int(y) - 6, 0), 40), min(max(int(x) - 6, 0), 60)
            h, w = min(r0 + 13, 40) - r0, min(c0 + 13, 60) - c0
            free = rng.random((h, w)) < 0.7
            footprints.append(Footprint(r0, c0, free, ~free & (rng.random((h, w)) < 0.2)))
        robots = [bits.robot(int(i)) for i in rng.integers(0, 9, n)]  # packed windows
        many = crescent_counts_many(centres, previous, R, shape, robots, footprints)
        one = [
            crescent_counts(c, p, R, shape, b, fp)
            for c, p, b, fp in zip(centres, previous, robots, footprints, strict=True)
        ]
        assert many == one


def test_sensed_bits_hold_each_robot_apart():
    for n, packed in ((3, False), (3, True), (8, True), (9, True), (33, True), (70, True)):
        bits = SensedBits((4, 5), n, packed)
        dense = np.zeros((n, 4, 5), bool)
        rng = np.random.default_rng(n)
        for _ in range(3 * n):
            i = int(rng.integers(n))
            cells = rng.random((2, 3)) < 0.5
            bits.add(i, slice(1, 3), slice(2, 5), cells)
            dense[i, 1:3, 2:5] |= cells
        assert np.array_equal(bits.dense(), dense)
        assert np.array_equal(bits.robot(n - 1)[0:4, 0:5], dense[n - 1])
    assert not SensedBits((480, 600), 16).packed  # the default run: one byte per robot-cell
    assert SensedBits((1920, 2400), 64).packed  # 64 robots in 96 x 120 m: bits
