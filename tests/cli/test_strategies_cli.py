"""`bullet-search strategies [NAME]`: every strategy and every declared parameter, described."""

from __future__ import annotations

import dataclasses
import json

import pytest

from bullet_search.cli.main import main
from bullet_search.strategies.registry import default_registry
from bullet_search.strategies.sos.sos_params import SOSParams
from bullet_search.strategies.sos.strategy import PLUS


def test_the_listing_names_every_registered_strategy(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")
    assert main(["strategies"]) == 0
    out = capsys.readouterr().out
    names = [ln.split()[0] for ln in out.splitlines() if ln and not ln.startswith((" ", "`"))]
    assert names == default_registry().names()
    sos_line = next(ln for ln in out.splitlines() if ln.startswith("sos "))
    assert "(paper III; " in sos_line
    assert f"{len(dataclasses.fields(SOSParams))} parameters" in sos_line
    assert main(["strategies", "--format", "json"]) == 0
    rows = json.loads(capsys.readouterr().out)["strategies"]
    assert {r["strategy"]: r["paper section"] for r in rows}["frontier"] == ""


def test_one_strategy_lists_each_parameter_with_type_default_range_meaning(capsys):
    assert main(["strategies", "sos", "--format", "json"]) == 0
    rows = json.loads(capsys.readouterr().out)["parameters"]
    fields = dataclasses.fields(SOSParams)
    assert [r["parameter"] for r in rows] == [f.name for f in fields]
    by_key = {r["parameter"]: r for r in rows}
    assert by_key["margin_cells"] == {
        "parameter": "margin_cells",
        "type": "number or null",
        "default": "null",
        "range": "> 0 and <= 2000",
        "meaning": "margin width m, cells; None: 2r",
        "paper section": "III-E, eq. 9",
    }
    assert (
        by_key["travel"]["range"] == "one of bug, dijkstra"
        and by_key["travel"]["default"] == '"bug"'
    )
    assert (
        by_key["aspects"]["type"] == "list of numbers"
        and by_key["aspects"]["default"] == "[1.0, 2.0]"
    )
    assert by_key["replan_steps"]["paper section"] == ""  # roaming: not in the paper
    assert all(r["meaning"] for r in rows)  # every parameter says what it is


def test_a_bundle_shows_its_own_defaults(capsys):
    assert main(["strategies", "sos-plus", "--format", "json"]) == 0
    rows = {r["parameter"]: r for r in json.loads(capsys.readouterr().out)["parameters"]}
    for key, value in PLUS:
        assert rows[key]["default"] == json.dumps(value)


def test_the_compact_view_fits_the_terminal(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "60")
    assert main(["strategies", "prs"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert max(map(len, lines)) <= 60
    assert any(ln.startswith("b_steps = 100  (integer, >= 0 and <= 10000000)") for ln in lines)


def test_an_unknown_strategy_and_an_unknown_parameter_list_everything(capsys):
    assert main(["strategies", "sso"]) == 2
    err = capsys.readouterr().err
    assert "unknown strategy 'sso' (did you mean 'sos'?)" in err
    argv = ["run", "--backend", "grid", "--steps", "2", "--no-plots", "--param", "zz=1"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "..." not in err
    keys = err.split("valid keys: ", 1)[1].split(", ")
    assert keys == [f.name for f in dataclasses.fields(SOSParams)]


@pytest.mark.parametrize("name", ["ars", "prs", "frontier"])
def test_every_built_in_parameter_has_a_meaning(name):
    cls = default_registry().get(name)
    assert cls.params_type is not None
    assert all(f.metadata.get("doc") for f in dataclasses.fields(cls.params_type))
