"""The ``bullet-search`` command: a thin layer over the package's functions.

Exit status: 0 success, 2 bad input (one line naming the problem, checked before any work),
1 a failure during the work (one line; the traceback with ``--log-level debug`` or
``BULLET_SEARCH_LOG_LEVEL=debug``), 130 interrupted (SIGINT), 143 terminated (SIGTERM).
Errors go through :mod:`logging` (logger ``bullet_search.cli``), so they compose with the
log level options.
"""

from __future__ import annotations

import argparse
import contextlib
import difflib
import io
import logging
import os
import re
import signal
import sqlite3
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from bullet_search._version import __version__
from bullet_search.cli.logs import add_to_every_command, configure_logging, level_from_args
from bullet_search.errors import InputError, Terminated

log = logging.getLogger("bullet_search.cli")
EXIT_INPUT = 2
EXIT_FAILURE = 1
EXIT_SIGINT = 130
EXIT_SIGTERM = 143
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE, as a shell reports a process killed by it


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line (and exit 2) instead of usage + error.

    No abbreviations (``--strat`` is not ``--strategy``: a typo must not run something else),
    on every parser: subcommands are made by this class too. An unknown option is reported by
    the subcommand that was given it, with the nearest option it has
    (``bullet-search: error: run: unrecognized argument --stratgy (did you mean --strategy?)``);
    the program is named once.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs["allow_abbrev"] = False
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        where = self.prog.removeprefix("bullet-search").strip()
        head = f"{where}: " if where else ""
        log.error("bullet-search: error: %s%s", head, one_line(self._hint(message)))
        self.exit(EXIT_INPUT)

    def parse_known_args(  # type: ignore[override]
        self, args: Sequence[str] | None = None, namespace: argparse.Namespace | None = None
    ) -> tuple[argparse.Namespace, list[str]]:
        parsed, extras = super().parse_known_args(args, namespace)
        if extras and not self._has_subcommands():
            self.error(self._unrecognized(extras))
        return parsed, extras

    def _has_subcommands(self) -> bool:
        return any(isinstance(a, argparse._SubParsersAction) for a in self._actions)

    def _unrecognized(self, extras: list[str]) -> str:
        """'unrecognized argument --stratgy (did you mean --strategy?)': the unknown options
        (the value after an unknown option is no news), else the stray words."""
        options = [o for a in self._actions for o in a.option_strings if o.startswith("--")]
        flags = [e for e in extras if e.startswith("-") and e != "-"] or extras
        parts = []
        for extra in flags:
            hint = ""
            if extra.startswith("-"):
                name = extra.partition("=")[0]
                close = difflib.get_close_matches(name, options, n=1, cutoff=0.75)
                hint = f" (did you mean {close[0]}?)" if close else ""
            parts.append(f"{extra}{hint}")
        noun = "argument" if len(flags) == 1 else "arguments"
        return f"unrecognized {noun} " + ", ".join(parts)

    def _hint(self, message: str) -> str:
        """argparse's "invalid choice: 'rn' (choose from ...)" gains a did-you-mean."""
        found = re.search(r"invalid choice: '([^']*)' \(choose from (.*)\)", message)
        if found:
            choices = re.findall(r"'?([^',\s]+)'?", found.group(2))
            close = difflib.get_close_matches(found.group(1), choices, n=1)
            if close:
                return f"{message} (did you mean {close[0]}?)"
        return message


def one_line(text: object, limit: int = 400) -> str:
    """Collapse a message to one line (a damaged database may report many lines)."""
    lines = [ln.strip() for ln in str(text).splitlines() if ln.strip()]
    if not lines:
        return ""
    first = lines[0] if len(lines[0]) <= limit else lines[0][: limit - 3] + "..."
    return first + (f" (and {len(lines) - 1} more lines)" if len(lines) > 1 else "")


INPUT_ERROR_LIMIT = 4000
"""An InputError is ours and already one line (a user's value in it is shortened where it is
quoted): it is printed whole up to this length, so a list of valid keys is never cut."""


