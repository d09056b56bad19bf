"""The sweep's cross: seeds and list parsing, expansion, the paper preset, validation."""

from __future__ import annotations

import itertools

import pytest

from bullet_search.errors import InputError
from bullet_search.experiments.codec import config_hash
from bullet_search.experiments.plan import (
    Axes,
    Cross,
    build_plan,
    expand,
    paper_plan,
    parse_backends,
    parse_robots,
    parse_seeds,
    validate,
)


@pytest.mark.parametrize(
    "text,expected",
    [
        ("10", tuple(range(10))),
        ("1", (0,)),
        ("0-49", tuple(range(50))),
        ("5:10", (5, 6, 7, 8, 9)),
        ("0-0", (0,)),
        ("3,7,11", (3, 7, 11)),
        ("7, 3,3", (3, 7)),
        ("0-2,10:12", (0, 1, 2, 10, 11)),
    ],
)
def test_parse_seeds(text, expected):
    assert parse_seeds(text) == expected


@pytest.mark.parametrize(
    "text,needle",
    [
        ("0", "no seeds"),
        ("", "empty"),
        ("5-3", "empty range"),
        ("4:4", "empty range"),
        ("x", "expected an integer"),
        ("1,,2", "empty item"),
        ("-2", "negative"),
    ],
)
def test_parse_seeds_rejects(text, needle):
    with pytest.raises(InputError, match=needle):
        parse_seeds(text)


def test_parse_robots_and_backends():
    assert parse_robots("2-4") == (2, 3, 4)
    assert parse_robots("8,10,8") == (8, 10)
    with pytest.raises(InputError, match="at least 1 robot"):
        parse_robots("0")
    assert parse_backends("both") == ("grid", "bullet")
    assert parse_backends("bullet,grid") == ("bullet", "grid")
    with pytest.raises(InputError, match="did you mean 'grid'"):
        parse_backends("gird")


def test_cross_is_the_full_product_without_duplicates():
    cross = Cross(
        ("world1", "world2"), ("frontier", "ars"), (2, 3), (0, 1, 2), ("grid",), {"k": 0.1}
    )
    configs = cross.configs()
    got = {(c.world, c.strategy, c.robots, c.seed, c.backend, c.k) for c in configs}
    want = set(
        itertools.product(
            ("world1", "world2"), ("frontier", "ars"), (2, 3), (0, 1, 2), ("grid",), (0.1,)
        )
    )
    assert len(configs) == 24 and got == want
    again = expand([cross, Cross(("world2",), ("ars",), (3,), (2, 3), ("grid",), {"k": 0.1})])
    assert len(again) == 25  # only seed 3 is new
    assert len({config_hash(c) for c in again}) == 25


def test_paper_preset_counts():
    configs = expand(paper_plan(Axes()))
    stats = [c for c in configs if c.robots in (8, 10)]
    one_shot = [c for c in configs if c.robots in (2, 3, 4, 7)]
    assert len(stats) == 3 * 3 * 2 * 50 == 900
    assert len(one_shot) == 3 * 4
    assert {(c.world, c.seed) for c in one_shot} == {("world1", 0)}
    assert {c.strategy for c in configs} == {"sos", "ars", "prs"}
    assert {c.k for c in configs} == {0.6} and {c.backend for c in configs} == {"grid"}
    for n in (8, 10):  # 150 runs per strategy and N: 50 seeds on each of three worlds
        assert sum(1 for c in stats if (c.robots, c.strategy) == (n, "sos")) == 150


def test_paper_preset_narrowed_by_options():
    narrow = expand(paper_plan(Axes(seeds=parse_seeds("5"))))
    assert len(narrow) == 3 * 3 * 2 * 5 + 12
    only8 = expand(
        paper_plan(Axes(robots=(8,), strategies=("frontier",), backends=("grid", "bullet")))
    )
    assert len(only8) == 3 * 50 * 2 and {c.robots for c in only8} == {8}
    assert expand(paper_plan(Axes(robots=(2,), worlds=("world3",))))[0].world == "world3"
    with pytest.raises(InputError, match="the paper preset has N = 2, 3, 4, 7, 8, 10"):
        paper_plan(Axes(robots=(5,)))


def test_unknown_preset():
    with pytest.raises(InputError, match="unknown preset 'papr' \\(did you mean 'paper'\\?\\)"):
        build_plan("papr", Axes())


def test_validate_names_every_missing_strategy_and_bad_worlds():
    cross = Cross(("world2",), ("frontier", "zzz", "yyy"), (3,), (0,), ("grid",))
    with pytest.raises(InputError, match="strategy not registered: zzz, yyy"):
        validate([cross])
    with pytest.raises(InputError, match="unknown world 'nowhere'"):
        validate([Cross(("nowhere",), ("frontier",), (3,), (0,), ("grid",))])
    with pytest.raises(InputError, match="holds at most"):
        validate([Cross(("world2",), ("frontier",), (500,), (0,), ("grid",))])
    with pytest.raises(InputError, match="time budget is empty"):
        validate([Cross(("world2",), ("frontier",), (3,), (0,), ("grid",), {"k": 1e-6})])


def test_validate_resolves_world_files_to_absolute_paths(tmp_path, monkeypatch):
    from bullet_search.paths import WORLDS_DIR

    (tmp_path / "mine.yaml").write_text((WORLDS_DIR / "world2.yaml").read_text())
    monkeypatch.chdir(tmp_path)
    (cross,) = validate([Cross(("mine.yaml", "world1"), ("frontier",), (2,), (0,), ("grid",))])
    assert cross.worlds == (str(tmp_path / "mine.yaml"), "world1")
