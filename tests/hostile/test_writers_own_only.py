"""Every writer removes or replaces only what it can prove it wrote (bullet_search/ownership.py).

Each writer is pointed at three kinds of folder a user owns -- a home-like folder holding only
hidden entries, a git checkout, and a folder holding the run's own inputs -- and at files it
did not write. It must refuse with one line (exit 2 from the CLI, InputError from the API)
before any work, and every byte of the user's tree must be where it was.
"""

from __future__ import annotations

import hashlib
import json
import os
import sqlite3
from collections.abc import Callable
from pathlib import Path

import pytest

from bullet_search import ownership
from bullet_search.cli.main import main
from bullet_search.errors import InputError
from tests.hostile.helpers import TINY_RUN

GRID = ["--world", "world2", *TINY_RUN]
SWEEP = ["--worlds", "world2", "--strategies", "frontier", "--robots", "2", "--seeds", "1"]
SWEEP += ["--backend", "grid", "--steps", "3", "-q"]


def snapshot(root: Path) -> dict[str, str]:
    """Every entry under ``root``: a file's sha256, a link's target, 'dir' for a folder."""
    out: dict[str, str] = {}
    for folder, dirs, files in os.walk(root):
        for name in dirs + files:
            path = Path(folder) / name
            rel = str(path.relative_to(root))
            if path.is_symlink():
                out[rel] = "link:" + os.readlink(path)
            elif path.is_dir():
                out[rel] = "dir"
            else:
                out[rel] = hashlib.sha256(path.read_bytes()).hexdigest()
    return out


def home_like(root: Path) -> Path:
    home = root / "home"
    (home / ".ssh").mkdir(parents=True)
    (home / ".ssh" / "id_ed25519").write_text("secret")
    (home / ".bashrc").write_text("export PS1='$ '")
    (home / ".cache").mkdir()
    return home