class VersionAction(argparse.Action):
    """``--version``: the version and which path the kernels took (``bullet_search.kernels``),
    imported only when asked, so the kernels' debug line reaches a configured log."""

    def __call__(self, parser: argparse.ArgumentParser, *_: Any) -> NoReturn:
        from bullet_search.kernels import describe

        print(f"bullet-search {__version__} ({describe()})")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="bullet-search",
        description="Multi-robot search by solitary robots (SOS, ARS, PRS), PyBullet and grid.",
    )
    parser.add_argument(
        "--version", action=VersionAction, nargs=0, help="show the version and the kernels' path"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    from bullet_search.cli import compare as compare_cmd
    from bullet_search.cli import export as export_cmd
    from bullet_search.cli import render as render_cmd
    from bullet_search.cli import report as report_cmd
    from bullet_search.cli import run as run_cmd
    from bullet_search.cli import strategies as strategies_cmd
    from bullet_search.cli import sweep as sweep_cmd
    from bullet_search.cli import worlds as worlds_cmd

    run_cmd.register(sub)
    worlds_cmd.register(sub)
    sweep_cmd.register(sub)
    report_cmd.register(sub)
    compare_cmd.register(sub)
    render_cmd.register(sub)
    strategies_cmd.register(sub)
    export_cmd.register(sub)
    add_to_every_command(parser)
    return parser


class StopSignals:
    """SIGTERM, and Ctrl-C unless it is ignored (a background job), stop the command once.

    The first raises ``Terminated`` (exit 143) or ``KeyboardInterrupt`` (130) in the main
    thread, so the cleanup runs (no temporary folder, no worker left); from then on both are
    ignored until the process exits -- a repeat (``timeout`` and systemd together, a second
    Ctrl-C) used to break the cleanup into a traceback, or kill the exiting process by the
    signal. Without a stop, ``restore`` puts the previous handlers back (in-process callers).
    """

    def __init__(self) -> None:
        self.previous: dict[int, Any] = {}
        self.stopping = False

    def install(self) -> None:
        try:
            self.previous[signal.SIGTERM] = signal.signal(signal.SIGTERM, self._stop)
            if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
                self.previous[signal.SIGINT] = signal.signal(signal.SIGINT, self._stop)
        except ValueError:  # not the main thread: leave signals alone
            self.previous.clear()

    def restore(self) -> None:
        if not self.stopping:
            for signum, handler in self.previous.items():
                signal.signal(signum, handler)

    def _stop(self, signum: int, frame: Any) -> None:
        self.stopping = True
        for other in self.previous:
            signal.signal(other, signal.SIG_IGN)
        if signum == signal.SIGTERM:
            raise Terminated()
        raise KeyboardInterrupt


def _error_handler() -> logging.Handler:
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(message)s"))
    return handler


def _level(args: argparse.Namespace | None) -> int:
    """--log-level / -v / -q (cli/logs.py), or BULLET_SEARCH_LOG_LEVEL=debug for the traceback."""
    level = level_from_args(args) if args is not None else logging.INFO
    if os.environ.get("BULLET_SEARCH_LOG_LEVEL", "").lower() == "debug":
        level = logging.DEBUG
    return level


def one_blas_thread() -> None:
    """Default OpenBLAS (numpy's and scipy's) to one thread, unless the user chose a count.

    Nothing here makes a large BLAS call, and OpenBLAS's idle worker threads spin, taking CPU
    from the cores that sweep workers share (benchmarks/results-timings.md). Must run before
    numpy is imported; the results are the same (tested: byte-identical result.json).
    """
    if "OMP_NUM_THREADS" not in os.environ:
        os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def printable_streams() -> None:
    """Characters the terminal's encoding lacks (τ, Δ, ± on an ASCII locale) are escaped
    instead of failing with UnicodeEncodeError."""
    for stream in (sys.stdout, sys.stderr):
        if isinstance(stream, io.TextIOWrapper):  # not a test's or a notebook's stand-in
            with contextlib.suppress(ValueError, OSError):
                stream.reconfigure(errors="backslashreplace")


def main(argv: list[str] | None = None) -> int:
    one_blas_thread()
    printable_streams()
    handler = _error_handler()
    log.addHandler(handler)
    log.propagate = False
    log.setLevel(_level(None))  # until the options are parsed: argparse's errors
    signals = StopSignals()
    signals.install()
    try:
        return _main(argv)
    finally:
        signals.restore()
        log.removeHandler(handler)


def _main(argv: list[str] | None) -> int:
    parser = build_parser()
    args = None
    try:
        args = parser.parse_args(argv)
        if not getattr(args, "func", None):
            parser.print_help()
            return EXIT_INPUT
        level = _level(args)
        configure_logging(level)  # the bullet_search logger's one stderr handler (cli/logs.py)
        log.setLevel(logging.NOTSET)
        for handler in list(log.handlers):  # from now on through the configured handler
            log.removeHandler(handler)
        log.propagate = True
        return int(args.func(args) or 0)
    except InputError as exc:
        log.debug("details", exc_info=True)
        log.error("bullet-search: error: %s", one_line(exc, INPUT_ERROR_LIMIT))
        return EXIT_INPUT
    except BrokenPipeError:  # `bullet-search ... | head`: the reader left, nothing to say
        with contextlib.suppress(OSError):
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())  # no second error when Python flushes stdout
        return EXIT_BROKEN_PIPE
    except KeyboardInterrupt:
        log.error("bullet-search: interrupted")
        return EXIT_SIGINT
    except Terminated:
        log.error("bullet-search: terminated")
        return EXIT_SIGTERM
    except (OSError, sqlite3.Error, MemoryError) as exc:
        log.debug("details", exc_info=True)
        log.error("bullet-search: error: %s", one_line(_describe_failure(exc)))
        return EXIT_FAILURE
    except Exception as exc:  # noqa: BLE001 - one line, the traceback only at debug level
        log.debug("details", exc_info=True)
        log.error(
            "bullet-search: error: %s (rerun with --log-level debug for the traceback)",
            one_line(f"{type(exc).__name__}: {exc}"),
        )
        return EXIT_FAILURE


def _describe_failure(exc: BaseException) -> str:
    if isinstance(exc, OSError) and exc.strerror:
        where = f" ({exc.filename})" if exc.filename else ""
        return f"{exc.strerror}{where}"
    if isinstance(exc, MemoryError):
        return "out of memory"
    return f"{type(exc).__name__}: {exc}"


if __name__ == "__main__":
    sys.exit(main())
