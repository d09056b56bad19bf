"""`sweep --preset conditions`: the study's cross, its generated worlds, resume, bad input."""

from __future__ import annotations

from collections import Counter

import pytest
from sweep_helpers import TINY

from bullet_search.cli.main import main
from bullet_search.errors import InputError
from bullet_search.experiments import conditions as study
from bullet_search.experiments.codec import config_hash
from bullet_search.experiments.plan import (
    Axes,
    build_plan,
    expand,
    parse_seeds,
    validate,
    write_pending,
)
from bullet_search.world import load_world
from bullet_search.world.geometry import obstacle_area_fraction


def test_the_full_study_and_its_cells(tmp_path):
    crosses = validate(build_plan("conditions", Axes(db=tmp_path / "s.db")))
    configs = expand(crosses)
    assert len(configs) == 3 * 5 * 2 * 3 * 3 * 10 == 2700
    assert len({config_hash(c) for c in configs}) == 2700
    cells = Counter(study.condition_of(c.world) for c in configs)
    assert set(cells) == {(s, c) for s in study.START_PLACES for c in study.COVERS_PCT}
    assert set(cells.values()) == {2 * 3 * 3 * 10}  # N x strategies x 3 worlds x 10 seeds
    zero = [c for c in configs if study.condition_of(c.world) == ("wall", 0)]
    assert {c.seed for c in zero} == set(range(30))  # one world, three times the seeds
    assert {c.robots for c in configs} == {2, 8} and {c.k for c in configs} == {0.6}
    assert {c.backend for c in configs} == {"grid"}
    assert {c.strategy for c in configs} == {"sos", "ars", "prs"}
    assert not list(tmp_path.iterdir())  # planning writes nothing


def test_seeds_shrink_it_and_robots_narrow_it(tmp_path):
    axes = Axes(db=tmp_path / "s.db", seeds=parse_seeds("2"))
    assert len(expand(build_plan("conditions", axes))) == 2700 // 5
    only8 = Axes(db=tmp_path / "s.db", seeds=parse_seeds("1"), robots=(8,), strategies=("sos",))
    assert len(expand(build_plan("conditions", only8))) == 15 * 3
    with pytest.raises(InputError, match="the conditions preset has N = 2, 8"):
        build_plan("conditions", Axes(db=tmp_path / "s.db", robots=(3,)))
    with pytest.raises(InputError, match="--worlds: the conditions preset generates"):
        build_plan("conditions", Axes(db=tmp_path / "s.db", worlds=("world1",)))


def test_worlds_are_the_cells_and_their_keys_survive_writing(tmp_path):
    axes = Axes(db=tmp_path / "s.db", seeds=parse_seeds("1"), strategies=("prs",), robots=(2,))
    crosses = validate(build_plan("conditions", axes))
    before = [config_hash(c) for c in expand(crosses)]
    assert write_pending(crosses) == 39  # 3 starts x (1 + 4 x 3)
    folder = tmp_path / study.WORLDS_FOLDER
    assert len(list(folder.glob("cond-*.yaml"))) == 39
    after = [config_hash(c) for c in expand(validate(build_plan("conditions", axes)))]
    assert after == before  # hashed in memory = hashed from the files
    for path in folder.glob("cond-*.yaml"):
        start, cover = study.condition_of(str(path))
        world = load_world(path)
        assert world.start_zone is not None
        assert abs(obstacle_area_fraction(world) - cover / 100) <= 0.02 + 1e-9
        expected_y = {"centre": 15.0, "wall": 2.5, "corner": 2.5}[start]
        assert world.start_zone.center_m[1] == expected_y
    assert write_pending(validate(build_plan("conditions", axes))) == 0


def test_a_differing_file_is_never_replaced(tmp_path):
    folder = tmp_path / study.WORLDS_FOLDER
    folder.mkdir()
    mine = folder / "cond-wall-c06-w2.yaml"
    mine.write_text("name: mine\n")
    with pytest.raises(InputError, match="cond-wall-c06-w2.yaml: exists and is not the world"):
        build_plan("conditions", Axes(db=tmp_path / "s.db"))
    assert mine.read_text() == "name: mine\n"
    assert sorted(p.name for p in folder.iterdir()) == ["cond-wall-c06-w2.yaml"]


def test_generated_worlds_are_deterministic(tmp_path):
    one = study.study_worlds(tmp_path)
    two = study.study_worlds(tmp_path)
    assert [w.text for w in one] == [w.text for w in two]
    assert len({w.sha256 for w in one}) == 39


def test_sweep_resumes_and_dry_run_writes_nothing(capsys, tmp_path):
    db = tmp_path / "s.db"
    argv = ["sweep", "--preset", "conditions", "--db", str(db), "--jobs", "2"]
    narrow = ["--strategies", "prs", "--robots", "2", "--seeds", "1", *TINY]
    assert main([*argv, *narrow, "--dry-run"]) == 0
    assert "sweep: 45 runs, none stored" in capsys.readouterr().out
    assert not list(tmp_path.iterdir())
    assert main([*argv, *narrow]) == 0
    assert "ran 45 (45 ok, 0 failed)" in capsys.readouterr().out
    assert main([*argv, *narrow]) == 0
    assert "ran 0 (0 ok, 0 failed)" in capsys.readouterr().out
    assert main([*argv, *narrow, "--dry-run"]) == 0
    assert "sweep: 45 runs, 45 stored ok, 0 stored failed, 0 to run" in capsys.readouterr().out


def test_bad_strategy_writes_no_world(capsys, tmp_path):
    db = tmp_path / "s.db"
    code = main(["sweep", "--preset", "conditions", "--db", str(db), "--strategies", "sos,przz"])
    err = capsys.readouterr().err
    assert code == 2 and "przz" in err and err.count("\n") == 1
    assert not list(tmp_path.iterdir())


def test_unknown_preset_suggests_conditions():
    with pytest.raises(InputError, match="did you mean 'conditions'"):
        build_plan("conditons", Axes())
