"""The command defaults OpenBLAS to one thread, and leaves a count the user chose alone."""

from __future__ import annotations

import os

from bullet_search.cli.main import one_blas_thread


def test_one_blas_thread_by_default(monkeypatch):
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    one_blas_thread()
    assert os.environ["OPENBLAS_NUM_THREADS"] == "1"


def test_the_users_thread_count_wins(monkeypatch):
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "4")
    one_blas_thread()
    assert os.environ["OPENBLAS_NUM_THREADS"] == "4"
    monkeypatch.delenv("OPENBLAS_NUM_THREADS")
    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    one_blas_thread()
    assert "OPENBLAS_NUM_THREADS" not in os.environ
