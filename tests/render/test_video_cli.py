"""`bullet-search run --video` and `bullet-search render`: real videos, read back frame by frame."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from bullet_search.cli.main import main
from bullet_search.render.panel import SEPARATOR_PX, FrameLayout
from tests.render.conftest import coloured_pixels, read_video

STEPS, STRIDE, SIZE = 60, 5, 240
FRAMES = STEPS // STRIDE + 1  # steps 0, 5, ..., 60


def run_cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def video_run(
    capsys,
    world: Path,
    out_dir: Path,
    video: Path,
    backend: str = "grid",
    steps: int = STEPS,
    stride: int = STRIDE,
):
    return run_cli(
        capsys,
        "run",
        "--world",
        world,
        "--strategy",
        "frontier",  # it never stops to meet: every frame moves
        "--backend",
        backend,
        "--steps",
        steps,
        "--quiet",
        "--no-plots",
        "--out",
        out_dir,
        "--video",
        video,
        "--video-stride",
        stride,
        "--video-size",
        SIZE,
    )


def map_region(frame: np.ndarray, layout: FrameLayout) -> np.ndarray:
    """The map panel's pixels of a frame."""
    w = layout.map.width_px
    x0 = w + SEPARATOR_PX if layout.with_camera else 0
    return frame[:, x0 : x0 + w]


def even(size: tuple[int, int]) -> tuple[int, int]:
    return (size[0] + size[0] % 2, size[1] + size[1] % 2)


def tiny_layout(with_camera: bool) -> FrameLayout:
    return FrameLayout(8.0, 6.0, SIZE, with_camera)


def assert_growing_map(frames: list[np.ndarray], layout: FrameLayout) -> None:
    """Coverage grows (coloured pixels increase) and robots move (every map panel differs)."""
    maps = [map_region(f, layout) for f in frames]
    counts = [coloured_pixels(m) for m in maps]
    assert counts[-1] > 1.5 * counts[0], counts
    assert counts[len(counts) // 2] > counts[0], counts
    for a, b in zip(maps[:-1], maps[1:], strict=True):
        assert np.abs(a.astype(int) - b.astype(int)).mean() > 0.05


def test_grid_run_video_frames_size_and_change(capsys, tmp_path, tiny_world_file):
    video = tmp_path / "run.mp4"
    code, _, err = video_run(capsys, tiny_world_file, tmp_path / "out", video)
    assert code == 0, err
    frames, fps = read_video(video)
    layout = tiny_layout(with_camera=False)
    assert len(frames) == FRAMES
    assert fps == pytest.approx(10.0)
    assert frames[0].shape == (*even(layout.size)[::-1], 3)
    assert_growing_map(frames, layout)
    assert not list(tmp_path.glob(".*partial*"))  # the temporary name is gone
    assert (tmp_path / "out" / "result.json").exists()


def test_render_replays_the_run_folder(capsys, tmp_path, tiny_world_file):
    out_dir = tmp_path / "out"
    code, _, err = video_run(capsys, tiny_world_file, out_dir, tmp_path / "live.mp4")
    assert code == 0, err
    replay = tmp_path / "replay.webm"
    code, out, err = run_cli(
        capsys,
        "render",
        out_dir,
        "--out",
        replay,
        "--video-stride",
        STRIDE,
        "--video-size",
        SIZE,
        "--video-fps",
        5,
    )
    assert code == 0, err
    assert "13 frames" in out
    frames, fps = read_video(replay)
    layout = tiny_layout(with_camera=False)
    assert len(frames) == FRAMES
    assert fps == pytest.approx(5.0)
    assert frames[0].shape == (*even(layout.size)[::-1], 3)
    assert_growing_map(frames, layout)
    live, _ = read_video(tmp_path / "live.mp4")
    # Same drawing code, same final explored map: the last map panels nearly agree.
    a, b = (
        coloured_pixels(map_region(live[-1], layout)),
        coloured_pixels(map_region(frames[-1], layout)),
    )
    assert abs(a - b) < 0.03 * a


def test_render_default_out_and_missing_folder(capsys, tmp_path, tiny_world_file):
    out_dir = tmp_path / "out"
    code, _, _ = run_cli(
        capsys,
        "run",
        "--world",
        tiny_world_file,
        "--backend",
        "grid",
        "--steps",
        20,
        "--quiet",
        "--no-plots",
        "--out",
        out_dir,
    )
    assert code == 0
    code, _, err = run_cli(capsys, "render", out_dir, "--quiet", "--video-size", SIZE)
    assert code == 0, err
    frames, _ = read_video(out_dir / "replay.mp4")
    assert len(frames) == 21  # auto stride: 20 steps -> one frame per step
    (out_dir / "result.json").unlink()
    code, _, err = run_cli(capsys, "render", out_dir)
    assert code == 2 and "missing result.json (unfinished run?)" in err
    assert len(err.strip().splitlines()) == 1


def test_webm_video(capsys, tmp_path, tiny_world_file):
    video = tmp_path / "run.webm"
    code, _, err = video_run(capsys, tiny_world_file, tmp_path / "out", video, steps=20)
    assert code == 0, err
    frames, _ = read_video(video)
    assert len(frames) == 5
    assert frames[0].shape[:2] == even(tiny_layout(False).size)[::-1]


@pytest.fixture
def no_simulation(monkeypatch):
    """Fail the test if anything gets simulated."""

    def forbidden(*args, **kwargs):
        raise AssertionError("simulated although the command should have stopped before")

    monkeypatch.setattr("bullet_search.simulation.run.run", forbidden)


@pytest.mark.parametrize("name", ["run.avi", "run", "run.gif.mkv"])
def test_bad_extension_exit_2_before_simulating(
    capsys, tmp_path, tiny_world_file, name, no_simulation
):
    out_dir = tmp_path / "out"
    code, _, err = video_run(capsys, tiny_world_file, out_dir, tmp_path / name)
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and "use .mp4 / .webm / .gif" in err
    assert not out_dir.exists()
    assert not (tmp_path / name).exists()


def test_encoder_failure_exit_2_nothing_simulated_or_written(
    capsys, tmp_path, monkeypatch, tiny_world_file, no_simulation
):
    monkeypatch.setattr(
        "bullet_search.render.video.ffmpeg_exe", lambda: str(tmp_path / "no-ffmpeg-here")
    )
    out_dir = tmp_path / "out"
    code, _, err = video_run(capsys, tiny_world_file, out_dir, tmp_path / "v.mp4")
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and "no working video encoder for .mp4" in err
    assert not out_dir.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tiny.yaml"]


def test_bad_video_options_exit_2(capsys, tmp_path, tiny_world_file, no_simulation):
    for extra, needle in (
        (["--video-stride", "0"], "--video-stride"),
        (["--video-size", "50"], "--video-size"),
        (["--video-fps", "0"], "--video-fps"),
    ):
        code, _, err = run_cli(
            capsys,
            "run",
            "--world",
            tiny_world_file,
            "--backend",
            "grid",
            "--quiet",
            "--out",
            tmp_path / "out",
            "--video",
            tmp_path / "v.mp4",
            *extra,
        )
        assert code == 2 and needle in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "out").exists()


