"""``bullet-search render``: re-render the map-panel video of a finished run, without simulating.

The explored cells per frame are re-derived from the saved poses (see ``render.replay``).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from bullet_search.cli.common import HelpFormatter, path_arg
from bullet_search.cli.output import print_result


def register(sub: Any) -> None:
    from bullet_search.cli.run import add_video_options

    p = sub.add_parser(
        "render",
        help="re-render a finished run's map video from its run folder",
        description="Write the map-panel video (explored cells by robot, trajectories, "
        "overlays, meetings, step, time and coverage) of a finished run from its run folder "
        "(config.json, result.json, series.csv, explored.npz), without simulating again. "
        "When each cell was explored is re-derived by replaying the gridworld's sensing disk "
        "along the saved poses; the last frame is the run's saved explored map.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a run folder written by `run`")
    p.add_argument(
        "--out",
        type=path_arg,
        default=None,
        metavar="FILE",
        help="video to write: .mp4 (H.264), .webm (VP9) or .gif (a small loop) "
        "(default: RUN_DIR/replay.mp4)",
    )
    add_video_options(p, with_file=False)
    p.set_defaults(func=handle)


def handle(args: argparse.Namespace) -> int:
    from bullet_search.cli.run import video_options_from_args
    from bullet_search.render.replay import render_saved_run

    options = video_options_from_args(args)
    out = args.out if args.out is not None else args.run_dir / "replay.mp4"
    path, frames, stride = render_saved_run(args.run_dir, out, options)
    line = (
        f"video: {path} ({frames} frames, one every {stride} steps, "
        f"{frames / options.fps:.1f} s at {options.fps:g} fps)"
    )
    print_result(args, line, path)
    return 0
