"""Tables fit the terminal, and every table command takes --format table|csv|json|md."""

from __future__ import annotations

import csv
import io
import json
import re

import pytest

from bullet_search.cli.main import main
from bullet_search.experiments.table import (
    Num,
    PlusMinus,
    Table,
    csv_text,
    json_text,
    markdown_table,
    records,
    text_table,
)

WIDE = Table(
    "wide",
    ["strategy", "N", "coverage %", "sustainability (std)", "interruptibility %", "paper"],
    [
        ["sos", 8, PlusMinus(78.4731, 2.6729), Num(2.6729, 3), Num(1.0, 3), "87.857 ± 0.437"],
        ["ars", 8, PlusMinus(70.1, 3.2), Num(3.2, 3), Num(0.5, 3), "—"],
    ],
)


def test_a_table_that_fits_is_one_aligned_block():
    text = text_table(WIDE, width=200)
    lines = text.splitlines()
    assert len(lines) == 4 and lines[0].split()[:3] == ["strategy", "N", "coverage"]
    assert "78.473 ± 2.673" in lines[2] and lines[3].endswith("—")
    assert len({len(ln) for ln in lines}) == 1  # aligned: every line as wide


def test_a_wide_table_wraps_headers_then_splits_into_blocks_that_fit():
    assert max(map(len, text_table(WIDE).splitlines())) > 80
    headers_wrapped = text_table(WIDE, width=80)
    assert max(map(len, headers_wrapped.splitlines())) <= 80
    assert "sustainability" in headers_wrapped and "(std)" in headers_wrapped
    assert "\n\n" not in headers_wrapped  # wrapped headers were enough
    narrow = text_table(WIDE, width=40)
    blocks = narrow.split("\n\n")
    assert len(blocks) >= 2 and max(map(len, narrow.splitlines())) <= 40
    for block in blocks:  # the key column in every block; every cell whole, once
        assert block.splitlines()[-1].lstrip().startswith("ars")
    assert narrow.count("78.473 ± 2.673") == 1 and narrow.count("87.857 ± 0.437") == 1


def test_machine_formats_carry_numbers_and_split_plus_minus():
    rows = records(WIDE)
    assert rows[0] == {
        "strategy": "sos",
        "N": 8,
        "coverage % mean": 78.4731,
        "coverage % std": 2.6729,
        "sustainability (std)": 2.6729,
        "interruptibility %": 1.0,
        "paper": "87.857 ± 0.437",
    }
    assert rows[1]["paper"] is None  # "—"
    assert json.loads(json_text([WIDE])) == {"wide": rows}
    parsed = list(csv.DictReader(io.StringIO(csv_text([WIDE]))))
    assert parsed[0]["coverage % mean"] == "78.4731" and parsed[1]["paper"] == ""
    md = markdown_table(WIDE).splitlines()
    assert md[0].startswith("| strategy | N | coverage % |") and md[1] == "|---" + "|---" * 5 + "|"
    assert "| 78.473 ± 2.673 |" in md[2]


RUN = ["run", "--backend", "grid", "--robots", "2", "--steps", "30", "--no-plots"]


def test_run_tables_in_each_format_agree_with_result_json(capsys, tmp_path, monkeypatch):
    out = tmp_path / "r"
    assert main([*RUN, "--out", str(out), "--format", "json"]) == 0
    printed = capsys.readouterr()
    tables = json.loads(printed.out)  # stdout holds the tables alone
    assert f"run folder: {out}" in printed.err
    result = json.loads((out / "result.json").read_text())
    robots = tables["robots"]
    assert [r["robot"] for r in robots] == ["R0", "R1", "team"]
    for row, robot in zip(robots, result["robots"], strict=False):
        assert row["coverage % mean"] == pytest.approx(robot["coverage_pct"], abs=1e-4)
        assert row["distance m"] == pytest.approx(robot["distance_m"], abs=1e-3)
    team = robots[-1]
    assert team["coverage % std"] == pytest.approx(result["team"]["coverage_std_pct"], abs=1e-4)
    losses = tables["losses"]
    for row, robot in zip(losses, result["robots"], strict=False):
        pct = robot["losses"]["pct"]
        assert row["covered"] == pytest.approx(pct["covered"], abs=1e-4)
        assert all(v >= 0 for k, v in row.items() if k != "robot")
        shown = sum(v for k, v in row.items() if k not in ("robot", "bonus"))
        assert shown - row.get("bonus", 0.0) == pytest.approx(100.0, abs=0.01)
    monkeypatch.setenv("COLUMNS", "50")
    assert main([*RUN, "--out", str(out)]) == 0
    text = capsys.readouterr().out
    title, *tables_text, closing = text.splitlines()
    assert title.startswith("sos on world2 (grid), N = 2")  # prose: the terminal folds it
    assert closing == f"run folder: {out}"
    rows = [ln for ln in tables_text if not ln.startswith("where A(tau) went")]  # its title
    assert max(map(len, rows)) <= 50 and sum(ln.lstrip().startswith("R1") for ln in rows) >= 3
    assert main([*RUN, "--out", str(out), "--format", "csv"]) == 0
    first = capsys.readouterr().out.split("\n\n")[0]
    assert first.splitlines()[0].startswith("robot,coverage % mean,coverage % std,")


@pytest.fixture(scope="module")
def small_db(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("tables")
    db = tmp / "s.db"
    argv = ["sweep", "--db", str(db), "--backend", "grid", "--worlds", "world1"]
    argv += ["--strategies", "sos,ars", "--robots", "2", "--seeds", "2", "--steps", "15"]
    assert main([*argv, "--jobs", "1", "-q"]) == 0
    return db


def test_report_and_sweep_list_take_formats_and_q_keeps_one_line(capsys, tmp_path, small_db):
    capsys.readouterr()
    assert main(["report", "--db", str(small_db), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert sorted(r["strategy"] for r in data["coverage"]) == ["ars", "sos"]
    assert all(r["runs"] == 2 and r["robots"] == 4 for r in data["coverage"])
    assert sum(r["ok"] for r in data["runs"]) == 4
    assert main(["sweep", "--list", "--db", str(small_db), "--format", "csv", "-q"]) == 0
    lines = capsys.readouterr().out.splitlines()  # a listing: -q keeps it
    assert lines[0] == "backend,variant,N,strategy,world,ok,failed" and len(lines) == 3
    out = tmp_path / "rep"
    argv = ["report", "--db", str(small_db), "--out", str(out), "--no-videos", "-q"]
    assert main(argv) == 0
    assert capsys.readouterr().out == f"{out}\n"  # the report folder alone
    assert (out / "report.html").is_file()
    assert main(["report", "--db", str(small_db), "--format", "md"]) == 0
    md = capsys.readouterr().out
    assert re.search(r"^\| backend \| variant \| N \| strategy \|", md, re.M)


def test_a_sweep_with_q_prints_the_database(capsys, tmp_path):
    db = tmp_path / "q.db"
    argv = ["sweep", "--db", str(db), "--backend", "grid", "--worlds", "world1", "-q"]
    argv += ["--strategies", "frontier", "--robots", "1", "--seeds", "1", "--steps", "5"]
    assert main([*argv, "--jobs", "1"]) == 0
    assert capsys.readouterr() == (f"{db}\n", "")
