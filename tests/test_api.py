"""The public surface: the names ``bullet_search`` exports, the one registry per process, the
plug-in hooks, missing data files, and ``--help`` printing each default once."""

from __future__ import annotations

import argparse
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

import bullet_search
from bullet_search.cli.main import build_parser
from bullet_search.errors import InputError
from bullet_search.paths import asset
from bullet_search.strategies.base import Strategy
from bullet_search.strategies.registry import EXTRA_ENV, StrategyRegistry, default_registry

PUBLIC = {
    "run": "bullet_search.simulation.run",
    "RunConfig": "bullet_search.config",
    "Result": "bullet_search.simulation.result",
    "load_world": "bullet_search.world.loader",
    "Strategy": "bullet_search.strategies.base",
    "Agent": "bullet_search.strategies.base",
    "register_strategy": "bullet_search.strategies.registry",
}


def test_public_names_are_the_real_objects_with_docstrings() -> None:
    for name, module in PUBLIC.items():
        obj = getattr(bullet_search, name)
        assert obj.__module__ == module
        assert inspect.getdoc(obj), name
    for name in bullet_search.__all__:
        assert name == "__version__" or inspect.getdoc(getattr(bullet_search, name)), name
    assert set(PUBLIC) < set(bullet_search.__all__)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        bullet_search.nope  # noqa: B018
    assert (Path(bullet_search.__file__).parent / "py.typed").is_file()


def test_import_is_cheap() -> None:
    code = "import sys, bullet_search; print(sorted({'numpy', 'pybullet'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


class _Mine(Strategy):
    name = "api-test-mine"

    def make_agent(self, robot_id: int):  # pragma: no cover - never run
        raise NotImplementedError


def test_default_registry_is_one_per_process() -> None:
    assert default_registry() is default_registry()
    fresh = StrategyRegistry()
    fresh.register(_Mine)
    assert "api-test-mine" in fresh.names()
    assert "api-test-mine" not in StrategyRegistry().names()  # registries are independent
    with pytest.raises(TypeError, match="not a subclass"):
        fresh.register(object)  # type: ignore[arg-type]


def test_environment_strategies_count_while_the_variable_is_set(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    plugin = tmp_path / "plugin_file.py"
    plugin.write_text(
        "from bullet_search import Strategy\n"
        "class Env(Strategy):\n    name = 'api-test-env'\n"
        "    def make_agent(self, robot_id):\n        raise NotImplementedError\n"
        "class NoName(Strategy):\n    def make_agent(self, robot_id):\n        pass\n"
    )
    registry = StrategyRegistry()
    monkeypatch.setenv(EXTRA_ENV, f"{plugin}:Env")
    assert registry.get("api-test-env").__name__ == "Env"
    assert "api-test-env" in registry.names()
    monkeypatch.delenv(EXTRA_ENV)
    assert "api-test-env" not in registry.names()
    for spec, message in [
        (f"{plugin}:Missing", "cannot load"),
        (f"{plugin}:NoName", "is not a Strategy subclass with a `name`"),
        (f"{tmp_path / 'absent.py'}:X", "cannot load"),
        ("no_such_module_xyz:X", "cannot load"),
    ]:
        monkeypatch.setenv(EXTRA_ENV, spec)
        with pytest.raises(InputError, match=message):
            registry.names()


def test_entry_point_strategies_are_found(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """An installed package's ``bullet_search.strategies`` entry point (a dist-info on the path)."""
    (tmp_path / "ep_plugin_mod.py").write_text(
        "from bullet_search import Strategy\n"
        "class Ep(Strategy):\n    name = 'api-test-ep'\n"
        "    def make_agent(self, robot_id):\n        raise NotImplementedError\n"
    )
    info = tmp_path / "ep_plugin-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: ep-plugin\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(
        "[bullet_search.strategies]\napi-test-ep = ep_plugin_mod:Ep\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    registry = StrategyRegistry()
    assert "api-test-ep" in registry.names()
    assert registry.get("api-test-ep").__module__ == "ep_plugin_mod"


def test_missing_data_file_is_one_line(tmp_path: Path) -> None:
    with pytest.raises(InputError) as err:
        asset(tmp_path / "urdf" / "robot.urdf")
    text = str(err.value)
    assert "missing data file" in text and "urdf/ folder" in text and "\n" not in text


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    (action,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(action.choices)


def test_help_prints_each_default_once() -> None:
    for name, sub in _subparsers(build_parser()).items():
        formatter = sub._get_formatter()
        for action in sub._actions:
            if action.help in (None, argparse.SUPPRESS):
                continue
            text = formatter._expand_help(action)  # the text --help prints for the option
            assert text.count("default") <= 1, f"{name} {action.option_strings}: {text}"
    run_help = _subparsers(build_parser())["run"].format_help()
    assert "(default: 3)" in run_help and "(default: None)" not in run_help
