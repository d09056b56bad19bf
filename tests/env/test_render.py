"""``render_mode``: the rgb_array frame is the video's frame, pixel for pixel; PettingZoo's
``render_test`` (which opens the ``human`` windows) passes on both backends under Xvfb."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bullet_search.env import parallel_env
from bullet_search.errors import InputError
from bullet_search.render.recorder import VideoRecorder
from bullet_search.render.video import VideoOptions
from tests.render.xvfb import virtual_display

from .helpers import small_world

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize(("backend", "width"), [("grid", 986), ("bullet", 1708)])
def test_rgb_array_is_the_video_frame(tmp_path: Path, backend: str, width: int) -> None:
    env = parallel_env(world=small_world(), backend=backend, steps=6, render_mode="rgb_array")
    env.reset(seed=1)
    for a in env.possible_agents:
        env.action_space(a).seed(0)
    frame = env.render()
    assert frame.shape == (480, width, 3) and frame.dtype == np.uint8  # camera | map | info
    sim = env.simulation
    recorder = VideoRecorder(
        tmp_path / "v.mp4", VideoOptions(), env.world, backend, 3, sim.config.robot_radius_m
    )
    recorder.title = env.renderer.drawer.title
    recorder(sim.snapshot())  # the recorder's first frame
    try:
        frames = [frame]
        expected = [recorder.frame(sim.snapshot())[..., ::-1]]
        while env.agents:
            env.step({a: env.action_space(a).sample() for a in env.agents})
            frames.append(env.render())
            expected.append(recorder.frame(sim.snapshot())[..., ::-1])
    finally:
        recorder.abort()
        env.close()
    assert len(frames) == 7
    for got, want in zip(frames, expected, strict=True):
        assert np.array_equal(got, want)
    assert not np.array_equal(frames[0], frames[-1])  # the robots moved, coverage grew


def test_render_errors_are_named() -> None:
    with pytest.raises(InputError, match="render_mode must be None or one of human, rgb_array"):
        parallel_env(world=small_world(), render_mode="rgb")
    env = parallel_env(world=small_world(), steps=3)
    with pytest.raises(RuntimeError, match="before reset"):
        env.render()
    env.reset(seed=0)
    assert env.render() is None  # no render_mode: nothing drawn


def test_pettingzoo_render_test_and_the_human_windows(tmp_path: Path) -> None:
    """``human``: PyBullet's window on bullet, a matplotlib (TkAgg) window on the grid."""
    with virtual_display(tmp_path / "fb") as display:
        env = dict(os.environ, DISPLAY=display, HOME=str(tmp_path))
        env["PYTHONPATH"] = os.pathsep.join([str(REPO), env.get("PYTHONPATH", "")])
        done = subprocess.run(
            [sys.executable, str(REPO / "tests/env/render_child.py")],
            env=env,
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=600,
        )
    assert done.returncode == 0, done.stderr[-3000:]
    report = json.loads(done.stdout.strip().splitlines()[-1])
    assert report["grid"] == report["bullet"] == "render_test passed"
    assert report["grid_window_backend"] == "TkAgg" and report["grid_window_shows_frame"]
    assert report["bullet_live_window"]
