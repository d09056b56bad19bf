"""Statistics over a store, the way the paper reports them (section IV).

Coverage is pooled over the robots of all runs of a group (backend, variant, N, strategy):
mean and population std (ddof = 0, as ``team_metrics``) of every robot's coverage in % of
A(τ). The std is the paper's *sustainability* (smaller is more sustainable); the mean of the
robots' interrupted % of τ is its *interruptibility*.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from bullet_search.experiments.store import Store
from bullet_search.simulation.result import _r

if TYPE_CHECKING:
    from bullet_search.experiments.table import Table

PAPER_COVERAGE: dict[tuple[int, str], tuple[float, float]] = {
    (2, "sos"): (87.857, 0.437),
    (2, "ars"): (78.224, 3.715),
    (2, "prs"): (50.755, 0.326),
    (8, "sos"): (83.140, 6.913),
    (8, "ars"): (68.108, 13.189),
    (8, "prs"): (37.016, 4.269),
    (10, "sos"): (80.239, 5.909),
    (10, "ars"): (63.053, 13.046),
    (10, "prs"): (31.090, 2.574),
}
"""The paper's coverage, % of A(τ), mean ± std over robots (N = 2 one shot; 8, 10: 150 runs)."""
PAPER_EXPERIMENT = {2: "one shot", 8: "150 runs", 10: "150 runs"}
PAPER_PRS_INTERRUPTED_N2_PCT = 49.0
"""PRS's interruptibility with N = 2: "roughly 49% of the search time"."""
STRATEGY_ORDER = ("sos", "ars", "prs")


def strategy_sort_key(name: str) -> tuple[int, str]:
    """sos, ars, prs first (the paper's order), then the others by name."""
    return (STRATEGY_ORDER.index(name) if name in STRATEGY_ORDER else len(STRATEGY_ORDER), name)


@dataclass(frozen=True)
class GroupKey:
    backend: str
    variant: str
    n_robots: int
    strategy: str

    def sort_key(self) -> tuple:
        return (self.backend, self.variant, self.n_robots, strategy_sort_key(self.strategy))


@dataclass(frozen=True)
class GroupStats:
    """Pooled statistics of one group of ok runs."""

    key: GroupKey
    runs: int
    robots: int
    worlds: tuple[str, ...]
    coverage_mean_pct: float
    coverage_std_pct: float
    interrupted_mean_pct: float
    run_mean_min_pct: float
    run_mean_max_pct: float
    taus: tuple[int, ...] = ()
    area_max_cells: tuple[int, ...] = ()
    explored_mean_pct: float | None = None  # every cell first sensed (docs/metrics.md)
    explored_std_pct: float | None = None

    @property
    def paper(self) -> tuple[float, float] | None:
        return PAPER_COVERAGE.get((self.key.n_robots, self.key.strategy))


