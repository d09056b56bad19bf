"""Run under an X display by ``test_render.py``: PettingZoo's ``render_test`` on both backends
(``human`` opens PyBullet's window on bullet, a matplotlib window on the grid), then a
screenshot-free check that the grid's window shows the env's frame. Prints one JSON line."""

from __future__ import annotations

import json
import sys

import matplotlib

matplotlib.use("TkAgg")  # an interactive backend: the human window is a real window

import numpy as np  # noqa: E402
from pettingzoo.test import render_test  # noqa: E402

from bullet_search.env import env, parallel_env  # noqa: E402
from bullet_search.testing.conformance import conformance_world  # noqa: E402


def main() -> None:
    world = conformance_world("envtest")
    report: dict[str, object] = {}
    for backend in ("grid", "bullet"):
        render_test(
            lambda render_mode, b=backend: env(
                world=world, backend=b, steps=20, render_mode=render_mode
            )
        )
        report[backend] = "render_test passed"
    par = parallel_env(world=world, backend="grid", steps=5, render_mode="human")
    par.reset(seed=0)
    par.step({a: 0 for a in par.agents})
    window = par.renderer.window
    shown = np.asarray(window.image.get_array())
    par.renderer.mode = "rgb_array"
    report["grid_window_shows_frame"] = bool(np.array_equal(shown, par.render()))
    report["grid_window_backend"] = matplotlib.get_backend()
    width, height = window.fig.canvas.get_width_height()
    report["grid_window_px"] = [width, height]
    par.close()
    bullet = parallel_env(world=world, backend="bullet", steps=3, render_mode="human")
    bullet.reset(seed=0)
    bullet.step({a: 0 for a in bullet.agents})
    report["bullet_live_window"] = bullet.renderer.live is not None and bullet.render() is None
    bullet.close()
    print(json.dumps(report))


if __name__ == "__main__":
    sys.exit(main())
