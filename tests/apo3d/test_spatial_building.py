"""Spatial scene files: shapes, exact poses, placement rules, meshes, one line per problem."""

from __future__ import annotations

import copy
import math
from decimal import Decimal
from fractions import Fraction

import numpy as np
import pytest
import yaml

from apo_sym.apo.scene_reading import read_scene_data
from apo_sym.apo3d import (
    CUBE_OBJ,
    EXAMPLE_SPATIAL_SCENE,
    check_spatial_scene_data,
    load_spatial_scene_file,
    mesh_text_obj,
    parse_spatial_scene_text,
    spatial_scene_from_data,
    volume6,
)
from apo_sym.errors import SceneFileError
from apo_sym.solids import ConvexPolyhedron, detect_contacts
from tests.support.paths import ROOT

INCH = Fraction(1)


def _scene(**part):
    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    data["parts"][0] = {"name": "block", "storage": {"x": 3, "y": 3, "rest_on": "table"}, **part}
    return data


def test_example_scene_rests_exactly():
    spec = spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE)
    final = spec.observations[0].final
    assert final.pose.translation == (2, 1, 1)  # the unit box centred: half above z = 1/2
    assert final.rule == "rest_on plate.top" and final.exact


@pytest.mark.parametrize(
    ("shape", "pieces", "vertices"),
    [
        ({"box": {"size": [1, 2, 3]}}, 1, 8),
        ({"prism": {"polygon": [[0, 0], [2, 0], [2, 2], [1, 1], [0, 2]], "height": 1}}, 3, 18),
        ({"regular_prism": {"sides": 6, "radius": 1, "height": 1}}, 1, 12),
        ({"wedge": {"length": 2, "width": 1, "height": 1}}, 1, 6),
        ({"hull": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0.1, 0.1, 0.1]]}, 1, 4),
        (
            {
                "union": [
                    {"box": {"size": [1, 1, 1]}},
                    {"wedge": {"length": 1, "width": 1, "height": 1}},
                ]
            },
            2,
            14,
        ),
    ],
)
def test_shapes_become_exact_convex_pieces(shape, pieces, vertices):
    spec = spatial_scene_from_data(_scene(**shape))
    solid = spec.parts[0].solid
    assert len(solid.pieces) == pieces
    assert sum(len(p.vertices) for p in solid.pieces) == vertices
    assert all(isinstance(c, Fraction) for p in solid.pieces for v in p.vertices for c in v)


def test_millimetres_are_inches_exactly():
    data = _scene(box={"size": [25.4, 25.4, 25.4]})
    data["units"] = "mm"
    data["tables"]["work_table"]["fixtures"][0]["box"] = {
        "size": [254, 254, 12.7],
        "corner": [0, 0, 0],
    }
    data["observations"][0]["frames"] = [{"x": 50.8, "y": 25.4, "rest_on": "plate"}]
    spec = spatial_scene_from_data(data)
    assert spec.observations[0].final.pose.translation == (2, 1, 1)
    assert spec.units == ("mm", "deg")


def test_rotations_exact_for_quarter_turns_and_quaternions():
    data = _scene(box={"size": [2, 1, 1]})
    data["observations"][0]["frames"] = [
        {"x": 2, "y": 2, "z": 3, "rpy": [90, 0, 90]},
        {"x": 2, "y": 2, "z": 3, "quaternion": [1, 0, 0, 1]},  # 90° about z
        {"x": 2, "y": 2, "z": 3, "rpy": [0, 0, 30]},
    ]
    frames = spatial_scene_from_data(data).observations[0].frames
    r = frames[0].pose.rotation  # Rz(90) Rx(90): x -> y, y -> z, z -> x
    assert r == ((0, 0, 1), (1, 0, 0), (0, 1, 0)) and frames[0].exact
    assert frames[1].pose.rotation[0] == (0, -1, 0) and frames[1].exact
    assert not frames[2].exact and frames[2].rpy_degrees()[2] == pytest.approx(30, abs=1e-6)
    assert frames[0].rpy_degrees() == pytest.approx((90, 0, 90))


