"""The report's and the comparison's figures (paper section IV, figures 4-8 and 9).

- ``plot_error_bars``: mean ± std coverage per strategy for one team size (the paper's figure
  of error bars), with the paper's numbers beside ours when it has them;
- ``plot_one_shot_coverage`` / ``plot_one_shot_progress``: final coverage per robot and
  coverage over time of one run per strategy (the paper's one-shot panels);
- ``plot_compare``: grid versus continuous, mean ± std per strategy, one panel per N.

All in the look of ``render.figstyle`` (the run folder's plots share it): numbers in the tick
labels, legends outside the axes, titles wrapped to the figure, PNG + SVG. Each ``*_figure``
returns the matplotlib figure (tests inspect it); each ``plot_*`` saves it and returns the paths.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from bullet_search.experiments.summary import GroupStats
from bullet_search.render import figstyle, style
from bullet_search.simulation.result import Result

PAPER_COLOUR = style.rgb01(style.PAPER_RGB)
BACKEND_COLOURS = {name: style.rgb01(rgb) for name, rgb in style.BACKEND_RGB.items()}
Panels = Sequence[tuple[str, Sequence[tuple[str, GroupStats | None, GroupStats | None]]]]


def error_bars_figure(stats: Sequence[GroupStats], title: str) -> Any:
    """Mean ± std coverage (% of A(τ)) per strategy; the paper's as hollow grey markers."""
    from matplotlib.lines import Line2D

    width = 5.2
    fig, ax = figstyle.subplots(figsize=(width, 3.9))
    xs = np.arange(len(stats))
    means = [s.coverage_mean_pct for s in stats]
    stds = [s.coverage_std_pct for s in stats]
    ax.errorbar(xs - 0.1, means, yerr=stds, fmt="o", color="k", capsize=5, lw=1.4)
    handles = [Line2D([], [], marker="o", color="k", lw=1.4, label="this run set (mean ± std)")]
    paper = [(x, s.paper) for x, s in zip(xs, stats, strict=True) if s.paper is not None]
    if paper:
        ax.errorbar(
            [x + 0.1 for x, _ in paper],
            [p[0] for _, p in paper],
            yerr=[p[1] for _, p in paper],
            fmt="o",
            mfc="white",
            color=PAPER_COLOUR,
            capsize=5,
            lw=1.2,
        )
        handles.append(
            Line2D([], [], marker="o", mfc="white", color=PAPER_COLOUR, lw=1.2, label="paper")
        )
    ax.set_xticks(
        xs,
        [
            f"{s.key.strategy.upper()}\n{s.coverage_mean_pct:.1f} ± {s.coverage_std_pct:.1f}"
            f"\n{s.runs} runs"
            for s in stats
        ],
    )
    ax.set_xlim(-0.6, len(stats) - 0.4)
    ax.set_ylim(0, 105)
    ax.set_ylabel("coverage (% of A(τ))")
    ax.grid(axis="y")
    fig.suptitle(figstyle.wrap(title, width))
    figstyle.legend_outside(fig, handles, loc="outside lower center", ncol=len(handles))
    return fig


def plot_error_bars(stats: Sequence[GroupStats], title: str, path: Path) -> list[Path]:
    with figstyle.context():
        return figstyle.save(error_bars_figure(stats, title), path)


