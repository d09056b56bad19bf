"""``compare``: the same worlds, strategies, N and seeds on the grid and the bullet backend.

The runs go through the sweep store (so what is stored is reused); this module turns the
stored runs of the plan into rows: mean ± std coverage per strategy on each backend, the
difference (bullet − grid), and per team size whether the ranking of strategies is the same.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bullet_search.experiments.document import Document, write_text_atomic
from bullet_search.experiments.figures import plot_compare
from bullet_search.experiments.report import fmt_explored, fmt_pm, prepare_out, variant_label
from bullet_search.experiments.store import Store
from bullet_search.experiments.summary import (
    GroupKey,
    GroupStats,
    group_stats,
    ranking,
    ranking_text,
)
from bullet_search.experiments.table import Num, PlusMinus
from bullet_search.ownership import publish_owned_folder

BACKEND_PAIR = ("grid", "bullet")


@dataclass(frozen=True)
class CompareRow:
    variant: str
    n_robots: int
    strategy: str
    grid: GroupStats | None
    bullet: GroupStats | None

    @property
    def diff_mean(self) -> float | None:
        if self.grid is None or self.bullet is None:
            return None
        return round(self.bullet.coverage_mean_pct - self.grid.coverage_mean_pct, 3)

    @property
    def diff_std(self) -> float | None:
        if self.grid is None or self.bullet is None:
            return None
        return round(self.bullet.coverage_std_pct - self.grid.coverage_std_pct, 3)


@dataclass(frozen=True)
class RankingRow:
    variant: str
    n_robots: int
    grid: list[tuple[str, ...]]
    bullet: list[tuple[str, ...]]

    @property
    def same(self) -> bool:
        return self.grid == self.bullet


@dataclass
class Comparison:
    rows: list[CompareRow]
    rankings: list[RankingRow]


def compare(store: Store, hashes: set[str]) -> Comparison:
    """Grid versus bullet for the stored ok runs among ``hashes``."""
    stats = group_stats(store, hashes)
    cells = sorted(
        {(k.variant, k.n_robots, k.strategy) for k in stats},
        key=lambda c: GroupKey("", c[0], c[1], c[2]).sort_key(),
    )
    rows = [
        CompareRow(
            v, n, s, stats.get(GroupKey("grid", v, n, s)), stats.get(GroupKey("bullet", v, n, s))
        )
        for v, n, s in cells
    ]
    rankings = [
        RankingRow(v, n, ranking(stats, "grid", v, n), ranking(stats, "bullet", v, n))
        for v, n in sorted({(v, n) for v, n, _ in cells})
    ]
    return Comparison(rows, rankings)


HEADERS = [
    "variant",
    "N",
    "strategy",
    "runs grid/bullet",
    "grid coverage %",
    "bullet coverage %",
    "Δ mean (bullet − grid)",
    "Δ std",
    "grid explored %",
    "bullet explored %",
]


def _pm(s: GroupStats | None) -> PlusMinus | str:
    return fmt_pm(s.coverage_mean_pct, s.coverage_std_pct) if s is not None else "—"


def table(comparison: Comparison) -> list[list[Any]]:
    return [
        [
            variant_label(r.variant),
            str(r.n_robots),
            r.strategy,
            f"{r.grid.runs if r.grid else 0}/{r.bullet.runs if r.bullet else 0}",
            _pm(r.grid),
            _pm(r.bullet),
            Num(r.diff_mean, 3, signed=True),
            Num(r.diff_std, 3, signed=True),
            fmt_explored(r.grid) if r.grid else "—",
            fmt_explored(r.bullet) if r.bullet else "—",
        ]
        for r in comparison.rows
    ]


RANK_HEADERS = ["variant", "N", "grid ranking", "bullet ranking", "same ranking"]


def ranking_table(comparison: Comparison) -> list[list[str]]:
    return [
        [
            variant_label(r.variant),
            str(r.n_robots),
            ranking_text(r.grid) or "—",
            ranking_text(r.bullet) or "—",
            "yes" if r.same else "no",
        ]
        for r in comparison.rankings
    ]


def write_compare(comparison: Comparison, out: Path, store_path: Path) -> list[Path]:
    """compare.md, compare.png and compare.svg in the folder ``out`` (written as a whole, see
    ``ownership.publish_owned_folder``)."""
    out = prepare_out(out, "compare")
    written: list[list[Path]] = []

    def fill(folder: Path) -> None:
        written.append(_write_compare(comparison, folder, store_path))

    publish_owned_folder(out, "compare", fill, ("compare.md", "compare.png", "compare.svg"))
    return [out / f.name for f in written[0]]


def _write_compare(comparison: Comparison, out: Path, store_path: Path) -> list[Path]:
    panels = []
    for r in comparison.rankings:
        rows = [
            (c.strategy, c.grid, c.bullet)
            for c in comparison.rows
            if (c.variant, c.n_robots) == (r.variant, r.n_robots)
        ]
        label = f"N = {r.n_robots}" + (f" ({r.variant})" if r.variant else "")
        panels.append((label, rows))
    figure = out / "compare.png"
    figures = plot_compare(panels, "grid versus continuous (bullet): coverage mean ± std", figure)
    doc = Document("bullet-search compare: grid versus continuous")
    doc.paragraph(
        f"Store `{store_path}`. Coverage in % of A(τ), mean ± std pooled over the "
        "robots of all runs; Δ is bullet minus grid."
    )
    doc.table(HEADERS, table(comparison))
    doc.paragraph(
        "Explored: every cell, free or occupied, first sensed (the area A(τ) bounds); "
        "coverage counts free cells only (docs/metrics.md)."
    )
    doc.heading("Ranking of strategies by mean coverage")
    doc.table(RANK_HEADERS, ranking_table(comparison))
    doc.image(figure, "grid versus bullet, mean ± std coverage per strategy")
    md = out / "compare.md"
    write_text_atomic(md, doc.markdown())
    return [*figures, md]
