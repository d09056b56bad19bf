"""Dask is an extra (``pip install 'bullet-search[cluster]'``): without it, ``sweep --scheduler``
stops before any work with one line saying what to install, and a local sweep needs no Dask."""

from __future__ import annotations

import sys

from sweep_helpers import TINY

from bullet_search.cli.main import main
from bullet_search.experiments.store import Store


def _without_dask(monkeypatch) -> None:
    """Make ``distributed`` and ``dask`` unimportable in this process (None in sys.modules)."""
    for name in list(sys.modules):
        if name.split(".")[0] in ("distributed", "dask"):
            monkeypatch.delitem(sys.modules, name)
    for name in ("distributed", "distributed.comm", "distributed.comm.addressing", "dask"):
        monkeypatch.setitem(sys.modules, name, None)


def test_scheduler_without_the_cluster_extra_is_one_line_naming_it(capsys, monkeypatch, tmp_path):
    _without_dask(monkeypatch)
    db = tmp_path / "runs" / "s.db"
    argv = ["sweep", "--db", str(db), "--backend", "grid", "--strategies", "frontier", *TINY]
    code = main([*argv, "--scheduler", "tcp://10.0.0.5:8786"])
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert code == 2 and len(lines) == 1, err
    assert "pip install 'bullet-search[cluster]'" in lines[0]
    assert not (tmp_path / "runs").exists()  # nothing written


def test_local_sweep_needs_no_dask(capsys, monkeypatch, tmp_path):
    _without_dask(monkeypatch)
    db = tmp_path / "s.db"
    argv = ["sweep", "--db", str(db), "--backend", "grid", "--strategies", "frontier", *TINY]
    assert main([*argv, "--seeds", "2", "--jobs", "1"]) == 0, capsys.readouterr().err
    with Store.open(db) as store:
        assert sorted((r.strategy, r.seed, r.status) for r in store.rows()) == [
            ("frontier", 0, "ok"),
            ("frontier", 1, "ok"),
        ]
