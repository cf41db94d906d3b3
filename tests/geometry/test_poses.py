"""Planar pose algebra and the rotation between two observed poses."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym import InvalidInputError
from apo_sym.geometry.poses import (
    ROTATION_ANGLE_TOLERANCE,
    Pose,
    compose,
    interpolate_rotation,
    invert,
    is_rotation,
    rotate_about,
    rotation_between,
)

coord = st.floats(min_value=-20, max_value=20, allow_nan=False)
angle = st.floats(min_value=-3, max_value=3, allow_nan=False)
poses = st.builds(Pose, coord, coord, angle)


@given(poses, st.tuples(coord, coord), angle)
def test_rotation_between_recovers_centre_and_angle(pose, centre, turn):
    if abs(turn) < 10 * ROTATION_ANGLE_TOLERANCE:
        turn = 0.5
    c, a = rotation_between(pose, rotate_about(pose, centre, turn))
    assert a == pytest.approx(turn, abs=1e-9)
    assert c == pytest.approx(centre, abs=1e-6)


@given(poses, poses)
def test_compose_with_inverse_is_identity(a, b):
    x, y, t = compose(invert(a), compose(a, b))
    assert (x, y) == pytest.approx((b.x, b.y), abs=1e-9)
    assert t == pytest.approx(b.theta, abs=1e-12)


def test_a_translation_has_no_rotation_centre():
    a, b = Pose(0.0, 0.0, 0.1), Pose(3.0, 1.0, 0.1 + ROTATION_ANGLE_TOLERANCE / 2)
    assert not is_rotation(a, b)
    with pytest.raises(InvalidInputError, match="differ by a translation"):
        rotation_between(a, b)


def test_interpolated_rotation_keeps_the_centre_fixed():
    steps = interpolate_rotation(Pose(1.0, 0.0, 0.0), (0.0, 0.0), math.pi, 4)
    assert [round(math.hypot(x, y), 12) for x, y, _ in steps] == [1.0] * 5
    assert (steps[-1].x, steps[-1].y) == pytest.approx((-1.0, 0.0))
    with pytest.raises(InvalidInputError, match="steps must be at least 1"):
        interpolate_rotation(Pose(0.0, 0.0, 0.0), (0.0, 0.0), 1.0, 0)
