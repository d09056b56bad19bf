"""World files a careless user or script could hand the loader: one InputError line, no hang."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from bullet_search.errors import InputError
from bullet_search.world.loader import MAX_OBSTACLES, load_world, world_from_dict
from bullet_search.world.safe_yaml import MAX_DEPTH, MAX_FILE_BYTES

HERE = Path(__file__).resolve().parent
VALID = (HERE.parent / "world" / "minimal_valid.yaml").read_text()


def load_error(path: Path) -> str:
    with pytest.raises(InputError) as exc:
        load_world(path)
    message = str(exc.value)
    assert "\n" not in message
    return message


HOSTILE_TEXT = {
    "alias": ("size_m: &s [24.0, 30.0]\nother: *s\n", "anchors"),
    "alias_only": ("a: [1]\nb: *a\n", "YAML"),
    "billion_laughs": (
        'a: &a ["x","x","x","x","x","x","x","x","x"]\n'
        "b: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a]\nc: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b]\n",
        "anchors",
    ),
    "python_object": ("size_m: !!python/object/apply:os.system ['true']\n", "tags"),
    "python_name": ("size_m: !!python/name:os.system\n", "tags"),
    "binary": ("name: !!binary aGVsbG8=\n", "tags"),
    "set": ("boxes: !!set {a, b}\n", "tags"),
    "local_tag": ("size_m: !mine [1, 2]\n", "tags"),
    "str_tag": ("cell_m: !!str 0.05\n", "tags"),
    "timestamp": (VALID.replace("cell_m: 0.05", "cell_m: 2001-12-14"), "2001-12-14"),
    "merge_key": ("<<: {size_m: [24, 30]}\ncell_m: 0.05\n", "merge"),
    "deep_list": ("size_m: " + "[" * 5000 + "]" * 5000 + "\n", "nested deeper"),
    "deep_map": ("a: " + "{b: " * (MAX_DEPTH + 2) + "1" + "}" * (MAX_DEPTH + 2) + "\n", "nested"),
    "huge_int": ("cell_m: " + "9" * 5000 + "\n", "not valid YAML"),
    "two_documents": (VALID + "\n---\n" + VALID, "not valid YAML"),
    "empty": ("", "is empty"),
    "comment_only": ("# nothing\n", "is empty"),
    "scalar": ("42\n", "mapping"),
    "list_top": ("- 1\n- 2\n", "mapping"),
    "tab_indent": ("size_m:\n\t- 1\n", "not valid YAML"),
    "duplicate": (VALID + "cell_m: 0.1\n", "duplicate key"),
    "inf_cell": (VALID.replace("cell_m: 0.05", "cell_m: .inf"), "finite"),
    "nan_size": (VALID.replace("[24.0, 30.0]", "[.nan, 30.0]"), "finite"),
    "bool_size": (VALID.replace("[24.0, 30.0]", "[true, 30.0]"), "number"),
    "null_start": (VALID.replace("start_area: {", "start_area: null\nx: {"), "start_area"),
    "key_not_string": (VALID + "1: 2\n", "must be a string"),
    # a mapping or a list as a key (found by the fuzz test: a TypeError, not one line)
    "mapping_key": ("{}:\n", "a key must be a string or a number"),
    "list_key": (VALID + "[1, 2]: 3\n", "a key must be a string or a number"),
    "nested_mapping_key": (VALID + "extra:\n  - {? {a: 1} : 2}\n", "a key must be"),
    "zero_wall_thickness": (VALID.replace("thickness_m: 0.15", "thickness_m: 0"), "positive"),
    "negative_wall_thickness": (
        VALID.replace("thickness_m: 0.15", "thickness_m: -0.15"),
        "walls[0].thickness_m: must be positive",
    ),
    "zero_obstacle_height": (VALID + "obstacle_height_m: 0\n", "obstacle_height_m"),
    "negative_obstacle_height": (VALID + "obstacle_height_m: -0.5\n", "must be positive"),
    "zero_boundary_wall": (VALID + "boundary_wall: {thickness_m: 0.0}\n", "boundary_wall"),
    "zero_radius": (VALID.replace("radius_m: 0.6", "radius_m: 0"), "radius_m"),
    "zero_box_size": (VALID.replace("size_m: [1.0, 2.0]", "size_m: [0, 2.0]"), "positive"),
    "infinite_cells": (VALID.replace("[24.0, 30.0]", "[24.0, 1.7e+307]"), "more than"),
    "huge_grid": (
        VALID.replace("[24.0, 30.0]", "[24000.0, 30000.0]").replace("0.05", "0.05"),
        "cells",
    ),
    "too_many_boxes": (
        VALID.replace(
            "boxes:\n",
            "boxes:\n" + "  - {center_m: [5, 5], size_m: [1, 1]}\n" * (MAX_OBSTACLES + 1),
        ),
        "at most",
    ),
}


@pytest.mark.parametrize("case", sorted(HOSTILE_TEXT))
def test_hostile_world_text_is_one_line(tmp_path, case):
    text, needle = HOSTILE_TEXT[case]
    path = tmp_path / f"{case}.yaml"
    path.write_text(text)
    assert needle in load_error(path)


def test_non_utf8_and_oversized_files(tmp_path):
    latin = tmp_path / "latin.yaml"
    latin.write_bytes(b"name: caf\xe9\n")
    assert "UTF-8" in load_error(latin)
    big = tmp_path / "big.yaml"
    big.write_text("# " + "x" * MAX_FILE_BYTES + "\n")
    assert "too large" in load_error(big)


def test_paths_that_are_not_regular_files(tmp_path):
    folder = tmp_path / "folder.yaml"
    folder.mkdir()
    assert "directory" in load_error(folder)
    assert "no such file" in load_error(tmp_path / "missing.yaml")
    assert "not a regular file" in load_error(Path(os.devnull))
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.symlink_to(b)
    b.symlink_to(a)
    assert "symbolic links" in load_error(a)
    dangling = tmp_path / "dangling.yaml"
    dangling.symlink_to(tmp_path / "nowhere.yaml")
    assert "no such file" in load_error(dangling)


def test_a_symlink_to_a_valid_world_is_fine(tmp_path):
    link = tmp_path / "link.yaml"
    link.symlink_to(HERE.parent / "world" / "minimal_valid.yaml")
    assert load_world(link).cols == 480


def test_a_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "world.yaml"
    os.mkfifo(fifo)
    code = (
        "import sys; from bullet_search.world.loader import load_world\n"
        "from bullet_search.errors import InputError\n"
        f"try:\n    load_world({str(fifo)!r})\nexcept InputError as e:\n    print(e)\n"
    )
    # the timeout only guards the suite against a hang; nothing is measured
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert "not a regular file" in proc.stdout


def test_world_from_dict_rejects_non_plain_python_values():
    data = {
        "size_m": [24.0, 30.0],
        "cell_m": 0.05,
        "start_area": {"center_m": [12, 15], "size_m": [2, 2]},
    }
    assert world_from_dict(data, "ok").rows == 600
    for bad in ({**data, "cell_m": object()}, {**data, "size_m": {24, 30}}, [data], None):
        with pytest.raises(InputError):
            world_from_dict(bad, "bad")


def _nested(levels: int) -> str:
    return "[" * levels + "1" + "]" * levels


def test_nesting_limit_is_exact_and_counted_per_branch(tmp_path):
    from bullet_search.world.safe_yaml import read_plain_yaml

    ok = tmp_path / "ok.yaml"
    ok.write_text(f"a: {_nested(MAX_DEPTH - 1)}\n")  # the mapping + MAX_DEPTH - 1 lists
    assert read_plain_yaml(ok, "ok.yaml") == {"a": [[[[[[[1]]]]]]]}
    # closed siblings give their depth back one level each, no more
    deep = tmp_path / "deep.yaml"
    deep.write_text("a: " + "[[1], " * 3 + "[]" + "]" * 3 + f"\nb: {_nested(MAX_DEPTH)}\n")
    with pytest.raises(
        InputError, match=rf"deep.yaml: nested deeper than {MAX_DEPTH} levels \(line 2\)"
    ):
        read_plain_yaml(deep, "deep.yaml")


def test_a_cylinder_below_the_bottom_edge_is_outside():
    import yaml

    data = yaml.safe_load(VALID)
    data["cylinders"] = [{"center_m": [18.0, 0.3], "radius_m": 0.6}]  # y from -0.3 to 0.9
    with pytest.raises(InputError, match=r"cylinders\[0\].*outside.*y -0\.300\.\.0\.900"):
        world_from_dict(data, "x")
