"""render.plots: the run's PNGs use the video's colours, legend words and overlays."""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np

from bullet_search.config import RunConfig
from bullet_search.render import style
from bullet_search.render.info import ALWAYS_IN_LEGEND, LEGEND_ORDER
from bullet_search.render.plots import (
    overlay_handles,
    plot_coverage,
    plot_progress,
    plot_trajectories,
)
from bullet_search.simulation.run import run
from bullet_search.world.raster import rasterize_obstacles

OUTPUTS = {
    "sectors": [{"owner": 1, "apex_m": [1.5, 1.5], "start_rad": 0.0, "end_rad": 1.0}],
    "regions": [{"owner": 0, "lower_left_m": [5.0, 0.5], "width_m": 2.0, "height_m": 1.5}],
    "margins": [{"owner": 0, "lower_left_m": [4.6, 0.2], "width_m": 2.8, "height_m": 2.3}],
    "rendezvous": [{"point_m": [2.0, 4.0], "step": 30}],
}


def test_legend_entries_match_the_video(tmp_path):
    kinds = {"meetings", "sectors"}
    labels = [h.get_label() for h in overlay_handles(kinds)]
    assert labels == [lab for k, lab in LEGEND_ORDER if k in kinds | ALWAYS_IN_LEGEND]
    assert style.LABEL_MEETING in labels and style.LABEL_REGION not in labels


def test_plots_of_a_short_run_use_the_robot_colours(tmp_path, tiny_world):
    result = run(RunConfig(world="tiny", backend="grid", steps=40), world=tiny_world)
    result = dataclasses.replace(
        result, strategy_outputs=OUTPUTS, meetings=[{"step": 3, "position_m": [1.6, 1.6]}]
    )
    obstacles = rasterize_obstacles(tiny_world)
    paths = [tmp_path / n for n in ("coverage.png", "progress.png", "trajectories.png")]
    plot_coverage(result, paths[0])
    plot_progress(result, paths[1])
    plot_trajectories(result, obstacles, tiny_world.cell_m, paths[2])
    for path in paths:
        img = cv2.imread(str(path))[:, :, ::-1]  # RGB
        assert 10_000 < path.stat().st_size < 400_000
        for i in range(3):  # bars / legend swatches in each robot's exact colour
            assert np.count_nonzero(np.all(img == style.robot_rgb(i), axis=2)) > 20, (path, i)
