"""Scene files: safe loading, the schema, and the checks a schema cannot make."""

from __future__ import annotations

import copy
import json
import re
from fractions import Fraction

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from apo_sym import SceneFileError
from apo_sym.apo.scenefile import (
    EXAMPLE_MINIMAL_SCENE,
    Grasp,
    check_scene_data,
    edge_of,
    load_scene_file,
    parse_scene_text,
    regular_polygon_points,
    scene_from_data,
)

from ..support.paths import ROOT

EXAMPLE = ROOT / "examples" / "three_part_assembly.yaml"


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
    assert spec.observations[0].final.theta == Fraction(1, 10)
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
            r"parts\[0\]\.polygon: is not a simple polygon \(Self-intersection",
        ),
        ({"parts__0__polygon": [[0, 0], [1, 0], [1, 0], [0, 1]]}, r"repeats a vertex"),
        ({"robot__grasp_height": 5}, r"robot\.grasp_height: 5 inch must be below safe_height 3"),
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


# --- units, shapes, frames and snapped poses -----------------------------------------------

BASE = """\
format: apo-sym-scene
version: 1
{units}
robot: {{arm: 1, safe_height: 4, grasp_height: 1}}
tables:
  parts_table:
    origin: [0, 0]
    outline: {{rectangle: {{width: 10, height: 8, corner: [0, 0]}}}}
    fixtures:
      - {{name: shelf, rectangle: {{width: 10, height: 1, corner: [0, 0]}}}}
  work_table:
    origin: [14, 0]
    outline: {{rectangle: {{width: 10, height: 8, corner: [0, 0]}}}}
    frames: {{corner: {{x: 6, y: 1, theta: 90}}}}
    fixtures:
      - {{name: base, rectangle: {{width: 10, height: 1, corner: [0, 0]}}}}
      - {{name: ramp, polygon: [[6, 1], [9, 1], [9, 3]]}}
      - {{name: post, rectangle: {{width: 0.5, height: 2, corner: [1, 1]}}}}
parts:
{parts}
observations:
{observations}
"""


def build(parts, observations, units=""):
    text = BASE.format(units=units, parts=parts, observations=observations)
    if "rad" in units:
        text = text.replace("theta: 90", "theta: 0")
    return parse_scene_text(text)


BLOCK = "  - {name: block, rectangle: {width: 2, height: 1}, storage: {x: 3, rest_on: shelf}}"


def final(frame, part=BLOCK):
    spec = build(part, f"  - part: block\n    frames: [{frame}]")
    return spec.observations[0].final


def test_millimetres_are_inches_exactly():
    spec = build(
        "  - {name: block, rectangle: {width: 50.8, height: 25.4}, storage: {x: 76.2, y: 38.1}}",
        "  - {part: block, frames: [{x: 127, y: 38.1, theta: 0}]}",
        units="units: {length: mm}",
    )
    block = spec.parts[0]
    assert block.polygon[0] == (-1, Fraction(-1, 2))
    assert spec.robot.safe_height == Fraction(4, 254) * 10  # 4 written in mm
    assert (block.storage.x, block.storage.y) == (3, Fraction(3, 2))
    assert spec.observations[0].final.x == 5 and spec.units == ("mm", "deg")
    # 0.1 mm is 1/254 inch, not a binary float
    assert build(
        BLOCK, "  - {part: block, frames: [{x: 0.1, y: 2, theta: 0}]}", units="units: mm"
    ).observations[0].final.x == Fraction(1, 254)


def test_radians_are_kept_as_written():
    spec = build(
        BLOCK, "  - {part: block, frames: [{x: 5, y: 2, theta: 0.5}]}", units="units: {angle: rad}"
    )
    pose = spec.observations[0].final
    assert pose.theta == Fraction(1, 2) and pose.unit == "rad" and pose.radians == 0.5
    assert pose.rotation is None and pose.as_floats() == (5.0, 2.0, 0.5)


def test_quarter_turns_are_exact_rotations():
    pose = final("{x: 5, y: 3, theta: -90}")
    assert pose.rotation == (0, -1) and pose.is_exact
    assert pose.apply((1, 0)) == (5, 2)