def group_stats(store: Store, hashes: set[str] | None = None) -> dict[GroupKey, GroupStats]:
    """Pooled statistics per (backend, variant, N, strategy) of the ok runs (of ``hashes``)."""
    sql = (
        "SELECT r.hash, r.backend, r.variant, r.n_robots, r.strategy, r.world, r.tau, "
        "r.area_max_cells, b.coverage_pct, b.interrupted_pct, b.explored_pct "
        "FROM robots b JOIN runs r ON r.hash = b.hash WHERE r.status = 'ok'"
    )
    cov: dict[GroupKey, list[float]] = defaultdict(list)
    inter: dict[GroupKey, list[float]] = defaultdict(list)
    per_run: dict[GroupKey, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    worlds: dict[GroupKey, set[str]] = defaultdict(set)
    budgets: dict[GroupKey, set[tuple[int, int]]] = defaultdict(set)
    explored: dict[GroupKey, list[float | None]] = defaultdict(list)
    for h, backend, variant, n, strategy, world, tau, area, c, i, e in store.conn.execute(sql):
        if hashes is not None and h not in hashes:
            continue
        key = GroupKey(backend, variant, n, strategy)
        cov[key].append(c)
        explored[key].append(e)
        inter[key].append(i)
        per_run[key][h].append(c)
        worlds[key].add(world)
        budgets[key].add((tau, area))
    out = {}
    for key in sorted(cov, key=GroupKey.sort_key):
        c = np.asarray(cov[key], dtype=float)
        run_means = [float(np.mean(v)) for v in per_run[key].values()]
        e = explored[key]
        ex = np.asarray(e, dtype=float) if all(v is not None for v in e) else None
        out[key] = GroupStats(
            key=key,
            runs=len(per_run[key]),
            robots=int(c.size),
            worlds=tuple(sorted(worlds[key])),
            coverage_mean_pct=_r(float(c.mean()), 3),
            coverage_std_pct=_r(float(c.std()), 3),
            interrupted_mean_pct=_r(float(np.mean(inter[key])), 3),
            run_mean_min_pct=_r(min(run_means), 3),
            run_mean_max_pct=_r(max(run_means), 3),
            taus=tuple(sorted({t for t, _ in budgets[key]})),
            area_max_cells=tuple(sorted({a for _, a in budgets[key]})),
            explored_mean_pct=None if ex is None else _r(ex.mean(), 3),
            explored_std_pct=None if ex is None else _r(ex.std(), 3),
        )
    return out


@dataclass(frozen=True)
class Claim:
    text: str
    holds: bool | None  # None: not checkable (a strategy missing)


def paper_claims(
    stats: dict[GroupKey, GroupStats], backend: str, variant: str, n_robots: int
) -> list[Claim]:
    """The paper's claims for one team size: SOS covers most, PRS least but is the most
    sustainable, SOS is more sustainable than ARS."""
    by = {
        k.strategy: s
        for k, s in stats.items()
        if (k.backend, k.variant, k.n_robots) == (backend, variant, n_robots)
    }
    if not all(s in by for s in STRATEGY_ORDER):
        return []
    sos, ars, prs = (by[s] for s in STRATEGY_ORDER)
    return [
        Claim(
            "SOS covers most",
            sos.coverage_mean_pct > max(ars.coverage_mean_pct, prs.coverage_mean_pct),
        ),
        Claim(
            "PRS covers least",
            prs.coverage_mean_pct < min(sos.coverage_mean_pct, ars.coverage_mean_pct),
        ),
        Claim(
            "PRS is the most sustainable (smallest std)",
            prs.coverage_std_pct < min(sos.coverage_std_pct, ars.coverage_std_pct),
        ),
        Claim("SOS is more sustainable than ARS", sos.coverage_std_pct < ars.coverage_std_pct),
    ]


def ranking(
    stats: dict[GroupKey, GroupStats], backend: str, variant: str, n_robots: int
) -> list[tuple[str, ...]]:
    """Strategies of one (backend, variant, N) by mean coverage, best first; ties grouped."""
    group = [
        s
        for k, s in stats.items()
        if (k.backend, k.variant, k.n_robots) == (backend, variant, n_robots)
    ]
    group.sort(key=lambda s: (-s.coverage_mean_pct, s.key.strategy))
    out: list[tuple[str, ...]] = []
    last: float | None = None
    for s in group:
        if last is not None and s.coverage_mean_pct == last:
            out[-1] = (*out[-1], s.key.strategy)
        else:
            out.append((s.key.strategy,))
        last = s.coverage_mean_pct
    return out


def ranking_text(order: list[tuple[str, ...]]) -> str:
    """``sos > ars = frontier > prs``."""
    return " > ".join(" = ".join(tie) for tie in order)


def representative_runs(store: Store) -> dict[GroupKey, str]:
    """Per group, the run shown as its one-shot: first world by name, then lowest seed."""
    best: dict[GroupKey, tuple[tuple[str, int], str]] = {}
    for h, backend, variant, n, strategy, world, seed in store.conn.execute(
        "SELECT hash, backend, variant, n_robots, strategy, world, seed FROM runs "
        "WHERE status = 'ok'"
    ):
        key = GroupKey(backend, variant, n, strategy)
        rank = (world, seed)
        if key not in best or rank < best[key][0]:
            best[key] = (rank, h)
    return {key: h for key, (_, h) in best.items()}


def store_table(store: Store) -> Table:
    """What a store holds: runs per cell (backend x variant x N x strategy x world)."""
    from bullet_search.experiments.table import Table

    cells = store.cell_counts()
    rows: list[list[Any]] = [
        [b, v or "-", n, s, w, ok, failed] for w, s, n, b, v, ok, failed in cells
    ]
    total_ok = sum(c[5] for c in cells)
    total_failed = sum(c[6] for c in cells)
    head = f"{store.path}: {total_ok + total_failed} runs ({total_ok} ok, {total_failed} failed)"
    headers = ["backend", "variant", "N", "strategy", "world", "ok", "failed"]
    return Table(
        "runs", headers, rows, title=head if cells else f"{store.path}: empty store (0 runs)"
    )


def store_summary(store: Store) -> str:
    """``store_table`` as text."""
    from bullet_search.experiments.table import format_table

    table = store_table(store)
    if not table.rows:
        return table.title
    return table.title + "\n" + format_table(table.headers, table.rows)
