"""The conditions study's figure: coverage against obstacle cover, one panel per start.

One line per strategy (mean coverage over every robot of every run of the condition, % of
A(τ)) with its spread as a band (± the pooled std, the paper's sustainability), and the
paper's value for that N as a dashed reference line in the strategy's colour (N = 8 and 10:
its 150-run means; N = 2: its one-shot run). PNG + SVG in the look of ``render.figstyle``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from bullet_search.experiments.conditions import COVERS_PCT, START_PLACES
from bullet_search.experiments.conditions_stats import Cell, CellKey
from bullet_search.experiments.summary import PAPER_COVERAGE, strategy_sort_key
from bullet_search.render import figstyle

STRATEGY_COLOURS = {"sos": "#009e73", "ars": "#e69f00", "prs": "#cc79a7"}
"""Okabe-Ito colours (colour-blind safe); any other strategy is grey."""


def conditions_figure(
    cells: dict[CellKey, Cell], backend: str, variant: str, n_robots: int, title: str
) -> Any:
    """Coverage against cover per start (panels), a line and band per strategy."""
    from matplotlib.lines import Line2D

    mine = {
        k: c
        for k, c in cells.items()
        if (k.backend, k.variant, k.n_robots) == (backend, variant, n_robots)
    }
    starts = [s for s in START_PLACES if any(k.start == s for k in mine)]
    strategies = sorted({k.strategy for k in mine}, key=strategy_sort_key)
    width = max(3.4 * len(starts), 5.2)
    fig, axes = figstyle.subplots(1, len(starts), figsize=(width, 3.9), sharey=True, squeeze=False)
    for ax, start in zip(axes[0], starts, strict=True):
        for strategy in strategies:
            colour = STRATEGY_COLOURS.get(strategy, "0.4")
            points = sorted(
                (k.cover_pct, c)
                for k, c in mine.items()
                if (k.start, k.strategy) == (start, strategy)
            )
            xs = [x for x, _ in points]
            means = [c.coverage_mean_pct for _, c in points]
            stds = [c.coverage_std_pct for _, c in points]
            ax.fill_between(
                xs,
                [m - s for m, s in zip(means, stds, strict=True)],
                [m + s for m, s in zip(means, stds, strict=True)],
                color=colour,
                alpha=0.18,
                lw=0,
            )
            ax.plot(xs, means, "o-", color=colour, lw=1.6, ms=4)
            paper = PAPER_COVERAGE.get((n_robots, strategy))
            if paper is not None:
                ax.axhline(paper[0], color=colour, lw=1.0, ls="--")
        ax.set_title(f"start: {start}")
        ax.set_xticks(COVERS_PCT)
        ax.set_xlim(COVERS_PCT[0] - 0.6, COVERS_PCT[-1] + 0.6)
        ax.set_xlabel("obstacle cover (% of the area)")
        ax.set_ylim(0, 105)
        ax.grid(True)
    axes[0][0].set_ylabel("coverage (% of A(τ))")
    handles = [
        Line2D(
            [],
            [],
            color=STRATEGY_COLOURS.get(s, "0.4"),
            marker="o",
            lw=1.6,
            label=f"{s.upper()} (band: ± std)",
        )
        for s in strategies
    ]
    handles.append(
        Line2D(
            [],
            [],
            color="0.3",
            lw=1.0,
            ls="--",
            label=f"paper, N = {n_robots}" + (" (one shot)" if n_robots == 2 else ""),
        )
    )
    fig.suptitle(figstyle.wrap(title, width))
    figstyle.legend_outside(fig, handles, loc="outside lower center", ncol=len(handles))
    return fig


def plot_conditions(
    cells: dict[CellKey, Cell],
    backend: str,
    variant: str,
    n_robots: int,
    title: str,
    path: Path,
) -> list[Path]:
    with figstyle.context():
        return figstyle.save(conditions_figure(cells, backend, variant, n_robots, title), path)
