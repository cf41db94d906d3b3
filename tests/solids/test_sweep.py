"""Swept motions: translations against an exact LP, screw motions against dense exact poses."""

from __future__ import annotations

import math
from fractions import Fraction

import cdd
import cdd.gmp
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from apo_sym.errors import InvalidGeometryError, InvalidInputError
from apo_sym.solids.penetration import penetrates
from apo_sym.solids.polyhedra import ConvexPolyhedron, Solid, box
from apo_sym.solids.poses import POSE_DENOMINATOR
from apo_sym.solids.sweep import (
    Screw,
    screw_is_free,
    screw_motion_is_free,
    translation_is_free,
    translation_vector,
)

from .test_contacts import _touching_pair
from .test_polyhedra import clouds, spans_space

TABLE = box((-5, -5, -1), (5, 5, 0))
CUBE = box((0, 0, 0), (1, 1, 1))
small = st.integers(-3, 3)


def lp_sweep_penetrates(p, q, v):
    """Exact LP: max s over (x, t, s) with x − t v ∈ P and x ∈ Q shrunk by s, 0 ≤ t ≤ 1."""
    rows = []
    for f in p.faces:  # n·(x − t v) + s ≤ d
        nv = sum(a * b for a, b in zip(f.normal, v, strict=True))
        rows.append([f.offset, *(-Fraction(x) for x in f.normal), Fraction(nv), Fraction(-1)])
    for f in q.faces:
        rows.append([f.offset, *(-Fraction(x) for x in f.normal), Fraction(0), Fraction(-1)])
    rows += [[0, 0, 0, 0, 1, 0], [1, 0, 0, 0, -1, 0], [1, 0, 0, 0, 0, -1]]
    objective = [0, 0, 0, 0, 0, 1]
    mat = cdd.gmp.matrix_from_array(
        rows, rep_type=cdd.RepType.INEQUALITY, obj_type=cdd.LPObjType.MAX, obj_func=objective
    )
    lp = cdd.gmp.linprog_from_matrix(mat)
    cdd.gmp.linprog_solve(lp, cdd.LPSolverType.CRISS_CROSS)
    return lp.status == cdd.LPStatusType.OPTIMAL and lp.obj_value > 0


@given(clouds, clouds, st.tuples(small, small, small).filter(any), st.data())
def test_translation_sweep_agrees_with_an_exact_lp(a, b, direction, data):
    assume(spans_space(a) and spans_space(b))
    fixed, moving = ConvexPolyhedron(b), ConvexPolyhedron(a)
    m = data.draw(st.sampled_from([f.normal for f in fixed.faces]))
    moving = _touching_pair(moving, fixed, m)  # start touching: slides are the hard case
    if penetrates(moving, fixed):
        return
    length = math.sqrt(sum(x * x for x in direction))
    v = translation_vector(direction, length)
    assert v == tuple(Fraction(x) for x in direction)  # an integer vector of its own length
    assert translation_is_free(moving, fixed, direction, length) == (
        not lp_sweep_penetrates(moving, fixed, v)
    )


def _dense_poses_penetrate(moving, obstacle, screw, count=40):
    """Exact poses at count + 1 angles of the motion (rational half-turns): any penetration?"""
    for k in range(count + 1):
        part = Screw(screw.axis_point, screw.axis_direction, screw.half_turn * k / count,
                     screw.advance * Fraction(k, count))  # fmt: skip
        if penetrates(moving.transformed(part.pose()), obstacle):
            return True
    return False


@settings(max_examples=10)  # each example runs up to ~1 s of exact arithmetic
@given(clouds, clouds, st.tuples(small, small, small).filter(any),
       st.integers(-6, 6).filter(bool), st.data())  # fmt: skip
def test_a_free_screw_penetrates_at_no_dense_pose(a, b, axis, k, data):
    assume(spans_space(a) and spans_space(b))
    fixed, moving = ConvexPolyhedron(b), ConvexPolyhedron(a)
    m = data.draw(st.sampled_from([f.normal for f in fixed.faces]))
    moving = _touching_pair(moving, fixed, m)
    centre = data.draw(st.sampled_from(moving.vertices))  # turn about a point of the body
    screw = Screw(centre, axis, Fraction(k, 16))
    # sound: a certified motion penetrates at none of the dense exact poses
    if screw_motion_is_free(moving, fixed, screw):
        assert not _dense_poses_penetrate(moving, fixed, screw)


def test_rotations_that_keep_contacts_are_certified():
    # tip a cube up about its bottom edge x = 1; the other way goes into the table
    assert screw_motion_is_free(CUBE, TABLE, Screw((1, 0, 0), (0, 1, 0), Fraction(1, 2)))
    assert not screw_motion_is_free(CUBE, TABLE, Screw((1, 0, 0), (0, 1, 0), Fraction(-1, 2)))
    # spin on the table about a vertical axis, about a corner of the cube
    assert screw_is_free(CUBE, TABLE, (0, 0, 0), (0, 0, 1), 0, 2.5)
    # a tetrahedron standing on its tip, turned about any axis through the tip
    tip = ConvexPolyhedron([(0, 0, 0), (1, 0, 2), (-1, 1, 2), (-1, -1, 2)])
    for axis in ((1, 0, 0), (0, 1, 0), (1, 2, 3), (0, 0, 1)):
        assert screw_is_free(tip, TABLE, (0, 0, 0), axis, 0, 0.3)
    # a face on an obstacle's tip (face-vertex), turned about an axis through the tip
    spike = ConvexPolyhedron([(0, 0, 0), (1, 0, -2), (-1, 1, -2), (-1, -1, -2)])
    lid = box((-2, -2, 0), (2, 2, 1))
    assert screw_is_free(lid, spike, (0, 0, 0), (1, 1, 0), 0, 0.4)
    # crossed edges (edge-edge), turned about the moving edge
    upper = ConvexPolyhedron([(-2, 0, 0), (2, 0, 0), (0, 1, 1), (0, -1, 1)])
    lower = ConvexPolyhedron([(0, -2, 0), (0, 2, 0), (1, 0, -1), (-1, 0, -1)])
    assert screw_is_free(upper, lower, (0, 0, 0), (1, 0, 0), 0, 0.3)