def test_failed_run_leaves_no_video(capsys, tmp_path, monkeypatch, tiny_world_file):
    """A run that dies mid-way removes its partial video instead of leaving it half-written."""
    from bullet_search.simulation import run as run_module

    real_run = run_module.run

    def dying_run(*args, **kwargs):
        observer = kwargs["observer"]

        def boom(snap):
            observer(snap)
            if snap.step == 10:
                raise KeyboardInterrupt

        kwargs["observer"] = boom
        return real_run(*args, **kwargs)

    monkeypatch.setattr(run_module, "run", dying_run)
    code, _, _ = video_run(capsys, tiny_world_file, tmp_path / "out", tmp_path / "v.mp4")
    assert code == 130
    assert not (tmp_path / "v.mp4").exists()
    assert not list(tmp_path.glob(".v.partial*"))


def test_bullet_run_video_has_camera_panel(capsys, tmp_path, tiny_world_file):
    video = tmp_path / "bullet.mp4"
    code, _, err = video_run(capsys, tiny_world_file, tmp_path / "out", video, backend="bullet")
    assert code == 0, err
    frames, _ = read_video(video)
    layout = tiny_layout(with_camera=True)
    assert len(frames) == FRAMES
    assert frames[0].shape == (*even(layout.size)[::-1], 3)
    assert_growing_map(frames, layout)
    w = layout.map.width_px
    cam0, cam1 = frames[0][:, :w].astype(int), frames[-1][:, :w].astype(int)
    changed = np.abs(cam0 - cam1).max(axis=2) > 60
    # The robots moved: the camera view changed near the start area (lower left, x < 3.5 m,
    # y < 3.5 m) and nowhere far from every robot (upper right quarter: no robot gets there).
    assert changed[SIZE - int(3.5 * 40) :, : int(3.5 * 40)].sum() > 50
    assert changed[: SIZE // 3, w * 2 // 3 :].sum() == 0
    poses = json.loads((tmp_path / "out" / "result.json").read_text())["robots"]
    assert all(r["distance_m"] > 0.5 for r in poses)
