"""Fixtures for the video/plot tests: a tiny world file and reading videos back."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from bullet_search.world.generate import write_world_yaml
from bullet_search.world.model import World


@pytest.fixture
def tiny_world_file(tmp_path: Path, tiny_world: World) -> Path:
    """The 8 m x 6 m tiny world of tests/conftest.py as a world file (the CLI takes paths)."""
    return write_world_yaml(tiny_world, tmp_path / "tiny.yaml")


def read_video(path: Path) -> tuple[list[np.ndarray], float]:
    """Every frame (BGR) and the fps of a video file, read back with cv2.VideoCapture."""
    cap = cv2.VideoCapture(str(path))
    assert cap.isOpened(), f"cannot open {path}"
    fps = cap.get(cv2.CAP_PROP_FPS)
    frames = []
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        frames.append(frame)
    cap.release()
    return frames, fps


def coloured_pixels(img_bgr: np.ndarray, min_saturation: int = 45) -> int:
    """Pixels with a clear hue: explored tints and robot colours (greys, white, dark do not)."""
    hsv = cv2.cvtColor(img_bgr, cv2.COLOR_BGR2HSV)
    return int(np.count_nonzero(hsv[:, :, 1] >= min_saturation))
