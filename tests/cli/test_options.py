"""Option typos: the nearest option is suggested, the program named once, no abbreviations."""

from __future__ import annotations

import argparse

import pytest

from bullet_search.cli.main import build_parser, main


def _error(capsys, *argv: str) -> str:
    with pytest.raises(SystemExit) as stop:  # argparse's errors exit before any command runs
        main(list(argv))
    assert stop.value.code == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    return lines[0]


@pytest.mark.parametrize(
    "argv,expected",
    [
        (
            ("run", "--stratgy", "sos"),
            "bullet-search: error: run: unrecognized argument --stratgy (did you mean --strategy?)",
        ),
        (
            ("sweep", "--seed", "3"),
            "bullet-search: error: sweep: unrecognized argument --seed (did you mean --seeds?)",
        ),
        (
            ("run", "--robts=3"),
            "bullet-search: error: run: unrecognized argument --robts=3 (did you mean --robots?)",
        ),
        (("run", "--bogus-flag"), "bullet-search: error: run: unrecognized argument --bogus-flag"),
        (
            ("run", "stray", "words"),
            "bullet-search: error: run: unrecognized arguments stray, words",
        ),
    ],
)
def test_an_unknown_option_names_the_nearest_and_the_program_once(capsys, argv, expected):
    line = _error(capsys, *argv)
    assert line == expected
    assert line.count("bullet-search") == 1


@pytest.mark.parametrize(
    "argv,hint",
    [
        (("rn",), "(did you mean run?)"),
        (("worlds", "lst"), "(did you mean list?)"),
        (("run", "--backend", "grd"), "(did you mean grid?)"),
        (("strategies", "--format", "jsn"), "(did you mean json?)"),
    ],
)
def test_an_unknown_choice_names_the_nearest(capsys, argv, hint):
    line = _error(capsys, *argv)
    assert line.endswith(hint) and "invalid choice" in line and line.count("bullet-search") == 1


@pytest.mark.parametrize(
    "argv", [("run", "--strat", "sos"), ("run", "--rob", "2"), ("sweep", "--see", "2")]
)
def test_abbreviations_are_refused(capsys, argv):
    assert "unrecognized argument " + argv[1] in _error(capsys, *argv)


def _parsers(parser: argparse.ArgumentParser):
    yield parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for child in set(action.choices.values()):
                yield from _parsers(child)


def test_no_parser_allows_abbreviations():
    parsers = list(_parsers(build_parser()))
    assert len(parsers) >= 12  # the program, its commands and the worlds actions
    assert all(p.allow_abbrev is False for p in parsers)
