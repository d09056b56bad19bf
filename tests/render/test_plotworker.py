"""render.plotworker: the forked child writes the very PNGs the parent would, or says it did not."""

from __future__ import annotations

import os

import cv2
import numpy as np
import pytest

from bullet_search.config import RunConfig
from bullet_search.render.plotworker import PlotWorker
from bullet_search.render.runfolder import write_run_folder, write_run_plots
from bullet_search.simulation.run import run
from bullet_search.world.raster import rasterize_obstacles

NAMES = ("coverage.png", "progress.png", "trajectories.png")
pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="needs os.fork")


def _pixels(path):
    return cv2.imread(str(path), cv2.IMREAD_UNCHANGED)


def test_the_child_draws_the_same_pixels_as_the_parent(tmp_path, tiny_world):
    result = run(RunConfig(world="tiny", backend="grid", steps=40), world=tiny_world)
    obstacles = rasterize_obstacles(tiny_world)
    here, there = tmp_path / "here", tmp_path / "there"
    here.mkdir()
    there.mkdir()
    worker = PlotWorker.start(force=True)
    assert worker is not None
    assert worker.collect(result, there, obstacles, tiny_world.cell_m)
    write_run_plots(result, here, obstacles, tiny_world.cell_m)
    for name in NAMES:
        a, b = _pixels(here / name), _pixels(there / name)
        assert a.shape == b.shape and np.array_equal(a, b), name


def test_a_failed_child_is_reported_and_the_folder_still_gets_its_plots(tmp_path, tiny_world):
    result = run(RunConfig(world="tiny", backend="grid", steps=10), world=tiny_world)
    obstacles = rasterize_obstacles(tiny_world)
    worker = PlotWorker.start(force=True)
    assert worker is not None
    assert not worker.collect(result, tmp_path / "missing", obstacles, tiny_world.cell_m)
    assert not (tmp_path / "missing").exists()
    failing = PlotWorker.start(force=True)
    assert failing is not None
    failing.close()  # the child has exited: collect cannot succeed, the parent draws
    assert not failing.collect(result, tmp_path, obstacles, tiny_world.cell_m)
    write_run_folder(result, tmp_path / "run", obstacles, tiny_world.cell_m, plot_worker=failing)
    for name in (*NAMES, "result.json"):
        assert (tmp_path / "run" / name).stat().st_size > 0, name


def test_closing_without_a_job_reaps_the_child(tmp_path):
    worker = PlotWorker.start(force=True)
    assert worker is not None
    pid = worker.pid
    worker.close()
    worker.close()  # idempotent
    with pytest.raises(ChildProcessError):
        os.waitpid(pid, os.WNOHANG)
    assert list(tmp_path.iterdir()) == []
