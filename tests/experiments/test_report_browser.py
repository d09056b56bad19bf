"""report.html in a real browser (headless Chromium): every image decodes, every video plays,
no console errors, the per-world tables are there; a full-page screenshot is written."""

from __future__ import annotations

import re

import pytest
from PIL import Image

from bullet_search.cli.main import main
from tests.browser.cdp import chromium_path, inspect_page
from tests.render.conftest import probe_video

STRATEGIES = ("sos", "ars", "prs")


@pytest.fixture(scope="module")
def report_dir(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("browser")
    db = tmp / "s.db"
    sweep = [
        *("sweep", "--db", str(db), "--backend", "grid", "--worlds", "world1,world2"),
        *("--strategies", ",".join(STRATEGIES), "--robots", "2", "--seeds", "1"),
        *("--steps", "60", "--jobs", "1", "-q"),
    ]
    assert main(sweep) == 0
    assert main(["report", "--db", str(db), "--out", str(tmp / "rep"), "-q"]) == 0
    return tmp / "rep"


def test_report_videos_are_h264_one_per_strategy(report_dir):
    videos = sorted(report_dir.glob("video-*.mp4"))
    assert [re.search(r"-(\w+)\.mp4$", v.name).group(1) for v in videos] == sorted(STRATEGIES)
    for v in videos:
        meta, frames = probe_video(v)
        assert meta["codec"] == "h264" and meta["pix_fmt"].startswith("yuv420p")
        assert len(frames) == 61  # 60 steps, stride 1 (the report aims at ~60 frames), + step 0
        assert meta["size"][0] % 2 == 0 and meta["size"][1] % 2 == 0


@pytest.fixture(scope="module")
def chromium():
    """Chromium on PATH, checked before the report is built (else skipped, tests/tools.py)."""
    return chromium_path()


def test_report_in_headless_chromium(chromium, report_dir):
    page = report_dir / "report.html"
    html = page.read_text()
    assert html.count("<video") == len(STRATEGIES)
    assert "Coverage per world" in html and ">world1</td>" in html
    shot = report_dir / "screenshot.png"
    seen = inspect_page(page, shot)
    assert seen.console_errors == []
    pngs = sorted(report_dir.glob("*.png"))
    assert len(seen.images) == len([p for p in pngs if p.name != "screenshot.png"]) > 0
    for img in seen.images:
        assert img["complete"] and img["w"] > 0 and img["h"] > 0, img
    assert len(seen.videos) == len(STRATEGIES)
    for video in seen.videos:
        assert video["error"] is None and video["readyState"] >= 2, video
        assert video["duration"] == pytest.approx(6.1, abs=0.05)  # 61 frames at 10 fps
        assert video["w"] > 0 and video["played"] is True, video
    assert seen.tables >= 4  # coverage, per world, the paper's, claims
    with Image.open(shot) as im:  # the whole page, not just the first screen
        assert im.size[0] >= 1100 and im.size[1] >= seen.height_px - 2 > 900
