"""render.video: codec by extension, frame schedule, temporary name and atomic rename."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bullet_search.errors import InputError
from bullet_search.render.video import (
    VideoFile,
    VideoOptions,
    auto_stride,
    check_encoder,
    check_video_path,
    format_for,
    frame_steps,
)
from tests.render.conftest import read_video


def test_format_by_extension():
    assert format_for(Path("a.mp4")).codec == "h264"
    assert format_for(Path("a.MP4")).codec == "h264"
    assert format_for(Path("a.webm")).codec == "vp9"
    assert format_for(Path("a.gif")).codec == "gif"
    for bad in ("a.avi", "a.mkv", "a"):
        with pytest.raises(InputError, match="use .mp4 / .webm / .gif"):
            format_for(Path(bad))


def test_frame_schedule():
    assert frame_steps(60, 5) == list(range(0, 61, 5))
    assert frame_steps(7, 3) == [0, 3, 6, 7]  # the last step always gets a frame
    assert frame_steps(1421, 10)[-2:] == [1420, 1421] and len(frame_steps(1421, 10)) == 144
    assert auto_stride(1421) == 10  # the paper's N = 3 run: 144 frames, 14.4 s at 10 fps
    assert auto_stride(2141) == 15 and len(frame_steps(2141, 15)) <= 150
    assert auto_stride(60) == 1


def test_options_are_validated():
    VideoOptions().validate()
    for bad in (
        VideoOptions(stride=0),
        VideoOptions(size_px=100),
        VideoOptions(fps=0.5),
        VideoOptions(fps=float("nan")),
    ):
        with pytest.raises(InputError):
            bad.validate()


def test_frames_go_to_a_temporary_name_until_finish(tmp_path):
    path = tmp_path / "v.mp4"
    video = VideoFile(path, 10.0, (64, 48))
    for k in range(4):
        video.write(np.full((48, 64, 3), 50 * k, np.uint8))
    assert not path.exists()  # ffmpeg writes to the hidden temporary name
    assert video.tmp_path.parent == tmp_path and video.tmp_path.name.startswith(".")
    assert video.finish() == path
    assert path.exists() and not video.tmp_path.exists()
    frames, _ = read_video(path)
    means = [float(f.mean()) for f in frames]  # grey levels survive (up to YUV rounding)
    assert means == pytest.approx([0, 50, 100, 150], abs=6) and means == sorted(means)


def test_abort_and_context_manager_remove_the_partial_file(tmp_path):
    path = tmp_path / "v.webm"
    with pytest.raises(RuntimeError, match="boom"), VideoFile(path, 10.0, (64, 48)) as video:
        video.write(np.zeros((48, 64, 3), np.uint8))
        raise RuntimeError("boom")
    assert list(tmp_path.iterdir()) == []


def test_wrong_frame_size_is_refused(tmp_path):
    with VideoFile(tmp_path / "v.mp4", 10.0, (64, 48)) as video:
        with pytest.raises(ValueError, match="does not match"):
            video.write(np.zeros((48, 62, 3), np.uint8))
        video.abort()


def test_encoder_probe_and_output_path_checks(tmp_path):
    check_encoder(".mp4")
    check_encoder(".webm")
    check_encoder(".gif")
    (tmp_path / "d.mp4").mkdir()
    with pytest.raises(InputError, match="is a directory"):
        check_video_path(tmp_path / "d.mp4")
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(InputError, match="cannot write"):
        check_video_path(blocker / "v.mp4")
    assert check_video_path(tmp_path / "new" / "v.mp4").parent.is_dir()
