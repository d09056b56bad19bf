"""Property tests for what is read back: a run folder's JSON (``render``) and a sweep
database's JSON columns (``report``), each value replaced by generated JSON-like values. The
only outcomes are a drawn replay or a report's data, or the project's one-line InputError.

Case counts (CI profile; x25 with ``BULLET_SEARCH_FUZZ=nightly``) are in each ``@fuzz(...)``.
"""

from __future__ import annotations

import json
import shutil
import sqlite3
import tempfile
from pathlib import Path

import pytest
from hypothesis import event, given
from hypothesis import strategies as st

from bullet_search.cli.main import main
from bullet_search.errors import InputError
from bullet_search.experiments.loss_tables import loss_groups
from bullet_search.experiments.store import Store
from bullet_search.experiments.store_check import check_store_rows
from bullet_search.experiments.summary import group_stats, representative_runs
from bullet_search.render.replay import load_saved_run, replay_states
from tests.hostile.fuzzing import CLI_WORDS, fuzz, plain_values
from tests.hostile.helpers import TINY_RUN

RESULT_KEYS = (
    "world",
    "backend",
    "strategy",
    "n_robots",
    "seed",
    "steps_run",
    "area_max_cells",
    "free_cells",
    "meetings",
    "strategy_outputs",
    "robots",
    "team",
)
CONFIG_KEYS = ("world", "strategy", "robots", "seed", "backend", "dt_s", "sensing_range_cells")
MARK_KEYS = (
    "owner",
    "lower_left_m",
    "x_m",
    "y_m",
    "width_m",
    "height_m",
    "step",
    "assigned_step",
    "apex_m",
    "start_rad",
    "end_rad",
    "point_m",
    "position_m",
)
MARKS = st.lists(
    st.dictionaries(st.sampled_from(MARK_KEYS), plain_values(4), max_size=6), max_size=4
)
"""Overlay entries (regions, sectors, rendezvous, meetings) with generated fields."""


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "run"
    assert main(["run", *TINY_RUN, "--strategy", "sos", "--steps", "20", "--out", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def store_file(tmp_path_factory):
    db = tmp_path_factory.mktemp("store") / "s.db"
    sweep = ["sweep", "--strategies", "sos", "--seeds", "1", "--steps", "12", "--quiet"]
    assert main([*sweep, "--db", str(db)]) == 0
    return db


def _edit(path: Path, key: str | None, value: object) -> None:
    data = json.loads(path.read_text())
    if key is None:
        data = value
    elif isinstance(data, dict):
        data[key] = value
    path.write_text(json.dumps(data))


def _replays_or_refuses(folder: Path) -> None:
    """The folder's replay is drawn to its last frame, or refused in one line naming it."""
    try:
        run = load_saved_run(folder)
    except InputError as exc:
        event("refused")
        assert "\n" not in str(exc) and str(folder) in str(exc)
        return
    event("replayed")
    frames = list(replay_states(run, stride=run.steps_total))  # first and last frame
    assert frames[-1].step == run.steps_total


@fuzz(120)
@given(
    st.sampled_from(["result.json", "config.json"]),
    st.one_of(st.none(), st.sampled_from(RESULT_KEYS + CONFIG_KEYS)),
    plain_values(),
)
def test_a_run_folders_json_replays_or_fails_in_one_line(run_folder, name, key, value):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "run"
        shutil.copytree(run_folder, folder)
        _edit(folder / name, key, value)
        _replays_or_refuses(folder)


@fuzz(120)
@given(st.sampled_from(["regions", "margins", "sectors", "rendezvous", "meetings"]), MARKS)
def test_overlay_entries_of_any_shape_are_drawn_or_skipped(run_folder, kind, marks):
    """Overlays are decoration: whatever their entries hold, the replay's frames are drawn."""
    from bullet_search.render.panel import MapPanel

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "run"
        shutil.copytree(run_folder, folder)
        data = json.loads((folder / "result.json").read_text())
        if kind == "meetings":
            data["meetings"] = marks
        else:
            data["strategy_outputs"][kind] = marks
        (folder / "result.json").write_text(json.dumps(data))
        try:
            json.dumps(data, allow_nan=False)
        except ValueError:  # NaN or Infinity: not JSON, never written by a run, one line
            with pytest.raises(InputError, match="is not a finite number"):
                load_saved_run(folder)
            return
        run = load_saved_run(folder)
        panel = MapPanel(run.obstacles, run.cell_m, 120, run.n_robots)
        for state in replay_states(run, stride=run.steps_total):
            assert panel.draw(state).shape[2] == 3
        event(f"{len(run.overlays().kinds())} overlay kinds drawn")


@fuzz(120)
@given(
    st.integers(0, 10_000),
    st.integers(0, 9),
    st.one_of(CLI_WORDS, st.sampled_from(["<delete>", "<duplicate>", "<append>"])),
)
def test_a_run_folders_series_replays_or_fails_in_one_line(run_folder, row, column, word):
    """One cell of series.csv replaced (or a row deleted, duplicated, appended): the replay is
    drawn only from a complete, finite series; anything else is one line."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "run"
        shutil.copytree(run_folder, folder)
        lines = (folder / "series.csv").read_text().splitlines()
        k = row % len(lines)
        if word == "<delete>":
            del lines[k]
        elif word == "<duplicate>":
            lines.insert(k, lines[k])
        elif word == "<append>":
            lines.append(lines[k])
        else:
            cells = lines[k].split(",")
            cells[column % len(cells)] = word
            lines[k] = ",".join(cells)
        (folder / "series.csv").write_text("\n".join(lines) + "\n")
        _replays_or_refuses(folder)


@fuzz(80)
@given(
    st.sampled_from(["result_json", "config_json", "losses_json"]),
    st.one_of(st.none(), st.sampled_from(RESULT_KEYS + CONFIG_KEYS + ("own", "covered"))),
    plain_values(),
)
def test_a_stores_json_columns_report_or_fail_in_one_line(store_file, column, key, value):
    with tempfile.TemporaryDirectory() as tmp:
        db = Path(tmp) / "s.db"
        shutil.copy(store_file, db)
        table = "robots" if column == "losses_json" else "runs"
        conn = sqlite3.connect(db)
        for rowid, text in conn.execute(f"SELECT rowid, {column} FROM {table}").fetchall():
            data = json.loads(text)
            if key is None or not isinstance(data, dict):
                data = value
            else:
                data[key] = value
            conn.execute(
                f"UPDATE {table} SET {column} = ? WHERE rowid = ?", (json.dumps(data), rowid)
            )
        conn.commit()
        conn.close()
        with Store.open(db, readonly=True) as store:
            try:
                check_store_rows(store)
                reps = representative_runs(store)
                for h in reps.values():
                    store.load_result(h)
            except InputError as exc:
                event("refused")
                assert "\n" not in str(exc) and "is damaged" in str(exc)
                return
            event("read")
            assert group_stats(store) and loss_groups(store)
