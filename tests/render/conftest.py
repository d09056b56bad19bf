"""Fixtures for the video/plot tests: a tiny world file and reading videos back."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest

from bullet_search.world.generate import write_world_yaml
from bullet_search.world.model import World


@pytest.fixture
def tiny_world_file(tmp_path: Path, tiny_world: World) -> Path:
    """The 8 m x 6 m tiny world of tests/conftest.py as a world file (the CLI takes paths)."""
    return write_world_yaml(tiny_world, tmp_path / "tiny.yaml")


def probe_video(path: Path) -> tuple[dict[str, Any], list[np.ndarray]]:
    """ffmpeg's metadata (codec, pix_fmt, size, fps) and every frame (BGR) of a video file,
    decoded with the ffmpeg binary of imageio-ffmpeg (independent of the writer's code)."""
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(path), pix_fmt="bgr24")
    meta = dict(next(reader))
    meta["codec"] = str(meta["codec"]).rstrip(",")  # "gif," for a GIF stream
    w, h = meta["size"]
    frames = [np.frombuffer(buf, np.uint8).reshape(h, w, 3) for buf in reader]
    return meta, frames


def read_video(path: Path) -> tuple[list[np.ndarray], float]:
    """Every frame (BGR) and the fps of a video file."""
    meta, frames = probe_video(path)
    return frames, float(meta["fps"])


def coloured_pixels(img_bgr: np.ndarray, min_saturation: int = 45) -> int:
    """Pixels with a clear hue: explored tints and robot colours (greys, white, dark do not)."""
    hsv = cv2.cvtColor(img_bgr, cv2.COLOR_BGR2HSV)
    return int(np.count_nonzero(hsv[:, :, 1] >= min_saturation))
