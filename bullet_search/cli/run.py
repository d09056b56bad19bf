"""``bullet-search run``: one simulation, a progress bar, a results table and a run folder."""

from __future__ import annotations

import argparse
import logging
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from bullet_search.cli.common import HelpFormatter, parse_params, path_arg
from bullet_search.cli.output import add_format_option, machine_format, print_tables
from bullet_search.cli.progress import StepProgress
from bullet_search.config import BACKENDS, RunConfig, default_of
from bullet_search.errors import InputError
from bullet_search.experiments.table import Num, PlusMinus, Table
from bullet_search.metrics.bonus import BONUS_NOTE, split_bonus

if TYPE_CHECKING:
    from bullet_search.simulation.result import Result

log = logging.getLogger("bullet_search.cli")

DEFAULTS = RunConfig()


def register(sub: Any) -> None:
    p = sub.add_parser(
        "run",
        help="run one search and write a run folder",
        description="Run one multi-robot search, print per-robot and team results, and write "
        "config.json, result.json, series.csv and PNG plots to a run folder. Settings come "
        "from --config FILE (YAML or JSON, e.g. a run's config.json), then the options given "
        "here, which override the file.",
        formatter_class=HelpFormatter,
    )
    p.add_argument(
        "--config",
        type=path_arg,
        default=None,
        metavar="FILE",
        help="run settings from a YAML or JSON file of RunConfig keys (a run folder's "
        "config.json repeats that run); a relative world path in it is relative to the file",
    )
    p.add_argument(
        "--world",
        help="world name (see `bullet-search worlds list`) or path to a world YAML file "
        f"(default: {DEFAULTS.world})",
    )
    p.add_argument(
        "--strategy",
        help="strategy name: sos, ars, prs, frontier, sos-plus or a registered plug-in "
        f"(`bullet-search strategies` lists them) (default: {DEFAULTS.strategy}, the paper's)",
    )
    p.add_argument("--robots", type=int, help=f"number of robots N (default: {DEFAULTS.robots})")
    p.add_argument(
        "--seed", type=int, help=f"seed of the run's random generator (default: {DEFAULTS.seed})"
    )
    p.add_argument(
        "--k",
        type=float,
        help="fraction of the world the time budget allows, in (0, 1] (paper and default: "
        f"{DEFAULTS.k})",
    )
    p.add_argument(
        "--backend",
        choices=list(BACKENDS),
        help="bullet: PyBullet physics, wheels and lidar; grid: the paper's gridworld, "
        f"2-3x faster (default: {DEFAULTS.backend}: one run is the physics run; sweep and "
        "the PettingZoo env use grid, where the paper's experiments are)",
    )
    p.add_argument(
        "--out",
        type=path_arg,
        default=None,
        help="run folder to write (default: a new folder under runs/)",
    )
    p.add_argument(
        "--steps",
        type=int,
        metavar="STEPS",
        help="stop after this many steps instead of at tau (metrics stay %% of A(tau))",
    )
    p.add_argument(
        "--range",
        dest="sensing_range_cells",
        metavar="CELLS",
        type=float,
        help=f"sensing range r in cells (default: {DEFAULTS.sensing_range_cells})",
    )
    p.add_argument(
        "--comm-range",
        dest="comm_range_cells",
        metavar="CELLS",
        type=float,
        help="communication range in cells (default: the sensing range r)",
    )
    p.add_argument(
        "--meeting-steps",
        type=int,
        metavar="STEPS",
        help=f"duration ΔT of one coordination, in steps (default: {DEFAULTS.meeting_steps})",
    )
    p.add_argument(
        "--physics-substeps",
        type=int,
        metavar="N",
        help="bullet physics steps per 0.1 s control step "
        f"(default: {DEFAULTS.physics_substeps} = 60 Hz)",
    )
    p.add_argument(
        "--lidar-beams",
        type=int,
        metavar="N",
        help=f"bullet lidar beams per robot (default: {DEFAULTS.lidar_beams})",
    )
    p.add_argument(
        "--param",
        action="append",
        metavar="KEY=VALUE",
        help="strategy parameter (repeatable), e.g. --param replan_steps=20",
    )
    p.add_argument(
        "--gui",
        action="store_true",
        help="open PyBullet's window, framed top-down on the whole world, with the paths, "
        "the explored cells, step and coverage drawn as the run goes (needs a display; "
        "bullet backend only; keys in the README)",
    )
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    add_format_option(p)
    add_video_options(p)
    p.set_defaults(func=handle)


