"""A sweep store's rows as one flat file: CSV or JSON (standard library), Parquet (pyarrow).

One row per run (the cross axes, status, budget, team metrics, timing; ``error``: a failed
run's exception, the last line of its traceback) or, with ``robots=True``, one row per robot
of an ok run (its metrics and its loss buckets, ``loss_<bucket>_pct``, docs/metrics.md). The
format follows ``out``'s suffix. The file is written beside its name and renamed into place
when complete.
"""

from __future__ import annotations

import csv
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from bullet_search.errors import InputError
from bullet_search.experiments.store import Store
from bullet_search.metrics.losses import BUCKETS
from bullet_search.ownership import SIGNATURE, check_owned_file
from bullet_search.world.files import usual_mode

SUFFIXES = (".csv", ".json", ".parquet")
RUN_COLUMNS = (
    "hash",
    "world",
    "strategy",
    "n_robots",
    "seed",
    "backend",
    "k",
    "variant",
    "status",
    "tau",
    "area_max_cells",
    "free_cells",
    "steps_run",
    "coverage_mean_pct",
    "coverage_std_pct",
    "interrupted_mean_pct",
    "union_cells",
    "union_pct_of_free",
    "distance_total_m",
    "wall_s",
    "cpu_s",
    "started_at",
    "finished_at",
    "attempts",
    "error",
)
ROBOT_COLUMNS = (
    "robot_id",
    "coverage_pct",
    "coverage_cells",
    "explored_pct",
    "sensed_pct",
    "sensed_cells",
    "interrupted_pct",
    "interrupted_steps",
    "distance_m",
)
ROBOT_KEYS = ("hash", "world", "strategy", "n_robots", "seed", "backend", "k", "variant")


def check_out(out: Path) -> str:
    """The format of ``out`` (csv, json, parquet), checked before anything is read."""
    suffix = out.suffix.lower()
    if suffix not in SUFFIXES:
        raise InputError(f"--out {out}: must end with {', '.join(SUFFIXES)}")
    if out.is_dir():
        raise InputError(f"--out {out}: is a directory")
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"--out {out}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise InputError(f"--out {out}: cannot write in {parent}")
    check_owned_file(out)  # an existing file only if bullet-search provably wrote it
    if suffix == ".parquet":
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise InputError(
                f"--out {out}: Parquet needs pyarrow (pip install pyarrow); .csv and .json "
                "need nothing"
            ) from None
    return suffix[1:]


def columns(robots: bool) -> list[str]:
    if robots:
        return [*ROBOT_KEYS, *ROBOT_COLUMNS, *(f"loss_{b}_pct" for b in BUCKETS)]
    return list(RUN_COLUMNS)


def rows(store: Store, robots: bool = False) -> Iterator[dict[str, Any]]:
    """The store's runs (or robots of ok runs) as plain mappings, in a stable order."""
    if not robots:
        sql = (
            f"SELECT {', '.join(RUN_COLUMNS)} FROM runs ORDER BY {', '.join(ROBOT_KEYS[1:])}, hash"
        )
        for values in store.conn.execute(sql):
            row = dict(zip(RUN_COLUMNS, values, strict=True))
            if row["error"]:
                row["error"] = str(row["error"]).strip().splitlines()[-1][:300]
            yield row
        return
    keys = ", ".join(f"r.{k}" for k in ROBOT_KEYS)
    cols = ", ".join(f"b.{c}" for c in ROBOT_COLUMNS)
    sql = (
        f"SELECT {keys}, {cols}, b.losses_json FROM robots b JOIN runs r ON r.hash = b.hash "
        f"WHERE r.status = 'ok' ORDER BY {', '.join(f'r.{k}' for k in ROBOT_KEYS[1:])}, "
        "r.hash, b.robot_id"
    )
    for values in store.conn.execute(sql):
        *plain, losses_text = values
        row = dict(zip((*ROBOT_KEYS, *ROBOT_COLUMNS), plain, strict=True))
        losses = store.decode_json(row["hash"], "losses_json", losses_text) or {}
        if not isinstance(losses, dict):
            raise store.damaged(row["hash"], "losses_json is not a mapping")
        for bucket in BUCKETS:
            value = losses.get(bucket)
            row[f"loss_{bucket}_pct"] = float(value) if isinstance(value, int | float) else None
        yield row


def export(store: Store, out: Path, robots: bool = False) -> int:
    """Write the rows to ``out`` (format from its suffix); returns how many rows."""
    fmt = check_out(out)
    data = list(rows(store, robots))
    names = columns(robots)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent)
    tmp = Path(tmp_name)
    try:
        if fmt == "parquet":
            os.close(fd)
            import pyarrow as pa
            import pyarrow.parquet as pq

            table = pa.table({n: [r[n] for r in data] for n in names})
            table = table.replace_schema_metadata({"written_by": SIGNATURE})
            pq.write_table(table, tmp)
        else:
            with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
                if fmt == "csv":
                    writer = csv.DictWriter(f, fieldnames=names, lineterminator="\n")
                    writer.writeheader()
                    writer.writerows(data)
                else:
                    json.dump(data, f, indent=1, allow_nan=False)
                    f.write("\n")
        usual_mode(tmp)  # 0644, not mkstemp's 0600
        check_owned_file(out)  # still missing or ours
        os.replace(tmp, out)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return len(data)
