"""Backends are chosen by name from one registry and declare what differs between them."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from bullet_search.backends import BACKENDS, backend_class, has_camera, make_backend
from bullet_search.backends.base import BackendParams, body_inflation_cells
from bullet_search.config import BACKENDS as CONFIG_BACKENDS
from bullet_search.config import RunConfig, default_of
from bullet_search.errors import InputError

PACKAGE = Path(__file__).resolve().parents[2] / "bullet_search"
PARAMS = BackendParams(
    dt_s=0.1, max_speed_mps=0.5, max_turn_rps=2.0, sensing_range_m=1.0, robot_radius_m=0.15
)


def test_the_registry_names_every_configurable_backend():
    assert sorted(BACKENDS) == sorted(CONFIG_BACKENDS)
    with pytest.raises(InputError, match=r"unknown backend 'gird' \(did you mean 'grid'\?\)"):
        make_backend("gird")


def test_grid_capabilities():
    caps = backend_class("grid").capabilities(PARAMS, 0.05)
    assert caps.inflate_cells == 0
    assert caps.waypoint_tolerance_m == pytest.approx(0.5 * 0.5 * 0.1)
    assert caps.camera is False and has_camera("grid") is False


def test_bullet_capabilities():
    caps = backend_class("bullet").capabilities(PARAMS, 0.05)
    assert caps.inflate_cells == 4 == body_inflation_cells(0.15, 0.05)  # ceil(3) + 1
    assert caps.waypoint_tolerance_m == pytest.approx(0.075)  # half the radius, >= 6 cm
    small = backend_class("bullet").capabilities(
        BackendParams(0.1, 0.5, 2.0, 1.0, robot_radius_m=0.1), 0.05
    )
    assert small.waypoint_tolerance_m == pytest.approx(0.06) and small.inflate_cells == 3
    assert caps.camera is True and has_camera("bullet") is True


def test_one_source_for_the_defaults():
    assert PARAMS.lidar_beams == default_of("lidar_beams") == RunConfig().lidar_beams == 144
    assert PARAMS.physics_substeps == default_of("physics_substeps") == 6
    assert default_of("strategy_params") == {}
    with pytest.raises(KeyError):
        default_of("nope")


def test_no_backend_name_checks_outside_backends():
    pattern = re.compile(r"""backend(\.name)?\s*[!=]=\s*["'](grid|bullet)["']""")
    offenders = [
        f"{path.relative_to(PACKAGE)}:{n}"
        for path in PACKAGE.rglob("*.py")
        if "backends" not in path.relative_to(PACKAGE).parts
        for n, line in enumerate(path.read_text().splitlines(), 1)
        if pattern.search(line)
    ]
    assert offenders == []


def test_sensing_slack_is_declared():
    from bullet_search.backends import sensing_slack_cells

    assert sensing_slack_cells("grid") == 0.0 and sensing_slack_cells("bullet") == 1.0
