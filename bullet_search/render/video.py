"""Writing video files safely: codec by extension, encoder checked first, atomic rename.

``.mp4`` is written with fourcc ``mp4v`` and ``.webm`` with VP8 (``VP80``); the opencv wheel's
H.264 fourccs fail silently (PYBULLET-NOTES.md), so they are not offered. A frame is only ever
written through a writer whose ``isOpened()`` was checked, frames go to a hidden temporary file
beside the target, and only ``finish()`` renames it to the requested name: a video under that
name is always complete.
"""

from __future__ import annotations

import contextlib
import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType

import cv2
import numpy as np

from bullet_search.errors import InputError

FOURCC_BY_SUFFIX = {".mp4": "mp4v", ".webm": "VP80"}
DEFAULT_FPS = 10.0
DEFAULT_PANEL_PX = 480
TARGET_FRAMES = 150  # the automatic stride keeps a full run near this many frames (~15 s)


@dataclass(frozen=True)
class VideoOptions:
    """``--video-stride`` (None: automatic), ``--video-size`` (panel height), ``--video-fps``."""

    stride: int | None = None
    size_px: int = DEFAULT_PANEL_PX
    fps: float = DEFAULT_FPS

    def validate(self) -> None:
        from bullet_search.render.panel import MAX_PANEL_PX, MIN_PANEL_PX

        if self.stride is not None and self.stride < 1:
            raise InputError(f"--video-stride must be an integer >= 1, got {self.stride}")
        if not MIN_PANEL_PX <= self.size_px <= MAX_PANEL_PX:
            raise InputError(
                f"--video-size must be between {MIN_PANEL_PX} and {MAX_PANEL_PX} "
                f"pixels, got {self.size_px}"
            )
        if not (math.isfinite(self.fps) and 1.0 <= self.fps <= 120.0):
            raise InputError(f"--video-fps must be between 1 and 120, got {self.fps:g}")


def auto_stride(steps_total: int, target_frames: int = TARGET_FRAMES) -> int:
    """Steps per frame so that a whole run gives at most about ``target_frames`` frames."""
    return max(1, math.ceil(steps_total / target_frames))


def frame_steps(steps_total: int, stride: int) -> list[int]:
    """The steps that get a frame: 0, stride, 2 stride, ... and always the last step."""
    steps = list(range(0, steps_total + 1, stride))
    if steps[-1] != steps_total:
        steps.append(steps_total)
    return steps


def fourcc_for(path: Path) -> str:
    """The fourcc for the file's extension; InputError for anything but .mp4 / .webm."""
    suffix = path.suffix.lower()
    if suffix not in FOURCC_BY_SUFFIX:
        shown = suffix or "no extension"
        raise InputError(f"video {path}: unsupported extension '{shown}'; use .mp4 or .webm")
    return FOURCC_BY_SUFFIX[suffix]


def open_writer(path: Path, fourcc: str, fps: float, size: tuple[int, int]) -> cv2.VideoWriter:
    """The writer factory (one place, so tests can replace it)."""
    return cv2.VideoWriter(
        os.fspath(path),
        cv2.VideoWriter.fourcc(*fourcc),
        float(fps),
        (int(size[0]), int(size[1])),
        True,
    )


def check_encoder(suffix: str, fps: float = DEFAULT_FPS) -> None:
    """Encode a tiny probe video in a temporary folder; InputError if the encoder fails.

    Run before simulating, so a machine without a working encoder fails in a second with one
    line instead of after the whole run.
    """
    fourcc = fourcc_for(Path("probe" + suffix))
    with tempfile.TemporaryDirectory(prefix="bullet-search-probe-") as tmp:
        path = Path(tmp) / f"probe{suffix}"
        writer = open_writer(path, fourcc, fps, (64, 48))
        try:
            if not writer.isOpened():
                raise InputError(
                    f"no working video encoder for {suffix} (OpenCV could not open "
                    f"a '{fourcc}' writer); try the other of .mp4 / .webm"
                )
            frame = np.zeros((48, 64, 3), np.uint8)
            for k in range(3):
                frame[:] = 60 * k
                writer.write(frame)
        finally:
            writer.release()
        if not path.exists() or path.stat().st_size == 0:
            raise InputError(
                f"the video encoder for {suffix} ('{fourcc}') wrote nothing; "
                f"try the other of .mp4 / .webm"
            )


def check_video_path(path: Path) -> Path:
    """Validate the extension and make sure the folder exists and is writable."""
    fourcc_for(path)
    folder = path.parent if str(path.parent) else Path(".")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".probe-"):
            pass
    except OSError as exc:
        raise InputError(
            f"video {path}: cannot write to {folder} ({exc.strerror or exc})"
        ) from None
    if path.is_dir():
        raise InputError(f"video {path}: is a directory")
    return path


class VideoFile:
    """One video being written: a checked writer on a temporary name, renamed by ``finish``.

    Use as a context manager: leaving the block with an exception removes the partial file.
    """

    def __init__(self, path: Path, fps: float, size: tuple[int, int]) -> None:
        self.path = Path(path)
        self.size = (int(size[0]), int(size[1]))
        fourcc = fourcc_for(self.path)
        self.tmp_path = self.path.with_name(f".{self.path.stem}.partial{self.path.suffix}")
        self.frames = 0
        self._writer = open_writer(self.tmp_path, fourcc, fps, self.size)
        if not self._writer.isOpened():
            self._writer.release()
            self._remove_tmp()
            raise InputError(
                f"video {self.path}: OpenCV could not open a '{fourcc}' writer "
                f"({self.size[0]}x{self.size[1]} px at {fps:g} fps)"
            )
        self._open = True

    def write(self, frame_bgr: np.ndarray) -> None:
        """Append one BGR uint8 frame of exactly ``size``."""
        if not self._open:
            raise RuntimeError("video already finished or aborted")
        h, w = frame_bgr.shape[:2]
        if (w, h) != self.size or frame_bgr.dtype != np.uint8 or frame_bgr.ndim != 3:
            raise ValueError(
                f"frame {w}x{h} {frame_bgr.dtype} does not match the video's "
                f"{self.size[0]}x{self.size[1]} uint8 BGR"
            )
        self._writer.write(frame_bgr)
        self.frames += 1

    def finish(self) -> Path:
        """Close the file and give it its real name; returns that path."""
        if not self._open:
            raise RuntimeError("video already finished or aborted")
        self._open = False
        self._writer.release()
        if self.frames == 0 or not self.tmp_path.exists():
            self._remove_tmp()
            raise RuntimeError(f"video {self.path}: nothing was written")
        os.replace(self.tmp_path, self.path)
        return self.path

    def abort(self) -> None:
        """Close and delete the partial file (safe to call more than once)."""
        if self._open:
            self._open = False
            self._writer.release()
        self._remove_tmp()

    def _remove_tmp(self) -> None:
        with contextlib.suppress(FileNotFoundError):
            self.tmp_path.unlink()

    def __enter__(self) -> VideoFile:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if exc_type is not None:
            self.abort()
