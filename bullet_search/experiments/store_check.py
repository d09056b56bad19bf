"""A sweep database's rows checked before a report reads them.

``store_file`` refuses a file that is not a bullet-search store; this module checks what is
*inside* one, since a store can be copied between machines, written by another version or
edited by hand. ``check_store_rows`` looks at every ok run's columns that ``report`` reads,
without unpacking the blobs: the cross axes and budgets of the right SQLite types, one robot
row per robot with finite percentages, ``losses_json`` a mapping of loss buckets to finite
numbers, config_json a config ``run`` would accept and result_json a mapping with the fields
``Result.from_dict`` needs. ``Store.load_result`` and ``Store.explored`` check the blobs of a
run when it is drawn (``codec.decode_series``, ``decode_explored``). Every problem is one
``InputError`` line naming the run (``Store.damaged``).
"""

from __future__ import annotations

import math
import sqlite3
from typing import Any, Protocol

from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.validation import is_number


class StoreAccess(Protocol):
    """What the checks need of ``experiments.store.Store`` (which imports this module)."""

    conn: sqlite3.Connection

    def damaged(self, run_hash: str, what: str) -> InputError: ...

    def decode_json(self, run_hash: str, column: str, text: Any) -> Any: ...


_NUMBER = "typeof({c}) IN ('integer', 'real') AND abs({c}) <= 1e9"

RUN_CHECK_SQL = (
    "SELECT hash FROM runs WHERE status = 'ok' AND NOT ("
    "typeof(n_robots) = 'integer' AND n_robots >= 1 AND typeof(seed) = 'integer' "
    "AND typeof(tau) = 'integer' AND tau >= 1 "
    "AND typeof(area_max_cells) = 'integer' AND area_max_cells >= 1 "
    "AND typeof(world) = 'text' AND typeof(strategy) = 'text' AND typeof(variant) = 'text' "
    "AND backend IN ('grid', 'bullet') AND typeof(result_json) = 'text' "
    "AND typeof(config_json) = 'text') LIMIT 1"
)

ROBOT_CHECK_SQL = (
    "SELECT b.hash FROM robots b JOIN runs r ON r.hash = b.hash WHERE r.status = 'ok' AND NOT ("
    f"{_NUMBER.format(c='b.coverage_pct')} AND {_NUMBER.format(c='b.interrupted_pct')} "
    f"AND (b.explored_pct IS NULL OR {_NUMBER.format(c='b.explored_pct')}) "
    "AND typeof(b.robot_id) = 'integer' AND b.robot_id >= 0 AND b.robot_id < r.n_robots "
    "AND (b.losses_json IS NULL OR typeof(b.losses_json) = 'text')) LIMIT 1"
)

TEAM_CHECK_SQL = (
    "SELECT r.hash FROM runs r LEFT JOIN robots b ON b.hash = r.hash WHERE r.status = 'ok' "
    "GROUP BY r.hash HAVING count(b.hash) != max(r.n_robots) LIMIT 1"
)

RESULT_FIELDS: dict[str, type | tuple[type, ...]] = {
    "world": str,
    "backend": str,
    "strategy": str,
    "tau": int,
    "steps_run": int,
    "area_max_cells": int,
    "free_cells": int,
    "robots": list,
    "team": dict,
    "meetings": list,
    "strategy_outputs": (dict, type(None)),
    "timing": dict,
}
"""result_json's fields and their JSON types (what ``Result.from_dict`` takes)."""


def _finite(value: Any) -> bool:
    return is_number(value) and math.isfinite(value) and abs(value) <= 1e9


def check_result_dict(store: StoreAccess, run_hash: str, config: Any, data: Any) -> None:
    """config_json and result_json of one run: a valid config, a result with typed fields."""
    if not isinstance(config, dict):
        raise store.damaged(run_hash, "config_json is not a mapping")
    try:
        RunConfig.from_dict(config)
    except (InputError, TypeError) as exc:
        raise store.damaged(run_hash, f"config_json: {exc}") from None
    if not isinstance(data, dict):
        raise store.damaged(run_hash, "result_json is not a mapping")
    for key, kind in RESULT_FIELDS.items():
        value = data.get(key)
        if not isinstance(value, kind) or isinstance(value, bool):
            raise store.damaged(run_hash, f"result_json: {key} missing or of the wrong type")
    if data["steps_run"] < 0 or not data["robots"]:
        raise store.damaged(run_hash, "result_json: no steps or no robots")
    for robot in data["robots"]:
        if not isinstance(robot, dict) or not _finite(robot.get("coverage_pct")):
            raise store.damaged(run_hash, "result_json: a robot without a finite coverage_pct")
    if len(data["robots"]) != config.get("robots", len(data["robots"])):
        raise store.damaged(run_hash, "result_json and config_json count different robots")


def check_store_rows(store: StoreAccess) -> None:
    """Every ok run's columns and JSON that ``report`` reads (module docstring)."""
    conn = store.conn
    for sql, what in (
        (RUN_CHECK_SQL, "a cross axis, budget or JSON column of the wrong type"),
        (ROBOT_CHECK_SQL, "a robot row with a non-number or an id beyond the team"),
        (TEAM_CHECK_SQL, "robot rows missing or extra"),
    ):
        bad = conn.execute(sql).fetchone()
        if bad is not None:
            raise store.damaged(bad[0], what)
    for run_hash, config_text, result_text in conn.execute(
        "SELECT hash, config_json, result_json FROM runs WHERE status = 'ok'"
    ):
        check_result_dict(
            store,
            run_hash,
            store.decode_json(run_hash, "config_json", config_text),
            store.decode_json(run_hash, "result_json", result_text),
        )
    for run_hash, losses_text in conn.execute(
        "SELECT b.hash, b.losses_json FROM robots b JOIN runs r ON r.hash = b.hash "
        "WHERE r.status = 'ok' AND b.losses_json IS NOT NULL"
    ):
        losses = store.decode_json(run_hash, "losses_json", losses_text)
        if not isinstance(losses, dict) or not all(
            isinstance(k, str) and _finite(v) for k, v in losses.items()
        ):
            raise store.damaged(run_hash, "losses_json is not a mapping of buckets to numbers")
