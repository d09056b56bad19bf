"""Writing video files safely: format by extension, encoder probed first, atomic rename.

Frames are piped to the ffmpeg binary that ships inside the ``imageio-ffmpeg`` wheel (nothing is
downloaded, nothing depends on how OpenCV was built):

- ``.mp4``: H.264 (libx264), yuv420p, ``+faststart`` -- plays in every browser and slide program;
- ``.webm``: VP9 (libvpx-vp9), yuv420p;
- ``.gif``: a 256-colour palette made from the whole clip; its defaults (smaller panels, fewer
  frames) suit a README or a talk.

Frames are BGR uint8 (OpenCV's order). H.264 and VP9 in yuv420p need even dimensions, so a frame
of odd width or height is padded by one edge column/row (``encoded_size``). ffmpeg writes to a
hidden temporary file beside the target and its messages go to a buffer, never to the terminal;
only ``finish()`` renames the file to the requested name, so a video under that name is always
complete.
"""

from __future__ import annotations

import contextlib
import math
import os
import subprocess
import tempfile
from dataclasses import dataclass, replace
from fractions import Fraction
from pathlib import Path
from types import TracebackType
from typing import IO

import numpy as np

from bullet_search.errors import InputError
from bullet_search.ownership import (
    VIDEO_TAG,
    add_to_marker,
    check_owned_file,
    remove_stale_temporaries,
    sign_gif,
    temp_name,
)

DEFAULT_FPS = 10.0
DEFAULT_PANEL_PX = 480
TARGET_FRAMES = 150  # the automatic stride keeps a full run near this many frames (~15 s)
GIF_PANEL_PX = 240
GIF_TARGET_FRAMES = 60


@dataclass(frozen=True)
class VideoFormat:
    """One container/codec pair: ffmpeg's output arguments and the defaults that suit it."""

    codec: str  # the codec name ffmpeg reports when decoding the file
    output_args: tuple[str, ...]
    panel_px: int = DEFAULT_PANEL_PX
    target_frames: int = TARGET_FRAMES


FORMATS: dict[str, VideoFormat] = {
    ".mp4": VideoFormat(
        "h264",
        (
            *("-c:v", "libx264", "-pix_fmt", "yuv420p", "-preset", "veryfast", "-crf", "23"),
            *("-movflags", "+faststart"),
            *("-metadata", VIDEO_TAG),
        ),
    ),
    ".webm": VideoFormat(
        "vp9",
        (
            *("-c:v", "libvpx-vp9", "-pix_fmt", "yuv420p", "-b:v", "0", "-crf", "36"),
            *("-deadline", "realtime", "-cpu-used", "8", "-row-mt", "1"),
            *("-metadata", VIDEO_TAG),
        ),
    ),
    ".gif": VideoFormat(
        "gif",
        (
            "-vf",
            "split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse=dither=bayer",
            *("-loop", "0"),
        ),
        panel_px=GIF_PANEL_PX,
        target_frames=GIF_TARGET_FRAMES,
    ),
}
SUFFIXES = " / ".join(FORMATS)


@dataclass(frozen=True)
class VideoOptions:
    """``--video-stride`` (None: automatic), ``--video-size`` (panel height, None: the
    format's default), ``--video-fps``."""

    stride: int | None = None
    size_px: int | None = None
    fps: float = DEFAULT_FPS
    target_frames: int = TARGET_FRAMES

    def validate(self) -> None:
        from bullet_search.render.panel import MAX_PANEL_PX, MIN_PANEL_PX

        if self.stride is not None and self.stride < 1:
            raise InputError(f"--video-stride must be an integer >= 1, got {self.stride}")
        if self.size_px is not None and not MIN_PANEL_PX <= self.size_px <= MAX_PANEL_PX:
            raise InputError(
                f"--video-size must be between {MIN_PANEL_PX} and {MAX_PANEL_PX} "
                f"pixels, got {self.size_px}"
            )
        if not (math.isfinite(self.fps) and 1.0 <= self.fps <= 120.0):
            raise InputError(f"--video-fps must be between 1 and 120, got {self.fps:g}")

    def for_path(self, path: Path) -> VideoOptions:
        """These options with the panel size and frame target of the file's format filled in."""
        fmt = format_for(path)
        return replace(
            self,
            size_px=self.size_px if self.size_px is not None else fmt.panel_px,
            target_frames=fmt.target_frames,
        )

    @property
    def panel_px(self) -> int:
        return self.size_px if self.size_px is not None else DEFAULT_PANEL_PX

    def stride_for(self, steps_total: int) -> int:
        return self.stride or auto_stride(steps_total, self.target_frames)


