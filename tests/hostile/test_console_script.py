"""Exit statuses through the installed ``bullet-search`` command: 0, 2 (bad input), 1, 130, 143."""

from __future__ import annotations

import json
import signal
import subprocess
import time

import pytest

from tests.hostile.helpers import TINY_RUN, bullet_search, cli_env, console_script, error_lines

BAD_RUNS = [
    (["--comm-range", "inf"], "--comm-range"),
    (["--comm-range", "nan"], "--comm-range"),
    (["--comm-range", "-1"], "--comm-range"),
    (["--range", "1e400"], "sensing_range_cells"),
    (["--seed", "-1"], "--seed"),
    (["--seed", "9223372036854775808"], "--seed"),
    (["--robots", "0"], "--robots"),
    (["--robots", "x"], "--robots"),
    (["--k", "0"], "--k"),
    (["--k", "nan"], "--k"),
    (["--k", "0.000001"], "time budget is empty"),
    (["--steps", "0"], "--steps"),
    (["--meeting-steps", "-1"], "meeting_steps"),
    (["--lidar-beams", "3"], "lidar_beams"),
    (["--physics-substeps", "0"], "physics_substeps"),
    (["--backend", "grd"], "--backend"),
    (["--out", ""], "--out"),
    (["--world", "/dev/null"], "not a regular file"),
    (["--world", ""], "world"),
    (["--strategy", "nope"], "nope"),
    (["--param", "novalue"], "KEY=VALUE"),
    (["--bogus-flag"], "unrecognized"),
]


