"""Planar rigid poses in floating point: composition, inverse, and the rotation between two.

A pose is a tuple ``(x, y, theta)``: the position of the body frame's origin and
its angle in **radians**, counter-clockwise.  It maps a body point ``p`` to
``R(theta) p + (x, y)``.  These helpers serve observations and robot programs,
which are measured, so they are float code with the named tolerance
:data:`ROTATION_ANGLE_TOLERANCE`.

Examples
--------
>>> import math
>>> a = (0.0, 0.0, 0.0)
>>> b = rotate_about(a, (1.0, 0.0), math.pi / 2)
>>> centre, angle = rotation_between(a, b)
>>> [round(c, 9) for c in centre], round(math.degrees(angle), 9)
([1.0, 0.0], 90.0)
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from apo_sym.errors import InvalidInputError

__all__ = [
    "ROTATION_ANGLE_TOLERANCE",
    "PoseTuple",
    "apply_pose",
    "compose",
    "interpolate_rotation",
    "invert",
    "is_rotation",
    "normalise_angle",
    "rotate_about",
    "rotation_between",
]

PoseTuple = tuple[float, float, float]

#: Two observed poses whose angles differ by less than this (radians, about 0.06°)
#: are related by a translation, not a rotation.
ROTATION_ANGLE_TOLERANCE = 1e-3


def normalise_angle(theta: float) -> float:
    """The angle in ``(-pi, pi]``.

    >>> round(normalise_angle(3 * math.pi / 2), 12) == round(-math.pi / 2, 12)
    True
    """
    t = math.remainder(theta, 2 * math.pi)
    return math.pi if t == -math.pi else t


def _rot(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def apply_pose(pose: PoseTuple, points: Sequence[Sequence[float]]) -> np.ndarray:
    """World coordinates of body points (an ``(n, 2)`` array).

    >>> apply_pose((1.0, 0.0, math.pi / 2), [(1.0, 0.0)]).round(12).tolist()
    [[1.0, 1.0]]
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    return pts @ _rot(pose[2]).T + np.array(pose[:2])


def compose(a: PoseTuple, b: PoseTuple) -> PoseTuple:
    """The pose ``a ∘ b``: first ``b`` (in ``a``'s frame), then ``a``."""
    x, y = apply_pose(a, [b[:2]])[0]
    return (float(x), float(y), a[2] + b[2])


def invert(a: PoseTuple) -> PoseTuple:
    """The inverse pose, so that ``compose(a, invert(a))`` is the identity."""
    x, y = -(_rot(-a[2]) @ np.array(a[:2]))
    return (float(x), float(y), -a[2])


def rotate_about(pose: PoseTuple, centre: Sequence[float], angle: float) -> PoseTuple:
    """The pose after rotating the body by ``angle`` (radians, CCW) about a fixed ``centre``."""
    c = np.asarray(centre, dtype=float)
    x, y = _rot(angle) @ (np.array(pose[:2]) - c) + c
    return (float(x), float(y), pose[2] + angle)


def is_rotation(a: PoseTuple, b: PoseTuple) -> bool:
    """True when the angles of ``a`` and ``b`` differ by at least ROTATION_ANGLE_TOLERANCE."""
    return abs(normalise_angle(b[2] - a[2])) >= ROTATION_ANGLE_TOLERANCE


def rotation_between(a: PoseTuple, b: PoseTuple) -> tuple[tuple[float, float], float]:
    """The fixed centre and signed angle of the rotation taking pose ``a`` to pose ``b``.

    Every planar displacement with a change of angle is a rotation about one
    fixed point (its pole).  The angle is ``b.theta - a.theta`` as given (not
    reduced), so a program may turn through more than half a turn.

    Raises
    ------
    InvalidInputError
        The angles differ by less than :data:`ROTATION_ANGLE_TOLERANCE`: the
        displacement is a translation and has no centre.
    """
    angle = b[2] - a[2]
    if not is_rotation(a, b):
        raise InvalidInputError(
            f"poses {a} and {b} differ by a translation (angle change {angle:.2e} rad is below "
            f"ROTATION_ANGLE_TOLERANCE={ROTATION_ANGLE_TOLERANCE}); there is no rotation centre"
        )
    # Solve (I - R) c = pb - R pa for the fixed point c.
    r = _rot(angle)
    rhs = np.array(b[:2]) - r @ np.array(a[:2])
    cx, cy = np.linalg.solve(np.eye(2) - r, rhs)
    return (float(cx), float(cy)), angle


def interpolate_rotation(
    a: PoseTuple, centre: Sequence[float], angle: float, steps: int
) -> list[PoseTuple]:
    """``steps + 1`` poses from ``a`` along the rotation by ``angle`` about ``centre``."""
    if steps < 1:
        raise InvalidInputError(f"steps must be at least 1, got {steps}")
    return [rotate_about(a, centre, angle * k / steps) for k in range(steps + 1)]