def test_rest_on_snaps_along_the_normal_keeping_x():
    pose = final("{x: 5, y: 7, rest_on: base}")
    assert (pose.x, pose.y, pose.theta) == (5, Fraction(3, 2), 0) and pose.is_exact
    assert pose.rule == "rest_on base"


def test_rest_on_without_x_or_y_is_refused():
    with pytest.raises(SceneFileError, match=r"frames\[0\]: rest_on base needs x \(or y\)"):
        final("{rest_on: base}")
    assert final("{y: 7, rest_on: base}").x == 0  # a y given: the edge is placed as written
    assert final("{rest_on: base, touch: base.left}").rule == "rest_on base; touch base.left"


def test_rest_on_snaps_to_the_edge_not_its_line():
    # beside the base's right end: resting on its line would touch nothing
    with pytest.raises(SceneFileError, match=r"rest_on: the part is not over the edge base"):
        final("{x: 12, rest_on: base}")
    # a block wider than the post's top, turned: the lowest point over the top rests on
    # it (the post's corner under the block's bottom edge), not the lowest vertex
    pose = final("{x: 1.25, rest_on: post}")
    assert (pose.x, pose.y) == (Fraction(5, 4), Fraction(7, 2))  # level: on the post top
    tilted = final("{x: 1.25, y: 9, theta: 10, rest_on: post}")
    cos, sin = tilted.cos_sin()
    corners = [(tilted.x + cos * x - sin * y, tilted.y + sin * x + cos * y)
               for x, y in [(-1, -0.5), (1, -0.5)]]  # fmt: skip
    assert min(y for _, y in corners) < 3  # the lowest vertex hangs below the post top
    bottom_at_post = corners[0][1] + (1 - corners[0][0]) * (
        (corners[1][1] - corners[0][1]) / (corners[1][0] - corners[0][0])
    )
    assert bottom_at_post == pytest.approx(3)  # the bottom edge on the post's left corner


def test_touch_snaps_to_the_edge_not_its_line():
    from apo_sym.apo.scene_rules import _lowest_over

    square = [(Fraction(0), Fraction(0)), (Fraction(1), Fraction(0)),
              (Fraction(1), Fraction(1)), (Fraction(0), Fraction(1))]  # fmt: skip
    high = ((Fraction(5), Fraction(2)), (Fraction(5), Fraction(3)))  # above its path
    assert _lowest_over(square, high, (Fraction(-1), Fraction(0)), (1, 0)) is None
    low = ((Fraction(5), Fraction(1, 2)), (Fraction(5), Fraction(3)))
    assert _lowest_over(square, low, (Fraction(-1), Fraction(0)), (1, 0)) == -1
    pose = final("{x: 5, rest_on: base, touch: post.right}")
    assert pose.x == Fraction(5, 2)  # slid left until touching the post's right side


def test_side_lays_an_edge_flat_on_a_slanted_edge_exactly():
    # the ramp's slanted edge (9, 1) -> (9, 3) -> (6, 1): its hypotenuse has slope 2/3,
    # length sqrt(13); a 3-4-5 triangle's hypotenuse is rational, so is the rotation
    tri = "  - {name: block, polygon: [[0, 0], [4, 0], [0, 3]], storage: {x: 3, rest_on: shelf}}"
    pose = final("{x: 6, y: 3, rest_on: ramp.e2, side: e1}", part=tri)
    assert pose.rotation is None  # sqrt(13) * 5 is not rational: the angle is a float
    a, b = (9, 3), (6, 1)
    tip = pose.apply((4, 0)), pose.apply((0, 3))
    for p in tip:  # both ends of the part's edge lie on the ramp's line
        cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
        assert abs(cross) < 1e-12
    # resting on a horizontal edge with a 3-4-5 hypotenuse: an exact rational rotation
    pose = final("{x: 5, rest_on: base, side: e1}", part=tri)
    assert pose.rotation == (Fraction(-4, 5), Fraction(-3, 5)) and pose.is_exact
    ends = [pose.apply(v) for v in ((4, 0), (0, 3))]
    assert [p[1] for p in ends] == [1, 1]  # exactly on the base's top, y = 1