def git_checkout(root: Path) -> Path:
    repo = root / "repo"
    (repo / ".git" / "objects").mkdir(parents=True)
    (repo / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    return repo


def holding_inputs(root: Path) -> Path:
    """A folder whose hidden sub-folder holds the world file the run reads."""
    folder = root / "inputs"
    assert main(["worlds", "generate", "--seed", "2", "--out", str(root / "w.yaml")]) == 0
    (folder / ".worlds").mkdir(parents=True)
    os.replace(root / "w.yaml", folder / ".worlds" / "w.yaml")
    return folder


OWNED = [home_like, git_checkout, holding_inputs]


@pytest.fixture
def user_tree(
    tmp_path: Path, tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch
) -> Path:
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    # a scratch HOME outside the tree compared (matplotlib caches its fonts there)
    monkeypatch.setenv("HOME", str(tmp_path_factory.mktemp("scratch-home")))
    return tmp_path


def refused(capsys: pytest.CaptureFixture[str], argv: list[str], root: Path) -> str:
    before = snapshot(root)
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert snapshot(root) == before
    return err


@pytest.fixture(scope="module")
def a_store(tmp_path_factory: pytest.TempPathFactory) -> Path:
    db = tmp_path_factory.mktemp("store") / "runs.db"
    assert main(["sweep", "--db", str(db), *SWEEP]) == 0
    return db


@pytest.fixture(scope="module")
def a_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("run") / "r"
    assert main(["run", *GRID, "--out", str(out)]) == 0
    return out


@pytest.mark.parametrize("make", OWNED)
def test_run_out_refuses_user_folders(capsys, user_tree, make):
    target = make(user_tree)
    world = ["--world", str(target / ".worlds" / "w.yaml")] if make is holding_inputs else []
    err = refused(capsys, ["run", *GRID, *world, "--out", str(target)], user_tree)
    assert "did not write" in err or "input" in err


@pytest.mark.parametrize("make", OWNED)
def test_save_run_refuses_user_folders(user_tree, make):
    from bullet_search import RunConfig, run, save_run

    target = make(user_tree)
    result = run(RunConfig(world="world2", backend="grid", robots=2, steps=3))
    before = snapshot(user_tree)
    with pytest.raises(InputError, match="did not write"):
        save_run(result, target, plots=False)
    assert snapshot(user_tree) == before


@pytest.mark.parametrize("make", OWNED)
def test_report_and_compare_out_refuse_user_folders(capsys, user_tree, make, a_store):
    target = make(user_tree)
    refused(capsys, ["report", "--db", str(a_store), "--out", str(target), "-q"], user_tree)
    argv = ["compare", "--db", str(a_store), *SWEEP[:-1], "--out", str(target)]
    argv.remove("--backend")
    argv.remove("grid")
    refused(capsys, argv, user_tree)


@pytest.mark.parametrize("make", OWNED)
def test_env_write_run_folder_refuses_user_folders(user_tree, make):
    pytest.importorskip("pettingzoo", reason="the env needs the [env] extra")
    from bullet_search.env import parallel_env

    target = make(user_tree)
    env = parallel_env(world="world2", robots=2, backend="grid", steps=3)
    env.reset(seed=0)
    while env.agents:
        env.step({a: env.action_space(a).sample() for a in env.agents})
    before = snapshot(user_tree)
    with pytest.raises(InputError, match="did not write"):
        env.write_run_folder(target, plots=False)
    assert snapshot(user_tree) == before


SINGLE_FILE_WRITERS: list[tuple[str, Callable[[Path, Path], list[str]]]] = [
    (
        "worlds show",
        lambda f, run: ["worlds", "show", "world2", "--out", str(f.with_suffix(".png"))],
    ),
    (
        "worlds generate",
        lambda f, run: ["worlds", "generate", "--seed", "1", "--out", str(f.with_suffix(".yaml"))],
    ),
    ("render", lambda f, run: ["render", str(run), "--out", str(f.with_suffix(".mp4")), "-q"]),
    ("render gif", lambda f, run: ["render", str(run), "--out", str(f.with_suffix(".gif")), "-q"]),
    ("run --video", lambda f, run: ["run", *GRID, "--video", str(f.with_suffix(".webm"))]),
]


@pytest.mark.parametrize("name,argv", SINGLE_FILE_WRITERS, ids=[w[0] for w in SINGLE_FILE_WRITERS])
def test_single_file_writers_replace_only_their_own_files(capsys, user_tree, a_run, name, argv):
    home = home_like(user_tree)
    mine = home / "thesis"
    target = Path(argv(mine, a_run)[-1 if argv(mine, a_run)[-1] != "-q" else -2])
    target.write_text("the user's own file")
    err = refused(capsys, argv(mine, a_run), user_tree)
    assert "did not write" in err
    link = home / "link"
    link_target = Path(argv(link, a_run)[-1 if argv(link, a_run)[-1] != "-q" else -2])
    link_target.symlink_to(home / ".bashrc")
    assert "symbolic link" in refused(capsys, argv(link, a_run), user_tree)
    # what it wrote itself it replaces: twice into a fresh name
    fresh = user_tree / "fresh"
    fresh.mkdir()
    assert main(argv(fresh / "out", a_run)) == 0
    assert main(argv(fresh / "out", a_run)) == 0, capsys.readouterr().err
    written = [p for p in fresh.iterdir()]
    assert len(written) == 1 and ownership.carries_signature(written[0])


def test_sweep_db_is_never_a_user_file(capsys, user_tree):
    home = home_like(user_tree)
    (home / "notes.db").write_text("my notes")
    refused(capsys, ["sweep", "--db", str(home / "notes.db"), *SWEEP], user_tree)
    conn = sqlite3.connect(home / "other.sqlite")
    conn.execute("CREATE TABLE mine (x)")
    conn.commit()
    conn.close()
    refused(capsys, ["sweep", "--db", str(home / "other.sqlite"), *SWEEP], user_tree)
    refused(capsys, ["sweep", "--db", str(home / ".ssh"), *SWEEP], user_tree)


def test_a_run_folder_of_ours_is_replaced_by_name(capsys, user_tree):
    out = user_tree / "r"
    assert main(["run", *GRID, "--out", str(out)]) == 0
    marker = json.loads((out / ownership.MARKER).read_text())
    assert marker["kind"] == "run"
    assert set(marker["files"]) == {"config.json", "explored.npz", "result.json", "series.csv"}
    assert main(["run", *GRID, "--seed", "1", "--out", str(out)]) == 0  # ours: replaced
    assert json.loads((out / "config.json").read_text())["seed"] == 1
    assert sorted(p.name for p in user_tree.iterdir()) == ["r", "work"]  # no temporaries left


DAMAGE = {
    "a file added": lambda out: (out / "notes.txt").write_text("mine"),
    "a hidden folder added": lambda out: (out / ".git").mkdir(),
    "a known name, unlisted": lambda out: (out / "coverage.png").write_bytes(b"my own plot"),
    "a listed file edited": lambda out: (out / "series.csv").write_text("edited"),
    "a listed file made a link": lambda out: (
        (out / "series.csv").unlink(),
        (out / "series.csv").symlink_to(out / "config.json"),
    ),
    "the marker removed": lambda out: (out / ownership.MARKER).unlink(),
}


@pytest.mark.parametrize("damage", DAMAGE.values(), ids=DAMAGE.keys())
def test_a_run_folder_changed_since_is_not_replaced(capsys, user_tree, damage):
    out = user_tree / "r"
    assert main(["run", *GRID, "--out", str(out)]) == 0
    damage(out)
    refused(capsys, ["run", *GRID, "--out", str(out)], user_tree)


def test_stale_temporaries_of_a_dead_process_are_removed_and_nothing_else(user_tree):
    parent = user_tree / "p"
    parent.mkdir()
    dead = 2**22 + 12345  # above Linux's default pid_max
    stale_dir = parent / f".r.tmp-{dead}-0123abcd"
    stale_dir.mkdir()
    (stale_dir / "config.json").write_text("{}")
    (stale_dir / "series.csv").write_text("step")
    stale_video = parent / f".v.mp4.partial-{dead}-89abcdef.mp4"
    stale_video.write_bytes(b"partial")
    alive = parent / f".r.tmp-{os.getpid()}-00000000"
    alive.mkdir()
    foreign = parent / f".r.tmp-{dead}-fedcba98"
    foreign.mkdir()
    (foreign / "thesis.tex").write_text("not ours")
    lookalike = parent / ".r.old-notapid"
    lookalike.write_text("user")
    removed = ownership.remove_stale_temporaries(parent, "r", {"config.json", "series.csv"})
    assert removed == [stale_dir.name]
    assert ownership.remove_stale_temporaries(parent, "v.mp4") == [stale_video.name]
    assert alive.is_dir() and (foreign / "thesis.tex").read_text() == "not ours"
    assert lookalike.read_text() == "user"


def test_remove_owned_folder_leaves_what_is_not_proven(tmp_path):
    folder = tmp_path / "f"
    folder.mkdir()
    (folder / "a.txt").write_text("a")
    (folder / "b.txt").write_text("b")
    ownership.write_marker(folder, "run", ["a.txt", "b.txt"])
    (folder / "b.txt").write_text("changed")
    (folder / "c.txt").write_text("added")
    assert ownership.remove_owned_folder(folder) is False
    assert sorted(p.name for p in folder.iterdir()) == ["b.txt", "c.txt"]


@pytest.mark.parametrize(
    "marker",
    [
        "not json",
        json.dumps({"written_by": "someone", "kind": "run", "files": {}}),
        json.dumps({"written_by": "bullet-search", "kind": "run", "files": {"../x": {}}}),
        json.dumps({"written_by": "bullet-search", "kind": "run", "files": {"a": {"size": "1"}}}),
        json.dumps({"written_by": "bullet-search", "files": {}}),
    ],
)
def test_a_forged_or_broken_marker_proves_nothing(tmp_path, marker):
    folder = tmp_path / "f"
    folder.mkdir()
    (folder / "config.json").write_text("{}")
    (folder / ownership.MARKER).write_text(marker)
    assert ownership.read_marker(folder) is None
    with pytest.raises(InputError, match="did not write"):
        ownership.check_owned_folder(folder, "run")


def test_signatures_are_read_from_the_files_own_format(tmp_path, a_run):
    png = a_run / "coverage.png"
    assert ownership.carries_signature(png) is False or (a_run / ownership.MARKER).exists()
    plain = tmp_path / "x.png"
    plain.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\x00" * 40)
    assert not ownership.carries_signature(plain)
    gif = tmp_path / "x.gif"
    gif.write_bytes(b"GIF89a" + bytes([2, 0, 2, 0, 0x80, 0, 0]) + b"\x00" * 6 + b";")
    assert not ownership.carries_signature(gif)
    ownership.sign_gif(gif)
    assert ownership.carries_signature(gif)
    yaml_file = tmp_path / "w.yaml"
    yaml_file.write_text("name: w\n# written by bullet-search\n")
    assert not ownership.carries_signature(yaml_file)  # only in the leading comments
    yaml_file.write_text("# a header\n# written by bullet-search\nname: w\n")
    assert ownership.carries_signature(yaml_file)


@pytest.mark.parametrize("suffix", [".csv", ".json"])
def test_export_never_replaces_a_file_it_cannot_prove_it_wrote(capsys, user_tree, a_store, suffix):
    home = home_like(user_tree)
    mine = home / f"runs{suffix}"
    mine.write_text("the user's own table")
    err = refused(capsys, ["export", "--db", str(a_store), "--out", str(mine)], user_tree)
    assert "carries no mark" in err
    fresh = user_tree / f"fresh{suffix}"
    assert main(["export", "--db", str(a_store), "--out", str(fresh), "-q"]) == 0
    assert "carries no mark" in refused(
        capsys, ["export", "--db", str(a_store), "--out", str(fresh)], user_tree
    )
