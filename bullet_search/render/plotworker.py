"""A run folder's PNGs drawn by a forked child that imported matplotlib while the run simulated.

matplotlib's import and first draw (font cache, Agg, the artists' generated docstrings) are a
large share of the CPU of a process that draws three small figures (``benchmarks/plot_cost.py``;
the figures: benchmarks/results-timings.md). A simulation runs on one core;
``PlotWorker.start()`` forks before the run, the child imports matplotlib on the other core
(it draws no warm-up figure: one was measured to move almost nothing off the critical path),
then waits on a pipe. When the run is done the parent sends the pickled result and the child
writes the same PNGs (``write_run_plots``, the same code, so the same pixels) into the run
folder; the parent waits for it. The CPU seconds are the same as drawing in-process; the wall
time of the import leaves the critical path, and the parent never holds matplotlib.

The child costs a little more CPU than drawing in-process (measured on a 300-step frontier
run), which only pays off when a core is idle; so ``start`` forks only while the 1-minute load
average leaves a core free (< CPUs - 0.5). Where
``os.fork`` is missing, with ``BULLET_SEARCH_PLOT_WORKER=0`` in the environment, on a busy
machine, or when the child fails in any way, the parent draws the plots itself (``collect``
returns False), so a run folder never lacks its PNGs.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bullet_search.simulation.result import Result


def write_run_plots(result: Result, out: Path, obstacles: np.ndarray, cell_m: float) -> None:
    """coverage.png, progress.png and trajectories.png of one run."""
    from bullet_search.render.plots import plot_coverage, plot_progress, plot_trajectories

    plot_coverage(result, out / "coverage.png")
    plot_progress(result, out / "progress.png")
    plot_trajectories(result, obstacles, cell_m, out / "trajectories.png")


class PlotWorker:
    """One forked child that draws one run folder's PNGs (see the module docstring)."""

    def __init__(self, pid: int, write_fd: int) -> None:
        self.pid = pid
        self._write_fd: int | None = write_fd

    @classmethod
    def start(cls, force: bool = False) -> PlotWorker | None:
        """Fork the child now (before the physics server starts); None where fork is missing,
        when disabled, or (unless ``force``) when no core is idle."""
        if not hasattr(os, "fork") or os.environ.get("BULLET_SEARCH_PLOT_WORKER") == "0":
            return None
        if not force and not _core_free():
            return None
        sys.stdout.flush()
        sys.stderr.flush()
        read_fd, write_fd = os.pipe()
        pid = os.fork()
        if pid == 0:  # the child: never returns
            os.close(write_fd)
            _child(read_fd)
        os.close(read_fd)
        return cls(pid, write_fd)

    def collect(self, result: Result, folder: Path, obstacles: np.ndarray, cell_m: float) -> bool:
        """Have the child write the PNGs into ``folder``; True when it did (all three)."""
        fd, self._write_fd = self._write_fd, None
        if fd is None:
            return False
        payload = pickle.dumps((result, str(folder), obstacles, cell_m), pickle.HIGHEST_PROTOCOL)
        try:
            with os.fdopen(fd, "wb") as pipe:
                pipe.write(payload)
        except OSError:  # the child died early (closed its end)
            pass
        return self._wait() == 0

    def close(self) -> None:
        """Let the child exit without drawing (closing the pipe) and reap it; idempotent."""
        fd, self._write_fd = self._write_fd, None
        if fd is not None:
            os.close(fd)
            self._wait()

    def _wait(self) -> int:
        try:
            _, status = os.waitpid(self.pid, 0)
        except ChildProcessError:
            return -1
        self.pid = -1
        return os.waitstatus_to_exitcode(status)

    def __enter__(self) -> PlotWorker:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@dataclass(frozen=True)
class RunPlots:
    """The run folder's PNGs as a ``simulation.outputs.Writer``: drawn by ``worker`` when it
    is given and succeeds, else here (matplotlib is a costly import: only then)."""

    result: Result
    obstacles: np.ndarray
    cell_m: float
    worker: PlotWorker | None = None

    def __call__(self, folder: Path) -> None:
        worker = self.worker
        if worker is None or not worker.collect(self.result, folder, self.obstacles, self.cell_m):
            write_run_plots(self.result, folder, self.obstacles, self.cell_m)


def _core_free() -> bool:
    """Whether the 1-minute load average leaves one core idle for the child."""
    try:
        load = os.getloadavg()[0]
    except OSError:
        return False
    return load < (os.cpu_count() or 1) - 0.5


def _child(read_fd: int) -> None:
    """Import matplotlib and the plots, read one job, draw it; exit without the parent's
    cleanups. No warm-up figure is drawn (measured to gain almost nothing)."""
    code = 1
    try:
        from bullet_search.render import plots  # noqa: F401 - matplotlib, the slow part

        with os.fdopen(read_fd, "rb") as pipe:
            payload = pipe.read()
        if not payload:  # the parent closed the pipe: nothing to draw
            code = 0
        else:
            result, folder, obstacles, cell_m = pickle.loads(payload)
            write_run_plots(result, Path(folder), obstacles, cell_m)
            code = 0
    except BaseException:  # noqa: BLE001 - any failure: the parent draws instead
        code = 1
    finally:
        with contextlib.suppress(Exception):
            sys.stdout.flush()
            sys.stderr.flush()
        os._exit(code)