def test_touch_slides_along_the_resting_edge():
    pose = final("{rest_on: base, side: bottom, touch: post.right}")
    assert (pose.x, pose.y) == (Fraction(5, 2), Fraction(3, 2))  # left side on x = 1.5
    assert pose.rule == "rest_on base side bottom; touch post.right"


def test_frames_offset_and_turn():
    pose = final("{frame: corner, x: 0, y: -1, theta: -90}")
    assert (pose.x, pose.y, pose.theta) == (7, 1, 0)
    pose = final("{x: 5, rest_on: base, offset: [0, 0.5]}")
    assert (pose.x, pose.y) == (5, 2)
    pose = final("{x: 5, rest_on: base, turn: {angle: 90, about: v0}}")
    # the lower-left corner (4, 1) stays; the block now stands on its right side
    assert pose.is_exact and pose.apply((-1, Fraction(-1, 2))) == (4, 1)
    pose = final("{x: 5, rest_on: base, turn: {angle: 30, about: v0}}")
    assert pose.theta == 30 and isinstance(pose.x, float)
    assert pose.apply((-1, Fraction(-1, 2))) == pytest.approx((4, 1))
    assert pose.rule == "rest_on base; turn 30 deg about v0"


LATCH = "  - {name: block, rectangle: {width: 4, height: 0.5}, storage: {x: 3, rest_on: shelf}}"


def test_turn_until_swings_a_latch_shut_without_an_angle():
    # the bar lies on the base, x from 2 to 6; swung up about its left corner (2, 1), its
    # upper right corner first touches the underside y = 2.5 of a catch above its right end
    text = BASE.format(
        units="",
        parts=LATCH,
        observations="  - part: block\n    frames: [{x: 4, rest_on: base, turn: "
        "{until: catch.bottom, sense: ccw, about: v0}}]",
    ).replace(
        "      - {name: post,",
        "      - {name: catch, polygon: [[5, 2.5], [8, 2.5], [8, 3], [5, 3]]}\n"
        "      - {name: post,",
    )
    pose = parse_scene_text(text).observations[0].final
    corners = [pose.apply(v) for v in parse_scene_text(text).parts[0].polygon]
    assert corners[0] == pytest.approx((2, 1), abs=1e-12)  # the hinge corner stays
    assert max(y for _, y in corners) == pytest.approx(2.5, abs=1e-12)  # touches the catch
    import math

    expected = math.degrees(math.asin(1.5 / math.hypot(4, 0.5)) - math.atan2(0.5, 4))
    assert pose.theta == pytest.approx(expected, abs=1e-9)  # 1 + 4 sin t + 0.5 cos t = 2.5
    assert pose.rule == "rest_on base; turn ccw until catch.bottom about v0"
    far = text.replace(
        "[[5, 2.5], [8, 2.5], [8, 3], [5, 3]]", "[[5, 7], [8, 7], [8, 7.5], [5, 7.5]]"
    )
    with pytest.raises(SceneFileError, match=r"turning ccw about v0 never touches catch.bottom"):
        parse_scene_text(far)  # out of the bar's reach


def test_part_edges_of_assembled_parts_can_be_rested_on():
    parts = (
        BLOCK
        + "\n  - {name: cap, rectangle: {width: 1, height: 1}, storage: {x: 7, rest_on: shelf}}"
    )
    spec = build(
        parts,
        "  - {part: block, frames: [{x: 5, rest_on: base}]}\n"
        "  - {part: cap, frames: [{x: 5, rest_on: block.top}]}",
    )
    cap = spec.observations[1].final
    assert (cap.x, cap.y) == (5, Fraction(5, 2))


def test_a_snap_onto_an_assembled_part_uses_its_localised_pose():
    # the block is observed 0.004 inch high and tilted 0.08 degree; the planner
    # localises it flat on the base, and the cap snapped onto it rests on that pose,
    # not on the observation error (which would add to the cap's own)
    parts = (
        BLOCK
        + "\n  - {name: cap, rectangle: {width: 1, height: 1}, storage: {x: 7, rest_on: shelf}}"
    )
    spec = build(
        parts,
        "  - {part: block, frames: [{x: 5, rest_on: base, offset: [0, 0.004], "
        "turn: {angle: 0.08}}]}\n"
        "  - {part: cap, frames: [{x: 5, rest_on: block.top, side: bottom}]}",
    )
    block, cap = spec.observations[0].final, spec.observations[1].final
    assert block.y == pytest.approx(1.504) and block.theta == Fraction(8, 100)
    assert (cap.x, cap.y, cap.theta) == (5, Fraction(5, 2), 0)
    assert cap.rule == "rest_on block.top side bottom (as localised)"


