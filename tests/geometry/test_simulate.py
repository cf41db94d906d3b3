"""Finite motions, sweep penetration and the classifier's kinematics on polygons."""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import pytest

from apo_sym import InvalidInputError, classify
from apo_sym.core.freedom import Sense
from apo_sym.errors import InvalidGeometryError
from apo_sym.geometry.scene import Part, Pose, Scene
from apo_sym.geometry.simulate import (
    PENETRATION_AREA_TOLERANCE,
    SWEEP_CHORD_TOLERANCE,
    Rotation,
    Translation,
    execute,
    move,
    penetration_area,
    sweep_penetration_area,
)

TABLE = Part("table", [(-5, -1), (5, -1), (5, 0), (-5, 0)])
BLOCK = Part("block", [(0, 0), (2, 0), (2, 1), (0, 1)])
RESTING = Scene(BLOCK, (TABLE,))


def test_exact_translation_and_rotation_keep_scenes_exact():
    moved = move(RESTING, Translation((Fraction(1, 3), 0)))
    assert moved.exact and moved.obj.world[0] == (Fraction(1, 3), 0)
    turned = move(RESTING, Rotation((2, 0), Fraction(-1, 2)))  # cos 3/5, sin -4/5
    assert turned.exact and turned.obj.world[0] == (Fraction(4, 5), Fraction(8, 5))


def test_sliding_keeps_both_contacts_and_does_not_penetrate():
    r = execute(RESTING, Translation((1, 0)))
    assert not r.penetrates and classify(r.contacts).name == "A1"


def test_lifting_detaches_and_pressing_penetrates():
    up = execute(RESTING, Translation((0, Fraction(1, 10))))
    assert not up.penetrates and up.contacts == ()
    down = execute(RESTING, Translation((0, Fraction(-1, 100))))
    assert down.penetrates and down.sweep_penetration > PENETRATION_AREA_TOLERANCE


def test_translation_sweep_catches_passing_through_a_thin_wall():
    wall = Part("wall", [(3, 0), (Fraction(31, 10), 0), (Fraction(31, 10), 5), (3, 5)])
    scene = Scene(BLOCK.placed(Pose(0, 1)), (wall,))
    jump = Translation((5, 0))  # the end pose is clear of the wall, the path is not
    assert penetration_area(move(scene, jump)) == 0
    assert execute(scene, jump).penetrates


def test_rotation_sweep_catches_an_obstacle_passed_on_the_way():
    # turning 180° about the left corner swings the block through the post above it
    post = Part("post", [(-Fraction(1, 10), 2), (Fraction(1, 10), 2), (0, 3)])
    scene = Scene(BLOCK, (TABLE, post))
    half_turn = Rotation((0, 0), Fraction(1000))  # almost π
    end = move(scene, half_turn)
    assert penetration_area(end) > PENETRATION_AREA_TOLERANCE  # it ends inside the table
    quarter = Rotation((0, 0), Fraction(1))  # 90° CCW: upright, left of the post
    assert execute(scene, quarter).penetrates
    assert sweep_penetration_area(scene, quarter) > PENETRATION_AREA_TOLERANCE


def test_tipping_about_a_corner_keeps_one_contact():
    cw = execute(RESTING, Rotation((2, 0), Fraction(-1, 10)))
    assert not cw.penetrates and [c.point for c in cw.contacts] == [(2, 0)]
    ccw = execute(RESTING, Rotation((2, 0), Fraction(1, 10)))
    assert ccw.penetrates


def test_float_rotation_by_angle():
    r = Rotation.by_angle((0, 0), 0.2)
    assert not r.exact and r.sense is Sense.CCW and math.isclose(r.angle, 0.2)
    assert execute(RESTING, Rotation.by_angle((0, 0), 0.2)).penetrates is False
    with pytest.raises(InvalidInputError, match=r"\(-π, π\)"):
        Rotation.by_angle((0, 0), 4.0)


def test_motion_validation_errors():
    with pytest.raises(InvalidInputError, match="pair"):
        Translation(1)
    with pytest.raises(InvalidInputError, match="finite"):
        Translation((math.nan, 0))
    with pytest.raises(InvalidInputError, match="must be a number"):
        Rotation((0, 0), "x")
    with pytest.raises(InvalidInputError, match="Translation or Rotation"):
        move(RESTING, (1, 0))


def test_too_many_sweep_samples_is_refused():
    far = Scene(BLOCK.placed(Pose(10**6, 0)), (TABLE,))
    with pytest.raises(InvalidGeometryError, match="MAX_SWEEP_SAMPLES"):
        execute(far, Rotation((0, 0), Fraction(1)))