def one_shot_coverage_figure(results: Sequence[Result], title: str) -> Any:
    """Final coverage of every robot, one group of bars per strategy; team mean dashed."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    width = 6.4
    fig, ax = figstyle.subplots(figsize=(width, 4.0))
    n = max(len(r.robots) for r in results)
    bar_w = 0.8 / n
    for j, result in enumerate(results):
        for robot in result.robots:
            i = robot.id
            ax.bar(
                j - 0.4 + bar_w * (i + 0.5),
                robot.coverage_pct,
                bar_w * 0.95,
                color=style.robot_rgb01(i),
            )
        ax.hlines(result.team.coverage_mean_pct, j - 0.42, j + 0.42, colors="k", lw=1, ls="--")
    ax.set_xticks(
        range(len(results)),
        [
            f"{r.strategy.upper()}\n{r.team.coverage_mean_pct:.1f} ± {r.team.coverage_std_pct:.1f}"
            for r in results
        ],
    )
    ax.set_ylim(0, 105)
    ax.set_ylabel("final coverage (% of A(τ))")
    ax.grid(axis="y")
    handles: list[Any] = [Patch(color=style.robot_rgb01(i), label=f"R{i}") for i in range(n)]
    handles.append(Line2D([], [], color="k", lw=1, ls="--", label="team mean (± std below)"))
    fig.suptitle(figstyle.wrap(title, width))
    figstyle.legend_rows(fig, handles)
    return fig


def plot_one_shot_coverage(results: Sequence[Result], title: str, path: Path) -> list[Path]:
    with figstyle.context():
        return figstyle.save(one_shot_coverage_figure(results, title), path)


def one_shot_progress_figure(results: Sequence[Result], title: str) -> Any:
    """Every robot's coverage over time, one panel per strategy; interruptions in a strip."""
    from matplotlib.patches import Patch

    from bullet_search.render.plots import INTERRUPTED_LABEL, interrupted_strip

    n = max(r.series.coverage_cells.shape[1] for r in results)
    width = max(3.3 * len(results), 5.2)
    fig, axes = figstyle.subplots(
        2,
        len(results),
        figsize=(width, 3.8 + 0.12 * n),
        sharey="row",
        sharex="col",
        squeeze=False,
        gridspec_kw={"height_ratios": [4.0, 0.5 + 0.22 * n]},
    )
    for col, result in enumerate(results):
        ax, strip = axes[0][col], axes[1][col]
        s = result.series
        steps = np.arange(s.coverage_cells.shape[0])
        for i in range(s.coverage_cells.shape[1]):
            pct = 100.0 * s.coverage_cells[:, i] / result.area_max_cells
            ax.plot(steps, pct, color=style.robot_rgb01(i), lw=1.2)
        interrupted_strip(strip, s.interrupted)
        if col:
            strip.set_ylabel("")
        ax.set_title(result.strategy.upper())
        strip.set_xlabel("step")
        ax.set_xlim(0, max(int(steps[-1]), 1))
        ax.set_ylim(0, 105)
        ax.grid(True)
    axes[0][0].set_ylabel("coverage (% of A(τ))")
    handles = [Patch(color=style.robot_rgb01(i), label=f"R{i}") for i in range(n)]
    handles.append(Patch(color="0.45", label=INTERRUPTED_LABEL + " (lower strips)"))
    fig.suptitle(figstyle.wrap(title, width))
    figstyle.legend_rows(fig, handles)
    return fig


def plot_one_shot_progress(results: Sequence[Result], title: str, path: Path) -> list[Path]:
    with figstyle.context():
        return figstyle.save(one_shot_progress_figure(results, title), path)


def compare_figure(panels: Panels, title: str) -> Any:
    """Grid vs continuous: per panel (a team size) bars of mean ± std per strategy."""
    from matplotlib.patches import Patch

    width = max(4.2 * len(panels), 5.2)
    fig, axes = figstyle.subplots(1, len(panels), figsize=(width, 3.7), sharey=True, squeeze=False)
    for ax, (label, rows) in zip(axes[0], panels, strict=True):
        xs = np.arange(len(rows))
        for offset, backend, idx in ((-0.2, "grid", 1), (0.2, "bullet", 2)):
            vals = [
                (x, s) for x, r in zip(xs, rows, strict=True) if isinstance(s := r[idx], GroupStats)
            ]
            ax.bar(
                [x + offset for x, _ in vals],
                [s.coverage_mean_pct for _, s in vals],
                0.38,
                yerr=[s.coverage_std_pct for _, s in vals],
                capsize=4,
                color=BACKEND_COLOURS[backend],
            )
        ax.set_xticks(xs, [r[0].upper() for r in rows])
        ax.set_title(label)
        ax.set_ylim(0, 105)
        ax.grid(axis="y")
    axes[0][0].set_ylabel("coverage (% of A(τ))")
    handles = [
        Patch(color=BACKEND_COLOURS[b], label=f"{b} (mean, bar: ± std)") for b in ("grid", "bullet")
    ]
    fig.suptitle(figstyle.wrap(title, width))
    figstyle.legend_outside(fig, handles, loc="outside lower center", ncol=2)
    return fig


def plot_compare(panels: Panels, title: str, path: Path) -> list[Path]:
    with figstyle.context():
        return figstyle.save(compare_figure(panels, title), path)