def auto_stride(steps_total: int, target_frames: int = TARGET_FRAMES) -> int:
    """Steps per frame so that a whole run gives at most about ``target_frames`` frames."""
    return max(1, math.ceil(steps_total / target_frames))


def frame_steps(steps_total: int, stride: int) -> list[int]:
    """The steps that get a frame: 0, stride, 2 stride, ... and always the last step."""
    steps = list(range(0, steps_total + 1, stride))
    if steps[-1] != steps_total:
        steps.append(steps_total)
    return steps


def format_for(path: Path) -> VideoFormat:
    """The format for the file's extension; InputError for anything else."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        shown = suffix or "no extension"
        raise InputError(f"video {path}: unsupported extension '{shown}'; use {SUFFIXES}")
    return FORMATS[suffix]


def even_size(size: tuple[int, int]) -> tuple[int, int]:
    """(width, height) rounded up to even numbers (yuv420p needs them)."""
    return (size[0] + size[0] % 2, size[1] + size[1] % 2)


def ffmpeg_exe() -> str:
    """The ffmpeg binary shipped in the imageio-ffmpeg wheel (one place: tests replace it)."""
    import imageio_ffmpeg

    return str(imageio_ffmpeg.get_ffmpeg_exe())


class FfmpegWriter:
    """A running ffmpeg that encodes raw BGR frames from its stdin into ``path``."""

    def __init__(self, path: Path, fmt: VideoFormat, fps: float, size: tuple[int, int]) -> None:
        rate = Fraction(float(fps)).limit_denominator(1000)
        cmd = [
            *(ffmpeg_exe(), "-hide_banner", "-nostdin", "-loglevel", "error", "-y"),
            *("-f", "rawvideo", "-pix_fmt", "bgr24", "-s", f"{size[0]}x{size[1]}"),
            *("-r", str(rate), "-i", "-", "-an", *fmt.output_args, os.fspath(path)),
        ]
        self._log: IO[bytes] = tempfile.TemporaryFile()  # noqa: SIM115 - closed in close()
        try:
            self._proc = subprocess.Popen(
                cmd, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=self._log
            )
        except OSError as exc:
            self._log.close()
            raise RuntimeError(f"cannot start ffmpeg ({exc.strerror or exc})") from None

    def message(self) -> str:
        """ffmpeg's last error line (empty if it said nothing)."""
        self._log.seek(0)
        lines = self._log.read().decode("utf-8", "replace").strip().splitlines()
        return lines[-1] if lines else ""

    def write(self, frame: np.ndarray) -> None:
        assert self._proc.stdin is not None
        try:
            self._proc.stdin.write(np.ascontiguousarray(frame).tobytes())
        except (BrokenPipeError, ValueError):
            self._proc.wait()
            raise RuntimeError(f"ffmpeg stopped: {self.message() or 'no message'}") from None

    def close(self) -> None:
        """Finish the file; RuntimeError if ffmpeg failed."""
        if self._proc.stdin is not None:
            with contextlib.suppress(BrokenPipeError):
                self._proc.stdin.close()
        code = self._proc.wait()
        message = self.message()
        self._log.close()
        if code != 0:
            raise RuntimeError(f"ffmpeg exited with status {code}: {message or 'no message'}")

    def kill(self) -> None:
        with contextlib.suppress(OSError):
            self._proc.kill()
        self._proc.wait()
        with contextlib.suppress(OSError, BrokenPipeError):
            if self._proc.stdin is not None:
                self._proc.stdin.close()
        self._log.close()