def add_video_options(p: argparse.ArgumentParser, with_file: bool = True) -> None:
    """--video FILE and its knobs (shared with `bullet-search render`)."""
    from bullet_search.render.video import (
        DEFAULT_FPS,
        DEFAULT_PANEL_PX,
        GIF_PANEL_PX,
        GIF_TARGET_FRAMES,
        TARGET_FRAMES,
    )

    if with_file:
        p.add_argument(
            "--video",
            type=path_arg,
            default=None,
            metavar="FILE",
            help="also write a video of the run, headless: .mp4 (H.264), .webm (VP9) or "
            ".gif (small, for a README); bullet: top-down PyBullet camera beside the map "
            "panel, grid: the map panel alone",
        )
    p.add_argument(
        "--video-stride",
        type=int,
        default=None,
        metavar="STEPS",
        help=f"steps per video frame (default: the whole run in about "
        f"{TARGET_FRAMES} frames, e.g. 10 for 1421 steps; {GIF_TARGET_FRAMES} for .gif)",
    )
    p.add_argument(
        "--video-size",
        type=int,
        default=None,
        metavar="PX",
        help=f"height of the video's panels in pixels (default: {DEFAULT_PANEL_PX}; "
        f"{GIF_PANEL_PX} for .gif)",
    )
    p.add_argument(
        "--video-fps",
        type=float,
        default=DEFAULT_FPS,
        metavar="FPS",
        help="video frames per second of playback",
    )


def video_options_from_args(args: argparse.Namespace) -> Any:
    from bullet_search.render.video import VideoOptions

    options = VideoOptions(stride=args.video_stride, size_px=args.video_size, fps=args.video_fps)
    options.validate()
    return options


# The options that set a RunConfig field (argparse dest = field name); None: not given.
CONFIG_OPTIONS = (
    "world",
    "strategy",
    "robots",
    "seed",
    "k",
    "backend",
    "steps",
    "sensing_range_cells",
    "comm_range_cells",
    "meeting_steps",
    "physics_substeps",
    "lidar_beams",
)


def config_from_args(args: argparse.Namespace) -> RunConfig:
    """RunConfig defaults, then ``--config FILE``, then the options given on the command line."""
    from bullet_search.world.resolve import load_config_file

    config = load_config_file(args.config) if args.config is not None else RunConfig()
    changes: dict[str, Any] = {
        name: getattr(args, name) for name in CONFIG_OPTIONS if getattr(args, name) is not None
    }
    if "world" in changes:
        changes["world"] = str(changes["world"])
        changes["world_sha256"] = None  # another world: the file's pin does not apply
    params = parse_params(args.param)
    if params:
        changes["strategy_params"] = {**config.strategy_params, **params}
    config = config.replace(**changes) if changes else config
    from bullet_search.backends import BACKEND_OPTIONS, reads_option

    for name in BACKEND_OPTIONS:
        if name in changes and not reads_option(config.backend, name):
            # given for this run: say so, and record the default instead
            flag = "--" + name.replace("_", "-")
            log.warning("%s: the %s backend ignores it", flag, config.backend)
            config = config.replace(**{name: default_of(name)})
    return config


def results_tables(result: Result) -> list[Table]:
    """Per robot and team ("robots"), and where each robot's A(τ) went ("losses")."""
    rows: list[list[Any]] = [
        [
            f"R{r.id}",
            Num(r.coverage_pct),
            Num(r.explored_pct),
            Num(r.sensed_pct),
            Num(r.interrupted_pct),
            Num(r.distance_m, 1),
        ]
        for r in result.robots
    ]
    t = result.team
    rows.append(
        [
            "team",
            PlusMinus(t.coverage_mean_pct, t.coverage_std_pct, 2),
            PlusMinus(
                math.nan if t.explored_mean_pct is None else t.explored_mean_pct,
                math.nan if t.explored_std_pct is None else t.explored_std_pct,
                2,
            ),
            "",
            Num(t.interrupted_mean_pct),
            Num(t.distance_total_m, 1),
        ]
    )
    head = (
        f"{result.strategy} on {result.world} ({result.backend}), N = {len(result.robots)}, "
        f"seed {result.config['seed']}: tau = {result.tau} steps, A(tau) = "
        f"{result.area_max_cells} cells, union = {t.union_cells} cells "
        f"({t.union_pct_of_free:.1f} % of free), wall {result.timing['wall_s']:.2f} s"
    )
    headers = ["robot", "coverage %", "explored %", "sensed %", "interrupted %", "distance m"]
    tables = [Table("robots", headers, rows, title=head)]
    losses = losses_table(result)
    return tables + ([losses] if losses is not None else [])