def test_rest_on_and_touch_make_contacts_exactly():
    data = _scene(box={"size": [1, 1, 1]})
    plate = data["tables"]["work_table"]["fixtures"]
    plate.append({"name": "wall", "box": {"size": [1, 6, 2], "corner": [6, 0, 0]}})
    data["observations"][0]["frames"] = [
        {"x": 2, "y": 3, "rest_on": "plate", "touch": "wall.left", "rpy": [0, 0, 30]}
    ]
    spec = spatial_scene_from_data(data)
    solid = spec.parts[0].placed(spec.observations[0].final)
    bodies = spec.work_table.bodies()
    assert detect_contacts(solid, bodies["plate"]) and detect_contacts(solid, bodies["wall"])
    assert max(v[0] for p in solid.pieces for v in p.vertices) == 6


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            lambda d: d["observations"][0]["frames"][1].update(rest_on="nowhere"),
            "observations[0].frames[1].rest_on: unknown body 'nowhere' at the work table",
        ),
        (
            lambda d: d["observations"][0]["frames"][1].update(rest_on="plate.f99"),
            "observations[0].frames[1].rest_on: plate has no face 'f99'",
        ),
        (
            lambda d: d["observations"][0]["frames"][1].update(x=9, y=9),
            "observations[0].frames[1].rest_on: after snapping, the part does not touch plate",
        ),
        (
            lambda d: (
                d["tables"]["work_table"]["fixtures"][0].update(name="block")
                or d["observations"][0]["frames"][1].update(rest_on="table")
            ),
            "tables.work_table.fixtures[0].name: name 'block' is already used by parts[0].name",
        ),
        (
            lambda d: d["observations"][0].update(part="ghost"),
            "observations[0].part: unknown part 'ghost'",
        ),
        (
            lambda d: d["parts"][0].update(box={"size": [1, 0, 1]}),
            "parts[0].box.size: every edge length must be positive",
        ),
        (
            lambda d: (
                d["parts"][0].pop("box")
                and d["parts"][0].update(hull=[[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
            ),
            "parts[0].hull: the points lie on one plane",
        ),
        (
            lambda d: d["observations"][0]["frames"][0].update(quaternion=[0, 0, 0, 0]),
            "the quaternion (0, 0, 0, 0) has no rotation",
        ),
        (
            lambda d: d["observations"][0]["frames"][0].pop("z"),
            "observations[0].frames[0]: give z, or rest_on to snap it onto a face",
        ),
        (
            lambda d: d["observations"][0]["frames"][0].update(
                rpy=[0, 0, 0], quaternion=[1, 0, 0, 0]
            ),
            "observations[0].frames[0]: give rpy or quaternion, not both",
        ),
        (
            lambda d: d["tables"]["work_table"]["fixtures"][0].update(hull=[[0, 0, 0]] * 4),
            "tables.work_table.fixtures[0]: exactly one shape of box, prism, regular_prism, "
            "wedge, hull, mesh, union (got box, hull)",
        ),
    ],
)
def test_problems_one_line_each_naming_the_field(change, message):
    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    change(data)
    spec, problems = check_spatial_scene_data(data, "s")
    assert spec is None and len(problems) == 1, problems
    assert problems[0].startswith("s: ") and message in problems[0], problems
    with pytest.raises(SceneFileError, match=r"^s: "):
        spatial_scene_from_data(data, "s")


def _mesh_scene(tmp_path, text, name="m.obj"):
    if isinstance(text, str):
        (tmp_path / name).write_text(text)
    else:
        (tmp_path / name).write_bytes(text)
    return check_spatial_scene_data(_scene(mesh={"file": name, "scale": 2}), "s", tmp_path)


def test_convex_mesh_is_one_exact_piece(tmp_path):
    spec, problems = _mesh_scene(tmp_path, CUBE_OBJ)
    assert not problems
    assert spec.parts[0].solid.pieces[0] == ConvexPolyhedron(
        [(x, y, z) for x in (0, 2) for y in (0, 2) for z in (0, 2)]
    )


def test_binary_stl_coordinates_become_the_decimals_written(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    box = trimesh.creation.box((0.1, 0.2, 0.3))
    spec, problems = _mesh_scene(tmp_path, box.export(file_type="stl"), "b.stl")
    assert not problems
    xs = sorted({v[0] for v in spec.parts[0].solid.pieces[0].vertices})
    assert xs == [Fraction(-1, 10), Fraction(1, 10)]  # ±0.05 scaled by 2, exactly


_VERTS = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
_FACES = [
    tuple(int(i) - 1 for i in line.split()[1:])
    for line in CUBE_OBJ.splitlines()
    if line.startswith("f")
]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (mesh_text_obj(_VERTS, _FACES[:-1]), "the mesh is not closed"),
        (mesh_text_obj(_VERTS, [f[::-1] for f in _FACES]), "the triangles face inwards"),
        (mesh_text_obj(_VERTS, [*_FACES[:-1], _FACES[-1][::-1]]), "not"),
        ("v 0 0 0\n", "the file has no triangles"),
    ],
)
def test_bad_meshes_refused_with_one_clear_line(tmp_path, text, message):
    spec, problems = _mesh_scene(tmp_path, text)
    assert spec is None and len(problems) == 1 and message in problems[0], problems
    assert problems[0].startswith("s: parts[0].mesh: m.obj: ")


