"""Random worlds: deterministic per seed, valid, with the shipped worlds' character."""

from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np
import pytest
from shapely.geometry import box as shapely_box

from bullet_search.errors import InputError
from bullet_search.world import load_world, rasterize_obstacles
from bullet_search.world.generate import (
    generate_world,
    sealed_free_cells,
    world_yaml_text,
    write_world_yaml,
)
from bullet_search.world.geometry import labelled_obstacles, obstacle_area_fraction
from bullet_search.world.loader import world_from_dict
from bullet_search.world.model import Box, StartArea, Wall, World
from bullet_search.world.writer import world_to_dict


def test_same_seed_same_world_different_seed_different_world():
    assert generate_world(3) == generate_world(3)
    assert generate_world(3) != generate_world(4)


@pytest.mark.parametrize("seed", [0, 1, 2, 5, 99])
def test_generated_world_is_valid_and_has_the_character(seed):
    world = generate_world(seed)
    assert world.name == f"random-{seed}"
    assert world_from_dict(world_to_dict(world), world.name) == world  # passes the loader
    assert (world.width_m, world.height_m, world.cell_m) == (24.0, 30.0, 0.05)
    assert 12 <= len(world.boxes) <= 25 and len(world.cylinders) >= 1 and len(world.walls) >= 2
    assert 0.08 <= obstacle_area_fraction(world) <= 0.15
    start = shapely_box(*world.start_area.bounds_m)
    assert all(start.distance(p) >= 0.5 for _, p in labelled_obstacles(world))
    free = (~rasterize_obstacles(world)).astype(np.uint8)
    _, labels = cv2.connectedComponents(free, connectivity=4)
    sizes = np.bincount(labels.ravel())[1:]
    assert sizes.sum() - sizes.max() <= 4


def test_start_centre_and_name_can_be_fixed():
    world = generate_world(7, "mine", start_center_m=(12.0, 1.5))
    assert world.name == "mine"
    assert world.start_area == StartArea(center_m=(12.0, 1.5), size_m=(2.0, 2.0))


def test_bad_seed_and_bad_start_are_input_errors():
    with pytest.raises(InputError, match="--seed -1"):
        generate_world(-1)
    with pytest.raises(InputError, match="start_area: lies outside"):
        generate_world(1, start_center_m=(0.5, 5.0))


def test_sealed_free_cells_counts_a_walled_in_pocket():
    walls = tuple(
        Wall(start_m=a, end_m=b, thickness_m=0.1)
        for a, b in [((1, 1), (3, 1)), ((3, 1), (3, 3)), ((3, 3), (1, 3)), ((1, 3), (1, 1))]
    )
    world = World(
        name="p",
        width_m=6.0,
        height_m=6.0,
        cell_m=0.05,
        start_area=StartArea(center_m=(5.0, 5.0), size_m=(1.0, 1.0)),
        walls=walls,
    )
    # walls at x = 1 and 3 occupy columns 19..21 and 59..61 (same for rows): 37 x 37 inside
    assert sealed_free_cells(world) == 37 * 37
    assert sealed_free_cells(replace(world, walls=walls[:3])) == 0


def test_yaml_text_round_trips_through_a_file(tmp_path):
    world = generate_world(11, "written")
    path = write_world_yaml(world, tmp_path / "w.yaml", header="line one\nline two")
    text = path.read_text()
    assert text.startswith("# line one\n# line two\n# written by bullet-search\nname: written\n")
    assert text == world_yaml_text(world, "line one\nline two\nwritten by bullet-search")
    assert load_world(path) == world
    assert [p.name for p in tmp_path.iterdir()] == ["w.yaml"]  # no temp file left behind


def test_yaml_text_lists_one_obstacle_per_line():
    world = World(
        name="x",
        width_m=4.0,
        height_m=4.0,
        cell_m=0.5,
        start_area=StartArea(center_m=(3.0, 3.0), size_m=(1.0, 1.0)),
        boxes=(Box(center_m=(1.0, 1.0), size_m=(0.5, 0.5)),),
    )
    text = world_yaml_text(world)
    assert "boxes:\n  - {center_m: [1.0, 1.0], size_m: [0.5, 0.5], yaw_deg: 0.0}\n" in text
    assert "cylinders: []\n" in text


def test_write_to_a_missing_folder_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="cannot write there"):
        write_world_yaml(generate_world(0), tmp_path / "no" / "w.yaml")


def test_size_scales_the_world_and_its_obstacle_counts():
    world = generate_world(4, size_m=(48.0, 30.0))
    assert (world.width_m, world.height_m) == (48.0, 30.0)
    assert world_from_dict(world_to_dict(world), world.name) == world
    assert len(world.boxes) >= 24  # twice the area: at least twice the default minimum
    assert 0.08 <= obstacle_area_fraction(world) <= 0.15
    assert sealed_free_cells(world) <= 4
    assert generate_world(4) == generate_world(4, size_m=None, density=None)  # default intact


@pytest.mark.parametrize("density", [0.04, 0.16])
def test_density_sets_the_obstacle_cover(density):
    world = generate_world(2, density=density)
    assert abs(obstacle_area_fraction(world) - density) <= 0.02
    assert sealed_free_cells(world) <= 4


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"size_m": (5.0, 30.0)}, "--size 5x30: both sides must be at least 8 m"),
        ({"size_m": (300.0, 300.0)}, "at most 40000"),
        ({"density": 0.5}, "--density 0.5: must be 0 \\(no obstacles\\) or between"),
    ],
)
def test_bad_size_and_density_are_input_errors(kwargs, message):
    with pytest.raises(InputError, match=message):
        generate_world(1, **kwargs)


def test_a_density_that_cannot_fit_names_the_cover_that_did():
    """10 x 12 m at 18 %: boxes kept apart and off the start area fit 14 % at most, every
    seed. The error said "is the start area too close to the middle of everything?"."""
    with pytest.raises(InputError) as err:
        generate_world(301, size_m=(10.0, 12.0), density=0.18)
    message = str(err.value)
    assert "obstacle cover fits in 10 x 12 m" in message and "16%-20% asked" in message
    reached = float(message.split("at most ")[1].split("%")[0]) / 100
    assert 0.05 < reached < 0.16
    assert "lower --density or a larger --size" in message


@pytest.mark.parametrize(
    ("size", "density"),
    [((8.0, 8.0), None), ((8.0, 9.0), None), ((9.0, 8.0), None), ((8.0, 2000.0), 0.01)],
)
def test_the_smallest_and_the_thinnest_sizes_generate(size, density):
    """8 m sides crashed (a free-standing 8 m wall and its gaps did not fit: numpy's 'high -
    low < 0'), as did an 8 m x 2000 m world (its start area was drawn 10 m wide). Now walls
    fit the side and the start area is at most half the shorter side; most seeds give a world,
    the rest the generator's own one-line error."""
    made = 0
    for seed in range(6):
        try:
            world = generate_world(seed, size_m=size, density=density)
        except InputError as exc:
            assert "no valid world found" in str(exc)
            continue
        made += 1
        assert (world.width_m, world.height_m) == size
        assert max(world.start_area.size_m) <= max(2.0, min(size) / 2)
        assert world_from_dict(world_to_dict(world), world.name) == world  # the loader's checks
        assert sealed_free_cells(world) <= 4
    assert made >= 4