def test_chord_tolerance_bounds_the_sample_spacing():
    # a rotation whose chord error at one sample would exceed the tolerance is sampled
    r = Rotation((0, 0), Fraction(1, 2))
    radius = math.hypot(2, 1)
    assert radius * (1 - math.cos(r.angle / 2)) > SWEEP_CHORD_TOLERANCE
    assert not execute(Scene(BLOCK.placed(Pose(0, 2)), (TABLE,)), r).penetrates


# --- the classifier's kinematics as small finite motions -------------------------------

EPS = Fraction(1, 50)


def small_motion(twist):
    """The twist ``(vx, vy, ω)`` followed for a short time as an exact finite motion."""
    vx, vy, w = (Fraction(v) for v in twist)
    if w == 0:
        return Translation((EPS * vx, EPS * vy))
    return Rotation((-vy / w, vx / w), EPS * w / 2)  # angle ≈ EPS·ω


SCENES = {
    "A1 block on table": RESTING,
    "A tipped triangle": Scene(Part("tri", [(0, 0), (3, 1), (1, 3)]), (TABLE,)),
    "B in a corner": Scene(
        Part("r", [(1, 0), (3, 2), (2, 3), (0, 1)]),
        (Part("corner", [(-2, -2), (10, -2), (10, 0), (0, 0), (0, 10), (-2, 10)]),),
    ),
}
TWISTS = [t for t in itertools.product((-2, -1, 0, 1, 2), repeat=3) if any(t)]


@pytest.mark.parametrize("name", list(SCENES))
def test_strictly_feasible_twists_do_not_penetrate_infeasible_ones_do(name):
    scene = SCENES[name]
    rows = [c.row for c in scene.contacts()]
    checked = {"feasible": 0, "infeasible": 0}
    for twist in TWISTS:
        values = [sum(r[i] * twist[i] for i in range(3)) for r in rows]
        result = execute(scene, small_motion(twist))
        if all(v > 0 for v in values):
            assert not result.penetrates, twist
            assert result.contacts == ()  # every contact opens
            checked["feasible"] += 1
        elif any(v < 0 for v in values):
            assert result.penetrates, twist
            checked["infeasible"] += 1
    assert checked["feasible"] >= 2 and checked["infeasible"] >= 2


# --- penetration depth: a corner cut at the tolerance boundary ----------------------------


@pytest.mark.parametrize(("dip", "caught"), [(0.0099, False), (0.0101, True)])
def test_a_corner_cut_at_the_tolerance_boundary(dip, caught):
    from apo_sym.apo.plan import PENETRATION_DEPTH_TOLERANCE
    from apo_sym.geometry.simulate import sweep_penetration_depth

    # a 2 x 1 block on a table tipped CW about its left bottom corner: the right bottom
    # corner dips 2 sin(angle) = dip below the table top
    scene = Scene(BLOCK, (TABLE,))
    turn = Rotation.by_angle((0, 0), -math.asin(dip / 2))
    depth, hit = sweep_penetration_depth(scene, turn)
    assert depth == pytest.approx(dip, abs=1e-9) and hit == "table"
    assert (depth > PENETRATION_DEPTH_TOLERANCE) is caught
    # the overlap area is tiny either way: spread over the perimeter (the former
    # measure) it reads a fifth of the tolerance, and cannot tell the two apart
    band = sweep_penetration_area(scene, turn) / BLOCK.shape.length
    assert band < PENETRATION_DEPTH_TOLERANCE / 5


def test_penetration_depth_of_crossing_bars_without_a_vertex_inside():
    from shapely.geometry import Polygon

    from apo_sym.geometry.simulate import penetration_depth

    horizontal = Polygon([(-2, -0.1), (2, -0.1), (2, 0.1), (-2, 0.1)])
    vertical = Polygon([(-0.1, -2), (0.1, -2), (0.1, 2), (-0.1, 2)])
    assert penetration_depth(horizontal, vertical) == pytest.approx(0.1, abs=1e-3)
    touching = Polygon([(2, -1), (3, -1), (3, 1), (2, 1)])
    assert penetration_depth(horizontal, touching) == 0.0


def test_penetration_depth_of_a_collection_with_a_stray_line():
    # a union that leaves a line or a point beside the area (a vertex in a corner) is a
    # GeometryCollection; its area is what penetrates
    from shapely.geometry import GeometryCollection, LineString, Polygon

    from apo_sym.geometry.simulate import penetration_depth

    wall = Polygon([(0, 0), (4, 0), (4, 1), (0, 1)])
    tip = Polygon([(2, 0.9), (3, 1.9), (2, 2.9), (1, 1.9)])
    mixed = GeometryCollection([tip, LineString([(5, 5), (6, 6)])])
    assert penetration_depth(mixed, wall) == pytest.approx(0.1)
    assert penetration_depth(wall, mixed) == pytest.approx(0.1)
    assert penetration_depth(GeometryCollection([LineString([(1, 0.5), (2, 0.5)])]), wall) == 0