@pytest.mark.parametrize("extra,needle", BAD_RUNS, ids=[" ".join(a) for a, _ in BAD_RUNS])
def test_bad_run_input_exit_2_one_line_nothing_written(tmp_path, extra, needle):
    proc = bullet_search("run", *TINY_RUN, "--out", str(tmp_path / "run"), *extra, cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    lines = error_lines(proc.stderr)
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # no run folder, no runs/, no temp


def test_a_good_run_exits_0_and_writes_strict_json(tmp_path):
    out = tmp_path / "run"
    proc = bullet_search("run", *TINY_RUN, "--comm-range", "5", "--out", str(out), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    config = json.loads((out / "config.json").read_text(), parse_constant=_no_constants)
    assert config["comm_range_cells"] == 5.0
    assert json.loads((out / "result.json").read_text(), parse_constant=_no_constants)["tau"] > 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def _no_constants(name: str) -> None:
    raise AssertionError(f"{name} in JSON output")


def test_bad_subcommands_and_values_exit_2(tmp_path):
    cases = [
        (["worlds", "show", "world2", "--out", str(tmp_path / "w.png"), "--dpi", "100000"], "dpi"),
        (["worlds", "show", "world2", "--out", str(tmp_path / "w.png"), "--dpi", "0"], "dpi"),
        (["sweep", "--seeds", "99999999999999999999999", "--dry-run"], "--seeds"),
        (["sweep", "--seeds", "9223372036854775807-9223372036854775808", "--dry-run"], "64-bit"),
        (["sweep", "--set", "meeting_steps=true", "--dry-run"], "meeting_steps"),
        (["sweep", "--set", "comm_range_cells=Infinity", "--dry-run"], "comm_range_cells"),
        (["sweep", "--scheduler", "foo://bar"], "--scheduler"),
        (["sweep", "--scheduler", "tcp://nohost"], "--scheduler"),
        (["sweep", "--scheduler", ""], "--scheduler"),
        (["sweep", "--scheduler", "tls://127.0.0.1:1", "--scheduler-timeout", "1"], "tls://"),
        (["sweep", "--scheduler", "inproc://x"], "cannot reach a cluster"),
        (["sweep", "--jobs", "100000", "--seeds", "1", "--steps", "1"], "--jobs"),
        (["sweep", "--db", "", "--dry-run"], "--db"),
        (["render", str(tmp_path / "nowhere")], "run folder"),
        (["nosuchcommand"], "invalid choice"),
    ]
    for argv, needle in cases:
        quiet = ["--quiet"] if argv[0] == "sweep" else []
        proc = bullet_search(*argv, *quiet, cwd=tmp_path)
        lines = error_lines(proc.stderr)
        assert proc.returncode == 2, (argv, proc.stderr)
        assert len(lines) == 1 and needle in lines[0], (argv, proc.stderr)
        assert "Traceback" not in proc.stderr
    assert not (tmp_path / "runs").exists() and not (tmp_path / "w.png").exists()


def test_a_damaged_database_is_one_line(tmp_path):
    db = tmp_path / "s.db"
    ok = bullet_search(
        "sweep",
        "--db",
        str(db),
        "--strategies",
        "frontier",
        "--seeds",
        "3",
        "--steps",
        "3",
        "--quiet",
        cwd=tmp_path,
    )
    assert ok.returncode == 0, ok.stderr
    raw = bytearray(db.read_bytes())
    raw[4096 * 2 : 4096 * 2 + 3000] = b"\xff" * 3000  # trash the second table's pages
    db.write_bytes(bytes(raw))
    for argv in (["sweep", "--strategies", "frontier", "--seeds", "4", "--steps", "3"], ["report"]):
        quiet = ["--quiet"] if argv[0] == "sweep" else []
        proc = bullet_search(*argv, "--db", str(db), *quiet, cwd=tmp_path)
        assert proc.returncode == 2, proc.stderr
        lines = error_lines(proc.stderr)
        assert len(lines) == 1 and "damaged" in lines[0], proc.stderr


def test_traceback_only_at_debug_level(tmp_path):
    bad = ["run", *TINY_RUN, "--k", "0", "--out", str(tmp_path / "r")]
    quiet = bullet_search(*bad, cwd=tmp_path)
    loud = bullet_search(*bad, "--log-level", "debug", cwd=tmp_path)
    assert quiet.returncode == loud.returncode == 2
    assert "Traceback" not in quiet.stderr and "Traceback" in loud.stderr


def _interrupt(sig: int, tmp_path, repeats: int = 1) -> subprocess.CompletedProcess:
    """Start a long grid run into an existing finished run folder and send it ``sig``
    (``repeats`` times, 20 ms apart: an impatient user, or ``timeout`` and systemd together)."""
    out = tmp_path / "run"
    first = bullet_search("run", *TINY_RUN, "--out", str(out), cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    before = (out / "result.json").read_bytes()
    proc = subprocess.Popen(
        [
            *console_script(),
            "run",
            "--backend",
            "grid",
            "--robots",
            "1",
            "--range",
            "3",
            "--k",
            "1",
            "--no-plots",
            "--out",
            str(out),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
        env=cli_env(),
        # as from a terminal: a shell's background job (CI) inherits SIGINT ignored, which
        # Python, by convention, then leaves ignored
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    assert proc.stderr is not None
    seen = ""
    while "step" not in seen:  # the progress bar is up: it is simulating (τ ≈ 48000 steps)
        char = proc.stderr.read(1)
        assert char, "the run ended before it could be interrupted"
        seen += char
    for k in range(repeats):
        if k:
            time.sleep(0.02)
        if proc.poll() is None:
            proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert (out / "result.json").read_bytes() == before  # the old result is intact
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # no temporary folder left
    return subprocess.CompletedProcess(proc.args, proc.returncode, "", err)


@pytest.mark.parametrize(
    "sig,status,repeats",
    [
        (signal.SIGINT, 130, 1),
        (signal.SIGTERM, 143, 1),
        (signal.SIGINT, 130, 6),
        (signal.SIGTERM, 143, 6),
    ],
)
def test_interrupting_a_rerun_keeps_the_old_result(tmp_path, sig, status, repeats):
    proc = _interrupt(sig, tmp_path, repeats)
    assert proc.returncode == status, proc.stderr
    assert "Traceback" not in proc.stderr and proc.stderr.count("bullet-search: ") == 1
