"""The report's and the comparison's figures (paper section IV, figures 4-8 and 9).

- ``plot_error_bars``: mean ± std coverage per strategy for one team size (the paper's figure
  of error bars), with the paper's numbers beside ours when it has them;
- ``plot_one_shot_coverage`` / ``plot_one_shot_progress``: final coverage per robot and
  coverage over time of one run per strategy (the paper's one-shot panels);
- ``plot_compare``: grid versus continuous, mean ± std per strategy, one panel per N.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from bullet_search.experiments.summary import GroupStats  # noqa: E402
from bullet_search.render.style import robot_rgb01  # noqa: E402
from bullet_search.simulation.result import Result  # noqa: E402

PAPER_COLOUR = (0.45, 0.45, 0.45)
BACKEND_COLOURS = {"grid": (0.0, 0.447, 0.698), "bullet": (0.835, 0.369, 0.0)}


def _save(fig: plt.Figure, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_error_bars(stats: Sequence[GroupStats], title: str, path: Path) -> None:
    """Mean ± std coverage (% of A(τ)) per strategy; the paper's as hollow grey markers."""
    fig, ax = plt.subplots(figsize=(5.2, 3.8), dpi=110)
    xs = np.arange(len(stats))
    means = [s.coverage_mean_pct for s in stats]
    stds = [s.coverage_std_pct for s in stats]
    ax.errorbar(
        xs - 0.08, means, yerr=stds, fmt="o", color="k", capsize=5, lw=1.4, label="this run set"
    )
    paper = [(x, s.paper) for x, s in zip(xs, stats, strict=True) if s.paper is not None]
    if paper:
        ax.errorbar(
            [x + 0.08 for x, _ in paper],
            [p[0] for _, p in paper],
            yerr=[p[1] for _, p in paper],
            fmt="o",
            mfc="white",
            color=PAPER_COLOUR,
            capsize=5,
            lw=1.2,
            label="paper",
        )
    for x, s in zip(xs, stats, strict=True):
        ax.annotate(
            f"{s.coverage_mean_pct:.1f}±{s.coverage_std_pct:.1f}\n{s.runs} runs",
            (x - 0.08, s.coverage_mean_pct),
            xytext=(-8, 0),
            textcoords="offset points",
            ha="right",
            va="center",
            fontsize=7,
        )
    ax.set_xticks(xs, [s.key.strategy.upper() for s in stats])
    ax.set_xlim(-0.6, len(stats) - 0.4)
    ax.set_ylim(0, 105)
    ax.set_ylabel("coverage (% of A(τ))")
    ax.set_title(title, fontsize=9)
    ax.legend(loc="best", fontsize=7)
    ax.grid(axis="y", alpha=0.3)
    _save(fig, path)


def plot_one_shot_coverage(results: Sequence[Result], title: str, path: Path) -> None:
    """Final coverage of every robot, one group of bars per strategy."""
    fig, ax = plt.subplots(figsize=(6.4, 3.8), dpi=110)
    n = max(len(r.robots) for r in results)
    width = 0.8 / n
    for j, result in enumerate(results):
        for robot in result.robots:
            i = robot["id"]
            ax.bar(
                j - 0.4 + width * (i + 0.5),
                robot["coverage_pct"],
                width * 0.95,
                color=robot_rgb01(i),
                label=f"R{i}" if j == 0 else None,
            )
        mean, std = result.team["coverage_mean_pct"], result.team["coverage_std_pct"]
        ax.hlines(mean, j - 0.42, j + 0.42, colors="k", lw=1, linestyles="--")
        ax.annotate(
            f"{mean:.1f}±{std:.1f}",
            (j, mean),
            xytext=(0, 3),
            textcoords="offset points",
            ha="center",
            fontsize=7,
        )
    ax.set_xticks(range(len(results)), [r.strategy.upper() for r in results])
    ax.set_ylim(0, 105)
    ax.set_ylabel("final coverage (% of A(τ))")
    ax.set_title(title, fontsize=9)
    ax.legend(loc="upper right", fontsize=6, ncol=min(n, 5))
    _save(fig, path)


def plot_one_shot_progress(results: Sequence[Result], title: str, path: Path) -> None:
    """Every robot's coverage over time, one panel per strategy; interruptions shaded."""
    fig, axes = plt.subplots(
        1, len(results), figsize=(3.3 * len(results), 3.4), dpi=110, sharey=True, squeeze=False
    )
    for ax, result in zip(axes[0], results, strict=True):
        s = result.series
        steps = np.arange(s.coverage_cells.shape[0])
        for i in range(s.coverage_cells.shape[1]):
            pct = 100.0 * s.coverage_cells[:, i] / result.area_max_cells
            ax.plot(steps, pct, color=robot_rgb01(i), lw=1.2, label=f"R{i}")
            if s.interrupted[:, i].any():
                ax.fill_between(
                    steps, 0, pct, where=s.interrupted[:, i], color=robot_rgb01(i), alpha=0.12, lw=0
                )
        ax.set_title(result.strategy.upper(), fontsize=9)
        ax.set_xlabel("step")
        ax.set_xlim(0, max(int(steps[-1]), 1))
        ax.set_ylim(0, 105)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("coverage (% of A(τ))")
    axes[0][-1].legend(loc="upper left", fontsize=6, ncol=2)
    fig.suptitle(title, fontsize=9)
    _save(fig, path)


def plot_compare(
    panels: Sequence[tuple[str, Sequence[tuple[str, GroupStats | None, GroupStats | None]]]],
    title: str,
    path: Path,
) -> None:
    """Grid vs continuous: per panel (a team size) bars of mean ± std per strategy."""
    fig, axes = plt.subplots(
        1, len(panels), figsize=(4.2 * len(panels), 3.6), dpi=110, sharey=True, squeeze=False
    )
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
                label=backend,
            )
        ax.set_xticks(xs, [r[0].upper() for r in rows])
        ax.set_title(label, fontsize=9)
        ax.set_ylim(0, 105)
        ax.grid(axis="y", alpha=0.3)
    axes[0][0].set_ylabel("coverage (% of A(τ))")
    axes[0][0].legend(loc="upper right", fontsize=7)
    fig.suptitle(title, fontsize=9)
    _save(fig, path)
