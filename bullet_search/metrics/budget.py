"""The paper's time budget and area bound (section IV-A and equation 7, Table II)."""

from __future__ import annotations

import math


def search_time(
    width_cells: int, height_cells: int, r_cells: float, gamma: float, n_robots: int, k: float
) -> float:
    """τ = k (w h / (2 γ r N) − π r / (2 γ)), in steps, not yet truncated (Table II)."""
    return k * (
        width_cells * height_cells / (2.0 * gamma * r_cells * n_robots)
        - math.pi * r_cells / (2.0 * gamma)
    )


def search_time_steps(
    width_cells: int, height_cells: int, r_cells: float, gamma: float, n_robots: int, k: float
) -> int:
    """τ (:func:`search_time`) truncated to whole steps, at least 0."""
    tau = search_time(width_cells, height_cells, r_cells, gamma, n_robots, k)
    return max(int(math.floor(tau)), 0)


def max_area_cells(r_cells: float, gamma: float, tau_steps: float) -> int:
    """A(τ) = π r² + 2 γ r τ, the most one robot can sense in τ steps, truncated (Table II)."""
    return int(math.floor(math.pi * r_cells**2 + 2.0 * gamma * r_cells * tau_steps))