def test_primitives_and_edge_names():
    square = tuple((Fraction(x), Fraction(y)) for x, y in [(0, 0), (2, 0), (2, 2), (0, 2)])
    assert [edge_of(square, n) for n in ("bottom", "right", "top", "left", "e3")] == [0, 1, 2, 3, 3]
    with pytest.raises(SceneFileError, match="no top edge"):
        edge_of(((0, 0), (2, 0), (1, 1)), "top")
    notch = [(0, 0), (3, 0), (3, 2), (2, 2), (2, 1), (1, 1), (1, 2), (0, 2)]
    with pytest.raises(SceneFileError, match="top is ambiguous"):
        edge_of([(Fraction(x), Fraction(y)) for x, y in notch], "top")
    with pytest.raises(SceneFileError, match="unknown edge 'lid'"):
        edge_of(square, "lid")
    ell = (
        "  - {name: block, l_shape: {width: 3, height: 2, thickness: 0.5}, "
        "grasps: [{x: 1, y: 0.25}], storage: {x: 3, rest_on: shelf}}"
    )
    spec = build(ell, "  - {part: block, frames: [{x: 3, rest_on: base}]}")
    part = spec.parts[0]
    assert len(part.polygon) == 6 and edge_of(part.polygon, "foot_top", part.edge_names) == 2
    assert edge_of(part.polygon, "top", part.edge_names) == 4


@pytest.mark.parametrize("sides", [3, 4, 5, 6, 8])
def test_regular_polygons_are_rational_symmetric_and_on_their_circle(sides):
    pts = regular_polygon_points(sides, Fraction(2))
    assert all(isinstance(c, Fraction) for p in pts for c in p)
    assert all(x * x + y * y == 4 for x, y in pts)
    assert pts[0][1] == pts[1][1] and pts[0][0] == -pts[1][0]  # bottom edge level, centred
    assert {(-x, y) for x, y in pts} == set(pts)
    if sides % 2 == 0:
        assert {(-x, -y) for x, y in pts} == set(pts)
    import math

    for k, (x, y) in enumerate(pts):
        ideal = -math.pi / 2 - math.pi / sides + 2 * math.pi * k / sides
        assert math.dist((float(x), float(y)), (2 * math.cos(ideal), 2 * math.sin(ideal))) < 1e-8


def test_default_grasp_is_the_centroid():
    assert build(BLOCK, "  - {part: block, frames: [{x: 5, rest_on: base}]}").parts[0].grasps[
        0
    ] == (Grasp(0, 0))


@pytest.mark.parametrize(
    ("frame", "match"),
    [
        ("{rest_on: gear}", r"frames\[0\]\.rest_on: unknown body 'gear' at the work table"),
        ("{rest_on: base.lid}", r"rest_on: base: unknown edge 'lid'"),
        ("{rest_on: base, touch: base.top}", r"touch: base.top is parallel to base"),
        ("{rest_on: base, side: bottom, theta: 3}", r"theta: give either theta or side"),
        ("{frame: nowhere, x: 1}", r"frame: unknown frame 'nowhere' \(frames here: corner\)"),
        ("{rest_on: base, turn: {angle: 5, about: v9}}", r"vertex v9 does not exist"),
        ("{side: bottom}", r"'rest_on' is a dependency of 'side'"),
    ],
)
def test_bad_rules_name_the_field(frame, match):
    with pytest.raises(SceneFileError, match=match):
        final(frame)


