"""Exact spatial poses: quaternion rotations, composition, inversion, float edges."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym.errors import InexactInputError, InvalidGeometryError, InvalidInputError
from apo_sym.solids.poses import POSE_DENOMINATOR, SpatialPose

small = st.integers(-6, 6)
quaternions = st.tuples(small, small, small, small).filter(any)
shifts = st.tuples(small, small, small)
points = st.tuples(small, small, small)


def as_float(pose):
    return np.array(pose.rotation, dtype=float), np.array(pose.translation, dtype=float)


@given(quaternions, shifts)
def test_quaternion_gives_an_exact_rotation(q, t):
    pose = SpatialPose.from_quaternion(*q, translation=t)  # validated in the constructor
    r, _ = as_float(pose)
    w, x, y, z = (v / math.sqrt(sum(c * c for c in q)) for v in q)
    # the standard float formula of the rotation of a unit quaternion
    ref = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])  # fmt: skip
    assert np.allclose(r, ref, atol=1e-12)
    assert all(isinstance(v, Fraction) for row in pose.rotation for v in row)


@given(quaternions, shifts, quaternions, shifts, points)
def test_compose_and_inverse(q1, t1, q2, t2, p):
    a = SpatialPose.from_quaternion(*q1, translation=t1)
    b = SpatialPose.from_quaternion(*q2, translation=t2)
    assert a.compose(b).apply(p) == a.apply(b.apply(p))
    assert a.inverse().apply(a.apply(p)) == tuple(Fraction(v) for v in p)
    assert a.compose(a.inverse()).is_identity
    assert a.apply_vector(p) == tuple(x - y for x, y in zip(a.apply(p), a.apply((0, 0, 0)),
                                                             strict=True))  # fmt: skip


@given(quaternions, shifts, points)
def test_about_keeps_the_centre_fixed(q, c, p):
    pose = SpatialPose.from_quaternion(*q).about(c)
    assert pose.apply(c) == tuple(Fraction(v) for v in c)
    # distances to the centre are kept
    d0 = sum((Fraction(x) - y) ** 2 for x, y in zip(p, c, strict=True))
    d1 = sum((x - y) ** 2 for x, y in zip(pose.apply(p), c, strict=True))
    assert d0 == d1


@given(
    st.tuples(*[st.floats(-3, 3, allow_nan=False)] * 3).filter(
        lambda v: sum(x * x for x in v) > 0.01
    ),
    st.floats(-3.1, 3.1),
    st.tuples(*[st.floats(-50, 50)] * 3),
)
def test_float_edges_round_within_the_stated_bound(axis, angle, shift):
    pose = SpatialPose.from_axis_angle_float(axis, angle, translation=shift)
    u = np.array(axis) / np.linalg.norm(axis)
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    ref = np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k  # Rodrigues
    r, t = as_float(pose)
    # the stated bound: a point at distance r moves at most 4 r / POSE_DENOMINATOR
    assert np.linalg.norm(r - ref, 2) <= 4 / POSE_DENOMINATOR
    assert np.abs(t - np.array(shift)).max() <= 1 / POSE_DENOMINATOR
    back = SpatialPose.from_float(ref, shift)
    assert np.linalg.norm(as_float(back)[0] - ref, 2) <= 4 / POSE_DENOMINATOR


@given(st.tuples(small, small, small).filter(any), st.floats(-3.1, 3.1))
def test_exact_axis_is_kept_exactly(axis, angle):
    pose = SpatialPose.from_axis_angle_float(axis, angle, centre=(1, 2, 3))
    u = np.array(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    ref = np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k
    assert np.linalg.norm(as_float(pose)[0] - ref, 2) <= 4 / POSE_DENOMINATOR
    assert pose.apply_vector(axis) == tuple(Fraction(v) for v in axis)
    assert pose.apply((1, 2, 3)) == (1, 2, 3)


def test_bad_input_is_refused_clearly():
    with pytest.raises(InvalidGeometryError, match="not orthogonal"):
        SpatialPose(((1, 1, 0), (0, 1, 0), (0, 0, 1)))
    with pytest.raises(InvalidGeometryError, match="reflection"):
        SpatialPose(((0, 1, 0), (1, 0, 0), (0, 0, 1)))
    with pytest.raises(InexactInputError, match="from_float"):
        SpatialPose(((1.0, 0, 0), (0, 1, 0), (0, 0, 1)))
    with pytest.raises(InvalidInputError, match="3 rows"):
        SpatialPose(((1, 0, 0),))
    with pytest.raises(InvalidGeometryError, match="no rotation"):
        SpatialPose.from_quaternion(0, 0, 0, 0)
    with pytest.raises(InvalidGeometryError, match="not orthogonal"):
        SpatialPose.from_float(((1, 0.1, 0), (0, 1, 0), (0, 0, 1)), (0, 0, 0))
    with pytest.raises(InvalidGeometryError, match="determinant"):
        SpatialPose.from_float(((-1, 0, 0), (0, 1, 0), (0, 0, 1)), (0, 0, 0))
    with pytest.raises(InvalidInputError, match="finite"):
        SpatialPose.from_axis_angle_float((0, 0, 1), math.nan)
    with pytest.raises(InvalidGeometryError, match="non-zero"):
        SpatialPose.from_axis_angle_float((0, 0, 0), 1.0)
    with pytest.raises(InvalidInputError, match="SpatialPose"):
        SpatialPose().compose("x")
