"""Parts, poses and contact detection (exact and float paths)."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest

from apo_sym import Contact, InexactInputError, classify
from apo_sym.errors import InvalidGeometryError
from apo_sym.geometry.scene import (
    CONTACT_DISTANCE_TOLERANCE,
    Part,
    Pose,
    Scene,
    detect_contacts,
)

TABLE = Part("table", [(-5, -1), (5, -1), (5, 0), (-5, 0)])
CORNER = Part("corner", [(-2, -2), (10, -2), (10, 0), (0, 0), (0, 10), (-2, 10)])


def square(x=0, y=0, size=1, name="block"):
    return Part(name, [(x, y), (x + size, y), (x + size, y + size), (x, y + size)])


def contact_list(scene):
    return [(c.point, c.normal) for c in scene.contacts()]


# --- geometry validation -------------------------------------------------------------


@pytest.mark.parametrize(
    ("vertices", "match"),
    [
        ([(0, 0), (1, 0)], "at least 3 vertices"),
        ([(0, 0), (1, 0), (0, 0), (0, 1)], "repeats vertex 0"),
        ([(0, 0), (1, 1), (2, 2)], "zero area"),
        ([(0, 0), (3, 0), (0, 2), (2, 3)], "self-intersecting"),
        ([(0, 0), (1, 0), (2, 0), (2, 1)], "collinear; drop the middle one"),
        ([(0, 0), (1, 0), (math.nan, 1)], "must be finite"),
        ([(0, 0), (1, 0), ("a", 1)], "must be a number"),
        ([(0, 0), (1, 0), (1, 1, 1)], "2 coordinates"),
        ("abc", "sequence of"),
        ([(0.0, 0.0), (3.0, 0.0), (0.0, 2.0), (2.0, 3.0)], "self-intersecting"),
        ([(0.0, 0.0), (1.0, 0.0), (0.5, 1e-13)], "zero area"),
    ],
)
def test_invalid_polygons_are_rejected(vertices, match):
    with pytest.raises(InvalidGeometryError, match=match):
        Part("p", vertices)


def test_bowtie_touching_itself_at_a_vertex_is_rejected():
    with pytest.raises(InvalidGeometryError, match="self-intersecting"):
        Part("p", [(0, 0), (6, 0), (6, 6), (0, 6), (6, 3)])  # vertex 4 on edge 1


def test_orientation_is_normalised_and_exactness_tracked():
    cw = Part("p", [(0, 0), (0, 1), (1, 1), (1, 0)])
    assert cw.vertices == ((0, 0), (1, 0), (1, 1), (0, 1))
    assert cw.exact and not Part("q", [(0.0, 0), (1, 0), (0, 1)]).exact
    assert not cw.placed(Pose(0, 0, 0.3)).exact


def test_pose_exact_rotation_and_errors():
    p = Pose.from_cos_sin(1, 0, cos=(3, 5), sin=(4, 5))
    assert p.is_exact and p.apply((5, 0)) == (4, 4)
    assert math.isclose(p.theta, math.atan2(4, 3))
    with pytest.raises(InvalidGeometryError, match=r"cos² \+ sin² = 1"):
        Pose.from_cos_sin(0, 0, cos=1, sin=1)
    with pytest.raises(InvalidGeometryError, match="either theta or"):
        Pose(0, 0, 0.5, Fraction(3, 5), Fraction(4, 5))
    with pytest.raises(InvalidGeometryError, match="must be finite"):
        Pose(math.inf, 0)
    with pytest.raises(InexactInputError, match="must be exact"):
        Pose.from_cos_sin(0.5, 0)
    with pytest.raises(InvalidGeometryError, match="pose must be a Pose"):
        Part("p", [(0, 0), (1, 0), (0, 1)], pose=(0, 0, 0))


def test_pose_then_composes_rotations_exactly():
    quarter = Pose().then(Fraction(0), Fraction(1), (1, 0))  # rotate 90° about (1, 0)
    assert quarter.apply((0, 0)) == (1, -1)
    assert quarter.then(Fraction(0), Fraction(1), (1, 0)).apply((0, 0)) == (2, 0)


# --- contact detection -----------------------------------------------------------------


def test_edge_on_edge_gives_two_contacts_at_the_segment_ends():
    scene = Scene(square(1, 0, 2), (TABLE,))
    assert contact_list(scene) == [((1, 0), (0, 1)), ((3, 0), (0, 1))]
    assert classify(scene.contacts()).name == "A1"


def test_partial_overlap_ends_are_object_and_environment_vertices():
    # the block hangs over the table's right end: shared segment [4, 5]
    scene = Scene(square(4, 0, 2), (TABLE,))
    detected = scene.detected()
    assert [(d.contact.point, d.vertex_owner) for d in detected] == [
        ((4, 0), "object"),
        ((5, 0), "environment"),
    ]
    assert all(d.contact.normal == (0, 1) for d in detected)


def test_environment_vertex_on_object_edge_has_inward_object_normal():
    tooth = Part("tooth", [(0, 2), (1, 4), (-1, 4)])
    obj = Part("wedge", [(-2, 2), (0, 0), (2, 2)])
    scene = Scene(obj, (TABLE, tooth))
    assert contact_list(scene) == [((0, 0), (0, 1)), ((0, 2), (0, -1))]
    d = scene.detected()[1]
    assert (d.vertex_owner, d.vertex_part, d.edge_part) == ("environment", "tooth", "wedge")
    assert classify(scene.contacts()).name == "C"


def test_flush_at_the_table_end_gives_one_contact_per_shared_vertex():
    # vertex-on-vertex: the side edge of the table does not separate the bodies
    scene = Scene(square(4, 0, 1), (TABLE,))
    assert contact_list(scene) == [((4, 0), (0, 1)), ((5, 0), (0, 1))]


def test_vertex_in_concave_corner_touches_both_edges():
    obj = Part("tri", [(0, 0), (2, 1), (1, 2)])
    assert contact_list(Scene(obj, (CORNER,))) == [((0, 0), (0, 1)), ((0, 0), (1, 0))]


def test_corner_against_corner_gives_one_contact_per_separating_line():
    scene = Scene(square(1, 1, 1), (square(0, 0, 1, "env"),))
    assert sorted(contact_list(scene)) == [((1, 1), (0, 1)), ((1, 1), (1, 0))]


def test_separated_and_single_vertex_contacts():
    assert Scene(square(0, 1, 1), (TABLE,)).contacts() == ()
    tri = Part("tri", [(0, 0), (3, 1), (1, 3)])
    assert contact_list(Scene(tri, (TABLE,))) == [((0, 0), (0, 1))]


def test_normals_are_primitive_integer_directions():
    slope = Part("slope", [(0, 0), (4, 0), (0, 4)])  # hypotenuse x + y = 4
    obj = Part("tri", [(2, 2), (4, 3), (3, 4)])
    ((point, normal),) = contact_list(Scene(obj, (slope,)))
    assert point == (2, 2) and normal == (1, 1)


def test_contacts_are_invariant_under_an_exact_rigid_motion():
    pose = Pose.from_cos_sin(3, -2, cos=(3, 5), sin=(4, 5))
    obj, env = square(0, 0, 1), Part("e", [(-3, -1), (3, -1), (3, 0), (-3, 0)])
    moved = Scene(obj.placed(pose), (env.placed(pose),))
    assert len(moved.contacts()) == 2
    assert classify(moved.contacts()).name == "A1"


def test_float_path_uses_the_distance_tolerance():
    near = square(0, CONTACT_DISTANCE_TOLERANCE / 2, 1).placed(Pose(0.0, 0.0))
    far = square(0, 0, 1).placed(Pose(0.0, 10 * CONTACT_DISTANCE_TOLERANCE))
    contacts = Scene(near, (TABLE,)).contacts()
    assert len(contacts) == 2 and not contacts[0].exact
    assert math.isclose(math.hypot(*contacts[0].normal), 1)
    assert Scene(far, (TABLE,)).contacts() == ()


def test_float_path_after_a_float_rotation():
    # a square tipped by 30° about its left corner keeps that vertex on the table
    tipped = square(0, 0, 1).placed(Pose(0, 0, math.pi / 6))
    ((c,),) = [Scene(tipped, (TABLE,)).contacts()]
    assert isinstance(c, Contact) and math.isclose(c.normal[1], 1)


def test_scene_rejects_non_parts():
    with pytest.raises(InvalidGeometryError, match="holds Part objects"):
        Scene(square(), ((0, 0),))
    with pytest.raises(InvalidGeometryError, match="takes Part objects"):
        detect_contacts(square(), ["table"])
