"""The run folder's PNG plots: final coverage per robot, coverage over time, trajectories.

The figure types follow the paper's section IV (individual coverage, coverage over time,
trajectories). Colours per robot, map shades, overlay markers, legend labels and the scale bar
length come from ``render.style`` — the same as the video's map panel (``render.panel``), so a
PNG and a video frame of the same run read alike. Strategy overlays (meetings, sectors,
regions, margins, rendezvous) are parsed by ``render.overlays`` from ``result.json``'s entries.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, cast

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.offsetbox import AnchoredOffsetbox, AuxTransformBox, TextArea, VPacker
from matplotlib.patches import Patch, Polygon, Rectangle

from bullet_search.render import figstyle, style
from bullet_search.render.overlays import Overlays, parse_overlays, sector_polygon_m
from bullet_search.simulation.result import Result

DPI = figstyle.DPI
INTERRUPTED_LABEL = "interrupted (meeting / rendezvous)"
RUN_FORMATS = (".png",)  # a run folder's plots: PNG only, to keep runs cheap (report: + SVG)
RUN_PNG_LEVEL = 1  # zlib level of a run folder's PNGs: faster to encode than 6, same pixels


def _title(result: Result) -> str:
    return (
        f"{result.strategy} on {result.world} ({result.backend}), N = {len(result.robots)}, "
        f"seed {result.config.get('seed')}"
    )


def coverage_figure(result: Result) -> Any:
    """Bars of each robot's final coverage (% of A(τ)); values in the tick labels, the team
    mean ± std as a dashed line named in the legend."""
    fig, ax = figstyle.subplots(figsize=(6.4, 4.0))
    ids = [r.id for r in result.robots]
    cov = [r.coverage_pct for r in result.robots]
    ax.bar(range(len(ids)), cov, color=[style.robot_rgb01(i) for i in ids], width=0.7)
    ax.set_xticks(range(len(ids)), [f"R{i}\n{c:.1f} %" for i, c in zip(ids, cov, strict=True)])
    mean, std = result.team.coverage_mean_pct, result.team.coverage_std_pct
    line = ax.axhline(mean, color="k", lw=1, ls="--", label=f"team mean {mean:.1f} ± {std:.1f} %")
    ax.set_ylabel("coverage (% of A(τ))")
    ax.set_ylim(0, max(100.0, max(cov, default=0.0) * 1.1))
    ax.grid(axis="y")
    fig.suptitle(figstyle.wrap(_title(result), 6.4))
    figstyle.legend_outside(fig, [line], loc="outside lower center")
    return fig


def plot_coverage(result: Result, path: Path, formats: Sequence[str] = RUN_FORMATS) -> list[Path]:
    """coverage.png (and .svg): see ``coverage_figure``."""
    with figstyle.context():
        return figstyle.save(
            coverage_figure(result), path, formats, png_compress_level=RUN_PNG_LEVEL
        )


def interrupted_strip(ax: Any, interrupted: np.ndarray) -> None:
    """Each robot's interrupted stretches as a bar in its colour, one row per robot."""
    n = interrupted.shape[1]
    for i in range(n):
        runs = _true_runs(interrupted[:, i])
        if runs:
            ax.broken_barh(runs, (n - 1 - i - 0.4, 0.8), color=style.robot_rgb01(i), lw=0)
    ax.set_yticks(range(n), [f"R{i}" for i in reversed(range(n))])
    ax.set_ylim(-0.6, n - 0.4)
    ax.tick_params(axis="y", length=0)
    ax.set_ylabel("interrupted", rotation=0, ha="right", va="center")


