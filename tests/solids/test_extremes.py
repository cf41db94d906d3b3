"""Extreme inputs to poses, contacts and hulls: an answer or one ApoSymError."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest

from apo_sym.errors import ApoSymError, InvalidInputError
from apo_sym.solids import (
    ConvexPolyhedron,
    Screw,
    SpatialPose,
    box,
    detect_contacts,
    translation_is_free,
)

R = 1 / math.sqrt(2)


@pytest.mark.parametrize(
    ("axis", "unit"),
    [((1e308, 1e308, 0), (R, R, 0)), ((1e-320, 0, 0), (1, 0, 0)),
     ((1e-200, 1e-200, 0), (R, R, 0)), ((10**400, 0, 0), (1, 0, 0)),
     ((Fraction(1, 10**400), 0, 0), (1, 0, 0)), ((0, 3, 4), (0, 0.6, 0.8))],
)  # fmt: skip
def test_axis_scale_does_not_change_the_turn(axis, unit):
    """Only the axis's direction counts: huge or tiny axes turn as the unit one does."""
    expected = SpatialPose.from_axis_angle_float(unit, 1.0)
    got = SpatialPose.from_axis_angle_float(axis, 1.0)
    for e, g in zip(expected.rotation, got.rotation, strict=True):
        assert max(abs(float(a - b)) for a, b in zip(e, g, strict=True)) < 1e-6


def test_angle_and_translation_beyond_floats():
    with pytest.raises(InvalidInputError, match="too large"):
        SpatialPose.from_axis_angle_float((1, 0, 0), 10**400)
    pose = SpatialPose.from_axis_angle_float((1, 0, 0), 1.0, translation=(1e308, 0, 0))
    assert pose.translation[0] == Fraction(1e308)
    rotation = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    assert SpatialPose.from_float(rotation, (1e308, 0, 0)).translation[0] == Fraction(1e308)


@pytest.mark.parametrize("tol", [math.inf, -math.inf, math.nan])
def test_non_finite_tolerance_is_refused(tol):
    with pytest.raises(ApoSymError):
        detect_contacts(box((0, 0, 0), (1, 1, 1)), box((0, 0, -1), (1, 1, 0)), tol=tol)


def test_hull_of_points_in_convex_position_is_quick_and_complete():
    """The moment curve: every point a vertex, 2n - 4 triangles (the cyclic polytope)."""
    n = 300
    hull = ConvexPolyhedron([(i, i * i, i**3) for i in range(n)])
    assert len(hull.vertices) == n and len(hull.faces) == 2 * n - 4


@pytest.mark.parametrize(
    "make",
    [
        lambda: Screw((0, 0, 0), (0, 0, 1), 10**400),
        lambda: Screw((0, 0, 0), (0, 0, 10**300), 1),
        lambda: Screw((10**200, 0, 0), (0, 0, 1), 1),
        lambda: Screw((0, 0, 0), (0, 0, 1), 1, advance=10**400),
    ],
)
def test_screws_beyond_the_magnitude_limit_are_refused(make):
    with pytest.raises(InvalidInputError, match="SCREW_MAGNITUDE_LIMIT"):
        make()


def test_a_translation_beyond_floats_is_refused():
    with pytest.raises(InvalidInputError, match="too large"):
        translation_is_free(
            box((0, 0, 0), (1, 1, 1)), [box((5, 5, 5), (6, 6, 6))], (1, 0, 0), 10**400
        )


def test_tolerances_of_every_number_type_and_a_refused_decimal_exponent():
    from decimal import Decimal

    import numpy as np

    a, b = box((0, 0, 0), (1, 1, 1)), box((0, 0, -1), (1, 1, 0))
    for tol in (0, Fraction(1, 3), 0.5, np.float32(0.1), np.int64(0), Decimal("0.001")):
        assert len(detect_contacts(a, b, tol=tol)) == 4
    with pytest.raises(InvalidInputError, match="exponent"):  # would never finish exactly
        detect_contacts(a, b, tol=Decimal("9.9E-99999998"))