def test_non_convex_mesh_is_split_into_exact_convex_pieces(tmp_path):
    # an L-shaped prism: two boxes' worth of volume, not its hull's
    pts = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]
    verts = [(x, y, z) for z in (0, 1) for x, y in pts]
    faces = [(0, 2, 1), (0, 3, 2), (0, 5, 3), (3, 5, 4)]
    faces += [(6 + a, 6 + c, 6 + b) for a, b, c in faces]
    for i in range(6):
        j = (i + 1) % 6
        faces += [(i, j, 6 + j), (i, 6 + j, 6 + i)]
    spec, problems = _mesh_scene(tmp_path, mesh_text_obj(verts, faces))
    assert not problems
    pieces = spec.parts[0].solid.pieces  # scaled by 2: a 4 x 2 x 2 foot, a 2 x 2 x 2 upright
    assert sorted(volume6(p) for p in pieces) == [6 * 8, 6 * 16]


def test_missing_mesh_file(tmp_path):
    _, problems = check_spatial_scene_data(_scene(mesh={"file": "no.stl"}), "s", tmp_path)
    assert problems == [f"s: parts[0].mesh: no mesh file {str(tmp_path / 'no.stl')!r}"]


def test_starter_example_loads():
    spec = load_spatial_scene_file(ROOT / "examples" / "spatial" / "peg_in_hole_3d.yaml")
    assert [p.name for p in spec.parts] == ["peg", "lid"]
    assert len(spec.work_table.fixtures[0].pieces) == 4
    lid = spec.observations[1].final.pose.translation
    assert lid[2] == Fraction(30, 1) / Fraction(254, 10) + Fraction(2, 100) / Fraction(254, 10)


def test_face_names_and_fixture_poses():
    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    data["units"] = {"length": "inch", "angle": "rad"}
    fixtures = data["tables"]["work_table"]["fixtures"]
    # a wall turned a quarter about z (exact, as a quaternion) and moved: its front is -y
    fixtures.append(
        {
            "name": "wall",
            "box": {"size": [1, 4, 2], "corner": [0, 0, 0]},
            "pose": {"x": 8, "y": 1, "quaternion": [1, 0, 0, 1]},
        }
    )
    data["observations"][0]["frames"] = [
        {"x": 5, "y": 0.5, "rest_on": "plate.top", "touch": "wall.back"},
        {"x": 2, "y": 2, "z": 3, "rpy": [0, 0, 0.5]},  # radians: not a quarter turn, rounded
    ]
    spec = spatial_scene_from_data(data)
    wall = spec.work_table.bodies()["wall"]
    assert sorted({v[1] for p in wall.pieces for v in p.vertices}) == [1, 2]
    first, second = spec.observations[0].frames
    assert first.pose.translation[1] == Fraction(5, 2)  # slid to the wall's back face y = 2
    assert not second.exact
    assert second.rpy_degrees()[2] == pytest.approx(math.degrees(0.5), abs=1e-5)


def test_touch_parallel_to_the_resting_face_is_refused():
    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    data["observations"][0]["frames"][1]["touch"] = "table.top"
    _, problems = check_spatial_scene_data(data, "s")
    assert problems == [
        "s: observations[0].frames[1].touch: the touched face is parallel to the resting "
        "face: no slide reaches it"
    ]


