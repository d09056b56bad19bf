"""Run folders: written as a temporary sibling and renamed when complete; nothing left on error."""

from __future__ import annotations

import errno
import json
from pathlib import Path

import pytest

from bullet_search.cli.main import main
from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.simulation import outputs
from bullet_search.simulation.outputs import check_out_dir, publish_folder, write_json_atomic
from tests.hostile.helpers import TINY_RUN


def cli(capsys, *argv: str) -> tuple[int, str]:
    code = main(list(argv))
    return code, capsys.readouterr().err


def test_a_finished_run_is_replaced_only_by_a_finished_one(capsys, tmp_path):
    out = tmp_path / "run"
    assert cli(capsys, "run", *TINY_RUN, "--seed", "1", "--out", str(out))[0] == 0
    first = json.loads((out / "config.json").read_text())
    assert cli(capsys, "run", *TINY_RUN, "--seed", "2", "--out", str(out))[0] == 0
    second = json.loads((out / "config.json").read_text())
    assert first["seed"] == 1 and second["seed"] == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_full_disk_leaves_the_old_run_and_no_temporary_files(capsys, tmp_path, monkeypatch):
    out = tmp_path / "run"
    assert cli(capsys, "run", *TINY_RUN, "--out", str(out))[0] == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(outputs, "write_series_csv", full)
    code, err = cli(capsys, "run", *TINY_RUN, "--seed", "5", "--out", str(out))
    assert code == 1
    assert err.strip().count("\n") == 0 and "No space left on device" in err and str(out) in err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_full_disk_on_a_new_folder_leaves_nothing(capsys, tmp_path, monkeypatch):
    def full(path, data):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(outputs, "write_json_atomic", full)
    code, _ = cli(capsys, "run", *TINY_RUN, "--out", str(tmp_path / "a" / "b" / "run"))
    assert code == 1 and list(tmp_path.iterdir()) == []  # the parents made are removed too


def test_strict_json_and_no_temp_file_on_error(tmp_path):
    with pytest.raises(ValueError):
        write_json_atomic(tmp_path / "x.json", {"a": float("inf")})
    with pytest.raises(TypeError):
        write_json_atomic(tmp_path / "x.json", {"a": object()})
    assert list(tmp_path.iterdir()) == []


def test_publish_on_interrupt_keeps_the_old_folder(tmp_path):
    out = tmp_path / "run"
    publish_folder(out, lambda folder: (folder / "result.json").write_text("old"))

    def interrupted(folder):
        (folder / "result.json").write_text("new")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        publish_folder(out, interrupted)
    assert (out / "result.json").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]
    publish_folder(out, lambda folder: (folder / "result.json").write_text("new"))
    assert (out / "result.json").read_text() == "new"
    plain = tmp_path / "plain"
    plain.mkdir()  # the run folder gets the usual permissions, not mkdtemp's 0o700
    assert out.stat().st_mode & 0o777 == plain.stat().st_mode & 0o777


@pytest.mark.parametrize(
    "make,needle",
    [
        (lambda p: p.write_text("x"), "not a folder"),
        (lambda p: (p.mkdir(), (p / "thesis.tex").write_text("x")), "did not write"),
    ],
)
def test_targets_that_must_not_be_replaced(tmp_path, make, needle):
    target = tmp_path / "target"
    make(target)
    with pytest.raises(InputError, match=needle):
        check_out_dir(target)


def test_out_empty_and_current_folder_are_refused(tmp_path, monkeypatch):
    with pytest.raises(InputError, match="empty"):
        check_out_dir("")  # type: ignore[arg-type]
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError, match="working folder"):
        check_out_dir(tmp_path)
    with pytest.raises(InputError, match="working folder or one of its parents"):
        check_out_dir(tmp_path.parent)


