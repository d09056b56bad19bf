"""Declared, typed strategy parameters: one validation for the CLI, config files and the API."""

from __future__ import annotations

import math
from dataclasses import FrozenInstanceError, dataclass

import pytest

from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.simulation.run import run
from bullet_search.strategies.ars import ARSParams
from bullet_search.strategies.frontier import FrontierParams
from bullet_search.strategies.params import (
    StrategyParams,
    describe_params,
    param,
    parse_params,
)
from bullet_search.strategies.prs import PRSParams
from bullet_search.strategies.registry import default_registry
from bullet_search.strategies.sos.sos_params import SOSParams


@dataclass(frozen=True)
class Demo(StrategyParams):
    count: int = param(3, ge=1)
    rate: float = param(0.5, gt=0, le=1)
    flag: bool = param(False)
    mode: str = param("a", choices=("a", "b"))
    width: float | None = param(None, gt=0)
    shapes: tuple[float, ...] = param((1.0,), ge=1)


def test_defaults_and_overrides_become_the_declared_types():
    p = parse_params(Demo, {"count": 7, "rate": 1, "shapes": [1, 2.5], "width": 2})
    assert p == Demo(count=7, rate=1.0, shapes=(1.0, 2.5), width=2.0)
    assert isinstance(p.rate, float) and isinstance(p.width, float)
    assert p.count == 7 and p.to_dict()["mode"] == "a" and len(p.to_dict()) == 6
    with pytest.raises(TypeError):  # read by attribute (the type checker sees it), not by key
        p["count"]  # type: ignore[index]
    assert parse_params(Demo, None) == Demo()
    with pytest.raises(FrozenInstanceError):
        p.count = 2  # type: ignore[misc]


@pytest.mark.parametrize(
    "key,value,needle",
    [
        ("count", "abc", "'count' must be an integer >= 1, got 'abc'"),
        ("count", math.nan, "'count' must be an integer >= 1, got nan"),
        ("count", [1, 2], "'count' must be an integer >= 1, got [1, 2]"),
        ("count", None, "got None"),
        ("count", 0, "got 0"),
        ("count", -5, "got -5"),
        ("count", True, "got True"),  # a bool is not a number
        ("count", 2.0, "got 2.0"),  # a float is not an integer
        ("rate", math.inf, "'rate' must be a number > 0 and <= 1, got inf"),
        ("rate", 0, "got 0"),
        ("rate", 1.5, "got 1.5"),
        ("rate", False, "got False"),
        ("flag", "maybe", "'flag' must be true or false, got 'maybe'"),
        ("flag", 1, "got 1"),  # an integer is not a bool
        ("mode", "c", "'mode' must be one of a, b, got 'c'"),
        ("width", 0, "'width' must be a number > 0 or null, got 0"),
        (
            "shapes",
            [],
            "'shapes' must be a non-empty list of at most 16 numbers, each >= 1, got []",
        ),
        ("shapes", [0.5], "got [0.5]"),
    ],
)
def test_wrong_type_or_range_names_the_expected_type(key, value, needle):
    with pytest.raises(InputError) as exc:
        parse_params(Demo, {key: value}, "demo")
    message = str(exc.value)
    assert needle in message and "\n" not in message


def test_unknown_key_suggests_and_lists_the_valid_keys():
    with pytest.raises(InputError) as exc:
        parse_params(Demo, {"cuont": 2}, "demo")
    message = str(exc.value)
    assert (
        "unknown strategy parameter 'cuont' (did you mean 'count'?) of strategy 'demo'" in message
    )
    assert message.endswith("valid keys: count, rate, flag, mode, width, shapes")


def test_not_a_mapping():
    with pytest.raises(InputError, match="must be a mapping, got list"):
        parse_params(Demo, [("count", 2)], "demo")  # type: ignore[arg-type]


def test_describe_lists_every_key_with_its_type_and_default():
    rows = describe_params(Demo)
    assert rows[0] == ("count", "an integer >= 1", 3)
    assert ("shapes", "a non-empty list of at most 16 numbers, each >= 1", [1.0]) in rows


def test_built_in_strategies_declare_their_parameters():
    registry = default_registry()
    declared = {name: registry.get(name).params_type for name in ("frontier", "ars", "prs", "sos")}
    assert declared == {
        "frontier": FrontierParams,
        "ars": ARSParams,  # Yamauchi's nearest frontier, re-planned on events
        "prs": PRSParams,
        "sos": SOSParams,
    }
    for cls in declared.values():  # every default passes its own declaration
        assert parse_params(cls, cls().to_dict()) == cls()
    assert PRSParams().serendipity is False and PRSParams().b_steps == 100
    assert SOSParams().aspects == (1.0, 2.0) and SOSParams().world_extent == "sensed"
    assert (ARSParams().selection, ARSParams().replan) == ("nearest", "events")
    assert (SOSParams().selection, SOSParams().replan) == ("gain", "periodic")  # roaming


