"""How much the command says: ``--log-level``, ``-v`` and ``-q`` on every subcommand.

Results (tables, "run folder: ...") go to stdout with ``print``; everything else (progress,
notices) is a ``logging`` record of the ``bullet_search`` logger, written to stderr. Levels:
``-q`` warnings and errors only (and on stdout only the one line a script needs, cli/output.py),
default info, ``-v`` debug. Warnings from libraries (Python
``warnings``, matplotlib, dask/distributed, OpenCV's C++ log) are kept out of the terminal
unless ``-v`` or ``--log-level debug`` asks for them.
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
import sys
import warnings

LEVELS = ("debug", "info", "warning", "error")
LIBRARY_LOGGERS = ("matplotlib", "PIL", "distributed", "dask", "bokeh", "tornado", "asyncio")
_HANDLER_NAME = "bullet-search-cli"


class StderrHandler(logging.StreamHandler):  # type: ignore[type-arg,unused-ignore]
    """Writes to whatever ``sys.stderr`` is at the time (it may be replaced after setup)."""

    def emit(self, record: logging.LogRecord) -> None:
        self.stream = sys.stderr
        super().emit(record)


def add_logging_options(parser: argparse.ArgumentParser) -> None:
    """-v/--verbose, -q/--quiet and --log-level (on every leaf subcommand)."""
    group = parser.add_argument_group("output")
    group.add_argument(
        "-q",
        "--quiet",
        action="store_true",
        help="print only the one line a script needs (the run folder, the database, the file "
        "written; a listing whole), then warnings and errors: no progress, no tables",
    )
    group.add_argument(
        "-v",
        "--verbose",
        action="count",
        default=0,
        help="debug messages, including the libraries' own warnings",
    )
    group.add_argument(
        "--log-level",
        choices=LEVELS,
        default=None,
        type=str.lower,
        help="set the level directly (overrides -v / -q; default: info)",
    )


def add_to_every_command(parser: argparse.ArgumentParser) -> None:
    """Add the options to each leaf subcommand (nested ones such as ``worlds list`` too)."""
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        add_logging_options(parser)
        return
    for action in subs:
        for child in set(action.choices.values()):
            add_to_every_command(child)


def level_from_args(args: argparse.Namespace) -> int:
    name = getattr(args, "log_level", None)
    if name:
        return int(getattr(logging, name.upper()))
    if getattr(args, "verbose", 0):
        return logging.DEBUG
    if getattr(args, "quiet", False):
        return logging.WARNING
    return logging.INFO


def configure_logging(level: int) -> None:
    """One stderr handler on the ``bullet_search`` logger; libraries quiet unless debugging."""
    verbose = level <= logging.DEBUG
    fmt = "%(levelname)s %(name)s: %(message)s" if verbose else "%(message)s"
    logger = logging.getLogger("bullet_search")
    _replace_handler(logger, fmt, logging.NOTSET)
    logger.setLevel(level)
    logger.propagate = False
    # everything else (the libraries): errors only, everything with -v
    _replace_handler(logging.getLogger(), "%(levelname)s %(name)s: %(message)s", logging.NOTSET)
    logging.getLogger().setLevel(logging.DEBUG if verbose else logging.ERROR)
    quiet_libraries(verbose=verbose)


def _replace_handler(logger: logging.Logger, fmt: str, level: int) -> None:
    for h in list(logger.handlers):
        if h.get_name() == _HANDLER_NAME:
            logger.removeHandler(h)
    handler = StderrHandler(sys.stderr)
    handler.set_name(_HANDLER_NAME)
    handler.setLevel(level)
    handler.setFormatter(logging.Formatter(fmt))
    logger.addHandler(handler)


def quiet_libraries(verbose: bool) -> None:
    """Route Python warnings through logging and keep library chatter off the terminal."""
    logging.captureWarnings(True)
    py_warnings = logging.getLogger("py.warnings")
    py_warnings.propagate = False
    for h in list(py_warnings.handlers):
        py_warnings.removeHandler(h)
    if verbose:
        handler = StderrHandler(sys.stderr)
        handler.setFormatter(logging.Formatter("WARNING %(name)s: %(message)s"))
        py_warnings.addHandler(handler)
    else:
        py_warnings.addHandler(logging.NullHandler())
        warnings.simplefilter("ignore")
    for name in LIBRARY_LOGGERS:
        logging.getLogger(name).setLevel(logging.DEBUG if verbose else logging.ERROR)
    # OpenCV's C++ logger reads this when cv2 is first imported; set it now if it already was
    os.environ.setdefault("OPENCV_LOG_LEVEL", "INFO" if verbose else "ERROR")
    cv2 = sys.modules.get("cv2")
    if cv2 is not None:
        with contextlib.suppress(AttributeError):
            cv2.setLogLevel(3 if not verbose else 4)  # 3 = ERROR, 4 = WARNING