def test_rejected_runs_make_no_folder(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for bad in (["--k", "0.00001"], ["--comm-range", "inf"], ["--robots", "500"]):
        code, err = cli(capsys, "run", *TINY_RUN, *bad)
        assert code == 2 and err.count("\n") == 1, err
    assert list(tmp_path.iterdir()) == []


def test_two_seeds_give_different_runs_and_one_seed_the_same():
    from bullet_search.simulation.run import run

    base = RunConfig(world="world2", strategy="ars", backend="grid", robots=2, steps=40)
    a, b, a2 = (run(base.replace(seed=s)) for s in (11, 12, 11))
    assert a.config["seed"] == 11 and b.config["seed"] == 12
    assert (a.series.poses != b.series.poses).any()  # seed reaches the generator
    assert (a.series.poses == a2.series.poses).all()


def _edit_json(name: str, change):
    def damage(d: Path) -> None:
        data = json.loads((d / name).read_text())
        change(data)
        (d / name).write_text(json.dumps(data))

    return damage


def _edit_series(change):
    def damage(d: Path) -> None:
        lines = (d / "series.csv").read_text().splitlines()
        (d / "series.csv").write_text("\n".join(change(lines)) + "\n")

    return damage


def _edit_npz(**changes):
    import numpy as np

    def damage(d: Path) -> None:
        with np.load(d / "explored.npz") as npz:
            arrays = {k: npz[k] for k in npz.files}
        arrays.update({k: f(arrays[k]) for k, f in changes.items()})
        np.savez_compressed(d / "explored.npz", **arrays)

    return damage


def _set_pose(lines: list[str], column: int, value: str) -> list[str]:
    row = lines[2].split(",")
    row[column] = value
    return [*lines[:2], ",".join(row), *lines[3:]]


DAMAGE = {
    "no result.json": (lambda d: (d / "result.json").unlink(), "missing result.json"),
    "config not json": (lambda d: (d / "config.json").write_text("{"), "cannot read it"),
    "config a list": (lambda d: (d / "config.json").write_text("[]"), "must hold mappings"),
    "config empty": (lambda d: (d / "config.json").write_text("{}"), "config.json: missing"),
    "config dt a word": (_edit_json("config.json", lambda c: c.update(dt_s="fast")), "dt_s"),
    "config unknown key": (_edit_json("config.json", lambda c: c.update(spead=2)), "spead"),
    "config other strategy": (
        _edit_json("config.json", lambda c: c.update(strategy="frontier")),
        "disagree on strategy",
    ),
    "result robots": (_edit_json("result.json", lambda r: r.update(n_robots=50)), "robots"),
    "result area a word": (
        _edit_json("result.json", lambda r: r.update(area_max_cells="x")),
        "area_max_cells",
    ),
    "result outputs a list": (
        _edit_json("result.json", lambda r: r.update(strategy_outputs=[1, 2])),
        "strategy_outputs must be a mapping",
    ),
    "result meetings a word": (
        _edit_json("result.json", lambda r: r.update(meetings="zz")),
        "meetings must be a list",
    ),
    "series garbage": (lambda d: (d / "series.csv").write_text("a,b\n1,2\n"), "header"),
    "series header only": (_edit_series(lambda lines: lines[:1]), "no rows"),
    "series cut mid-row": (_edit_series(lambda lines: [*lines[:-1], lines[-1][:5]]), "cannot"),
    "series last row gone": (_edit_series(lambda lines: lines[:-1]), "truncated or edited"),
    "series last step gone": (_edit_series(lambda lines: lines[:-3]), "result.json says"),
    "series duplicate row": (
        _edit_series(lambda lines: [*lines[:-1], lines[-2]]),
        "truncated or edited",
    ),
    "series step 10^12": (  # would allocate terabytes if believed
        _edit_series(lambda lines: [*lines, "1000000000000,0,1,1,1.0,1.0,0.0,0"]),
        "truncated or edited",
    ),
    "series nan pose": (_edit_series(lambda lines: _set_pose(lines, 4, "nan")), "not finite"),
    "series far pose": (_edit_series(lambda lines: _set_pose(lines, 5, "1e300")), "outside"),
    "series fractional step": (
        _edit_series(lambda lines: [lines[0], "0.5" + lines[1][1:], *lines[2:]]),
        "whole numbers",
    ),
    "npz truncated": (
        lambda d: (d / "explored.npz").write_bytes((d / "explored.npz").read_bytes()[:100]),
        "cannot read it",
    ),
    "npz owner beyond the robots": (
        _edit_npz(coverage_owner=lambda a: a * 0 + 7),
        "robot ids",
    ),
    "npz owner fractions": (
        _edit_npz(coverage_owner=lambda a: a.astype(float) + 0.5),
        "whole numbers",
    ),
    "npz shapes differ": (_edit_npz(obstacles=lambda a: a[:-1]), "differ in shape"),
    "npz cell size zero": (_edit_npz(cell_m=lambda a: a * 0), "cell_m"),
    "huge range": (
        _edit_json("config.json", lambda c: c.update(sensing_range_cells=1e9)),
        "sensing_range_cells",
    ),
}


def test_render_on_a_damaged_run_folder_is_one_line(capsys, tmp_path):
    import shutil

    good = tmp_path / "good"
    assert cli(capsys, "run", *TINY_RUN, "--out", str(good))[0] == 0
    for name, (damage, needle) in DAMAGE.items():
        folder = tmp_path / name.replace(" ", "_")
        shutil.copytree(good, folder)
        damage(folder)
        code, err = cli(capsys, "render", str(folder), "--quiet")
        assert code == 2 and err.count("\n") == 1 and needle in err, (name, err)
        assert not (folder / "replay.mp4").exists()


def test_a_video_inside_the_run_folder_is_refused(capsys, tmp_path):
    out = tmp_path / "run"
    code, err = cli(capsys, "run", *TINY_RUN, "--out", str(out), "--video", str(out / "v.mp4"))
    assert code == 2 and "inside the run folder" in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_missing_parents_are_made_and_removed_again_on_failure(tmp_path):
    out = tmp_path / "a" / "b" / "run"

    def full_disk(folder: Path) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")

    with pytest.raises(OSError, match="No space left"):
        publish_folder(out, full_disk)
    assert list(tmp_path.iterdir()) == []  # a/ and a/b/ were made for the run, and undone
    assert publish_folder(out, lambda folder: (folder / "result.json").write_text("{}")) == out
    assert (out / "result.json").read_text() == "{}"


def test_run_data_calls_before_result_before_writing_result_json(tmp_path):
    from bullet_search.config import RunConfig
    from bullet_search.simulation.outputs import write_run_data
    from bullet_search.simulation.run import run
    from bullet_search.world import rasterize_obstacles
    from tests.conftest import make_tiny_world

    world = make_tiny_world()
    result = run(RunConfig(world="tiny", backend="grid", robots=1, steps=3), world=world)
    seen: list[list[str]] = []

    def plots(folder: Path) -> None:
        seen.append(sorted(p.name for p in folder.iterdir()))
        (folder / "plot.png").write_bytes(b"png")

    out = write_run_data(result, tmp_path / "run", rasterize_obstacles(world), world.cell_m, plots)
    assert seen == [["config.json", "explored.npz", "series.csv"]]  # result.json comes last
    assert sorted(p.name for p in out.iterdir()) == [
        ".bullet-search",
        "config.json",
        "explored.npz",
        "plot.png",
        "result.json",
        "series.csv",
    ]


def test_render_draws_a_run_whose_overlays_are_garbage(capsys, tmp_path):
    """Overlays are decoration: broken entries are skipped and the video is still written."""
    out = tmp_path / "run"
    assert cli(capsys, "run", *TINY_RUN, "--out", str(out))[0] == 0
    garbage = {
        "regions": [{"owner": 0, "lower_left_m": [1e300, "x"], "width_m": -1, "height_m": 1}],
        "sectors": [{"owner": "a", "apex_m": [0, 0], "start_rad": 1e308, "end_rad": 1}],
        "margins": "zz",
    }
    text = (out / "result.json").read_text()
    data = json.loads(text)
    data["strategy_outputs"] = garbage
    data["meetings"] = [{"step": "a", "position_m": [0, -1e308]}, 7]  # (NaN: not JSON, refused)
    (out / "result.json").write_text(json.dumps(data))
    video = tmp_path / "v.mp4"
    code, err = cli(capsys, "render", str(out), "--out", str(video), "--quiet")
    assert code == 0, err
    assert video.stat().st_size > 1000
