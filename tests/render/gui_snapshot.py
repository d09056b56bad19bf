"""Run a short bullet search with ``gui=True`` and, at its last step, copy the X screen.

Run as a script in a child process (one GUI window per process): ``python gui_snapshot.py
FBDIR OUT_DIR STEPS``. Writes OUT_DIR/screen.xwd and OUT_DIR/robots.json (each robot's window
pixel through the GUI camera's own matrices, and the world's corners).
"""

from __future__ import annotations

import json
import shutil
import sys
import time
from pathlib import Path

from bullet_search.config import RunConfig
from bullet_search.render.live import LiveObserver, chain
from bullet_search.simulation.run import run
from bullet_search.world import load_world


def main(fbdir: Path, out: Path, steps: int) -> None:
    world = load_world("world2")
    config = RunConfig(world="world2", strategy="sos", robots=3, steps=steps)
    live = LiveObserver(config.robots)

    def snapshot(snap) -> None:
        if snap.step != snap.steps_total:
            return
        view = live.window
        for _ in range(10):  # let the GUI thread draw the last updates
            view.screen_px((0.0, 0.0, 0.0))  # a round trip to the GUI
            time.sleep(0.1)
        shutil.copy(fbdir / "Xvfb_screen0", out / "screen.xwd")
        poses = snap.poses
        info = {
            "robots_px": [view.screen_px((float(x), float(y), 0.1)) for x, y, _ in poses],
            "corners_px": [
                view.screen_px((cx, cy, 0.0))
                for cx in (0.0, world.width_m)
                for cy in (0.0, world.height_m)
            ],
            "north_px": [
                view.screen_px((0.0, world.height_m, 0.0)),
                view.screen_px((world.width_m, 0.5 * world.height_m, 0.0)),
            ],
        }
        (out / "robots.json").write_text(json.dumps(info))

    run(config, world=world, gui=True, observer=chain(live, snapshot))


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3]))
