"""``--gui`` under a virtual X display: the window frames the whole world with the robots in
it (checked on a real screenshot of the X screen), and nothing but the project's own output
reaches the terminal."""

from __future__ import annotations

import colorsys
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bullet_search.render import style
from tests.render.xvfb import read_xwd, virtual_display

REPO = Path(__file__).resolve().parents[2]
STEPS = 40


def child_env(display: str) -> dict[str, str]:
    env = dict(os.environ, DISPLAY=display)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), env.get("PYTHONPATH", "")])
    return env


@pytest.fixture(scope="module")
def screen(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("gui")
    with virtual_display(tmp / "fb") as display:
        done = subprocess.run(
            [sys.executable, str(REPO / "tests/render/gui_snapshot.py"), str(tmp / "fb")]
            + [str(tmp), str(STEPS)],
            env=child_env(display),
            capture_output=True,
            text=True,
            timeout=300,
        )
    assert done.returncode == 0, done.stderr[-2000:]
    info = json.loads((tmp / "robots.json").read_text())
    return read_xwd(tmp / "screen.xwd"), info, done


def hue_matches(img: np.ndarray, rgb: tuple[int, int, int], tol: float = 0.04) -> np.ndarray:
    """Pixels of clearly saturated colour with the hue of ``rgb`` (shading changes value)."""
    hsv = np.asarray(
        [colorsys.rgb_to_hsv(*(c / 255.0 for c in p)) for p in img.reshape(-1, 3)]
    ).reshape(*img.shape[:2], 3)
    target = colorsys.rgb_to_hsv(*(c / 255.0 for c in rgb))[0]
    dh = np.abs(hsv[..., 0] - target)
    dh = np.minimum(dh, 1.0 - dh)
    return (dh < tol) & (hsv[..., 1] > 0.55) & (hsv[..., 2] > 0.25)


def test_window_frames_the_whole_world(screen):
    img, info, _ = screen
    h, w = 768, 1024
    xs = [p[0] for p in info["corners_px"]]
    ys = [p[1] for p in info["corners_px"]]
    assert min(xs) >= 0 and max(xs) <= w and min(ys) >= 0 and max(ys) <= h
    assert max(ys) - min(ys) > 0.75 * h  # framed: the world fills most of the window height
    window = img[:h, :w]
    floor = window[int(min(ys)) + 5 : int(max(ys)) - 5, int(min(xs)) + 5 : int(max(xs)) - 5]
    dark = np.count_nonzero(floor.max(axis=2) < 130)  # obstacles (dark grey, top-down)
    assert dark > 0.03 * floor.shape[0] * floor.shape[1]


def test_robots_are_in_the_window_in_their_colours(screen):
    img, info, _ = screen
    for i, (x, y) in enumerate(info["robots_px"]):
        assert 0 <= x < 1024 and 0 <= y < 768, (i, x, y)
        x0, y0 = int(round(x)), int(round(y))
        patch = img[max(y0 - 8, 0) : y0 + 9, max(x0 - 8, 0) : x0 + 9]
        assert np.count_nonzero(hue_matches(patch, style.robot_rgb(i))) >= 4, i
    # the robots start at the south wall: their colours are not all over the window
    (nx, ny), (ex, ey) = info["north_px"]
    north = img[int(ny) : int(ey), int(nx) : int(ex)]
    for i in range(len(info["robots_px"])):
        assert np.count_nonzero(hue_matches(north, style.robot_rgb(i))) < 20, i


def test_gui_run_prints_only_the_projects_output(tmp_path):
    with virtual_display(tmp_path / "fb") as display:
        argv = [sys.executable, "-m", "bullet_search.cli.main", "run", "--gui", "--steps", "10"]
        argv += ["--no-plots", "--world", "world2", "--strategy", "sos"]
        quiet = subprocess.run(
            [*argv, "-q", "--out", str(tmp_path / "a")],
            env=child_env(display),
            capture_output=True,
            text=True,
            timeout=300,
        )
        loud = subprocess.run(
            [*argv, "--out", str(tmp_path / "b")],
            env=child_env(display),
            capture_output=True,
            text=True,
            timeout=300,
        )
    assert quiet.returncode == 0  # -q: the run folder, and nothing from PyBullet
    assert (quiet.stdout, quiet.stderr) == (f"{tmp_path / 'a'}\n", "")
    assert loud.returncode == 0
    assert all(line.startswith("sos/bullet: ") for line in loud.stderr.splitlines())
    assert loud.stdout.startswith("sos on world2 (bullet)") and "Mesa" not in loud.stdout
    assert "run folder:" in loud.stdout.splitlines()[-1]
