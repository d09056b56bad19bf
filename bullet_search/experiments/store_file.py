"""Opening a sweep store's SQLite file safely (``experiments/store.py`` has the tables).

A file is opened only when it is a bullet-search sweep store: the SQLite header, the
``application_id`` (0x42535357, "BSSW"), the ``meta`` magic and the schema version are checked
without writing; a foreign, damaged or unreadable file, an unwritable place or a read-only file
system is one ``InputError`` line, and nothing is written. Opening for writing probes the lock
first (``probe_write``), so a sweep fails before its first run, not after it.
"""

from __future__ import annotations

import contextlib
import os
import sqlite3
from datetime import UTC, datetime
from pathlib import Path

from bullet_search.errors import InputError

APPLICATION_ID = 0x42535357  # "BSSW": bullet-search sweep
MAGIC = "bullet-search-sweep-store"
SCHEMA_VERSION = 2  # 2: robots.explored_pct, robots.losses_json (docs/metrics.md)
BUSY_TIMEOUT_S = 30.0
LOCK_PROBE_S = 5.0
"""How long opening for writing waits for another process's lock before giving up."""

SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE runs (
    hash TEXT PRIMARY KEY,
    config_json TEXT NOT NULL,
    world TEXT NOT NULL,
    strategy TEXT NOT NULL,
    n_robots INTEGER NOT NULL,
    seed INTEGER NOT NULL,
    backend TEXT NOT NULL,
    k REAL NOT NULL,
    variant TEXT NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('ok', 'failed')),
    error TEXT,
    tau INTEGER,
    area_max_cells INTEGER,
    free_cells INTEGER,
    steps_run INTEGER,
    coverage_mean_pct REAL,
    coverage_std_pct REAL,
    interrupted_mean_pct REAL,
    union_cells INTEGER,
    union_pct_of_free REAL,
    distance_total_m REAL,
    result_json TEXT,
    series BLOB,
    explored BLOB,
    timing_json TEXT,
    versions_json TEXT,
    started_at TEXT,
    finished_at TEXT,
    wall_s REAL,
    cpu_s REAL,
    host TEXT,
    pid INTEGER,
    attempts INTEGER NOT NULL DEFAULT 1
);
CREATE INDEX runs_cell ON runs (world, strategy, n_robots, backend, variant);
CREATE TABLE robots (
    hash TEXT NOT NULL REFERENCES runs (hash) ON DELETE CASCADE,
    robot_id INTEGER NOT NULL,
    coverage_pct REAL NOT NULL,
    coverage_cells INTEGER NOT NULL,
    sensed_pct REAL NOT NULL,
    sensed_cells INTEGER NOT NULL,
    interrupted_pct REAL NOT NULL,
    interrupted_steps INTEGER NOT NULL,
    distance_m REAL NOT NULL,
    interrupted_breakdown_json TEXT,
    explored_pct REAL,
    losses_json TEXT,
    PRIMARY KEY (hash, robot_id)
);
"""


def describe(path: Path) -> str:
    return f"--db {path}"


def check_path(path: Path) -> bool:
    """Validate ``path`` without writing: True if it is a store, False if it is to be made.

    Raises InputError for a foreign, corrupt or unreadable file, or an unwritable place.
    """
    if not str(path).strip():
        raise InputError("--db is empty: give a database file")
    path = Path(path)
    if path.exists() and not path.is_file():
        raise InputError(f"{describe(path)}: not a file")
    if path.exists() and path.stat().st_size > 0:
        validate_file(path)
        return True
    parent = path.parent if str(path.parent) else Path(".")
    probe = parent
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if not probe.is_dir() or not writable(probe):
        raise InputError(f"{describe(path)}: cannot create the database there")
    if read_only_fs(probe):
        raise InputError(f"{describe(path)}: {probe} is on a read-only file system")
    return False


def open_connection(path: Path, readonly: bool = False) -> sqlite3.Connection:
    """A connection to the store at ``path`` (made there unless ``readonly``); refuse anything
    that is not one (``Store.open`` wraps it)."""
    path = Path(path)
    if readonly:
        if not path.is_file():
            raise InputError(f"{describe(path)}: no such database (run `bullet-search sweep`)")
        if path.stat().st_size == 0:
            raise InputError(f"{describe(path)}: empty file, not a sweep database")
    exists = check_path(path)
    if exists and not readonly and read_only_fs(path.parent):
        raise InputError(f"{describe(path)}: the database is on a read-only file system")
    if not exists:
        path.parent.mkdir(parents=True, exist_ok=True)
    conn = connect(path, readonly=readonly)
    try:
        if exists:
            validate(conn, path, thorough=False)  # check() ran the integrity check
        else:
            create(conn)
        if not readonly:
            conn.execute("PRAGMA journal_mode = WAL")
            conn.execute("PRAGMA synchronous = FULL")
            probe_write(conn, path)
        conn.execute("PRAGMA foreign_keys = ON")
    except sqlite3.Error as exc:
        conn.close()
        raise InputError(f"{describe(path)}: {sqlite_problem(exc)}") from None
    except BaseException:
        conn.close()
        raise
    return conn


def probe_write(conn: sqlite3.Connection, path: Path) -> None:
    """Fail now, before any run, if the store cannot be written (read-only, locked)."""
    conn.execute(f"PRAGMA busy_timeout = {int(LOCK_PROBE_S * 1000)}")
    try:
        conn.execute("BEGIN IMMEDIATE")
        try:
            conn.execute("UPDATE meta SET value = value WHERE key = 'magic'")
        finally:
            conn.execute("ROLLBACK")
    except sqlite3.Error as exc:
        raise InputError(f"{describe(path)}: {sqlite_problem(exc)}") from None
    conn.execute(f"PRAGMA busy_timeout = {int(BUSY_TIMEOUT_S * 1000)}")


def validate_file(path: Path) -> None:
    """Read the SQLite header (no connection, nothing written), then check the content."""
    try:
        with path.open("rb") as fh:
            header = fh.read(100)
    except OSError as exc:
        raise InputError(f"{describe(path)}: cannot read ({exc.strerror or exc})") from None
    if len(header) < 100 or not header.startswith(b"SQLite format 3\x00"):
        raise InputError(f"{describe(path)}: not an SQLite database; refusing to touch it")
    app_id = int.from_bytes(header[68:72], "big")
    if app_id != APPLICATION_ID:
        raise InputError(
            f"{describe(path)}: not a bullet-search sweep database "
            f"(SQLite application id {app_id:#x}); refusing to touch it"
        )
    conn = connect(path, readonly=not writable(path))
    conn.execute(f"PRAGMA busy_timeout = {int(LOCK_PROBE_S * 1000)}")
    try:
        validate(conn, path)
    finally:
        conn.close()


def connect(path: Path, readonly: bool) -> sqlite3.Connection:
    mode = "ro" if readonly else "rwc"
    if readonly and read_only_fs(path.parent):
        mode += "&immutable=1"  # WAL needs a writable -shm file; nothing can change here
    try:
        conn = sqlite3.connect(
            f"{path.resolve().as_uri()}?mode={mode}",
            uri=True,
            timeout=BUSY_TIMEOUT_S,
            isolation_level=None,
        )
    except sqlite3.Error as exc:
        raise InputError(f"{describe(path)}: cannot open ({exc})") from None
    conn.execute(f"PRAGMA busy_timeout = {int(BUSY_TIMEOUT_S * 1000)}")
    return conn


def validate(conn: sqlite3.Connection, path: Path, thorough: bool = True) -> None:
    try:
        app_id = conn.execute("PRAGMA application_id").fetchone()[0]
        if app_id != APPLICATION_ID:
            raise InputError(
                f"{describe(path)}: not a bullet-search sweep database "
                f"(application id {app_id:#x}); refusing to touch it"
            )
        rows = conn.execute("PRAGMA quick_check(3)").fetchall() if thorough else [("ok",)]
        check = "; ".join(" ".join(str(r[0]).split()) for r in rows)
        if check != "ok":
            raise InputError(
                f"{describe(path)}: the database is damaged ({check[:200]}); "
                f"restore a copy or start a new --db"
            )
        meta = dict(conn.execute("SELECT key, value FROM meta").fetchall())
    except sqlite3.DatabaseError as exc:
        raise InputError(f"{describe(path)}: {sqlite_problem(exc)}") from None
    if meta.get("magic") != MAGIC:
        raise InputError(f"{describe(path)}: not a bullet-search sweep database")
    text = str(meta.get("schema_version", "0"))
    if not (text.isascii() and text.isdigit() and len(text) <= 6):
        raise InputError(f"{describe(path)}: its schema version {text!r:.20} is not a number")
    version = int(text)
    if version != SCHEMA_VERSION:
        raise InputError(
            f"{describe(path)}: schema version {version}, this bullet-search "
            f"reads version {SCHEMA_VERSION}"
        )
    missing = _missing_columns(conn)
    if missing:
        raise InputError(
            f"{describe(path)}: the database lacks {', '.join(missing[:4])} (dropped or "
            "altered); restore a copy or start a new --db"
        )


def _expected_columns() -> dict[str, list[str]]:
    """Each table's columns as SCHEMA makes them (built once in memory)."""
    memory = sqlite3.connect(":memory:")
    try:
        memory.executescript(SCHEMA)
        tables = [r[0] for r in memory.execute("SELECT name FROM sqlite_master WHERE type='table'")]
        return {t: [r[1] for r in memory.execute(f"PRAGMA table_info({t})")] for t in tables}
    finally:
        memory.close()