def open_writer(path: Path, fmt: VideoFormat, fps: float, size: tuple[int, int]) -> FfmpegWriter:
    """The writer factory (one place, so tests can replace it)."""
    return FfmpegWriter(path, fmt, fps, size)


def check_encoder(suffix: str, fps: float = DEFAULT_FPS) -> None:
    """Encode a tiny probe video in a temporary folder; InputError if the encoder fails.

    Run before simulating, so a machine without a working encoder fails in a second with one
    line instead of after the whole run.
    """
    fmt = format_for(Path("probe" + suffix))
    with tempfile.TemporaryDirectory(prefix="bullet-search-probe-") as tmp:
        path = Path(tmp) / f"probe{suffix}"
        try:
            writer = open_writer(path, fmt, fps, (64, 48))
            frame = np.zeros((48, 64, 3), np.uint8)
            for k in range(3):
                frame[:] = 60 * k
                writer.write(frame)
            writer.close()
        except RuntimeError as exc:
            raise InputError(
                f"no working video encoder for {suffix} ({fmt.codec}: {exc}); "
                f"try another of {SUFFIXES}"
            ) from None
        if not path.exists() or path.stat().st_size == 0:
            raise InputError(
                f"the video encoder for {suffix} ({fmt.codec}) wrote nothing; "
                f"try another of {SUFFIXES}"
            )


def check_video_path(path: Path) -> Path:
    """Validate the extension and make sure the folder exists and is writable."""
    format_for(path)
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
    return check_owned_file(path, flag="video")  # replaced only if we wrote it


class VideoFile:
    """One video being written: ffmpeg on a temporary name, renamed by ``finish``.

    Use as a context manager: leaving the block with an exception removes the partial file.
    """

    def __init__(self, path: Path, fps: float, size: tuple[int, int]) -> None:
        self.path = Path(path)
        self.size = (int(size[0]), int(size[1]))
        self.encoded_size = even_size(self.size)
        self.format = format_for(self.path)
        remove_stale_temporaries(self.path.parent, self.path.name)
        self.tmp_path = self.path.with_name(temp_name(self.path.name, "partial", self.path.suffix))
        self.frames = 0
        try:
            self._writer = open_writer(self.tmp_path, self.format, fps, self.encoded_size)
        except RuntimeError as exc:
            self._remove_tmp()
            raise InputError(f"video {self.path}: {exc}") from None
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
        if self.encoded_size != self.size:
            pad_h, pad_w = self.encoded_size[1] - h, self.encoded_size[0] - w
            frame_bgr = np.pad(frame_bgr, ((0, pad_h), (0, pad_w), (0, 0)), mode="edge")
        self._writer.write(frame_bgr)
        self.frames += 1

    def finish(self) -> Path:
        """Close the file and give it its real name; returns that path."""
        if not self._open:
            raise RuntimeError("video already finished or aborted")
        self._open = False
        if self.frames == 0:
            self._writer.kill()
            self._remove_tmp()
            raise RuntimeError(f"video {self.path}: nothing was written")
        try:
            self._writer.close()
        except RuntimeError:
            self._remove_tmp()
            raise
        if not self.tmp_path.exists():
            raise RuntimeError(f"video {self.path}: nothing was written")
        if self.format.codec == "gif":
            sign_gif(self.tmp_path)  # mp4 and webm carry ffmpeg's comment tag
        check_owned_file(self.path, flag="video")  # still missing or ours
        os.replace(self.tmp_path, self.path)
        add_to_marker(self.path)
        return self.path

    def abort(self) -> None:
        """Stop ffmpeg and delete the partial file (safe to call more than once)."""
        if self._open:
            self._open = False
            self._writer.kill()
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