def losses_table(result: Result) -> Table | None:
    """Where each robot's A(τ) went, % of A(τ) (docs/metrics.md); buckets all zero omitted.

    The lane bonus (negative slack or shadow: cells beyond A(τ)'s count) is a column of its own,
    so every loss shown is >= 0 (metrics/bonus.py)."""
    losses = [r.losses for r in result.robots]
    if any(x is None for x in losses):
        return None
    split = [split_bonus(x.pct) for x in losses if x is not None]
    pct = [p for p, _ in split]
    bonus = [b for _, b in split]
    names = [k for k in pct[0] if any(abs(p[k]) >= 0.005 for p in pct)]
    with_bonus = any(b >= 0.005 for b in bonus)
    rows: list[list[Any]] = [
        [f"R{r.id}", *(Num(p[k]) for k in names), *([Num(b)] if with_bonus else [])]
        for r, p, b in zip(result.robots, pct, bonus, strict=True)
    ]
    n = len(pct)
    rows.append(
        [
            "mean",
            *(Num(sum(p[k] for p in pct) / n) for k in names),
            *([Num(sum(bonus) / n)] if with_bonus else []),
        ]
    )
    headers = ["robot", *names, *(["bonus"] if with_bonus else [])]
    title = "where A(tau) went, % of A(tau)" + (
        " (the losses add up to 100 + bonus):" if with_bonus else " (they add up to 100):"
    )
    return Table("losses", headers, rows, title=title, notes=[BONUS_NOTE] if with_bonus else [])


def handle(args: argparse.Namespace) -> int:
    from bullet_search.render.plotworker import PlotWorker

    # The PNGs' matplotlib is imported by a forked child while the run simulates; forked
    # first, while this process is small (each page the parent writes after the fork is
    # copied, measurably so after the strategy and physics imports; see
    # benchmarks/results-timings.md).
    plot_worker = None if args.no_plots or args.gui else PlotWorker.start()
    try:
        return _handle(args, plot_worker)
    finally:
        if plot_worker is not None:
            plot_worker.close()


def _handle(args: argparse.Namespace, plot_worker: Any) -> int:
    from bullet_search.render.runfolder import check_out_dir, default_run_dir, write_run_folder
    from bullet_search.simulation.prepare import check_run
    from bullet_search.simulation.run import run
    from bullet_search.world import rasterize_obstacles
    from bullet_search.world.loader import is_world_path
    from bullet_search.world.pocket import POCKET_WARN_SHARE, start_reach_share

    config = config_from_args(args)
    if args.gui:
        from bullet_search.backends import check_gui

        check_gui(config.backend)
    # the strategy's parameters, the world resolved (config.json: absolute path + sha256), the
    # start area, the time budget and the run's memory: every check of a run, once
    checked = check_run(config)
    config, world = checked.config, checked.world
    reach = start_reach_share(world)
    if reach < POCKET_WARN_SHARE:
        log.warning(
            "the start area of %s reaches only %.1f %% of the free space (walled in): "
            "coverage is bounded by that pocket",
            world.name,
            100.0 * reach,
        )
    inputs = [args.config, config.world if is_world_path(config.world) else None]
    out = check_out_dir(
        args.out if args.out is not None else default_run_dir(config.to_dict()), inputs
    )
    video_path = Path(args.video).absolute() if args.video is not None else None
    if video_path is not None and out.absolute() in (video_path, *video_path.parents):
        raise InputError(
            f"--video {args.video}: inside the run folder {out}, which is replaced as a whole "
            "when the run is written; put the video beside it"
        )
    recorder = open_recorder(args, config, world)  # video encoder checked before simulating
    observer: Any = recorder
    if args.gui:
        from bullet_search.render.live import LiveObserver, chain

        # with a video, no explored texture: the video's camera renders only around the robots
        live = LiveObserver(config.robots, overlay=recorder is None)
        observer = chain(live, recorder)
    try:
        progress = StepProgress(f"{config.strategy}/{config.backend}", args.quiet)
        try:
            result = run(checked, on_step=progress, gui=args.gui, observer=observer)
        finally:
            progress.close()
        write_run_folder(
            result,
            out,
            rasterize_obstacles(world),
            world.cell_m,
            plots=not args.no_plots,
            plot_worker=plot_worker,
            inputs=inputs,
        )
        video = recorder.finish() if recorder is not None else None
    except BaseException:
        if recorder is not None:
            recorder.abort()  # no half-written video under the requested name
        raise
    if args.quiet:
        print(out)
        return 0
    print_tables(results_tables(result), args.format)
    closing = sys.stderr if machine_format(args) else sys.stdout  # csv/json: tables alone
    print(f"run folder: {out}", file=closing)
    if video is not None:
        print(recorder.summary(), file=closing)
    return 0


def open_recorder(args: argparse.Namespace, config: RunConfig, world: Any) -> Any:
    """The video observer for --video (None without it); fails before any simulation."""
    if args.video is None:
        return None
    from bullet_search.render.recorder import VideoRecorder, run_title

    options = video_options_from_args(args)
    title = run_title(config.strategy, world.name, config.backend, config.robots, config.seed)
    return VideoRecorder(
        args.video, options, world, config.backend, config.robots, config.robot_radius_m, title
    )
