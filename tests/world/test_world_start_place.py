"""``worlds generate --start centre|wall|corner|X,Y``: a start zone where asked, in free space."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from shapely.geometry import box as shapely_box

from bullet_search.cli.main import main
from bullet_search.errors import InputError
from bullet_search.world import load_world, rasterize_obstacles, start_poses
from bullet_search.world.generate import generate_world
from bullet_search.world.geometry import labelled_obstacles, obstacle_area_fraction
from bullet_search.world.model import StartArea
from bullet_search.world.start_place import parse_start_place, start_zone_for


@pytest.mark.parametrize(
    ("text", "centre", "zone"),
    [
        # the zone is the 2 m square of the start area's side around the place
        ("centre", (12.0, 15.0), StartArea((12.0, 15.0), (2.0, 2.0))),
        # the start area's south edge 0.5-2.5 m from the wall: centre y 1.5-3.5
        ("wall", (12.0, 2.5), StartArea((12.0, 2.5), (2.0, 2.0))),
        ("corner", (2.5, 2.5), StartArea((2.5, 2.5), (2.0, 2.0))),
        ("5,20", (5.0, 20.0), StartArea((5.0, 20.0), (2.0, 2.0))),
        # 0.5 m from the least centre x (0.5 + 1 = 1.5): the zone is cut to x 1.5..3
        ("2,20", (2.0, 20.0), StartArea((2.25, 20.0), (1.5, 2.0))),
        ("22.5,28.5", (22.5, 28.5), StartArea((22.0, 28.0), (1.0, 1.0))),
    ],
)
def test_the_zone_lies_where_asked(text, centre, zone):
    got_centre, got_zone = start_zone_for(parse_start_place(text), 24.0, 30.0, 2.0)
    assert got_centre == centre
    assert got_zone == zone


@pytest.mark.parametrize("text", ["centre", "wall", "corner", "20,26"])
def test_generated_start_is_free_and_reachable(text):
    world = generate_world(4, start=parse_start_place(text))
    assert world.start_zone is not None
    x0, y0, x1, y1 = world.start_bounds_m  # every place the start area can take
    assert x0 >= 0.5 - 1e-9 and y0 >= 0.5 - 1e-9
    assert x1 <= 24.0 - 0.5 + 1e-9 and y1 <= 30.0 - 0.5 + 1e-9
    region = shapely_box(x0, y0, x1, y1)
    assert all(region.distance(p) >= 0.5 - 1e-9 for _, p in labelled_obstacles(world))
    occupied = rasterize_obstacles(world)
    rows = slice(int(y0 / world.cell_m), int(np.ceil(y1 / world.cell_m)))
    cols = slice(int(x0 / world.cell_m), int(np.ceil(x1 / world.cell_m)))
    assert not occupied[rows, cols].any()
    _, labels = cv2.connectedComponents((~occupied).astype(np.uint8), connectivity=4)
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0  # label 0 is the obstacles
    main_label = int(np.argmax(sizes))
    assert np.all(labels[rows, cols] == main_label)  # the start reaches all the free space
    assert 0.08 <= obstacle_area_fraction(world) <= 0.15
    rng = np.random.default_rng(0)
    for _ in range(20):  # every run's draw keeps the team inside the start region
        poses = start_poses(world, 8, rng)
        assert np.all((poses[:, 0] > x0) & (poses[:, 0] < x1))
        assert np.all((poses[:, 1] > y0) & (poses[:, 1] < y1))


def test_place_is_deterministic_and_changes_the_world():
    wall = generate_world(4, start=parse_start_place("wall"))
    assert wall == generate_world(4, start=parse_start_place("wall"))
    assert wall != generate_world(4, start=parse_start_place("corner"))
    assert "start=wall" in wall.description


def test_density_zero_is_an_open_world_with_the_zone():
    world = generate_world(1, density=0.0, start=parse_start_place("corner"))
    assert (world.boxes, world.cylinders, world.walls) == ((), (), ())
    assert world.start_zone == StartArea((2.5, 2.5), (2.0, 2.0))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("centr", "unknown place (did you mean 'centre'?)"),
        ("wal", "(did you mean 'wall'?)"),
        ("30,5", "outside the 24 x 30 m world"),
        ("-1,5", "outside the 24 x 30 m world"),
        ("0.5,15", "would reach into the boundary wall; keep X in 1.5..22.5"),
        ("12,29", "keep X in 1.5..22.5 and Y in 1.5..28.5"),
        ("a,b", "X,Y must be two numbers"),
        ("1,2,3", "X,Y must be two numbers"),
        ("nan,3", "finite"),
    ],
)
def test_bad_start_exits_2_with_one_line(tmp_path, capsys, text, message):
    out = tmp_path / "w.yaml"
    # --start=X: a negative X would read as an option otherwise
    assert main(["worlds", "generate", "--seed", "1", f"--start={text}", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("bullet-search: error: --start ")
    assert message in err and err.count("\n") == 1
    assert not out.exists() and not list(tmp_path.iterdir())


def test_start_and_centre_together_are_refused():
    with pytest.raises(InputError, match="not both"):
        generate_world(1, start_center_m=(12.0, 15.0), start=parse_start_place("wall"))


def test_cli_writes_the_zone_beside_the_start_area(tmp_path, capsys):
    out = tmp_path / "w.yaml"
    argv = ["worlds", "generate", "--seed", "3", "--start", "corner", "--out", str(out)]
    assert main(argv) == 0
    text = out.read_text()
    assert text.startswith(
        "# random-3: generated by `bullet-search worlds generate --seed 3 --start corner`"
    )
    lines = text.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("start_area:"))
    assert lines[at + 1] == "start_zone: {center_m: [2.5, 2.5], size_m: [2.0, 2.0]}"
    assert load_world(out).start_zone == StartArea((2.5, 2.5), (2.0, 2.0))
    assert "start area at (2.5, 2.5) m" in capsys.readouterr().out
