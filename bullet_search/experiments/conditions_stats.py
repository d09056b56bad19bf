"""The conditions study over a store: statistics per condition and the paper's claims in each.

A condition is (start, obstacle cover %) of a study world (``conditions.condition_of``); its
statistics are ``summary.group_stats`` over the ok runs on its worlds, per (backend, variant,
N, strategy): coverage pooled over every robot of every run, mean and population std (the
paper's sustainability). The claims (paper section IV): SOS covers more than ARS, ARS more than
PRS, SOS's std is below ARS's, PRS's std is the smallest; each with its margin in points
(positive: the claim holds by that much).
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

from bullet_search.experiments.conditions import COVERS_PCT, START_PLACES, condition_of
from bullet_search.experiments.store import Store
from bullet_search.experiments.summary import GroupStats, group_stats


@dataclass(frozen=True)
class CellKey:
    """One condition of the study for one (backend, variant, N, strategy)."""

    backend: str
    variant: str
    n_robots: int
    start: str
    cover_pct: int
    strategy: str


@dataclass(frozen=True)
class Cell:
    """The numbers the report shows for one CellKey."""

    coverage_mean_pct: float
    coverage_std_pct: float
    runs: int
    worlds: int


def condition_stats(store: Store) -> dict[CellKey, Cell]:
    """Statistics per condition of every ok run on a study world (empty: no study here)."""
    by_condition: dict[tuple[str, int], set[str]] = defaultdict(set)
    for run_hash, world in store.conn.execute("SELECT hash, world FROM runs WHERE status = 'ok'"):
        condition = condition_of(world)
        if condition is not None:
            by_condition[condition].add(run_hash)
    out: dict[CellKey, Cell] = {}
    order = {(s, c): i for i, (s, c) in enumerate((s, c) for s in START_PLACES for c in COVERS_PCT)}
    for (start, cover), hashes in sorted(by_condition.items(), key=lambda kv: order[kv[0]]):
        for key, s in group_stats(store, hashes).items():
            out[CellKey(key.backend, key.variant, key.n_robots, start, cover, key.strategy)] = (
                _cell(s)
            )
    return out


def _cell(s: GroupStats) -> Cell:
    return Cell(s.coverage_mean_pct, s.coverage_std_pct, s.runs, len(s.worlds))


@dataclass(frozen=True)
class Margins:
    """The paper's four claims in one condition, as margins in points (> 0: holds)."""

    sos_over_ars: float  # SOS mean − ARS mean
    ars_over_prs: float  # ARS mean − PRS mean
    sos_std_below_ars: float  # ARS std − SOS std
    prs_most_even: float  # min(SOS std, ARS std) − PRS std


def margins(sos: Cell, ars: Cell, prs: Cell) -> Margins:
    return Margins(
        sos.coverage_mean_pct - ars.coverage_mean_pct,
        ars.coverage_mean_pct - prs.coverage_mean_pct,
        ars.coverage_std_pct - sos.coverage_std_pct,
        min(sos.coverage_std_pct, ars.coverage_std_pct) - prs.coverage_std_pct,
    )


CLAIM_HEADERS = [
    "backend",
    "N",
    "start",
    "cover %",
    "runs",
    "SOS %",
    "ARS %",
    "PRS %",
    "SOS > ARS",
    "ARS > PRS",
    "std SOS < ARS",
    "PRS most even",
]
CLAIM_NAMES = ("SOS > ARS", "ARS > PRS", "std SOS < ARS", "PRS most even")


def _pm(c: Cell) -> str:
    return f"{c.coverage_mean_pct:.1f} ± {c.coverage_std_pct:.1f}"


def _margin(value: float) -> str:
    return f"{value:+.2f} {'yes' if value > 0 else 'no'}"


def claim_rows(cells: dict[CellKey, Cell]) -> list[list[str]]:
    """One row per (backend, variant, N, start, cover) holding SOS, ARS and PRS."""
    rows = []
    for group, by in _groups(cells).items():
        backend, variant, n, start, cover = group
        m = margins(by["sos"], by["ars"], by["prs"])
        rows.append(
            [
                backend + (f" ({variant})" if variant else ""),
                str(n),
                start,
                str(cover),
                "/".join(str(by[s].runs) for s in ("sos", "ars", "prs")),
                *(_pm(by[s]) for s in ("sos", "ars", "prs")),
                *(_margin(v) for v in _values(m)),
            ]
        )
    return rows


def _values(m: Margins) -> tuple[float, float, float, float]:
    return (m.sos_over_ars, m.ars_over_prs, m.sos_std_below_ars, m.prs_most_even)


def _groups(cells: dict[CellKey, Cell]) -> dict[tuple, dict[str, Cell]]:
    groups: dict[tuple, dict[str, Cell]] = defaultdict(dict)
    for k, c in cells.items():
        groups[(k.backend, k.variant, k.n_robots, k.start, k.cover_pct)][k.strategy] = c
    complete = {g: by for g, by in groups.items() if all(s in by for s in ("sos", "ars", "prs"))}
    return dict(sorted(complete.items(), key=lambda kv: _group_order(kv[0])))


def _group_order(group: tuple) -> tuple:
    backend, variant, n, start, cover = group
    return (backend, variant, n, START_PLACES.index(start), cover)


def claim_tally(cells: dict[CellKey, Cell]) -> list[list[str]]:
    """Per (backend, variant, N, start): in how many covers each claim holds."""
    tally: dict[tuple, list[int]] = {}
    for group, by in _groups(cells).items():
        key = group[:4]
        counts = tally.setdefault(key, [0, 0, 0, 0, 0])
        for i, value in enumerate(_values(margins(by["sos"], by["ars"], by["prs"]))):
            counts[i] += value > 0
        counts[4] += 1
    return [
        [
            backend + (f" ({variant})" if variant else ""),
            str(n),
            start,
            *(f"{c}/{counts[4]}" for c in counts[:4]),
        ]
        for (backend, variant, n, start), counts in tally.items()
    ]


TALLY_HEADERS = ["backend", "N", "start", *CLAIM_NAMES]
