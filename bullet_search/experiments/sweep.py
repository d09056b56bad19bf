"""Running a plan into a store: locally in worker processes or on a Dask cluster.

The parent keeps at most a few runs in flight per worker, takes each finished run as it
completes and commits it to the store before taking the next (``Store.record``), so killing
the sweep loses only the runs in flight. Before submitting a run the parent looks in the store
again, so runs finished meanwhile by another sweep on the same file are not repeated.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import sys
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Any

from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.experiments.codec import config_hash
from bullet_search.experiments.store import Store
from bullet_search.experiments.worker import execute_run, failed_payload, init_worker

IN_FLIGHT_PER_WORKER = 2


@dataclass
class Todo:
    """What a sweep has to do: runs missing from the store (and failed ones on retry)."""

    configs: list[RunConfig]
    hashes: list[str]
    ok: int = 0
    failed_skipped: int = 0
    retry: int = 0

    @property
    def total(self) -> int:
        return len(self.configs)


def missing_runs(configs: Sequence[RunConfig], store: Store, retry_failed: bool) -> Todo:
    """Split the plan into runs to do and runs already stored."""
    statuses = store.statuses()
    todo = Todo([], [])
    for config in configs:
        h = config_hash(config)
        status = statuses.get(h)
        if status == "ok":
            todo.ok += 1
            continue
        if status == "failed" and not retry_failed:
            todo.failed_skipped += 1
            continue
        if status == "failed":
            todo.retry += 1
        todo.configs.append(config)
        todo.hashes.append(h)
    return todo


@dataclass
class Outcome:
    """Counts of a finished (or interrupted) sweep."""

    ran: int = 0
    ok: int = 0
    failed: int = 0
    skipped_meanwhile: int = 0
    duplicates: int = 0
    wall_s: float = 0.0
    failures: list[tuple[str, str]] = field(default_factory=list)  # (hash, first error line)


Submit = Callable[[dict[str, Any]], Any]


def _first_line(error: str | None) -> str:
    return (error or "").strip().splitlines()[0] if error else ""


class Runner:
    """Drives one sweep: submission, collection, commits, progress."""

    def __init__(self, store: Store, todo: Todo, progress: Any | None = None) -> None:
        self.store = store
        self.todo = todo
        self.progress = progress
        self.outcome = Outcome()
        statuses = store.statuses()
        self.retry = {h for h in todo.hashes if statuses.get(h) == "failed"}

    def _pending(self) -> Iterator[tuple[str, dict[str, Any]]]:
        """The runs still to submit; one stored meanwhile (by another sweep) is skipped."""
        for config, h in zip(self.todo.configs, self.todo.hashes, strict=True):
            status = self.store.status_of(h)
            if status == "ok" or (status == "failed" and h not in self.retry):
                self.outcome.skipped_meanwhile += 1
                self._tick()
                continue
            yield h, config.to_dict()

    def _tick(self) -> None:
        if self.progress is not None:
            self.progress.set_postfix(ok=self.outcome.ok, failed=self.outcome.failed, refresh=False)
            self.progress.update(1)

    def commit(self, run_hash: str, payload: dict[str, Any]) -> None:
        """Store one finished run now, then count it."""
        stored = self.store.record(run_hash, payload)
        self.outcome.ran += 1
        if not stored:
            self.outcome.duplicates += 1
        if payload["status"] == "ok":
            self.outcome.ok += 1
        else:
            self.outcome.failed += 1
            self.outcome.failures.append((run_hash, _first_line(payload.get("error"))))
        self._tick()

    # --- local worker processes --------------------------------------------------------------
    def run_local(self, jobs: int) -> Outcome:
        """Run in ``jobs`` local processes; a crashed worker fails only the run that crashed.

        When a worker dies (segfault, OOM kill) every run then in flight gets BrokenProcessPool,
        though only one caused it: those runs are re-run one at a time in a fresh pool, and a run
        is stored as failed only if it crashes its worker when running alone.
        """
        t0 = time.perf_counter()
        pending = self._pending()
        jobs = max(1, jobs)
        suspects: deque[tuple[str, dict[str, Any]]] = deque()
        in_flight: dict[Future, tuple[str, dict[str, Any]]] = {}
        exhausted = False
        pool = _make_pool(jobs)
        try:
            while True:
                if suspects:  # isolate: one suspect at a time, nothing beside it
                    if not in_flight:
                        suspect = suspects.popleft()
                        in_flight[pool.submit(execute_run, suspect[1])] = suspect
                else:
                    while not exhausted and len(in_flight) < jobs * IN_FLIGHT_PER_WORKER:
                        item = next(pending, None)
                        if item is None:
                            exhausted = True
                            break
                        in_flight[pool.submit(execute_run, item[1])] = item
                if not in_flight:
                    break
                done, _ = wait(in_flight, return_when=FIRST_COMPLETED)
                broken: list[tuple[str, dict[str, Any]]] = []
                for future in done:
                    h, config = in_flight.pop(future)
                    try:
                        payload = future.result()
                    except BrokenProcessPool:
                        broken.append((h, config))
                        continue
                    except Exception as exc:  # noqa: BLE001 - e.g. an unpicklable result
                        payload = failed_payload(config, f"{type(exc).__name__}: {exc}")
                    self.commit(h, payload)
                if broken:
                    broken += list(in_flight.values())  # the pool is gone: all of them
                    in_flight.clear()
                    if len(broken) == 1:  # it ran alone: it is the one that crashed
                        h, config = broken[0]
                        self.commit(h, failed_payload(config, CRASH_MESSAGE))
                    else:
                        suspects.extend(broken)
                    _stop_pool(pool)
                    pool = _make_pool(jobs)
        except BaseException:
            _stop_pool(pool)  # SIGTERM, Ctrl-C, a store error: no worker outlives the sweep
            raise
        pool.shutdown(wait=True)
        self.outcome.wall_s = time.perf_counter() - t0
        return self.outcome

    # --- Dask --------------------------------------------------------------------------------
    def run_dask(self, client: Any) -> Outcome:
        from distributed import as_completed

        t0 = time.perf_counter()
        pending = self._pending()
        futures: dict[Any, tuple[str, dict[str, Any]]] = {}
        queue = as_completed(loop=client.loop)
        stamp = f"{os.getpid()}-{time.time_ns()}"

        def submit_next() -> bool:
            item = next(pending, None)
            if item is None:
                return False
            future = client.submit(
                execute_run,
                item[1],
                key=f"bullet-search-run-{item[0]}-{stamp}",
                pure=False,
                retries=0,
            )
            futures[future] = item
            queue.add(future)
            return True

        def top_up() -> None:
            """Keep ~2 runs per worker thread in flight (workers may join or leave)."""
            limit = max(4, IN_FLIGHT_PER_WORKER * sum(client.nthreads().values()))
            while len(futures) < limit and submit_next():
                pass

        top_up()
        try:
            for future in queue:
                h, config = futures.pop(future)
                try:
                    payload = future.result()
                except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker
                    payload = failed_payload(config, f"{type(exc).__name__}: {exc}")
                future.release()
                self.commit(h, payload)
                top_up()
        finally:
            for future in futures:
                future.cancel()
        self.outcome.wall_s = time.perf_counter() - t0
        return self.outcome


CRASH_MESSAGE = (
    "BrokenProcessPool: the worker process died while running this run alone "
    "(a crash in native code or the process was killed)"
)


def _make_pool(jobs: int) -> ProcessPoolExecutor:
    """Worker processes that ignore Ctrl-C and die with this process (``init_worker``)."""
    return ProcessPoolExecutor(
        max_workers=jobs,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=init_worker,
        initargs=(os.getpid(),),
    )


def _stop_pool(pool: ProcessPoolExecutor) -> None:
    """Stop a pool now: cancel queued runs, terminate (then kill) its worker processes."""
    # ProcessPoolExecutor has no public terminate(); its ``_processes`` maps pid -> Process.
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(timeout=5.0)
        if process.is_alive():
            process.kill()
            process.join(timeout=5.0)


NETWORK_SCHEMES = frozenset({"tcp", "tls", "ws", "wss", "ucx"})


def check_scheduler_address(address: str) -> str:
    """A Dask scheduler address the client can parse (scheme://host:port), or an InputError."""
    text = str(address).strip()
    if not text:
        raise InputError("--scheduler is empty: give an address such as tcp://10.0.0.5:8786")
    try:
        from distributed.comm import registry
        from distributed.comm.addressing import parse_address, parse_host_port
    except ImportError as exc:
        raise InputError(
            f"--scheduler needs Dask: pip install 'bullet-search[cluster]' ({exc})"
        ) from None
    try:
        scheme, location = parse_address(text)
        known = sorted(set(registry.backends) & NETWORK_SCHEMES)
        if scheme not in known:
            raise InputError(
                f"--scheduler {text}: scheme {scheme!r} cannot reach a cluster from this "
                f"command (use {', '.join(known)})"
            )
        if scheme != "ucx":
            host, port = parse_host_port(location)
            if not host or port is None:
                raise ValueError("no host or port")
            if not 1 <= int(port) <= 65535:
                raise ValueError(f"port {port} is not in 1..65535")
    except InputError:
        raise
    except (ValueError, TypeError) as exc:
        raise InputError(
            f"--scheduler {text}: not a scheduler address like tcp://10.0.0.5:8786 ({exc})"
        ) from None
    return text


def connect_dask(address: str, timeout_s: float = 10.0) -> Any:
    """A ``distributed.Client`` for ``address``, or an InputError naming why not."""
    address = check_scheduler_address(address)
    if not (math.isfinite(timeout_s) and 0 < timeout_s <= 3600):
        raise InputError(f"--scheduler-timeout must be in (0, 3600] seconds, got {timeout_s}")
    from distributed import Client

    # Client's own timeout bounds the TCP connect, not the handshake after it: a server that
    # accepts and never answers held it for good. The whole connect runs in a daemon thread
    # with one deadline; a thread still waiting then is left to the process's exit.
    outcome: dict[str, Any] = {}

    def connect() -> None:
        try:
            outcome["client"] = Client(address, timeout=timeout_s, set_as_default=False)
        except Exception as exc:  # noqa: BLE001 - OSError, TimeoutError, TLS TypeError, ...
            outcome["error"] = f"{type(exc).__name__}: {exc}"

    thread = threading.Thread(target=connect, name="bullet-search-dask-connect", daemon=True)
    thread.start()
    thread.join(timeout_s + HANDSHAKE_SLACK_S)
    if thread.is_alive():
        raise InputError(
            f"--scheduler {address}: no answer from a Dask scheduler within {timeout_s:g} s "
            "(connected, but it never completed the handshake)"
        )
    if "error" in outcome:
        _collect_quietly()  # the half-made Client's __del__ would print a traceback at exit
        raise InputError(f"--scheduler {address}: cannot connect ({outcome['error']})")
    return outcome["client"]


HANDSHAKE_SLACK_S = 2.0
"""Beyond the scheduler timeout, how long the connecting thread may still take."""


def _collect_quietly() -> None:
    """Garbage-collect now with unraisable exceptions (from __del__) sent to the debug log."""
    import gc
    import logging

    previous = sys.unraisablehook

    def hook(unraisable: Any) -> None:
        logging.getLogger(__name__).debug("ignored at cleanup: %s", unraisable.exc_value)

    sys.unraisablehook = hook
    try:
        gc.collect()
    finally:
        sys.unraisablehook = previous


def make_progress(total: int, quiet: bool, desc: str = "sweep") -> Any | None:
    """A tqdm bar over runs (done, ok, failed, ETA) on stderr, or None when quiet."""
    if quiet:
        return None
    from tqdm import tqdm

    return tqdm(
        total=total, desc=desc, unit="run", file=sys.stderr, dynamic_ncols=True, smoothing=0.05
    )


def default_jobs() -> int:
    return os.cpu_count() or 1
