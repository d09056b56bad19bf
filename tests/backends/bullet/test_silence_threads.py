"""PyBullet's C prints are silenced per process: threads never leave stdout on /dev/null."""

from __future__ import annotations

import os
import threading

from bullet_search.backends.bullet.silence import silenced_c_output
from bullet_search.config import RunConfig
from bullet_search.simulation.run import run
from tests.conftest import make_tiny_world


def _where(fd: int) -> tuple[int, int]:
    info = os.fstat(fd)
    return info.st_dev, info.st_ino


def test_overlapping_silenced_blocks_restore_the_real_descriptors():
    """A enters, B enters, A leaves, B leaves: the order that used to strand 1 and 2."""
    before = (_where(1), _where(2))
    inside, release, left = threading.Event(), threading.Event(), threading.Event()
    seen: list[tuple[int, int]] = []

    def first() -> None:
        with silenced_c_output():
            inside.set()
            release.wait(10)
        left.set()

    thread = threading.Thread(target=first)
    thread.start()
    inside.wait(10)
    with silenced_c_output():  # enters while the other thread is inside, leaves after it
        release.set()
        left.wait(10)
        seen.append(_where(1))  # still silenced: this block has not ended
    thread.join(10)
    assert seen == [_where_path(os.devnull)]
    assert (_where(1), _where(2)) == before


def _where_path(path: str) -> tuple[int, int]:
    info = os.stat(path)
    return info.st_dev, info.st_ino


def test_two_bullet_runs_in_threads_leave_stdout_where_it_was():
    before = (_where(1), _where(2))
    world = make_tiny_world()
    results: list[float] = []
    errors: list[BaseException] = []

    def one(seed: int) -> None:
        try:
            config = RunConfig(world="tiny", backend="bullet", robots=1, steps=3, seed=seed)
            results.append(run(config, world=world).team.coverage_mean_pct)
        except BaseException as exc:  # reported below
            errors.append(exc)

    threads = [threading.Thread(target=one, args=(seed,)) for seed in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(300)
    assert errors == [] and len(results) == 2
    assert (_where(1), _where(2)) == before


def test_a_silenced_block_inside_the_last_leave_neither_deadlocks_nor_strands(monkeypatch):
    """The garbage collector can run a forgotten backend's ``__del__`` (a silenced close())
    while this thread flushes in ``leave``: the nested block only counts, 1 and 2 come back."""
    import bullet_search.backends.bullet.silence as silence

    before = (_where(1), _where(2))
    real_flush = silence._flush_c_stdio
    nested: list[tuple[int, int]] = []

    def flush_with_a_nested_block() -> None:
        monkeypatch.setattr(silence, "_flush_c_stdio", real_flush)  # nest once
        with silenced_c_output():
            nested.append(_where(1))
        real_flush()

    def silenced() -> None:
        monkeypatch.setattr(silence, "_flush_c_stdio", flush_with_a_nested_block)
        with silenced_c_output():
            pass

    thread = threading.Thread(target=silenced, daemon=True)
    thread.start()
    thread.join(10)
    assert not thread.is_alive(), "deadlocked in a nested silenced block"
    assert nested == [_where_path(os.devnull)]
    assert (_where(1), _where(2)) == before
