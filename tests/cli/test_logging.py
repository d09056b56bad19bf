"""What the command says: progress only on a terminal, -q / -v / --log-level, library noise."""

from __future__ import annotations

import argparse
import io
import logging
import warnings

import pytest

from bullet_search.cli.logs import configure_logging, level_from_args
from bullet_search.cli.main import build_parser, main
from bullet_search.cli.progress import Progress


def grid_run(tmp_path, *extra: str) -> list[str]:
    return [
        *("run", "--world", "world2", "--backend", "grid", "--steps", "50"),
        *("--no-plots", "--out", str(tmp_path / "out"), *extra),
    ]


def test_redirected_run_logs_a_line_per_tenth_and_no_carriage_returns(capsys, tmp_path):
    assert main(grid_run(tmp_path)) == 0
    out, err = capsys.readouterr()
    assert "\r" not in err
    lines = err.strip().splitlines()
    assert lines == [f"sos/grid: {10 * k} % ({5 * k}/50 steps)" for k in range(1, 11)]  # sos:
    # the default strategy
    assert "run folder:" in out and "team" in out


def test_quiet_prints_the_run_folder_alone_and_warning_level_keeps_the_table(capsys, tmp_path):
    assert main(grid_run(tmp_path, "-q")) == 0
    assert capsys.readouterr() == (f"{tmp_path / 'out'}\n", "")  # the one line a script needs
    assert main(grid_run(tmp_path, "--log-level", "WARNING")) == 0
    out, err = capsys.readouterr()
    assert err == "" and "run folder:" in out


def test_verbose_shows_debug_records(capsys, tmp_path):
    assert main(grid_run(tmp_path, "-v")) == 0
    configure_logging(logging.DEBUG)
    logging.getLogger("bullet_search.test").debug("a debug line")
    assert "DEBUG bullet_search.test: a debug line" in capsys.readouterr().err


def leaf_parsers(parser: argparse.ArgumentParser, path=()):
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        yield path, parser
    for action in subs:
        for name, child in action.choices.items():
            yield from leaf_parsers(child, (*path, name))


def test_every_subcommand_has_the_logging_options():
    leaves = dict(leaf_parsers(build_parser()))
    assert {("run",), ("sweep",), ("report",), ("compare",), ("render",)} <= set(leaves)
    assert ("worlds", "list") in leaves
    for parser in leaves.values():
        options = set(parser._option_string_actions)
        assert {"-q", "--quiet", "-v", "--verbose", "--log-level"} <= options


@pytest.mark.parametrize(
    ("argv", "level"),
    [
        ([], logging.INFO),
        (["-q"], logging.WARNING),
        (["-v"], logging.DEBUG),
        (["-q", "--log-level", "debug"], logging.DEBUG),
        (["--log-level", "error"], logging.ERROR),
    ],
)
def test_level_from_options(argv, level):
    args = build_parser().parse_args(["worlds", "list", *argv])
    assert level_from_args(args) == level


def test_library_warnings_hidden_unless_verbose(capsys):
    with warnings.catch_warnings():
        configure_logging(logging.INFO)
        assert warnings.filters[0][0] == "ignore"  # Python warnings are dropped
        logging.getLogger("py.warnings").warning("a captured warning")
        logging.getLogger("matplotlib.font_manager").warning("no such font")
        logging.getLogger("distributed.worker").warning("worker chatter")
        assert capsys.readouterr().err == ""
        configure_logging(logging.DEBUG)
        logging.getLogger("py.warnings").warning("a captured warning")
        logging.getLogger("distributed.worker").warning("worker chatter")
        err = capsys.readouterr().err
        assert "a captured warning" in err and "worker chatter" in err
    configure_logging(logging.INFO)


class FakeTerminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_terminal_gets_a_bar_a_file_gets_lines(caplog):
    configure_logging(logging.INFO)
    tty = FakeTerminal()
    bar = Progress(20, "demo", "step", stream=tty)
    for _ in range(20):
        bar.update(1)
    bar.close()
    assert bar.terminal and "\r" in tty.getvalue() and "20/20" in tty.getvalue()
    plain = io.StringIO()
    lines = Progress(20, "demo", "step", stream=plain)
    assert not lines.terminal
    for _ in range(20):
        lines.update(1)
    assert plain.getvalue() == ""  # the lines are log records, not writes to the stream