def test_schema_problems_come_all_at_once():
    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    data["parts"][0]["box"] = {"size": [1, 1]}
    data["observations"][0]["frames"][0]["rpy"] = [0, 0, 0]
    data["observations"][0]["frames"][0]["quaternion"] = [1, 0, 0, 0]
    _, problems = check_spatial_scene_data(data, "s")
    assert len(problems) == 2 and problems[0].startswith("s: observations[0].frames[0]: ")
    assert problems[1].startswith("s: parts[0].box.size: ")


def test_meshes_too_large_are_refused_before_the_work(tmp_path, monkeypatch):
    from apo_sym.apo3d import meshes

    monkeypatch.setattr(meshes, "MESH_FACE_LIMIT", 11)
    _, problems = _mesh_scene(tmp_path, CUBE_OBJ)
    assert problems == ["s: parts[0].mesh: m.obj: more than MESH_FACE_LIMIT = 11 triangles"]
    monkeypatch.setattr(meshes, "MESH_FILE_LIMIT", 100)
    _, problems = _mesh_scene(tmp_path, CUBE_OBJ)
    assert problems == ["s: parts[0].mesh: m.obj: larger than MESH_FILE_LIMIT = 100 bytes"]


def test_observation_noise_is_read_as_the_planar_scene_reads_it():
    from decimal import Decimal

    from apo_sym.apo.scene_spec import ObservationNoise
    from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE, scene_from_data

    noise = {"position": Decimal("0.01"), "angle": Decimal("0.002")}
    units = {"length": "inch", "angle": "rad"}
    planar = {**copy.deepcopy(EXAMPLE_MINIMAL_SCENE), "units": units, "observation_noise": noise}
    spatial = {**copy.deepcopy(EXAMPLE_SPATIAL_SCENE), "units": units, "observation_noise": noise}
    want = ObservationNoise(Fraction(1, 100), Fraction(math.degrees(0.002)))
    assert scene_from_data(planar).observation_noise == want
    assert spatial_scene_from_data(spatial).observation_noise == want
    spatial["observation_noise"] = {"angle": 1}  # position left out: the default
    assert spatial_scene_from_data(spatial).observation_noise.position == Fraction(1, 200)


@pytest.mark.parametrize("space", ["4d", "2d", 3])
def test_a_space_other_than_3d_is_named(space):
    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    data["space"] = space
    _, problems = check_spatial_scene_data(data, "s")
    assert problems == [
        f"s: space: space must be 3d (a planar scene leaves space out), not {space!r}"
    ]


def test_exponent_without_a_dot_is_a_number_in_both_readers():
    # YAML 1.1 reads 1e300 as a string; the shared reader of planar and spatial scene
    # files reads it as YAML 1.2 and JSON do, a number (then bounded like any other)
    assert read_scene_data("a: [1e3, -2E-1, 1_0e2, 1e, e5, '1e3']") == {
        "a": [Decimal(1000), Decimal("-0.2"), Decimal(1000), "1e", "e5", "1e3"]
    }
    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    data["parts"][0]["box"]["size"] = ["1e300", 19, 50]
    text = yaml.safe_dump(data).replace("'1e300'", "1e300")
    with pytest.raises(SceneFileError, match=r"box\.size\[0\]: 1\.000000E\+300 is out of range"):
        parse_spatial_scene_text(text, source="s")
    data["parts"][0]["box"]["size"] = ["1e0", 1, 1]
    spec = parse_spatial_scene_text(yaml.safe_dump(data).replace("'1e0'", "2e1"), source="s")
    assert spec.parts[0].name == data["parts"][0]["name"]


@pytest.mark.parametrize("value", [np.int64(2), np.float64(0.5), np.float32(0.5), np.uint8(2)])
def test_numpy_numbers_in_scene_data_are_read_as_the_numbers_they_hold(value):
    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    data["tables"]["parts_table"]["origin"][0] = value
    data["parts"][0]["box"]["size"][0] = value
    spec, problems = check_spatial_scene_data(data, "s")
    assert not problems, problems
    plain = value.item()  # the same number as a Python int or float
    data["tables"]["parts_table"]["origin"][0] = plain
    data["parts"][0]["box"]["size"][0] = plain
    assert spec == spatial_scene_from_data(data, "s")


def test_a_signalling_nan_in_scene_data_is_one_problem():
    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    data["version"] = Decimal("sNaN")
    _, problems = check_spatial_scene_data(data, "s")
    assert problems == ["s: (top level): a number that cannot be compared (a signalling NaN)"]
