"""``bullet-search worlds list|show|generate`` through the real entry point."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest

from bullet_search.cli.main import main
from bullet_search.world import load_world
from bullet_search.world.figure import draw_world_png

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
HERE = Path(__file__).resolve().parent


def test_worlds_list(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")  # one line per world
    assert main(["worlds", "list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == ["open", "world1", "world2", "world3"]
    world2 = load_world("world2")
    assert f"{len(world2.boxes)} boxes" in lines[2]
    assert "start area at (12, 1.5) m" in lines[2]


def test_worlds_list_fits_a_narrow_terminal_and_takes_formats(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "60")
    assert main(["worlds", "list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert max(map(len, lines)) <= 60 and len(lines) > 4  # wrapped, not cut
    assert [ln.split()[0] for ln in lines if not ln.startswith(" ")] == [
        "open",
        "world1",
        "world2",
        "world3",
    ]
    assert "0 boxes  0 cylinders  0 walls" in lines[0]
    assert main(["worlds", "list", "--format", "json"]) == 0
    rows = json.loads(capsys.readouterr().out)["worlds"]
    world2 = load_world("world2")
    assert [r["world"] for r in rows] == ["open", "world1", "world2", "world3"]
    assert rows[2]["boxes"] == len(world2.boxes) and rows[2]["width m"] == world2.width_m
    assert main(["worlds", "list", "--format", "csv"]) == 0
    csv_lines = capsys.readouterr().out.splitlines()
    assert csv_lines[0].startswith("world,width m,height m,boxes,cylinders,walls")
    assert len(csv_lines) == 5


def test_worlds_show_and_generate_write_0644_files_and_print_the_path_with_q(tmp_path, capsys):
    old = os.umask(0o022)
    try:
        png, yaml_file = tmp_path / "w.png", tmp_path / "g.yaml"
        assert main(["worlds", "show", "world1", "--out", str(png), "--dpi", "20", "-q"]) == 0
        assert main(["worlds", "generate", "--seed", "3", "--out", str(yaml_file), "-q"]) == 0
    finally:
        os.umask(old)
    assert capsys.readouterr().out.splitlines() == [str(png), str(yaml_file)]
    for path in (png, yaml_file):
        assert stat.S_IMODE(path.stat().st_mode) == 0o644, path


def test_worlds_show_writes_a_png(tmp_path, capsys):
    out = tmp_path / "w2.png"
    assert main(["worlds", "show", "world2", "--out", str(out), "--dpi", "30"]) == 0
    assert out.read_bytes()[:8] == PNG_MAGIC
    assert f"wrote {out}" in capsys.readouterr().out


def test_worlds_show_accepts_a_path(tmp_path):
    out = tmp_path / "min.png"
    source = str(HERE / "minimal_valid.yaml")
    assert main(["worlds", "show", source, "--out", str(out), "--dpi", "30"]) == 0
    assert out.stat().st_size > 1000


def test_draw_is_to_scale(tmp_path):
    import matplotlib.image

    path = draw_world_png(load_world("world1"), tmp_path / "w.png", dpi=40)
    image = matplotlib.image.imread(path)
    assert image.shape[0] > image.shape[1]  # 30 m tall, 24 m wide


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["worlds", "show", "wrold2", "--out", "{tmp}/a.png"], "did you mean 'world2'?"),
        (["worlds", "show", "world2", "--out", "{tmp}/no/a.png"], "does not exist"),
        (["worlds", "show", "world2", "--out", "{tmp}/a.jpg"], "must end with .png"),
        (["worlds", "show", "world2", "--out", "{tmp}"], "must end with .png"),
        (
            ["worlds", "show", str(HERE / "broken" / "box_outside.yaml"), "--out", "{tmp}/a.png"],
            "boxes[1]: lies outside",
        ),
        (["worlds", "generate", "--seed", "1", "--out", "{tmp}/no/w.yaml"], "does not exist"),
        (["worlds", "generate", "--seed", "1", "--out", "{tmp}/w.txt"], "must end with .yaml"),
        (
            ["worlds", "generate", "--seed", "1", "--name", "a b", "--out", "{tmp}/w.yaml"],
            "name: 'a b'",
        ),
    ],
)
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, argv, message):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("bullet-search: error: ")
    assert message in err and err.count("\n") == 1
    assert not any(p.suffix in (".png", ".yaml") for p in tmp_path.rglob("*"))


@pytest.fixture
def unwritable_folder(tmp_path):
    """A folder nobody may create files in: read-only, or /proc when running as root."""
    if os.geteuid() == 0:
        yield Path("/proc")
        return
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    yield locked
    locked.chmod(0o700)


def test_unwritable_out_folder(unwritable_folder, capsys):
    code = main(["worlds", "generate", "--seed", "2", "--out", str(unwritable_folder / "w.yaml")])
    assert code == 2
    assert "cannot write there" in capsys.readouterr().err
    code = main(["worlds", "show", "world1", "--out", str(unwritable_folder / "w.png")])
    assert code == 2
    assert "cannot write there" in capsys.readouterr().err


def test_worlds_generate_writes_a_loadable_world(tmp_path, capsys):
    out = tmp_path / "gen.yaml"
    assert main(["worlds", "generate", "--seed", "5", "--out", str(out), "--name", "g5"]) == 0
    world = load_world(out)
    assert world.name == "g5" and len(world.cylinders) >= 1
    assert out.read_text().startswith("# g5: generated by `bullet-search worlds generate --seed 5`")
    assert "wrote" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv",
    [
        ["worlds", "generate", "--seed", "-1", "--out", "x.yaml"],
        ["worlds", "generate", "--seed", "abc", "--out", "x.yaml"],
        ["worlds", "show", "world2"],
        ["worlds"],
    ],
)
def test_argparse_errors_exit_2(argv, capsys):
    with pytest.raises(SystemExit) as caught:
        main(argv)
    assert caught.value.code == 2


def test_every_option_has_help(capsys):
    for argv in (["worlds", "show", "--help"], ["worlds", "generate", "--help"]):
        with pytest.raises(SystemExit):
            main(argv)
        out = capsys.readouterr().out
        assert "--out" in out
    assert "--seed" in out and "--name" in out and "same seed, same world" in out


def test_worlds_generate_size_and_density(tmp_path, capsys):
    out = tmp_path / "big.yaml"
    argv = ["worlds", "generate", "--seed", "3", "--size", "36x40", "--density", "0.1"]
    assert main([*argv, "--out", str(out)]) == 0
    world = load_world(str(out))
    assert (world.width_m, world.height_m) == (36.0, 40.0)
    assert "--size 36x40 --density 0.1" in out.read_text().splitlines()[0]
    assert main(["worlds", "generate", "--seed", "3", "--size", "3x40", "--out", str(out)]) == 2
    assert "--size 3x40" in capsys.readouterr().err