def _missing_columns(conn: sqlite3.Connection) -> list[str]:
    """The tables (``runs``) and columns (``runs.status``) of SCHEMA that ``conn`` lacks."""
    missing: list[str] = []
    for table, columns in _expected_columns().items():
        have = {r[1] for r in conn.execute(f"PRAGMA table_info({table})")}
        if not have:
            missing.append(f"the {table} table")
        else:
            missing += [f"{table}.{c}" for c in columns if c not in have]
    return missing


def create(conn: sqlite3.Connection) -> None:
    conn.execute("BEGIN IMMEDIATE")
    try:
        if conn.execute("PRAGMA application_id").fetchone()[0] == APPLICATION_ID:
            conn.execute("ROLLBACK")  # another process made it a moment ago
            return
        for statement in SCHEMA.strip().split(";"):
            if statement.strip():
                conn.execute(statement)
        conn.executemany(
            "INSERT INTO meta (key, value) VALUES (?, ?)",
            [
                ("magic", MAGIC),
                ("schema_version", str(SCHEMA_VERSION)),
                ("created_at", datetime.now(UTC).isoformat(timespec="seconds")),
            ],
        )
        conn.execute(f"PRAGMA application_id = {APPLICATION_ID}")
        conn.execute("COMMIT")
    except BaseException:
        if conn.in_transaction:  # SQLite may have rolled back itself: keep the real cause
            with contextlib.suppress(sqlite3.Error):
                conn.execute("ROLLBACK")
        raise


def sqlite_problem(exc: BaseException) -> str:
    """One line saying what SQLite refused, in the user's terms."""
    text = " ".join(str(exc).split())
    low = text.lower()
    if "locked" in low or "busy" in low:
        return (
            f"the database is locked by another process (waited {LOCK_PROBE_S:g} s); "
            f"retry when it is done"
        )
    if "readonly" in low or "read-only" in low or "read only" in low:
        return "the database is read-only here (file or folder permissions, or the file system)"
    if "malformed" in low or "not a database" in low or "corrupt" in low:
        return f"the database is damaged ({text})"
    return f"cannot use the database ({text})"


def read_only_fs(path: Path) -> bool:
    """True when ``path`` lies on a file system mounted read-only."""
    try:
        return bool(os.statvfs(path).f_flag & os.ST_RDONLY)
    except (OSError, AttributeError):
        return False


def writable(path: Path) -> bool:
    """A directory we can create files in, or a file we can write."""
    return os.access(path, os.W_OK | os.X_OK if path.is_dir() else os.W_OK)
