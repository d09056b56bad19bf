"""`bullet-search run`: bad input gets one line and exit 2; a short grid run writes its folder."""

from __future__ import annotations

import json

import pytest

from bullet_search.cli.main import main


def run_cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


BAD = [
    (["--world", "nowhere"], "unknown world 'nowhere'"),
    (["--strategy", "frontiers"], "unknown strategy 'frontiers' (did you mean 'frontier'?)"),
    (["--world", "/tmp/definitely-missing-world.yaml"], "definitely-missing-world.yaml"),
    (["--robots", "0"], "--robots"),
    (["--robots", "500"], "start area"),
    (["--k", "0"], "--k must be in (0, 1]"),
    (["--k", "1.5"], "--k must be in (0, 1]"),
    (["--param", "bogus"], "KEY=VALUE"),
]


@pytest.mark.parametrize("extra,message", BAD)
def test_bad_input_one_line_exit_2(capsys, tmp_path, extra, message):
    out_dir = tmp_path / "out"
    code, out, err = run_cli(
        capsys, "run", "--backend", "grid", "--quiet", "--out", str(out_dir), *extra
    )
    assert code == 2
    lines = [ln for ln in err.strip().splitlines() if ln]
    assert len(lines) == 1, err
    assert message in lines[0]
    assert "Traceback" not in err
    assert not (out_dir / "result.json").exists()


def test_bad_world_files_through_the_cli(capsys, tmp_path):
    not_yaml = tmp_path / "bad.yaml"
    not_yaml.write_text("size_m: [24, 30\n  - : :\n")
    unknown = tmp_path / "unknown.yaml"
    unknown.write_text(
        "name: u\nsize_m: [24.0, 30.0]\ncell_m: 0.05\nboxs: []\n"
        "start_area: {center_m: [2, 2], size_m: [2, 2]}\n"
    )
    for path, needle in ((not_yaml, "YAML"), (unknown, "did you mean 'boxes'")):
        code, _, err = run_cli(
            capsys,
            "run",
            "--backend",
            "grid",
            "--quiet",
            "--world",
            str(path),
            "--out",
            str(tmp_path / "o"),
        )
        assert code == 2 and needle in err and len(err.strip().splitlines()) == 1, err


def test_unwritable_out(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = run_cli(
        capsys, "run", "--backend", "grid", "--quiet", "--out", str(blocker / "sub")
    )
    assert code == 2 and "--out" in err and len(err.strip().splitlines()) == 1


def test_short_grid_run_writes_the_run_folder(capsys, tmp_path, monkeypatch):
    out_dir = tmp_path / "run"
    monkeypatch.setenv("COLUMNS", "200")  # the tables at full width
    code, out, err = run_cli(
        capsys,
        "run",
        "--world",
        "world2",
        "--backend",
        "grid",
        "--k",
        "0.05",
        "--out",
        str(out_dir),
    )
    assert code == 0, err
    assert "team" in out and "coverage %" in out
    for name in (
        "config.json",
        "result.json",
        "series.csv",
        "coverage.png",
        "progress.png",
        "trajectories.png",
    ):
        assert (out_dir / name).stat().st_size > 0, name
    result = json.loads((out_dir / "result.json").read_text())
    config = json.loads((out_dir / "config.json").read_text())
    assert config["world"] == "world2" and config["k"] == 0.05
    assert result["tau"] == 118  # floor(0.05 * (480*600/(2*20*3) - pi*20/2))
    assert len(result["robots"]) == 3
    assert {"coverage_pct", "sensed_pct", "interrupted_pct", "distance_m", "id"} <= set(
        result["robots"][0]
    )
    assert {"coverage_mean_pct", "coverage_std_pct", "union_cells"} <= set(result["team"])
    assert {"explored_mean_pct", "explored_std_pct", "losses_mean_pct"} <= set(result["team"])
    # the printed loss table: one row per robot and the mean, its buckets adding up to 100 %
    assert "explored %" in out and "where A(tau) went" in out
    lines = out.splitlines()
    head = lines.index(next(ln for ln in lines if ln.startswith("where A(tau) went"))) + 1
    names = lines[head].split()[1:]
    assert names[-1] == "bonus"  # the grid's lane bonus, apart from the losses
    for robot, line in zip(result["robots"], lines[head + 2 : head + 5], strict=True):
        cells = line.split()
        assert cells[0] == f"R{robot['id']}"
        values = [float(c) for c in cells[1:]]
        assert min(values) >= 0  # no negative "loss"
        assert values[names.index("covered")] == pytest.approx(robot["coverage_pct"], abs=0.006)
        pct = robot["losses"]["pct"]
        bonus = -sum(min(pct[k], 0.0) for k in ("slack", "shadow"))
        assert values[-1] == pytest.approx(bonus, abs=0.006) and bonus > 0
        assert sum(values[:-1]) - values[-1] == pytest.approx(100.0, abs=0.01 * len(names))
    assert "timing" in result
    rows = (out_dir / "series.csv").read_text().splitlines()
    assert len(rows) == 1 + (118 + 1) * 3


def test_version_and_help(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert "bullet-search" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    helptext = capsys.readouterr().out
    for opt in (
        "--world",
        "--strategy",
        "--robots",
        "--seed",
        "--k",
        "--backend",
        "--out",
        "--quiet",
    ):
        assert opt in helptext