def test_check_scene_data_reports_every_problem():
    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    data["parts"][0]["polygon"] = [[0, 0], [2, 2], [2, 0], [0, 2]]
    data["observations"][0]["part"] = "gear"
    data["tables"]["work_table"]["fixtures"][0]["name"] = "fence"
    _, problems = check_scene_data(data, source="s")
    assert len(problems) == 3
    assert any("name 'fence' is already used" in p for p in problems)
    assert any("self-intersection" in p.lower() for p in problems)
    assert any("unknown part 'gear'" in p for p in problems)
    # schema problems: all of them, one line each
    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    data["robot"]["arm"] = 0
    data["parts"][0]["colour"] = "red"
    del data["observations"]
    spec, problems = check_scene_data(data, source="s")
    assert spec is None and len(problems) == 3
    assert all(p.startswith("s: ") and "\n" not in p for p in problems)


def test_scene_problems_geometry():
    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    data["parts"].append(
        {
            "name": "twin",
            "polygon": [[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]],
            "storage": {"x": 4, "y": 1.5, "theta": 0},
        }
    )
    data["observations"].append({"part": "twin", "frames": [{"x": 12, "y": 1, "theta": 0}]})
    _, problems = check_scene_data(data, source="s")
    assert problems == [
        "s: parts[1].storage: twin overlaps block at the parts table (area 1 inch²)",
        "s: observations[1].frames[0]: twin is not on the work table",
    ]
    touching = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)  # resting on the fence is no overlap
    assert check_scene_data(touching)[1] == []


@given(
    p=st.integers(1, 6),
    q=st.integers(0, 5),
    k=st.fractions(Fraction(1, 4), 3, max_denominator=8),
    w=st.fractions(Fraction(1, 4), 3, max_denominator=8),
    h=st.fractions(Fraction(1, 4), 3, max_denominator=8),
    along=st.fractions(0, 1, max_denominator=8),
    flip=st.booleans(),
)
def test_rest_on_with_side_is_exact_on_any_rational_direction(p, q, k, w, h, along, flip):
    """A part laid by ``side`` on an edge whose direction has a rational length lies on
    it exactly: both ends of its side on the edge's line, every vertex on the outside,
    the side running opposite to the edge (checked in exact arithmetic)."""
    v = (p * p - q * q, 2 * p * q) if not flip else (-2 * p * q, p * p - q * q)
    v = (k * v[0], k * v[1])
    a = (Fraction(0), Fraction(0))
    b = (a[0] + v[0], a[1] + v[1])
    c = (a[0] + v[0] / 2 - v[1], a[1] + v[1] / 2 + v[0])  # on the left: the triangle is CCW
    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    data["tables"]["work_table"]["fixtures"] = [
        {"name": "ramp", "polygon": [list(t) for t in (a, b, c)]}  # exact numbers as data
    ]
    x0, y0 = a[0] + along * v[0], a[1] + along * v[1]
    data["parts"][0]["polygon"] = [[0, 0], [w, 0], [w, h], [0, h]]
    data["observations"][0]["frames"] = [{"x": x0, "y": y0, "rest_on": "ramp.e0", "side": "bottom"}]
    pose = scene_from_data(data).observations[0].final
    assert pose.is_exact
    n = (v[1], -v[0])
    corners = [pose.apply(t) for t in [(0, 0), (w, 0), (w, h), (0, h)]]
    for end in corners[:2]:
        assert v[0] * (end[1] - a[1]) - v[1] * (end[0] - a[0]) == 0
    assert all(n[0] * (t[0] - a[0]) + n[1] * (t[1] - a[1]) >= 0 for t in corners)
    side = (corners[1][0] - corners[0][0], corners[1][1] - corners[0][1])
    assert side[0] * v[0] + side[1] * v[1] < 0


def test_yaml_decimals_keep_every_digit():
    text = EXAMPLE.read_text().replace("grasp_height: 1.08", "grasp_height: 1.0000000000000000001")
    spec = parse_scene_text(text)
    assert spec.robot.grasp_height == Fraction(10**19 + 1, 10**19)  # a float would give 1
    bad = EXAMPLE.read_text().replace("safe_height: 4.0", "safe_height: -1.5")
    with pytest.raises(SceneFileError, match=r"robot\.safe_height: -1\.5 is less than or equal"):
        parse_scene_text(bad)
    with pytest.raises(SceneFileError, match=r"parts\[0\]\.storage\.x: inf is not a finite number"):
        parse_scene_text(EXAMPLE.read_text().replace("storage: {x: 2.5,", "storage: {x: .inf,"))


