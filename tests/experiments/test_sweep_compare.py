"""`bullet-search compare`: grid versus bullet through the store; differences and rankings."""

from __future__ import annotations

import re

from sweep_helpers import COVERAGE, TINY, fake_store

from bullet_search.cli.main import main
from bullet_search.experiments.compare import compare
from bullet_search.experiments.store import Store
from bullet_search.experiments.summary import GroupKey, GroupStats, ranking, ranking_text


def test_ranking_groups_ties():
    def stats(strategy, mean):
        return GroupStats(
            GroupKey("grid", "", 3, strategy), 1, 3, ("world1",), mean, 1.0, 0.0, mean, mean
        )

    table = {
        s.key: s
        for s in (
            stats("sos", 80.0),
            stats("ars", 60.0),
            stats("frontier", 60.0),
            stats("prs", 30.0),
        )
    }
    order = ranking(table, "grid", "", 3)
    assert order == [("sos",), ("ars", "frontier"), ("prs",)]
    assert ranking_text(order) == "sos > ars = frontier > prs"


def test_compare_rows_and_rankings_from_stored_runs(tmp_path):
    db = tmp_path / "s.db"
    fake_store(db, "grid")
    flipped = {**COVERAGE, (2, "prs"): [[99.0, 99.0], [99.0, 99.0]]}
    fake_store(db, "bullet", flipped)
    with Store.open(db, readonly=True) as store:
        hashes = set(store.statuses())
        result = compare(store, hashes)
        only_grid = compare(
            store,
            {
                h
                for h in hashes
                if store.conn.execute("SELECT backend FROM runs WHERE hash = ?", (h,)).fetchone()[0]
                == "grid"
            },
        )
    rows = {r.strategy: r for r in result.rows}
    assert rows["sos"].diff_mean == 0.0 and rows["sos"].diff_std == 0.0
    assert rows["prs"].diff_mean == 99.0 - 50.5
    (rank,) = result.rankings
    assert rank.grid == [("sos",), ("ars",), ("prs",)]
    assert rank.bullet == [("prs",), ("sos",), ("ars",)]
    assert not rank.same
    assert all(r.bullet is None and r.diff_mean is None for r in only_grid.rows)


def test_compare_runs_both_backends_through_the_store(capsys, tmp_path, monkeypatch):
    monkeypatch.setenv("COLUMNS", "250")  # the tables at full width, headers on one line
    db, out = tmp_path / "s.db", tmp_path / "cmp"
    argv = [
        "compare",
        "--db",
        str(db),
        "--worlds",
        "world2",
        "--strategies",
        "frontier,ars",
        "--robots",
        "2",
        "--seeds",
        "1",
        "--jobs",
        "2",
        "--out",
        str(out),
        *TINY,
    ]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    with Store.open(db, readonly=True) as store:
        cells = sorted((r.backend, r.strategy, r.status) for r in store.rows())
    assert cells == [
        ("bullet", "ars", "ok"),
        ("bullet", "frontier", "ok"),
        ("grid", "ars", "ok"),
        ("grid", "frontier", "ok"),
    ]
    assert "grid coverage %" in printed and "same ranking" in printed
    md = (out / "compare.md").read_text()
    assert "| k=0.05, steps=4 | 2 | frontier | 1/1 |" in md
    assert re.search(r"\| k=0.05, steps=4 \| 2 \| [a-z =>]+ \| [a-z =>]+ \| (yes|no) \|", md)
    assert (out / "compare.png").read_bytes()[:4] == b"\x89PNG"
    assert main(argv) == 0  # again: everything is in the store, nothing runs
    assert "ran 0 (0 ok, 0 failed)" in capsys.readouterr().out
