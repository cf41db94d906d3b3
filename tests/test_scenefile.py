"""Scene files: safe loading, the schema, and the checks a schema cannot make."""

from __future__ import annotations

import copy
import json
from fractions import Fraction
from pathlib import Path

import pytest
import yaml

from apo_sym import SceneFileError
from apo_sym.apo.scenefile import (
    EXAMPLE_MINIMAL_SCENE,
    load_scene_file,
    parse_scene_text,
    scene_from_data,
)

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "three_part_assembly.yaml"


def scene(**changes):
    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    for path, value in changes.items():
        *head, last = path.split("__")
        target = data
        for key in head:
            target = target[int(key)] if key.isdigit() else target[key]
        if value is KeyError:
            del target[int(last) if last.isdigit() else last]
        else:
            target[int(last) if last.isdigit() else last] = value
    return data


def test_example_loads_with_exact_decimals():
    spec = load_scene_file(EXAMPLE)
    assert [p.name for p in spec.parts] == ["part1", "part2", "part3"]
    assert [o.part for o in spec.observations] == ["part1", "part2", "part3"]
    assert spec.robot.grasp_height == Fraction(27, 25)  # 1.08 exactly, not the binary float
    assert spec.observations[0].final.degrees == Fraction(1, 10)
    assert spec.work_table.origin == (24, 2)


def test_json_and_yaml_give_the_same_scene(tmp_path):
    data = yaml.safe_load(EXAMPLE.read_text())
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(data))
    from_json, from_yaml = load_scene_file(path), load_scene_file(EXAMPLE)
    assert from_json.parts == from_yaml.parts
    assert from_json.observations == from_yaml.observations
    assert from_json.work_table == from_yaml.work_table


def test_clockwise_polygons_are_stored_counter_clockwise():
    spec = scene_from_data(scene(parts__0__polygon=[[-1, -1], [-1, 1], [1, 1], [1, -1]]))
    pts = spec.parts[0].polygon
    area2 = sum(a[0] * b[1] - a[1] * b[0] for a, b in zip(pts, pts[1:] + pts[:1], strict=True))
    assert area2 > 0


@pytest.mark.parametrize(
    ("text", "fmt", "match"),
    [
        ("format: [unclosed", "yaml", r"s: malformed YAML: line 1 column 18: expected ',' or '\]'"),
        ("{format: apo-sym-scene, format: x}", "yaml", r"YAML: line 1 column 25: duplicate key"),
        ("!!python/object:os.system {}", "yaml", r"malformed YAML"),
        ('{"format": ', "json", r"s: malformed JSON"),
        ('{"version": NaN}', "json", r"malformed JSON: NaN is not a number"),
        ("- 1\n- 2", "yaml", r"s: \(top level\): \[1, 2\] is not of type 'object'"),
    ],
)
def test_malformed_text_is_one_scene_file_error(text, fmt, match):
    with pytest.raises(SceneFileError, match=match):
        parse_scene_text(text, fmt, source="s")


def test_unknown_format_name():
    with pytest.raises(SceneFileError, match="unknown scene format 'toml'"):
        parse_scene_text("", "toml")


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"format": "other"}, r"format: 'apo-sym-scene' was expected"),
        ({"robot": KeyError}, r"\(top level\): 'robot' is a required property"),
        ({"parts__0__polygon": [[0, 0], [1, 0]]}, r"parts\[0\]\.polygon: .* is too short"),
        ({"parts__0__storage__theta": "ten"}, r"parts\[0\]\.storage\.theta: 'ten' is not of type"),
        ({"parts__0__colour": "red"}, r"parts\[0\]: Additional properties are not allowed"),
        ({"observations__0__frames": []}, r"observations\[0\]\.frames: \[\] should be non-empty"),
        ({"robot__arm": 0}, r"robot\.arm: 0 is less than the minimum of 1"),
        ({"parts__0__name": "two words"}, r"parts\[0\]\.name: 'two words' does not match"),
    ],
)
def test_schema_violations_name_the_field(changes, match):
    with pytest.raises(SceneFileError, match=match):
        scene_from_data(scene(**changes), source="s")


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"observations__0__part": "gear"}, r"observations\[0\]\.part: unknown part 'gear'"),
        (
            {"parts__0__polygon": [[0, 0], [2, 2], [2, 0], [0, 2]]},
            r"parts\[0\]\.polygon: is self-intersecting",
        ),
        ({"parts__0__polygon": [[0, 0], [1, 0], [1, 0], [0, 1]]}, r"repeats vertex 1 at vertex 2"),
        ({"robot__grasp_height": 5}, r"robot\.grasp_height: 5.0 must be below safe_height 3.0"),
        (
            {"tables__work_table__fixtures__0__name": "block"},
            r"tables\.work_table\.fixtures\[0\]\.name: name 'block' is already used by parts\[0\]",
        ),
        ({"parts__0__storage__x": float("nan")}, r"parts\[0\]\.storage\.x: nan is not a finite"),
    ],
)
def test_inconsistent_scenes_are_refused(changes, match):
    with pytest.raises(SceneFileError, match=match):
        scene_from_data(scene(**changes), source="s")


def test_duplicate_names_and_double_observations():
    data = scene()
    data["parts"].append(copy.deepcopy(data["parts"][0]))
    with pytest.raises(SceneFileError, match=r"parts\[1\]\.name: duplicate name 'block'"):
        scene_from_data(data)
    data = scene()
    data["observations"].append(copy.deepcopy(data["observations"][0]))
    with pytest.raises(SceneFileError, match=r"observations\[1\]\.part: part 'block' is observed"):
        scene_from_data(data)


def test_scene_part_lookup():
    spec = scene_from_data(scene())
    assert spec.part("block").name == "block"
    with pytest.raises(SceneFileError, match="unknown part 'gear' \\(known parts: block\\)"):
        spec.part("gear")


def test_unreadable_file_is_an_os_error(tmp_path):
    with pytest.raises(OSError):
        load_scene_file(tmp_path / "missing.yaml")
