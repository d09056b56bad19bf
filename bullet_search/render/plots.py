"""The run folder's PNG plots: final coverage per robot, coverage over time, trajectories.

The figure types follow the paper's section IV (individual coverage, coverage over time,
trajectories). Colours per robot, map shades, overlay markers, legend labels and the scale bar
length come from ``render.style`` — the same as the video's map panel (``render.panel``), so a
PNG and a video frame of the same run read alike. Strategy overlays (meetings, sectors,
regions, margins, rendezvous) are parsed by ``render.overlays`` from ``result.json``'s entries.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, Polygon, Rectangle  # noqa: E402
from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar  # noqa: E402

from bullet_search.render import style  # noqa: E402
from bullet_search.render.overlays import Overlays, parse_overlays, sector_polygon_m  # noqa: E402
from bullet_search.simulation.result import Result  # noqa: E402

DPI = 110


def _title(result: Result) -> str:
    return (
        f"{result.strategy} on {result.world} ({result.backend}), N = {len(result.robots)}, "
        f"seed {result.config.get('seed')}"
    )


def plot_coverage(result: Result, path: Path) -> None:
    """Bar chart of each robot's final coverage (% of A(τ)), team mean ± std in the legend."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=DPI)
    ids = [r["id"] for r in result.robots]
    cov = [r["coverage_pct"] for r in result.robots]
    bars = ax.bar([f"R{i}" for i in ids], cov, color=[style.robot_rgb01(i) for i in ids])
    ax.bar_label(bars, labels=[f"{c:.1f}" for c in cov], fontsize=7, padding=2)
    mean, std = result.team["coverage_mean_pct"], result.team["coverage_std_pct"]
    ax.axhline(mean, color="k", lw=1, ls="--", label=f"team mean {mean:.1f} ± {std:.1f} %")
    ax.set_ylabel("coverage (% of A(τ))")
    ax.set_ylim(0, max(100.0, max(cov, default=0.0) * 1.1))
    ax.set_title(_title(result), fontsize=9)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_progress(result: Result, path: Path) -> None:
    """Each robot's coverage over time (% of A(τ)); interrupted stretches are shaded."""
    s = result.series
    steps = np.arange(s.coverage_cells.shape[0])
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=DPI)
    for i in range(s.coverage_cells.shape[1]):
        pct = 100.0 * s.coverage_cells[:, i] / result.area_max_cells
        ax.plot(steps, pct, color=style.robot_rgb01(i), lw=1.4, label=f"R{i}")
        inter = s.interrupted[:, i]
        if inter.any():
            ax.fill_between(
                steps, 0, pct, where=inter, color=style.robot_rgb01(i), alpha=0.15, lw=0
            )
    ax.set_xlabel("step")
    ax.set_ylabel("coverage (% of A(τ))")
    ax.set_xlim(0, max(int(steps[-1]), 1))
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3, lw=0.5)
    ax.set_title(_title(result), fontsize=9)
    ax.legend(loc="upper left", fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def add_scale_bar(ax: Any, width_m: float) -> None:
    """The same round-length bar as the video's map panel, bottom-left on a white box."""
    length = style.scale_bar_length_m(width_m)
    bar = AnchoredSizeBar(
        ax.transData,
        length,
        style.format_length(length),
        "lower left",
        pad=0.4,
        borderpad=0.5,
        sep=3,
        size_vertical=length / 25.0,
        frameon=True,
        fontproperties={"size": 7},
    )
    bar.patch.set_alpha(0.75)
    bar.patch.set_edgecolor("none")
    ax.add_artist(bar)


def draw_overlays(
    ax: Any, outputs: dict[str, Any], meetings: list[dict[str, Any]], extent_m: float
) -> list[Any]:
    """Meetings, sectors, regions, margins and rendezvous points from result.json entries.

    Returns legend handles, one per kind present, labelled as in the video.
    """
    ov = parse_overlays(outputs, meetings)
    draw_parsed_overlays(ax, ov, extent_m)
    return overlay_handles(ov.kinds())


def draw_parsed_overlays(ax: Any, ov: Overlays, extent_m: float) -> None:
    for sec in ov.sectors:
        colour = style.robot_rgb01(sec.owner)
        ax.add_patch(
            Polygon(
                sector_polygon_m(sec, extent_m),
                closed=True,
                facecolor=colour,
                alpha=style.SECTOR_ALPHA,
                edgecolor="none",
                zorder=2,
            )
        )
        ax.add_patch(
            Polygon(
                sector_polygon_m(sec, extent_m),
                closed=True,
                fill=False,
                edgecolor=colour,
                lw=0.8,
                zorder=2,
            )
        )
    # each robot's last region solid; its earlier ones (e.g. the initial regions, which may
    # overlap because the robots did not know each other yet) thin and faint
    latest: dict[int, int] = {}
    for k, reg in enumerate(ov.regions):
        prev = latest.get(reg.owner)
        if prev is None or (reg.step or 0) >= (ov.regions[prev].step or 0):
            latest[reg.owner] = k
    for k, reg in enumerate(ov.regions):
        current = latest.get(reg.owner) == k
        ax.add_patch(
            Rectangle(
                (reg.x_m, reg.y_m),
                reg.width_m,
                reg.height_m,
                fill=False,
                edgecolor=style.robot_rgb01(reg.owner),
                lw=1.6 if current else 0.7,
                alpha=1.0 if current else 0.45,
                zorder=5 if current else 4,
            )
        )
    for mar in ov.margins:
        ax.add_patch(
            Rectangle(
                (mar.x_m, mar.y_m),
                mar.width_m,
                mar.height_m,
                fill=False,
                edgecolor=style.robot_rgb01(mar.owner),
                lw=0.9,
                ls=(0, (3, 3)),
                zorder=5,
            )
        )
    if ov.rendezvous:
        ax.scatter(
            [p.x_m for p in ov.rendezvous],
            [p.y_m for p in ov.rendezvous],
            marker="X",
            s=70,
            color=style.rgb01(style.RENDEZVOUS_RGB),
            edgecolors="k",
            linewidths=0.5,
            zorder=7,
        )
        for p in ov.rendezvous:
            if p.step is not None:
                ax.annotate(
                    f"t={p.step}",
                    (p.x_m, p.y_m),
                    fontsize=6,
                    xytext=(3, 3),
                    textcoords="offset points",
                    zorder=7,
                )
    if ov.meetings:
        ax.scatter(
            [p.x_m for p in ov.meetings],
            [p.y_m for p in ov.meetings],
            marker="*",
            s=110,
            color=style.rgb01(style.MEETING_RGB),
            edgecolors="k",
            linewidths=0.6,
            zorder=7,
        )


def overlay_handles(kinds: set[str]) -> list[Any]:
    """Legend entries for the map symbols, in the video's order and words."""
    trail = style.rgb01(style.trail_rgb(0))
    robot = style.robot_rgb01(0)
    entries: dict[str, Any] = {
        "robot": Line2D(
            [],
            [],
            ls="none",
            marker="o",
            ms=6,
            color=robot,
            mec="k",
            mew=0.6,
            label=style.LABEL_ROBOT,
        ),
        "start": Line2D(
            [],
            [],
            ls="none",
            marker="o",
            ms=6,
            mfc="none",
            mec=trail,
            mew=1.5,
            label=style.LABEL_START,
        ),
        "trajectory": Line2D([], [], color=trail, lw=1.5, label=style.LABEL_TRAJECTORY),
        "meetings": Line2D(
            [],
            [],
            ls="none",
            marker="*",
            ms=10,
            color=style.rgb01(style.MEETING_RGB),
            mec="k",
            mew=0.6,
            label=style.LABEL_MEETING,
        ),
        "rendezvous": Line2D(
            [],
            [],
            ls="none",
            marker="X",
            ms=8,
            color=style.rgb01(style.RENDEZVOUS_RGB),
            mec="k",
            mew=0.5,
            label=style.LABEL_RENDEZVOUS,
        ),
        "regions": Patch(fill=False, edgecolor=robot, lw=1.4, label=style.LABEL_REGION),
        "margins": Patch(
            fill=False, edgecolor=robot, lw=0.9, ls=(0, (3, 3)), label=style.LABEL_MARGIN
        ),
        "sectors": Patch(
            facecolor=(*robot, style.SECTOR_ALPHA),
            edgecolor=robot,
            lw=0.8,
            label=style.LABEL_SECTOR,
        ),
        "obstacle": Patch(color=style.rgb01(style.OBSTACLE_RGB), label=style.LABEL_OBSTACLE),
        "unknown": Patch(
            facecolor=style.rgb01(style.UNKNOWN_RGB),
            edgecolor="0.5",
            lw=0.5,
            label=style.LABEL_UNKNOWN,
        ),
    }
    from bullet_search.render.info import ALWAYS_IN_LEGEND, LEGEND_ORDER

    shown = set(kinds) | set(ALWAYS_IN_LEGEND)
    return [entries[k] for k, _ in LEGEND_ORDER if k in shown]


def plot_trajectories(result: Result, obstacles: np.ndarray, cell_m: float, path: Path) -> None:
    """The world, explored cells coloured per robot, the paths, starts and overlays."""
    rows, cols = obstacles.shape
    w_m, h_m = cols * cell_m, rows * cell_m
    n = len(result.robots)
    owner = (
        result.coverage_owner
        if result.coverage_owner is not None
        else np.full(obstacles.shape, -1, np.int16)
    )
    img = style.owner_image(owner, obstacles, n_robots=max(n, 1))
    fig_w = 7.2
    fig, ax = plt.subplots(figsize=(fig_w, min(fig_w * h_m / w_m * 0.75 + 0.8, 12.0)), dpi=DPI)
    ax.imshow(img, origin="lower", extent=(0, w_m, 0, h_m), interpolation="nearest", zorder=0)
    ov = parse_overlays(result.strategy_outputs, result.meetings)
    draw_parsed_overlays(ax, ov, 2.0 * math.hypot(w_m, h_m))
    poses = result.series.poses
    robot_handles = []
    for i in range(poses.shape[1]):
        c, trail = style.robot_rgb01(i), style.rgb01(style.trail_rgb(i))
        ax.plot(poses[:, i, 0], poses[:, i, 1], color=trail, lw=0.9, zorder=4)
        ax.plot(poses[0, i, 0], poses[0, i, 1], "o", ms=6, mfc="none", mec=trail, mew=1.5, zorder=6)
        ax.plot(poses[-1, i, 0], poses[-1, i, 1], "o", color=c, ms=6, mec="k", mew=0.6, zorder=8)
        cov = result.robots[i]["coverage_pct"] if i < n else float("nan")
        robot_handles.append(Patch(color=c, label=f"R{i}  {cov:.1f} %"))
    ax.set_xlim(0, w_m)
    ax.set_ylim(0, h_m)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    add_scale_bar(ax, w_m)
    t = result.team
    ax.set_title(
        _title(result) + f"\nteam coverage {t['coverage_mean_pct']:.1f} ± "
        f"{t['coverage_std_pct']:.1f} % of A(τ), union {t['union_pct_of_free']:.1f} % "
        "of free",
        fontsize=8,
    )
    leg1 = ax.legend(
        handles=robot_handles,
        title="coverage",
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
        fontsize=7,
        title_fontsize=7,
        frameon=False,
    )
    ax.add_artist(leg1)
    ax.legend(
        handles=overlay_handles(ov.kinds()),
        loc="lower left",
        bbox_to_anchor=(1.02, 0.0),
        fontsize=7,
        frameon=False,
    )
    fig.savefig(path, bbox_inches="tight", pad_inches=0.08)
    plt.close(fig)