@pytest.mark.parametrize(
    "strategy,params,needle",
    [
        ("frontier", {"replan_steps": "abc"}, "'replan_steps' must be an integer >= 1"),
        ("frontier", {"block_cells": 0}, "'block_cells' must be an integer >= 1 and <= 64, got 0"),
        ("prs", {"serendipity": "maybe"}, "'serendipity' must be true or false"),
        ("prs", {"replan_steps": -5}, "got -5"),
        ("ars", {"near_m": math.nan}, "'near_m' must be a number > 0 and <= 1000, got nan"),
        ("sos", {"world_extent": "all"}, "'world_extent' must be one of sensed, map"),
        ("sos", {"seeds": True}, "'seeds' must be an integer >= 1 and <= 100000, got True"),
        ("sos", {"replan_stesp": 3}, "did you mean 'replan_steps'?"),
    ],
)
def test_the_api_rejects_before_any_work(strategy, params, needle, monkeypatch):
    """``run(RunConfig(...))`` checks the parameters before it loads a world or a backend."""
    from bullet_search.simulation import prepare as prepare_module

    def no_world(*args, **kwargs):
        raise AssertionError("the world was loaded before the parameters were checked")

    monkeypatch.setattr(prepare_module, "load_world", no_world)
    config = RunConfig(strategy=strategy, backend="grid", strategy_params=params)
    with pytest.raises(InputError, match=needle.replace("(", r"\(").replace(")", r"\)")):
        run(config)


def test_sos_margin_is_still_checked_against_the_sensing_range(tiny_world):
    config = RunConfig(strategy="sos", backend="grid", steps=1, strategy_params={"margin_cells": 5})
    with pytest.raises(InputError, match=r"margin_cells m = 5 must be >= 2r = 40 cells"):
        run(config, world=tiny_world)


def test_a_valid_override_reaches_the_strategy(tiny_world):
    from bullet_search.backends import make_backend
    from bullet_search.simulation.loop import Simulation

    config = RunConfig(
        strategy="prs",
        backend="grid",
        steps=2,
        strategy_params={"serendipity": True, "margin_rel": 1},
    )
    sim = Simulation(config, tiny_world, make_backend("grid"), default_registry())
    assert sim.strategy.params.serendipity is True
    assert sim.strategy.params.margin_rel == 1.0
    assert isinstance(sim.strategy.params.margin_rel, float)
    assert sim.strategy.params is sim.ctx.params  # parsed once, handed over in the context


def test_the_context_carries_the_parsed_parameters_bundle_defaults_first(tiny_world):
    from bullet_search.backends import make_backend
    from bullet_search.simulation.loop import Simulation

    config = RunConfig(
        strategy="sos-plus", backend="grid", steps=1, strategy_params={"travel": "bug"}
    )
    sim = Simulation(config, tiny_world, make_backend("grid"), default_registry())
    params = sim.ctx.params
    assert isinstance(params, SOSParams)
    assert (params.travel, params.reassign) == ("bug", "keep")  # given beats the bundle's
    assert sim.ctx.params_as(SOSParams) is params
    with pytest.raises(TypeError, match="are a SOSParams, not a PRSParams"):
        sim.ctx.params_as(PRSParams)


@pytest.mark.parametrize(
    "field,value",
    [
        ("robots", True),
        ("seed", False),
        ("meeting_steps", True),
        ("steps", True),
        ("lidar_beams", True),
        ("physics_substeps", True),
        ("k", True),
        ("dt_s", True),
        ("comm_range_cells", True),
    ],
)
def test_run_config_rejects_booleans_as_numbers(field, value):
    with pytest.raises(InputError, match=field.split("_")[0]):
        RunConfig(**{field: value})


def _numeric_fields(params_type):
    import dataclasses
    import typing

    hints = typing.get_type_hints(params_type)
    for f in dataclasses.fields(params_type):
        kind = hints[f.name]
        if kind in (bool, str) or f.metadata.get("choices"):
            continue
        yield f.name, kind, f.metadata


def test_every_built_in_number_has_an_upper_bound():
    """No parameter value may ask a run for unbounded time or memory (a 10^9-rotation sector
    balance hung PRS, a 100 km fresh-region window or gain window ran out of memory)."""
    registry = default_registry()
    checked = 0
    for name in registry.names():
        params_type = registry.get(name).params_type
        assert params_type is not None, name
        for key, kind, meta in _numeric_fields(params_type):
            assert meta.get("le") is not None, f"{name}: {key} ({kind}) declares no upper bound"
            assert meta.get("ge") is not None or meta.get("gt") is not None, (name, key)
            checked += 1
    assert checked >= 80  # 8 frontier numbers in each of five strategies, PRS 8, SOS 20 twice


@pytest.mark.parametrize(
    "strategy,key,value",
    [
        ("prs", "balance_offsets", 10**9),
        ("ars", "gain_window_r", 1e5),
        ("sos", "fresh_range_m", 1e5),
        ("sos", "seeds", 10**8),
        ("sos", "bug_max_steps", 10**12),
        ("frontier", "block_cells", 10**6),
    ],
)
def test_values_that_hung_or_ran_out_of_memory_are_refused_before_any_work(strategy, key, value):
    with pytest.raises(InputError, match=f"'{key}' must be .* and <= "):
        run(
            RunConfig(
                world="world2",
                strategy=strategy,
                backend="grid",
                steps=2,
                strategy_params={key: value},
            )
        )


def test_lists_hold_at_most_max_items():
    from bullet_search.strategies.params import MAX_ITEMS

    assert parse_params(Demo, {"shapes": [1.0] * MAX_ITEMS}).shapes == (1.0,) * MAX_ITEMS
    with pytest.raises(InputError, match=f"at most {MAX_ITEMS} numbers"):
        parse_params(Demo, {"shapes": [1.0] * (MAX_ITEMS + 1)})