@pytest.mark.parametrize("axis", [(1, 0, 0), (1, 2, 0), (-3, 1, 0)])
def test_contacts_opening_at_second_order_are_certified_and_digging_in_is_refused(axis):
    """A tip on the table turned about a horizontal axis above it rolls off at second
    order (g(0) = g'(0) = 0, g'' > 0); about the axis below it, it digs in at second order."""
    tip = ConvexPolyhedron([(0, 0, 0), (1, 0, 2), (-1, 1, 2), (-1, -1, 2)])
    for h in (1, 3):
        above = Screw((0, 0, h), axis, Fraction(1, 20))
        assert screw_motion_is_free(tip, TABLE, above)
        assert not _dense_poses_penetrate(tip, TABLE, above)
        below = Screw((0, 0, -h), axis, Fraction(1, 20))
        assert _dense_poses_penetrate(tip, TABLE, below)
        assert not screw_motion_is_free(tip, TABLE, below)
    # with pitch: rising along a tilted axis keeps it free, sinking along it does not
    rise = Screw((0, 0, 2), (axis[0], axis[1], 1), Fraction(1, 20), Fraction(1, 4))
    assert screw_motion_is_free(tip, TABLE, rise)
    assert not _dense_poses_penetrate(tip, TABLE, rise)
    sink = Screw((0, 0, 2), (axis[0], axis[1], 1), Fraction(1, 20), Fraction(-1, 4))
    assert not screw_motion_is_free(tip, TABLE, sink)


def test_a_face_rolling_on_an_edge_of_the_obstacle():
    """A block on a ridge (edge-face contact along y): rolled about an axis below its face
    the contact opens at second order (certified by a body-fixed plane); about an axis
    above it, the face sinks onto the ridge at second order (refused)."""
    ridge = ConvexPolyhedron([(-1, -3, -1), (1, -3, -1), (0, -3, 0), (-1, 3, -1), (1, 3, -1),
                              (0, 3, 0)])  # fmt: skip
    block = box((-1, -1, 0), (1, 1, 1))
    for u in (Fraction(1, 10), Fraction(-1, 10)):
        under = Screw((0, 0, -1), (0, 1, 0), u)
        assert screw_motion_is_free(block, ridge, under)
        assert not _dense_poses_penetrate(block, ridge, under)
        over = Screw((0, 0, 1), (0, 1, 0), u)
        assert _dense_poses_penetrate(block, ridge, over)
        assert not screw_motion_is_free(block, ridge, over)
    # about the ridge line itself the contact stays closed exactly (on the axis)
    assert screw_motion_is_free(block, ridge, Screw((0, 0, 0), (0, 1, 0), Fraction(1, 10)))


def test_screws_with_pitch():
    lift = Screw((0, 0, 0), (0, 0, 1), Fraction(1, 3), Fraction(1, 2))  # spin and rise
    assert screw_motion_is_free(CUBE, TABLE, lift)
    sink = Screw((0, 0, 0), (0, 0, 1), Fraction(1, 3), Fraction(-1, 2))
    assert not screw_motion_is_free(CUBE, TABLE, sink)
    peg = box((-1, -1, 0), (1, 1, 4))
    hole = Solid("plate", (box((-5, -5, -1), (5, -1, 0)), box((-5, 1, -1), (5, 5, 0))))
    # a pure advance (half-turn 0) is a translation, decided exactly
    assert screw_motion_is_free(peg, hole, Screw((0, 0, 0), (0, 0, 1), 0, 3))
    s = Screw.from_angle((0, 0, 0), (0, 0, 2), 0.25, 1.0)
    assert abs(s.angle - 1.0) < 1e-6 and abs(s.pitch - 0.25) < 1e-6
    end = s.pose().apply((0, 0, 0))
    assert end[:2] == (0, 0) and abs(float(end[2]) - 0.25) < 1e-6


def test_bad_motions_are_refused_clearly():
    with pytest.raises(InvalidInputError, match="split the motion"):
        screw_is_free(CUBE, TABLE, (0, 0, 0), (0, 0, 1), 0, 4.0)
    with pytest.raises(InvalidGeometryError, match="non-zero"):
        Screw((0, 0, 0), (0, 0, 0), 1)
    with pytest.raises(InvalidGeometryError, match="non-zero"):
        translation_is_free(CUBE, TABLE, (0, 0, 0), 1)
    with pytest.raises(InvalidInputError, match="non-negative"):
        translation_vector((1, 0, 0), -1)
    with pytest.raises(InvalidInputError, match="Screw"):
        screw_motion_is_free(CUBE, TABLE, "turn")
    with pytest.raises(InvalidInputError, match="obstacles"):
        translation_is_free(CUBE, 3, (1, 0, 0), 1)


def test_huge_translation_directions_are_refused_or_exact():
    """A direction beyond the magnitude limit is one clear error, not an OverflowError;
    a large one within it is measured exactly (no float of the direction's length)."""
    with pytest.raises(InvalidInputError, match="SCREW_MAGNITUDE_LIMIT"):
        translation_is_free(CUBE, TABLE, (4, 10**400, 0), 1)
    v = translation_vector((0, 10**90, 0), math.sqrt(2))
    assert v[0] == v[2] == 0 and abs(float(v[1]) - math.sqrt(2)) <= 1 / POSE_DENOMINATOR