def _true_runs(flags: np.ndarray) -> list[tuple[int, int]]:
    """(start, length) of each run of True in a 1-D bool array."""
    padded = np.concatenate([[False], np.asarray(flags, bool), [False]])
    edges = np.flatnonzero(padded[1:] != padded[:-1])
    return [(int(a), int(b - a)) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def progress_figure(result: Result) -> Any:
    """Each robot's coverage over time (% of A(τ)); below it, when each robot was interrupted."""
    s = result.series
    steps = np.arange(s.coverage_cells.shape[0])
    n = s.coverage_cells.shape[1]
    any_interrupted = bool(s.interrupted.any())
    if any_interrupted:
        fig, (ax, strip) = figstyle.subplots(
            2,
            1,
            figsize=(6.4, 4.0 + 0.12 * n),
            sharex=True,
            gridspec_kw={"height_ratios": [4.0, 0.5 + 0.22 * n]},
        )
    else:
        fig, ax = figstyle.subplots(figsize=(6.4, 4.0))
        strip = None
    handles = []
    for i in range(n):
        pct = 100.0 * s.coverage_cells[:, i] / result.area_max_cells
        (line,) = ax.plot(steps, pct, color=style.robot_rgb01(i), lw=1.4, label=f"R{i}")
        handles.append(line)
    ax.set_ylabel("coverage (% of A(τ))")
    ax.set_xlim(0, max(int(steps[-1]), 1))
    ax.set_ylim(bottom=0)
    ax.grid(True)
    if strip is not None:
        interrupted_strip(strip, s.interrupted)
        strip.set_xlabel("step")
        handles.append(Patch(color="0.45", label=INTERRUPTED_LABEL + " (lower strip)"))
    else:
        ax.set_xlabel("step")
    fig.suptitle(figstyle.wrap(_title(result), 6.4))
    figstyle.legend_rows(fig, handles, max_cols=6)
    return fig


def plot_progress(result: Result, path: Path, formats: Sequence[str] = RUN_FORMATS) -> list[Path]:
    """progress.png (and .svg): see ``progress_figure``."""
    with figstyle.context():
        return figstyle.save(
            progress_figure(result), path, formats, png_compress_level=RUN_PNG_LEVEL
        )


def add_scale_bar(ax: Any, width_m: float) -> None:
    """The same round-length bar as the video's map panel, bottom-left on a white box."""
    # mpl_toolkits' AnchoredSizeBar, built from its parts (importing axes_grid1 is costly)
    length = style.scale_bar_length_m(width_m)
    fontproperties = cast(Any, {"size": 7})  # matplotlib takes a dict (its stubs say not)
    size_bar = AuxTransformBox(ax.transData)
    size_bar.add_artist(
        Rectangle((0, 0), length, length / 25.0, fill=True, facecolor="black", edgecolor="black")
    )
    label = TextArea(
        style.format_length(length),
        textprops={"color": "black", "fontproperties": fontproperties},
    )
    box = VPacker(children=[size_bar, label], align="center", pad=0, sep=3)
    bar = AnchoredOffsetbox(
        "lower left", pad=0.4, borderpad=0.5, child=box, prop=fontproperties, frameon=True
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


def _opaque_rgba(rgb: np.ndarray) -> np.ndarray:
    """``rgb`` (uint8) with an opaque alpha channel: matplotlib resamples it as it does the
    RGB image (x / 255 in float32, alpha 1) but without its float64 copies of the whole map."""
    rgba = np.full((*rgb.shape[:2], 4), 0xFF, np.uint8)
    rgba[..., :3] = rgb
    return rgba


def trajectories_figure(result: Result, obstacles: np.ndarray, cell_m: float) -> Any:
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
    fig, ax = figstyle.subplots(figsize=(fig_w, min((fig_w - 1.8) * h_m / w_m + 1.2, 12.0)))
    ax.imshow(
        _opaque_rgba(img),
        origin="lower",
        extent=(0, w_m, 0, h_m),
        interpolation="nearest",
        zorder=0,
    )
    ov = parse_overlays(result.strategy_outputs, result.meetings)
    draw_parsed_overlays(ax, ov, 2.0 * math.hypot(w_m, h_m))
    poses = result.series.poses
    robot_handles = []
    for i in range(poses.shape[1]):
        c, trail = style.robot_rgb01(i), style.rgb01(style.trail_rgb(i))
        ax.plot(poses[:, i, 0], poses[:, i, 1], color=trail, lw=0.9, zorder=4)
        ax.plot(poses[0, i, 0], poses[0, i, 1], "o", ms=6, mfc="none", mec=trail, mew=1.5, zorder=6)
        ax.plot(poses[-1, i, 0], poses[-1, i, 1], "o", color=c, ms=6, mec="k", mew=0.6, zorder=8)
        cov = result.robots[i].coverage_pct if i < n else float("nan")
        robot_handles.append(Patch(color=c, label=f"R{i}  {cov:.1f} %"))
    ax.set_xlim(0, w_m)
    ax.set_ylim(0, h_m)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    add_scale_bar(ax, w_m)
    t = result.team
    fig.suptitle(
        figstyle.wrap(
            _title(result) + f"\nteam coverage {t.coverage_mean_pct:.1f} ± "
            f"{t.coverage_std_pct:.1f} % of A(τ), union {t.union_pct_of_free:.1f} % "
            "of free",
            fig_w,
            figstyle.FONT_PT,
        ),
        fontsize=figstyle.FONT_PT,
    )
    figstyle.legend_outside(fig, robot_handles, title="coverage", loc="outside right upper")
    figstyle.legend_outside(fig, overlay_handles(ov.kinds()), loc="outside right lower")
    return fig


def plot_trajectories(
    result: Result,
    obstacles: np.ndarray,
    cell_m: float,
    path: Path,
    formats: Sequence[str] = RUN_FORMATS,
) -> list[Path]:
    """trajectories.png (and .svg): see ``trajectories_figure``."""
    with figstyle.context():
        return figstyle.save(
            trajectories_figure(result, obstacles, cell_m),
            path,
            formats,
            png_compress_level=RUN_PNG_LEVEL,
        )
