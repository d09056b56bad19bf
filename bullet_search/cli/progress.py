"""Progress that suits where it goes: a tqdm bar on a terminal, a log line every 10 % elsewhere.

Redirected to a file, a bar would write hundreds of carriage-return frames; there a line such as
``sos/grid: 30 % (426/1421 steps)`` is logged (level info, so ``-q`` hides it) each time another
tenth is done.
"""

from __future__ import annotations

import logging
import sys
from typing import Any, TextIO

log = logging.getLogger("bullet_search.progress")
TENTHS = 10


def is_terminal(stream: TextIO) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


class Progress:
    """``update(n)`` / ``set_postfix(...)`` / ``close()``, like a tqdm bar (the part used here)."""

    def __init__(
        self,
        total: int,
        desc: str,
        unit: str,
        enabled: bool = True,
        stream: TextIO | None = None,
        **tqdm_kwargs: Any,
    ) -> None:
        self.total = max(int(total), 0)
        self.desc = desc
        self.unit = unit
        self.n = 0
        self.postfix: dict[str, Any] = {}
        self._bar: Any = None
        self._tenths_logged = 0
        stream = stream if stream is not None else sys.stderr
        self.enabled = enabled and log.isEnabledFor(logging.INFO)
        self.terminal = self.enabled and is_terminal(stream)
        if self.terminal:
            from tqdm import tqdm

            self._bar = tqdm(
                total=self.total,
                desc=desc,
                unit=unit,
                file=stream,
                dynamic_ncols=True,
                **tqdm_kwargs,
            )

    def update(self, n: int = 1) -> None:
        self.n += n
        if self._bar is not None:
            self._bar.update(n)
        elif self.enabled and self.total:
            tenths = min(TENTHS, self.n * TENTHS // self.total)
            if tenths > self._tenths_logged:
                self._tenths_logged = tenths
                extra = "".join(f", {k} {v}" for k, v in self.postfix.items())
                log.info(
                    "%s: %d %% (%d/%d %ss%s)",
                    self.desc,
                    tenths * 100 // TENTHS,
                    self.n,
                    self.total,
                    self.unit,
                    extra,
                )

    def set_postfix(self, refresh: bool = False, **values: Any) -> None:
        self.postfix = values
        if self._bar is not None:
            self._bar.set_postfix(refresh=refresh, **values)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None


class StepProgress:
    """A ``Progress`` over a run's steps, made at the first step (when the total is known)."""

    def __init__(self, desc: str, quiet: bool) -> None:
        self.desc = desc
        self.quiet = quiet
        self.bar: Progress | None = None

    def __call__(self, t: int, total: int) -> None:
        if self.quiet:
            return
        if self.bar is None:
            self.bar = Progress(total, self.desc, "step", leave=False)
        self.bar.update(t - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