FRICTION_SCENE = """
friction: 0.8
workspace:
  obstacles: [{name: pillar, polygon: [[14, 0], [15, 0], [15, 1], [14, 1]], friction: 0.6}]
"""


def test_friction_is_read_exactly_with_the_bodies_own():
    data = {**copy.deepcopy(EXAMPLE_MINIMAL_SCENE), **yaml.safe_load(FRICTION_SCENE)}
    data["parts"][0]["friction"] = 1.25
    data["tables"]["work_table"]["fixtures"][0]["friction"] = 0
    spec = parse_scene_text(json.dumps(data, default=str))
    assert spec.friction == Fraction(4, 5) and spec.body_friction == spec.table_friction
    assert spec.parts[0].friction == Fraction(5, 4)
    assert spec.work_table.fixtures[0].friction == 0
    assert spec.parts_table.fixtures[0].friction is None  # the scene's
    assert spec.obstacles[0].friction == Fraction(3, 5)
    # a decimal is the exact rational written, in YAML as in JSON
    assert parse_scene_text(yaml.safe_dump(data)).friction == Fraction(4, 5)


def test_friction_defaults_when_the_scene_gives_none():
    spec = scene_from_data(EXAMPLE_MINIMAL_SCENE)
    assert spec.friction is None and spec.parts[0].friction is None
    assert (spec.body_friction, spec.table_friction) == (Fraction(3, 10), Fraction(1, 4))


@pytest.mark.parametrize(
    "where", ["friction", "parts__0__friction", "tables__work_table__fixtures__0__friction"]
)
@pytest.mark.parametrize(
    "text, problem",
    [
        ("-0.1", "-0.1 is less than the minimum of 0"),
        (".nan", "nan is not a finite number"),
        (".inf", "inf is not a finite number"),
        ("high", "'high' is not of type 'number'"),
        ("[0.3]", "[0.3] is not of type 'number'"),
        ("true", "True is not of type 'number'"),
        ("null", "None is not of type 'number'"),
    ],
)
def test_bad_friction_is_one_problem_naming_its_field(where, text, problem):
    data = scene(**{where: yaml.safe_load(text)})
    field = where.replace("__0__", "[0].").replace("__", ".")
    _, problems = check_scene_data(data, source="s")
    assert problems == [f"s: {field}: {problem}"]
    with pytest.raises(SceneFileError, match=f"^s: {re.escape(field)}: "):
        scene_from_data(data, source="s")


def test_nan_friction_in_json_is_malformed():
    data = json.dumps(EXAMPLE_MINIMAL_SCENE)[:-1] + ', "friction": NaN}'
    with pytest.raises(SceneFileError, match="malformed JSON: NaN is not a number"):
        parse_scene_text(data, fmt="json")


@pytest.mark.parametrize("load", ["planar", "spatial"])
def test_both_scene_loaders_read_a_file_bounded(tmp_path, load):
    """The planar and the spatial loader share one bounded reader of the file."""
    from apo_sym.apo3d import load_spatial_scene_file

    reader = load_scene_file if load == "planar" else load_spatial_scene_file
    (tmp_path / "bin.yaml").write_bytes(b"\xff\xfe")
    with pytest.raises(SceneFileError, match=r"bin\.yaml: not UTF-8 text"):
        reader(tmp_path / "bin.yaml")
    with pytest.raises(SceneFileError, match="scene file larger than 1048576 bytes"):
        reader("/dev/zero")


@pytest.mark.parametrize("load", ["planar", "spatial"])
@pytest.mark.parametrize("path", [None, 3, ""])
def test_scene_loaders_refuse_a_path_that_is_no_file_name(load, path):
    """None, a number or an empty name is one InvalidInputError, not a TypeError."""
    from apo_sym.apo3d import load_spatial_scene_file
    from apo_sym.errors import InvalidInputError

    reader = load_scene_file if load == "planar" else load_spatial_scene_file
    with pytest.raises(InvalidInputError, match="scene file"):
        reader(path)
