"""Loader: shipped worlds, round trip, and a corpus of broken files each with its message."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from bullet_search.errors import InputError
from bullet_search.paths import WORLDS_DIR
from bullet_search.world import list_worlds, load_world
from bullet_search.world.loader import world_from_dict
from bullet_search.world.model import Box, Cylinder, StartArea, Wall
from bullet_search.world.writer import world_to_dict

HERE = Path(__file__).resolve().parent
BROKEN = sorted((HERE / "broken").glob("*.yaml"))
SHIPPED = sorted(p.stem for p in WORLDS_DIR.glob("*.yaml"))


def _expected(path: Path) -> str:
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert first.startswith("# expect: "), f"{path.name} must start with '# expect: ...'"
    return first.removeprefix("# expect: ")


def test_list_worlds_names_the_shipped_worlds():
    assert list_worlds() == ["open", "world1", "world2", "world3"]  # the paper's 3 + calibration
    assert list_worlds() == SHIPPED


def test_minimal_world_fields(minimal_world):
    w = minimal_world
    assert (w.name, w.width_m, w.height_m, w.cell_m) == ("minimal_valid", 24.0, 30.0, 0.05)
    assert w.shape == (600, 480)
    assert w.start_area == StartArea(center_m=(12.0, 15.0), size_m=(2.0, 2.0))
    assert w.boxes == (Box(center_m=(5.0, 5.0), size_m=(1.0, 2.0), yaw_rad=math.radians(30)),)
    assert w.cylinders == (Cylinder(center_m=(18.0, 20.0), radius_m=0.6),)
    assert w.walls == (Wall(start_m=(2.0, 25.0), end_m=(8.0, 25.0), thickness_m=0.15),)
    assert (w.boundary_wall_thickness_m, w.obstacle_height_m) == (0.2, 0.5)


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_world_round_trips_through_dict_and_yaml(name):
    world = load_world(name)
    data = world_to_dict(world)
    assert world_from_dict(data, "ignored") == world
    assert world_to_dict(world_from_dict(yaml.safe_load(yaml.safe_dump(data)), "x")) == data
    raw = yaml.safe_load((WORLDS_DIR / f"{name}.yaml").read_text())
    assert set(raw) == set(data)  # the file spells out every key
    assert world_to_dict(world_from_dict(raw, name)) == raw


def test_name_defaults_to_argument_and_file_name_wins_when_given(minimal_world):
    data = world_to_dict(minimal_world)
    del data["name"]
    assert world_from_dict(data, "fallback").name == "fallback"
    data["name"] = "given"
    assert world_from_dict(data, "fallback").name == "given"


def test_optional_keys_take_model_defaults():
    data = {
        "size_m": [4, 5],
        "cell_m": 0.5,
        "start_area": {"center_m": [2, 2.5], "size_m": [1, 1]},
        "boxes": [{"center_m": [0.5, 0.5], "size_m": [0.5, 0.5]}],
        "walls": [{"from_m": [3.5, 0.0], "to_m": [3.5, 1.0]}],
    }
    world = world_from_dict(data, "tiny")
    assert world.shape == (10, 8)
    assert world.boxes[0].yaw_rad == 0.0
    assert world.walls[0].thickness_m == 0.1
    assert world.cylinders == ()
    assert world.boundary_wall_thickness_m == 0.2


def test_obstacle_touching_the_world_edge_is_inside():
    data = {
        "size_m": [4, 4],
        "cell_m": 0.5,
        "start_area": {"center_m": [2, 2], "size_m": [1, 1]},
        "boxes": [{"center_m": [0.5, 0.5], "size_m": [1, 1], "yaw_deg": 90}],
        "cylinders": [{"center_m": [3.5, 3.5], "radius_m": 0.5}],
    }
    assert len(world_from_dict(data, "edge").boxes) == 1


def test_start_area_exactly_robot_radius_from_an_obstacle_is_accepted():
    data = {
        "size_m": [10, 10],
        "cell_m": 0.5,
        "start_area": {"center_m": [5, 5], "size_m": [2, 2]},
        "boxes": [{"center_m": [6.65, 5], "size_m": [1, 1]}],  # edge at x = 6.15
    }
    world_from_dict(data, "ok")
    data["boxes"][0]["center_m"] = [6.64, 5]  # clearance 0.14 m < 0.15 m
    with pytest.raises(InputError, match=r"start_area: overlaps boxes\[0\].*clearance 0\.140 m"):
        world_from_dict(data, "bad")


@pytest.mark.parametrize("path", BROKEN, ids=[p.stem for p in BROKEN])
def test_broken_world_file_is_rejected_with_its_message(path):
    with pytest.raises(InputError) as caught:
        load_world(path)
    message = str(caught.value)
    assert _expected(path) in message
    assert message.startswith("world file ")
    assert message.split(": ")[0].endswith(f"broken/{path.name}")
    assert "\n" not in message


def test_broken_corpus_covers_every_kind_of_problem():
    stems = {p.stem for p in BROKEN}
    for needed in (
        "not_yaml",
        "unknown_top_key",
        "unknown_box_key",
        "negative_world_size",
        "box_outside",
        "start_overlaps_box",
        "start_outside",
        "cell_is_string",
    ):
        assert needed in stems


def test_missing_file_is_rejected(tmp_path):
    with pytest.raises(InputError, match=r"^world file .*nope\.yaml: no such file$"):
        load_world(tmp_path / "nope.yaml")


def test_directory_is_rejected(tmp_path):
    folder = tmp_path / "folder.yaml"
    folder.mkdir()
    with pytest.raises(InputError, match="is a directory"):
        load_world(folder)


def test_non_utf8_file_is_rejected(tmp_path):
    path = tmp_path / "latin.yaml"
    path.write_bytes(b"name: caf\xe9\n")
    with pytest.raises(InputError, match="not valid YAML"):
        load_world(path)


def test_unknown_world_name_gets_a_hint():
    with pytest.raises(InputError) as caught:
        load_world("wrold2")
    message = str(caught.value)
    assert "unknown world 'wrold2' (did you mean 'world2'?)" in message
    assert "world1, world2, world3" in message


def test_unknown_world_name_without_a_close_match():
    with pytest.raises(InputError, match=r"^unknown world 'zzz'; known worlds: open, world1"):
        load_world("zzz")


def test_string_paths_are_told_apart_from_names(tmp_path, minimal_world):
    path = tmp_path / "mine.yml"
    path.write_text(yaml.safe_dump(world_to_dict(minimal_world)))
    assert load_world(str(path)) == minimal_world  # has '/' and ends in .yml
    assert load_world(str(path)).source.endswith("mine.yml")
    with pytest.raises(InputError, match="no such file"):
        load_world("world2.yaml")  # a .yaml suffix means a path, relative to the cwd


def test_error_from_dict_names_the_source():
    with pytest.raises(InputError, match=r"^generated: missing key 'size_m'$"):
        world_from_dict({"cell_m": 1, "start_area": {}}, "g", source="generated")
    with pytest.raises(InputError, match=r"^world g: must be a mapping"):
        world_from_dict([1, 2], "g")


def test_huge_integer_is_not_a_finite_number():
    data = {"size_m": [10**400, 30], "cell_m": 0.05, "start_area": {}}
    with pytest.raises(InputError, match=r"size_m\[0\]: must be a finite number"):
        world_from_dict(data, "big")
