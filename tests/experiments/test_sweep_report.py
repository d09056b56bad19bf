"""`bullet-search report`: pooled statistics, the paper's claims, PNG/Markdown/HTML output."""

from __future__ import annotations

import base64
import re

import numpy as np
import pytest
from sweep_helpers import COVERAGE, TINY, fake_store

from bullet_search.cli.main import main
from bullet_search.experiments.store import Store
from bullet_search.experiments.summary import GroupKey, group_stats, paper_claims, ranking


def test_statistics_pool_over_the_robots_of_all_runs(tmp_path):
    fake_store(tmp_path / "s.db")
    with Store.open(tmp_path / "s.db", readonly=True) as store:
        stats = group_stats(store)
    sos = stats[GroupKey("grid", "", 2, "sos")]
    pooled = np.array([88.0, 87.0, 86.0, 89.0])
    assert (sos.runs, sos.robots) == (2, 4)
    assert sos.coverage_mean_pct == pytest.approx(pooled.mean(), abs=1e-3)
    assert sos.coverage_std_pct == pytest.approx(pooled.std(), abs=1e-3)  # population std
    assert sos.interrupted_mean_pct == pytest.approx(10.0)
    assert sos.paper == (87.857, 0.437)
    assert ranking(stats, "grid", "", 2) == [("sos",), ("ars",), ("prs",)]
    claims = paper_claims(stats, "grid", "", 2)
    assert [c.holds for c in claims] == [True, True, True, True]
    swapped = {**COVERAGE, (2, "ars"): [[95.0, 95.0], [95.0, 95.0]]}
    fake_store(tmp_path / "t.db", coverage=swapped)
    with Store.open(tmp_path / "t.db", readonly=True) as store:
        claims = paper_claims(group_stats(store), "grid", "", 2)
    assert [c.holds for c in claims] == [False, True, False, False]  # ARS: 95 ± 0


def test_report_writes_figures_markdown_and_self_contained_html(capsys, tmp_path):
    db = tmp_path / "s.db"
    code = main(
        [
            "sweep",
            "--db",
            str(db),
            "--backend",
            "grid",
            "--strategies",
            "frontier,ars",
            "--robots",
            "2",
            "--seeds",
            "2",
            "--jobs",
            "2",
            *TINY,
        ]
    )
    assert code == 0
    capsys.readouterr()
    out = tmp_path / "rep"
    assert main(["report", "--db", str(db), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "78.224 ± 3.715 (one shot)" in printed  # ARS, N = 2: the paper's number beside ours
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert "errorbars-grid-k-0.05-steps-4-n2.png" in pngs
    assert {
        "oneshot-grid-k-0.05-steps-4-n2-coverage.png",
        "oneshot-grid-k-0.05-steps-4-n2-progress.png",
    } <= set(pngs)
    assert sum(p.startswith("trajectories-") for p in pngs) == 2  # N = 2: frontier and ars
    assert "losses-grid-k-0.05-steps-4.png" in pngs  # where A(τ) goes, stacked bars
    for name in pngs:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    md = (out / "report.md").read_text()
    for number in (
        "87.857 ± 0.437",
        "78.224 ± 3.715",
        "50.755 ± 0.326",
        "83.140 ± 6.913",
        "68.108 ± 13.189",
        "37.016 ± 4.269",
        "80.239 ± 5.909",
        "63.053 ± 13.046",
        "31.090 ± 2.574",
    ):
        assert number in md
    with Store.open(db, readonly=True) as store:
        ars = group_stats(store)[GroupKey("grid", "k=0.05, steps=4", 2, "ars")]
    row = next(ln for ln in md.splitlines() if ln.startswith("| grid | k=0.05, steps=4 | 2 | ars"))
    assert f"{ars.coverage_mean_pct:.3f} ± {ars.coverage_std_pct:.3f}" in row
    assert f"{ars.coverage_mean_pct - 78.224:+.3f}" in row
    assert f"{ars.explored_mean_pct:.3f} ± {ars.explored_std_pct:.3f}" in row
    assert "## Where A(τ) goes" in md
    losses = [ln for ln in md.splitlines() if ln.startswith("| grid (k=0.05, steps=4) | 2 | ")]
    assert [ln.split(" | ")[2] for ln in losses] == ["ars", "frontier"]
    header = next(ln for ln in md.splitlines() if ln.startswith("| backend | N | strategy | runs"))
    cols = [c.strip() for c in header.strip("|").split("|")]
    assert cols[-1] == "bonus"  # the grid's lane bonus, apart from the losses
    for ln in losses:  # every row's losses add up to 100 % of A(τ) + bonus (to the rounding)
        cells = [c.strip() for c in ln.strip("|").split("|")]
        values = [float(v) for v in cells[4:]]
        assert min(values) >= 0
        assert sum(values[:-1]) - values[-1] == pytest.approx(100.0, abs=0.01 * len(cols))
        assert "unrun" in cols and float(cells[cols.index("unrun")]) > 50  # 4 steps of τ
    assert set(re.findall(r"!\[[^]]*\]\(([^)]+)\)", md)) == set(pngs)
    page = (out / "report.html").read_text()
    images = re.findall(r'src="data:image/png;base64,([^"]+)"', page)
    assert len(images) == len(pngs) and "87.857 ± 0.437" in page
    assert {base64.b64decode(i) for i in images} == {(out / n).read_bytes() for n in pngs}
    assert not re.search(r'src="(?!data:)', page)  # nothing outside the page


def test_report_run_option_and_listing(capsys, tmp_path):
    db = tmp_path / "s.db"
    assert (
        main(
            [
                "sweep",
                "--db",
                str(db),
                "--backend",
                "grid",
                "--strategies",
                "frontier",
                "--robots",
                "3",
                "--seeds",
                "2",
                "--jobs",
                "1",
                *TINY,
            ]
        )
        == 0
    )
    capsys.readouterr()
    with Store.open(db, readonly=True) as store:
        h = [r.hash for r in store.rows() if r.seed == 1][0]
    assert main(["report", "--db", str(db), "--out", str(tmp_path / "r"), "--run", h[:8]]) == 0
    assert (tmp_path / "r" / f"trajectories-{h[:12]}.png").exists()
    capsys.readouterr()
    assert main(["report", "--db", str(db)]) == 0
    listing = capsys.readouterr().out
    assert "2 runs (2 ok, 0 failed)" in listing and "frontier" in listing
    for bad, needle in (("zz", "at least 6 hex digits"), ("abcdef12", "no such run")):
        assert main(["report", "--db", str(db), "--out", str(tmp_path / "q"), "--run", bad]) == 2
        assert needle in capsys.readouterr().err
    assert not (tmp_path / "q").exists()


def test_report_of_an_empty_or_missing_store_is_an_input_error(capsys, tmp_path):
    assert main(["report", "--db", str(tmp_path / "none.db")]) == 2
    assert "no such database" in capsys.readouterr().err
    Store.open(tmp_path / "empty.db").close()
    assert main(["report", "--db", str(tmp_path / "empty.db"), "--out", str(tmp_path / "o")]) == 2
    assert "no finished runs" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
