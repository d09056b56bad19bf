"""Strategy parameters and settings through the CLI: one line, exit 2, nothing written."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from bullet_search.cli.main import main

ROOT = Path(__file__).resolve().parents[2]


def run_cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


REPLAN_RANGE = "an integer >= 1 and <= 10000000"
PARAMS = [
    ("frontier", "replan_steps=abc", f"'replan_steps' must be {REPLAN_RANGE}, got 'abc'"),
    ("frontier", "replan_steps=NaN", "--param replan_steps: NaN is not a finite number"),
    ("frontier", "replan_steps=[1,2]", "got [1, 2]"),
    ("frontier", "replan_steps=null", "got None"),
    ("frontier", "replan_steps=-5", "got -5"),
    ("frontier", "block_cells=0", "'block_cells' must be an integer >= 1 and <= 64, got 0"),
    ("prs", "serendipity=maybe", "'serendipity' must be true or false, got 'maybe'"),
    (
        "prs",
        "grace_steps=1e999",
        "--param grace_steps: 1e999 is not a finite number",
    ),
    (
        "ars",
        "replan_step=5",
        "(did you mean 'replan_steps'?) of strategy 'ars'; valid keys: replan, replan_steps,",
    ),
    ("sos", "aspects=[0.5]", "'aspects' must be a non-empty list of at most 16 numbers, each >= 1"),
    # JSON nested past json's recursion limit raised RecursionError (exit 1), and nine levels
    # past the world files' limit of eight
    ("sos", "aspects=" + "[" * 5000 + "]" * 5000, "--param aspects: nested deeper than 8 levels"),
    ("sos", "aspects=" + "[" * 9 + "1" + "]" * 9, "--param aspects: nested deeper than 8 levels"),
]


@pytest.mark.parametrize("strategy,item,needle", PARAMS)
def test_bad_param_one_line_exit_2(capsys, tmp_path, strategy, item, needle):
    out_dir = tmp_path / "out"
    code, _, err = run_cli(
        capsys,
        "run",
        "--backend",
        "grid",
        "--strategy",
        strategy,
        "--quiet",
        "--out",
        str(out_dir),
        "--param",
        item,
    )
    lines = [ln for ln in err.strip().splitlines() if ln]
    assert code == 2 and len(lines) == 1, err
    assert needle in lines[0]
    assert not out_dir.exists()


def test_good_param_runs(capsys, tmp_path):
    out_dir = tmp_path / "out"
    code, _, err = run_cli(
        capsys,
        "run",
        "--backend",
        "grid",
        "--strategy",
        "prs",
        "--steps",
        "3",
        "--quiet",
        "--no-plots",
        "--out",
        str(out_dir),
        "--param",
        "serendipity=true",
        "--param",
        "replan_steps=10",
    )
    assert code == 0, err
    assert (out_dir / "result.json").exists()


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["--set", "meeting_steps=true"], "meeting_steps must be an integer >= 0, got True"),
        (["--set", "k=0.1", "--k", "0.5"], "--set k=... conflicts with --k"),
        (["--set", "steps=5", "--steps", "5"], "--set steps=... conflicts with --steps"),
        (
            ["--strategies", "prs", "--set", 'strategy_params={"serendipity": "maybe"}'],
            "'serendipity' must be true or false",
        ),
    ],
)
def test_bad_sweep_settings_one_line_exit_2(capsys, tmp_path, argv, needle):
    db = tmp_path / "s.db"
    code, _, err = run_cli(capsys, "sweep", "--db", str(db), "--dry-run", *argv)
    lines = [ln for ln in err.strip().splitlines() if ln]
    assert code == 2 and len(lines) == 1, err
    assert needle in lines[0]
    assert not db.exists()


def test_installed_command_exit_status(tmp_path):
    """The console script itself, in a subprocess: one line on stderr and exit 2."""
    exe = shutil.which("bullet-search")
    assert exe is not None, "pip install -e . puts the bullet-search command on PATH"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), *sys.path]))
    proc = subprocess.run(
        [exe, "run", "--backend", "grid", "--out", str(tmp_path / "o"), "--param", "block_cells=0"],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "bullet-search: error: strategy parameter 'block_cells' must be an integer "
        ">= 1 and <= 64, got 0"
    ]


@pytest.mark.parametrize(
    "text,needle",
    [
        (
            "strategy: prs\nbackend: grid\nstrategy_params: {serendipity: maybe}\n",
            "'serendipity' must be true or false, got 'maybe'",
        ),
        (
            "strategy: frontier\nbackend: grid\nstrategy_params: {block_cells: 0}\n",
            "'block_cells' must be an integer >= 1 and <= 64, got 0",
        ),
        ("robots: true\nbackend: grid\n", "--robots must be an integer >= 1, got True"),
        ("meeting_steps: true\nbackend: grid\n", "meeting_steps must be an integer >= 0, got True"),
    ],
)
def test_bad_config_file_one_line_exit_2(capsys, tmp_path, text, needle):
    """A config file's strategy parameters go through the same declared types as --param."""
    config = tmp_path / "run.yaml"
    config.write_text(text)
    out_dir = tmp_path / "out"
    code, _, err = run_cli(capsys, "run", "--config", str(config), "--quiet", "--out", str(out_dir))
    lines = [ln for ln in err.strip().splitlines() if ln]
    assert code == 2 and len(lines) == 1, err
    assert needle in lines[0]
    assert not out_dir.exists()
