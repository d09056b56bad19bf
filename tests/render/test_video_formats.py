"""Each video format decodes with the codec, pixel format, size and frame count it claims."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from bullet_search.cli.main import main
from bullet_search.render.video import (
    GIF_PANEL_PX,
    GIF_TARGET_FRAMES,
    VideoFile,
    VideoOptions,
    auto_stride,
    frame_steps,
)
from tests.render.conftest import probe_video

CODECS = {".mp4": ("h264", "yuv420p"), ".webm": ("vp9", "yuv420p"), ".gif": ("gif", None)}


def frames_of(n: int, w: int, h: int) -> list[np.ndarray]:
    """Distinct frames: a bright square walking right over a grey ramp."""
    out = []
    for k in range(n):
        f = np.full((h, w, 3), 30 + 20 * k, np.uint8)
        f[10:30, 4 + 6 * k : 24 + 6 * k] = (0, 200, 255)
        out.append(f)
    return out


@pytest.mark.parametrize("suffix", sorted(CODECS))
def test_each_format_decodes_with_codec_size_and_frames(tmp_path, capfd, suffix):
    path = tmp_path / f"v{suffix}"
    with VideoFile(path, 10.0, (65, 49)) as video:  # odd size: padded to even
        for frame in frames_of(7, 65, 49):
            video.write(frame)
        video.finish()
    assert video.encoded_size == (66, 50)
    meta, frames = probe_video(path)
    codec, pix_fmt = CODECS[suffix]
    assert meta["codec"] == codec
    if pix_fmt is not None:
        assert meta["pix_fmt"].startswith(pix_fmt)
    assert tuple(meta["size"]) == (66, 50)
    assert len(frames) == 7
    assert meta["fps"] == pytest.approx(10.0)  # GIF delays are whole centiseconds
    # the square moved: the frames differ where it was
    assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).max() > 100
    out, err = capfd.readouterr()
    assert out == "" and err == ""  # no encoder chatter reaches the terminal


def test_gif_defaults_suit_a_readme():
    opts = VideoOptions().for_path(Path("a.gif"))
    assert opts.panel_px == GIF_PANEL_PX and opts.stride_for(1421) == 24
    assert len(range(0, 1421 + 1, opts.stride_for(1421))) <= GIF_TARGET_FRAMES + 1
    mp4 = VideoOptions(size_px=300).for_path(Path("a.mp4"))
    assert mp4.panel_px == 300 and mp4.stride_for(1421) == 10


def test_run_writes_a_small_gif(capfd, tmp_path, tiny_world_file):
    gif = tmp_path / "run.gif"
    code = main(
        [
            *("run", "--world", str(tiny_world_file), "--backend", "grid", "--steps", "120"),
            *("--quiet", "--no-plots", "--out", str(tmp_path / "out"), "--video", str(gif)),
        ]
    )
    out, err = capfd.readouterr()
    assert code == 0 and out == f"{tmp_path / 'out'}\n" and err == "", err  # -q: the folder
    meta, frames = probe_video(gif)
    assert meta["codec"] == "gif"
    tau = json.loads((tmp_path / "out" / "result.json").read_text())["tau"]
    steps = min(120, tau)
    assert len(frames) == len(frame_steps(steps, auto_stride(steps, GIF_TARGET_FRAMES)))
    assert GIF_TARGET_FRAMES / 2 < len(frames) <= GIF_TARGET_FRAMES + 1
    assert meta["size"][1] == GIF_PANEL_PX
    assert gif.stat().st_size < 400_000
