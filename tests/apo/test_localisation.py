"""Fine localisation: the smallest pose correction making detected contacts exact."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym.apo.localisation import (
    LOCALISATION_TOLERANCE,
    POSE_DENOMINATOR,
    PointOnLine,
    contact_residuals,
    localise,
    rational_pose,
)
from apo_sym.errors import PlanningError
from apo_sym.geometry.poses import Pose

SQUARE = [(0, 0), (1, 0), (1, 1), (0, 1)]
FLOOR = ((-10.0, 0.0), (10.0, 0.0))
RESTING = [PointOnLine(True, (0, 0), FLOOR), PointOnLine(True, (1, 0), FLOOR)]
small = st.floats(min_value=-0.01, max_value=0.01, allow_nan=False)


@given(small, small, small)
def test_resting_square_is_put_flat_on_the_floor(dx, dy, dt):
    pose = localise(Pose(2 + dx, dy, dt), RESTING, SQUARE)
    assert np.max(np.abs(contact_residuals(pose, RESTING))) <= LOCALISATION_TOLERANCE
    assert pose.y == pytest.approx(0, abs=1e-12) and pose.theta == pytest.approx(0, abs=1e-12)


def test_directions_the_contacts_leave_free_are_not_moved():
    # Lifted straight up: the correction is straight down, the slide along the floor is kept.
    pose = localise(Pose(2.345, 0.004, 0.0), RESTING, SQUARE)
    assert tuple(pose) == pytest.approx((2.345, 0.0, 0.0), abs=1e-12)


def test_correction_is_the_smallest_vertex_displacement():
    # Tilted about the square's centre: undoing it is a rotation about that centre,
    # so the centre (the frame point (0.5, 0.5)) does not move -- to second order in
    # the tilt, since each Gauss-Newton step is the smallest correction of the linearised
    # equations.
    t = 0.004
    c, s = math.cos(t), math.sin(t)
    x0, y0 = 0.5 - (c * 0.5 - s * 0.5), 0.5 - (s * 0.5 + c * 0.5)
    pose = localise(Pose(x0, y0, t), RESTING, SQUARE)
    assert tuple(pose) == pytest.approx((0.0, 0.0, 0.0), abs=t**2)


def test_environment_vertex_on_part_edge():
    # A fixed corner at (0.5, 0) touching the square's bottom edge (part frame edge).
    c = [PointOnLine(False, (0.5, 0.0), ((0.0, 0.0), (1.0, 0.0)))]
    pose = localise(Pose(0.0, 0.003, 0.0), c, SQUARE)
    assert pose.y == pytest.approx(0.0, abs=1e-12)


def test_tangential_contacts_converge():
    # A rhombus wedged by its four vertices: rotating it opens every contact only to
    # second order (state E), so the angle is found by the slow, linear convergence.
    rhombus = [(0, -1), (1.5, 0), (0, 1), (-1.5, 0)]
    walls = [
        PointOnLine(True, (0, -1), ((10, -1), (-10, -1))),
        PointOnLine(True, (0, 1), ((-10, 1), (10, 1))),
        PointOnLine(True, (1.5, 0), ((1.5, -10), (1.5, 10))),
        PointOnLine(True, (-1.5, 0), ((-1.5, 10), (-1.5, -10))),
    ]
    pose = localise(Pose(0.0, 0.0, 0.002), walls, rhombus)
    exact = rational_pose(pose)
    assert (exact.x, exact.y, exact.cos, exact.sin) == (0, 0, 1, 0)


def test_contradictory_contacts_raise():
    ceiling = PointOnLine(True, (0, 1), ((-10.0, 0.5), (10.0, 0.5)))  # too low for the square
    with pytest.raises(PlanningError, match="contradict each other"):
        localise(Pose(0.0, 0.0, 0.0), [*RESTING, ceiling], SQUARE)


def test_too_large_a_correction_raises():
    with pytest.raises(PlanningError, match=r"would move the part by 0\.5 inch"):
        localise(Pose(0.0, 0.5, 0.0), RESTING, SQUARE, max_correction=0.04)


def test_no_contacts_no_correction():
    assert tuple(localise(Pose(1.0, 2.0, 0.3), [], SQUARE)) == (1.0, 2.0, 0.3)


@given(st.floats(min_value=-3.1, max_value=3.1), small, small)
def test_rational_pose_is_an_exact_rigid_motion_near_the_float_one(theta, x, y):
    p = rational_pose(Pose(x, y, theta))
    assert p.cos**2 + p.sin**2 == 1
    assert all(isinstance(v, Fraction) for v in (p.x, p.y, p.cos, p.sin))
    assert abs(float(p.x) - x) <= 1 / POSE_DENOMINATOR
    assert abs(math.remainder(p.theta - theta, 2 * math.pi)) <= 4 / POSE_DENOMINATOR
    wx, wy = p.apply((1, 0))
    assert (float(wx), float(wy)) == pytest.approx(
        (x + math.cos(theta), y + math.sin(theta)), abs=1e-5
    )


def test_rational_pose_half_turn_and_snapping():
    assert rational_pose(Pose(0.0, 0.0, math.pi)).cos == -1
    assert rational_pose(Pose(1.5 + 1e-12, 0.25, 1e-12)).x == Fraction(3, 2)
    assert rational_pose(Pose(0.0, 0.0, 0.0)).rotate((1, 2)) == (1, 2)
