"""The soft obstacle strategy's formulas, in the paper's units (cells and steps).

Eq. 7 (``region_area_cells``): the area a robot can still sense, pi r^2 + 2 gamma r (tau - t -
Delta T); eq. 9 (``margin_time_steps``): the time tau0 to explore a margin of width m; eq. 10
(``augmented_area_cells``): the area of the augmented region M_i U X_i. Bad arguments are
programming errors here (``ValueError``); user input is checked where it enters
(``strategies.sos.sos_params``).
"""

from __future__ import annotations

import math


def _check_positive(**values: float) -> None:
    for name, value in values.items():
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive number, got {value!r}")


def time_left_steps(tau: float, t: float, delta_t: float = 0.0) -> float:
    """tau - t - Delta T, clamped at 0: the search time a robot still has after coordinating."""
    return max(0.0, float(tau) - float(t) - float(delta_t))


def region_area_cells(
    r_cells: float, gamma: float, tau: float, t: float, delta_t: float = 0.0
) -> float:
    """Area of an exploration region, eq. 7 with the time left: pi r^2 + 2 gamma r (tau - t - dT).

    The time left is clamped at 0, so the area is never below one sensor disk.
    """
    _check_positive(r_cells=r_cells, gamma=gamma)
    return math.pi * r_cells**2 + 2.0 * gamma * r_cells * time_left_steps(tau, t, delta_t)


def margin_time_steps(
    m_cells: float, r_cells: float, gamma: float, tau: float, t: float, delta_t: float = 0.0
) -> float:
    """Time to explore a margin of width m, eq. 9.

    tau0 = 2 / (r gamma) * (m^2 + m sqrt(pi r^2 + 2 gamma r (tau - t - dT))). It is the time to
    sweep (lane width 2r) the ring of width m around a square of the region's area.
    """
    _check_positive(r_cells=r_cells, gamma=gamma)
    if not (math.isfinite(m_cells) and m_cells >= 0):
        raise ValueError(f"m_cells must be a non-negative number, got {m_cells!r}")
    side = math.sqrt(region_area_cells(r_cells, gamma, tau, t, delta_t))
    return 2.0 / (r_cells * gamma) * (m_cells**2 + m_cells * side)


def augmented_area_cells(
    m_cells: float, r_cells: float, gamma: float, tau: float, t: float, delta_t: float = 0.0
) -> float:
    """Area of the augmented region M_i U X_i, eq. 10: pi r^2 + 2 gamma r (tau + tau0 - t - dT).

    Equals (sqrt(A) + 2m)^2 with A the region area: a square region grown by m on every side.
    """
    tau0 = margin_time_steps(m_cells, r_cells, gamma, tau, t, delta_t)
    return math.pi * r_cells**2 + 2.0 * gamma * r_cells * (time_left_steps(tau, t, delta_t) + tau0)
