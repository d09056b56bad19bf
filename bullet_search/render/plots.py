"""The run folder's PNG plots: final coverage per robot, coverage over time, trajectories.

The figure types follow the paper's section IV (individual coverage, coverage over time,
trajectories). Colours per robot come from ``render.style`` so plots and video read alike.
Strategy overlays (meetings, sectors, regions, rendezvous) are drawn from ``result.json``'s
entries when present.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch, Rectangle, Wedge  # noqa: E402

from bullet_search.render.style import owner_image, robot_rgb01  # noqa: E402
from bullet_search.simulation.result import Result  # noqa: E402


def _title(result: Result) -> str:
    return (f"{result.strategy} on {result.world} ({result.backend}), N = {len(result.robots)}, "
            f"seed {result.config.get('seed')}")


def plot_coverage(result: Result, path: Path) -> None:
    """Bar chart of each robot's final coverage (% of A(τ)), team mean ± std in the legend."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=110)
    ids = [r["id"] for r in result.robots]
    cov = [r["coverage_pct"] for r in result.robots]
    ax.bar([f"R{i}" for i in ids], cov, color=[robot_rgb01(i) for i in ids])
    mean, std = result.team["coverage_mean_pct"], result.team["coverage_std_pct"]
    ax.axhline(mean, color="k", lw=1, ls="--", label=f"mean {mean:.1f} ± {std:.1f} %")
    ax.set_ylabel("coverage (% of A(τ))")
    ax.set_ylim(0, max(100.0, max(cov) * 1.1))
    ax.set_title(_title(result), fontsize=9)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_progress(result: Result, path: Path) -> None:
    """Each robot's coverage over time (% of A(τ)); interrupted stretches are shaded."""
    s = result.series
    steps = np.arange(s.coverage_cells.shape[0])
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=110)
    for i in range(s.coverage_cells.shape[1]):
        pct = 100.0 * s.coverage_cells[:, i] / result.area_max_cells
        ax.plot(steps, pct, color=robot_rgb01(i), lw=1.4, label=f"R{i}")
        inter = s.interrupted[:, i]
        if inter.any():
            ax.fill_between(steps, 0, pct, where=inter, color=robot_rgb01(i), alpha=0.15, lw=0)
    ax.set_xlabel("step")
    ax.set_ylabel("coverage (% of A(τ))")
    ax.set_xlim(0, max(int(steps[-1]), 1))
    ax.set_title(_title(result), fontsize=9)
    ax.legend(loc="upper left", fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _scale_bar(ax: Any, width_m: float) -> None:
    length = 5.0 if width_m >= 10 else 1.0
    ax.plot([0.5, 0.5 + length], [-0.6, -0.6], color="k", lw=3, clip_on=False)
    ax.text(0.5 + length / 2, -1.2, f"{length:g} m", ha="center", va="top", fontsize=7)


def draw_overlays(ax: Any, outputs: dict[str, Any], meetings: list[dict[str, Any]],
                  extent_m: float) -> list[Any]:
    """Meetings, sectors, regions, margins and rendezvous points from result.json entries."""
    handles: list[Any] = []
    if meetings:
        xs = [m["position_m"][0] for m in meetings if "position_m" in m]
        ys = [m["position_m"][1] for m in meetings if "position_m" in m]
        if xs:
            handles.append(ax.scatter(xs, ys, marker="*", s=90, c="gold", edgecolors="k",
                                      linewidths=0.6, zorder=6, label="meeting"))
    for sec in outputs.get("sectors", []):
        apex = sec["apex_m"]
        ax.add_patch(Wedge(apex, extent_m, math.degrees(sec["start_rad"]),
                           math.degrees(sec["end_rad"]), facecolor=robot_rgb01(sec["owner"]),
                           alpha=0.08, edgecolor=robot_rgb01(sec["owner"]), lw=0.8, zorder=2))
    for reg in outputs.get("regions", []):
        (x, y), w, h = reg["lower_left_m"], reg["width_m"], reg["height_m"]
        ax.add_patch(Rectangle((x, y), w, h, fill=False, edgecolor=robot_rgb01(reg["owner"]),
                               lw=1.4, ls="-", zorder=5))
    for mar in outputs.get("margins", []):
        (x, y), w, h = mar["lower_left_m"], mar["width_m"], mar["height_m"]
        ax.add_patch(Rectangle((x, y), w, h, fill=False, edgecolor=robot_rgb01(mar["owner"]),
                               lw=0.9, ls=":", zorder=5))
    rvs = outputs.get("rendezvous", [])
    if rvs:
        handles.append(ax.scatter([r["point_m"][0] for r in rvs], [r["point_m"][1] for r in rvs],
                                  marker="X", s=70, c="crimson", edgecolors="k", linewidths=0.5,
                                  zorder=6, label="rendezvous"))
        for r in rvs:
            ax.annotate(f"t={r['step']}", r["point_m"], fontsize=6, xytext=(3, 3),
                        textcoords="offset points")
    return handles


def plot_trajectories(result: Result, obstacles: np.ndarray, cell_m: float, path: Path) -> None:
    """The world, explored cells coloured per robot, the paths, starts and overlays."""
    rows, cols = obstacles.shape
    w_m, h_m = cols * cell_m, rows * cell_m
    owner = result.coverage_owner if result.coverage_owner is not None else np.full(
        obstacles.shape, -1, np.int16)
    img = owner_image(owner, obstacles)
    fig, ax = plt.subplots(figsize=(6.0, 6.0 * h_m / w_m + 0.6), dpi=110)
    ax.imshow(img, origin="lower", extent=(0, w_m, 0, h_m), interpolation="nearest")
    poses = result.series.poses
    legend = []
    for i in range(poses.shape[1]):
        c = robot_rgb01(i)
        ax.plot(poses[:, i, 0], poses[:, i, 1], color=c, lw=1.0)
        ax.plot(poses[0, i, 0], poses[0, i, 1], "o", color=c, ms=4, mec="k", mew=0.5)
        ax.plot(poses[-1, i, 0], poses[-1, i, 1], "s", color=c, ms=4, mec="k", mew=0.5)
        legend.append(Patch(color=c, label=f"R{i} {result.robots[i]['coverage_pct']:.1f} %"))
    legend += draw_overlays(ax, result.strategy_outputs, result.meetings, max(w_m, h_m) * 1.5)
    ax.set_xlim(0, w_m)
    ax.set_ylim(0, h_m)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    _scale_bar(ax, w_m)
    ax.set_title(_title(result) + "\n○ start  □ end", fontsize=8)
    ax.legend(handles=legend, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
