"""`--gui` without a display: one line, exit 2, nothing simulated and no run folder made."""

from __future__ import annotations

import pytest

from bullet_search.cli.main import main
from bullet_search.config import RunConfig
from bullet_search.errors import InputError


def gui_run(capsys, tmp_path, world):
    code = main(
        ["run", "--gui", "--world", str(world), "--steps", "5", "--out", str(tmp_path / "out")]
    )
    return code, capsys.readouterr().err


def test_gui_without_display_exit_2(capsys, tmp_path, monkeypatch, tiny_world_file):
    monkeypatch.delenv("DISPLAY", raising=False)
    code, err = gui_run(capsys, tmp_path, tiny_world_file)
    assert code == 2
    assert err.strip() == (
        "bullet-search: error: --gui needs a display (DISPLAY is not set); run without --gui"
    )
    assert not (tmp_path / "out").exists()


def test_gui_with_unreachable_display_exit_2(capsys, tmp_path, monkeypatch, tiny_world_file):
    """PyBullet itself would end the process with status 1 and no visible message here."""
    monkeypatch.setenv("DISPLAY", ":4711")  # no X server listens there
    code, err = gui_run(capsys, tmp_path, tiny_world_file)
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and "cannot open display ':4711'" in err
    assert not (tmp_path / "out").exists()


def test_gui_on_the_grid_backend_is_refused(capsys, tmp_path, tiny_world_file):
    code = main(
        [
            "run",
            "--gui",
            "--backend",
            "grid",
            "--world",
            str(tiny_world_file),
            "--out",
            str(tmp_path / "out"),
        ]
    )
    assert code == 2 and "--gui needs the bullet backend" in capsys.readouterr().err


def test_run_function_with_gui_and_no_display_raises_input_error(monkeypatch, tiny_world):
    """The same check guards ``run(..., gui=True)`` (the physics client raises it)."""
    from bullet_search.simulation.run import run

    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(InputError, match="DISPLAY is not set"):
        run(RunConfig(world="tiny", steps=5), world=tiny_world, gui=True)
