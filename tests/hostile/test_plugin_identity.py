"""A plug-in never takes a built-in's name by accident, nor its stored runs (issue: a plug-in
registered as ``sos`` stored its episode under the built-in's run hash, and a later sweep of
``sos`` served that row)."""

from __future__ import annotations

from pathlib import Path

import pytest

from bullet_search.cli.main import main
from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.experiments.codec import config_hash
from bullet_search.strategies.frontier import FrontierStrategy
from bullet_search.strategies.registry import EXTRA_ENV, StrategyRegistry, default_registry

PLUGIN = """
from bullet_search.strategies.frontier import FrontierStrategy


class FakeSOS(FrontierStrategy):
    name = "{name}"
    description = "a frontier robot calling itself {name}"
"""


class FakeSOS(FrontierStrategy):
    name = "sos"


class Other(FrontierStrategy):
    name = "other-plugin"


def test_registering_a_taken_name_is_refused_unless_replacing():
    registry = StrategyRegistry()
    with pytest.raises(InputError, match="'sos' is taken by bullet_search.strategies.sos"):
        registry.register(FakeSOS)
    assert registry.get("sos").__module__ == "bullet_search.strategies.sos.strategy"
    registry.register(Other)
    registry.register(Other)  # the same class again: fine

    class Another(FrontierStrategy):
        name = "other-plugin"

    with pytest.raises(InputError, match="taken by"):
        registry.register(Another)
    assert registry.register(FakeSOS, replace=True) is FakeSOS
    assert registry.get("sos") is FakeSOS


def test_a_plugin_file_named_like_a_builtin_is_refused(tmp_path, monkeypatch, capsys):
    plugin = tmp_path / "fake.py"
    plugin.write_text(PLUGIN.format(name="sos"))
    monkeypatch.setenv(EXTRA_ENV, f"{plugin}:FakeSOS")
    code = main(
        [
            "run",
            "--strategy",
            "sos",
            "--backend",
            "grid",
            "--steps",
            "3",
            "-q",
            "--no-plots",
            "--out",
            str(tmp_path / "o"),
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and "taken by bullet_search.strategies.sos" in err
    assert not (tmp_path / "o").exists()


def test_store_keys_carry_the_implementation_of_a_plugin(tmp_path, monkeypatch):
    config = RunConfig(world="world2", strategy="frontier", backend="grid", steps=3).to_dict()
    builtin_key = config_hash(config)
    assert builtin_key == config_hash(dict(config))  # the built-in's key: the config's alone
    plugin = tmp_path / "mine.py"
    plugin.write_text(PLUGIN.format(name="mine"))
    monkeypatch.setenv(EXTRA_ENV, f"{plugin}:FakeSOS")
    mine = {**config, "strategy": "mine"}
    first = config_hash(mine)
    ident = default_registry().implementation_id("mine")
    assert ident is not None and ident.startswith("bullet_search_plugin_mine:FakeSOS@sha256:")
    plugin.write_text(PLUGIN.format(name="mine") + "\n# edited\n")
    import sys

    sys.modules.pop("bullet_search_plugin_mine", None)
    default_registry()._from_env.clear()
    assert config_hash(mine) != first  # an edited plug-in file is another implementation


def test_a_replaced_builtin_gets_its_own_store_key(tmp_path):
    config = RunConfig(world="world2", strategy="sos", backend="grid", steps=3).to_dict()
    before = config_hash(config)
    registry = default_registry()
    original = registry.get("sos")
    registry.register(FakeSOS, replace=True)
    try:
        assert config_hash(config) != before
    finally:
        registry._classes.pop("sos")
    assert registry.get("sos") is original and config_hash(config) == before
    assert Path(tmp_path).is_dir()


@pytest.mark.parametrize("name", ["frontier", "ars", "prs", "sos", "sos-plus"])
def test_every_builtin_is_keyed_by_its_config_alone(name):
    """The project's own strategies carry no implementation in their store key, so a store
    from before a module moved still resumes (SOS is re-exported by its package: its key once
    carried ``strategies.sos.strategy:SOSStrategy`` because the spec strings differed)."""
    import hashlib

    from bullet_search.experiments.codec import canonical_config, canonical_json

    assert default_registry().implementation_id(name) is None
    config = RunConfig(world="world2", strategy=name, backend="grid", steps=3).to_dict()
    alone = hashlib.sha256(canonical_json(canonical_config(config)).encode("ascii")).hexdigest()
    assert config_hash(config) == alone
