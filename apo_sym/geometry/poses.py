"""Planar rigid poses: the one :class:`Pose` type and its algebra.

A :class:`Pose` places a body frame in the plane: it maps a body point ``p`` to
``R(θ) p + (x, y)``, with ``θ`` in **radians**, counter-clockwise.  It is exact
(``x, y, cos θ, sin θ`` all Fractions, a rational rotation) or float; exact
geometry (witness scenes, localised key frames) stays exact through
:meth:`Pose.then` and :meth:`Pose.shifted`.  Float helpers below
(:func:`compose`, :func:`rotation_between`, ...) serve observations and robot
programs, which are measured, with the named tolerance
:data:`ROTATION_ANGLE_TOLERANCE`.

Conversions happen at the edges only: scene files give angles in degrees
(:meth:`Pose.from_degrees`), robot programs take degrees (``Pose.degrees``).

Examples
--------
>>> a = Pose(0.0, 0.0, 0.0)
>>> b = rotate_about(a, (1.0, 0.0), math.pi / 2)
>>> centre, angle = rotation_between(a, b)
>>> [round(c, 9) for c in centre], round(math.degrees(angle), 9)
([1.0, 0.0], 90.0)
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np

from apo_sym.errors import InvalidGeometryError, InvalidInputError
from apo_sym.exact import as_rational, is_exact_number

__all__ = [
    "COORDINATE_LIMIT",
    "POSE_NORM_TOLERANCE",
    "ROTATION_ANGLE_TOLERANCE",
    "Pose",
    "apply_pose",
    "compose",
    "interpolate_rotation",
    "invert",
    "is_rotation",
    "normalise_angle",
    "pole",
    "rotate_about",
    "rotation_between",
]

Number = Fraction | float

#: Two observed poses whose angles differ by less than this (radians, about 0.06°)
#: are related by a translation, not a rotation.
ROTATION_ANGLE_TOLERANCE = 1e-3
#: Float poses: ``|cos² + sin² − 1|`` allowed for a given ``(cos, sin)`` pair
#: (unit: dimensionless).
POSE_NORM_TOLERANCE = 1e-9


#: Largest magnitude of a coordinate (or pose number) of a part, exact or float
#: (scene units).  The float checks (shapely areas and overlaps, the sweep) use
#: absolute tolerances of about 1e-9; beyond this a float's spacing (1.2e-10 at
#: 1e6) approaches them, and squares of far larger numbers overflow.
COORDINATE_LIMIT = 10**6


def _magnitude(value: Number) -> str:
    try:
        return f"{float(value):.6g}"
    except OverflowError:
        return f"a number of {len(str(abs(int(value))))} digits"


def _number(value: Any, what: str) -> Number:
    if is_exact_number(value):
        out: Number = as_rational(value, what)
    elif isinstance(value, numbers.Real) and not isinstance(value, bool):
        try:
            out = float(value)
        except OverflowError:
            out = math.inf
        if not math.isfinite(out):
            raise InvalidGeometryError(f"{what} must be finite, got {out!r}")
    else:
        raise InvalidGeometryError(
            f"{what} must be a number, got {type(value).__name__} {value!r}"[:200]
        )
    if abs(out) > COORDINATE_LIMIT:
        raise InvalidGeometryError(
            f"{what} = {_magnitude(out)} is out of range: coordinates are limited to "
            f"|x| <= COORDINATE_LIMIT = {COORDINATE_LIMIT:g}"
        )
    return out


def _uniform(values: list[Number]) -> list[Number]:
    """All Fractions, or all floats if any is a float."""
    if all(isinstance(v, Fraction) for v in values):
        return values
    return [float(v) for v in values]


_QUARTER_TURNS = {0: (1, 0), 1: (0, 1), 2: (-1, 0), 3: (0, -1)}


@dataclass(frozen=True)
class Pose:
    """A rigid placement ``p ↦ R(θ) p + (x, y)``, stored as ``x, y, θ, cos θ, sin θ``.

    Build it with ``Pose(x, y, theta)`` (θ in radians; a non-zero θ makes the pose
    float and is kept as given, not reduced), :meth:`Pose.from_cos_sin` (an exact
    rotation from rational ``cos, sin``) or :meth:`Pose.from_degrees` (a scene
    file's angle).  Iterating gives ``x, y, theta``.

    Examples
    --------
    >>> Pose(1, 2).is_exact, Pose(1, 2).apply((1, 0))
    (True, (Fraction(2, 1), Fraction(2, 1)))
    >>> Pose.from_cos_sin(0, 0, cos=(3, 5), sin=(4, 5)).apply((5, 0))
    (Fraction(3, 1), Fraction(4, 1))
    >>> round(Pose(0, 0, math.pi / 2).theta, 6)
    1.570796
    >>> Pose.from_degrees(Fraction(1, 2), 0, 90).sin, Pose.from_degrees(0, 0, 30).is_exact
    (Fraction(1, 1), False)
    """

    x: Number = 0
    y: Number = 0
    theta: float | int = 0
    cos: Number = field(default=1, repr=False)
    sin: Number = field(default=0, repr=False)
    #: The angle in degrees exactly as a scene file wrote it (``from_degrees``), else None.
    given_degrees: Fraction | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        x, y = _number(self.x, "pose x"), _number(self.y, "pose y")
        theta = _number(self.theta, "pose theta")
        c, s = _number(self.cos, "pose cos"), _number(self.sin, "pose sin")
        given = None
        if theta != 0:
            if (c, s) != (1, 0):
                raise InvalidGeometryError("give a pose either theta or (cos, sin), not both")
            given = float(theta)
            c, s = math.cos(given), math.sin(given)
        norm = c * c + s * s
        if isinstance(norm, Fraction) and norm != 1:
            raise InvalidGeometryError(f"exact pose needs cos² + sin² = 1, got {norm}")
        if not isinstance(norm, Fraction) and abs(norm - 1) > POSE_NORM_TOLERANCE:
            raise InvalidGeometryError(f"pose needs cos² + sin² = 1, got {norm!r}")
        x, y, c, s = _uniform([x, y, c, s])
        for name, value in (("x", x), ("y", y), ("cos", c), ("sin", s)):
            object.__setattr__(self, name, value)
        object.__setattr__(
            self, "theta", given if given is not None else math.atan2(float(s), float(c))
        )

    @classmethod
    def from_cos_sin(cls, x: Any, y: Any, *, cos: Any = 1, sin: Any = 0) -> Pose:
        """An exact pose; ``cos``/``sin`` may be numbers or ``(num, den)`` pairs."""

        def frac(v: Any, what: str) -> Fraction:
            if isinstance(v, tuple):
                return Fraction(as_rational(v[0], what), as_rational(v[1], what))
            return as_rational(v, what)

        return cls(frac(x, "pose x"), frac(y, "pose y"), 0, frac(cos, "cos"), frac(sin, "sin"))

    @classmethod
    def from_degrees(cls, x: Any, y: Any, degrees: Any) -> Pose:
        """The pose of a scene file: angle in degrees (CCW).

        A multiple of 90° keeps exact ``x, y`` exact; any other angle gives a float pose
        whose ``theta`` is ``radians(degrees)`` as given (not reduced).  An exact
        angle is kept in ``given_degrees`` (and returned by ``degrees``).
        """
        d = _number(degrees, "pose angle (degrees)")
        given = d if isinstance(d, Fraction) else None
        if isinstance(d, Fraction) and d.denominator == 1 and d % 90 == 0:
            c, s = _QUARTER_TURNS[int(d // 90) % 4]
            x, y = _number(x, "pose x"), _number(y, "pose y")
            if isinstance(x, Fraction) and isinstance(y, Fraction):
                return cls(x, y, 0, Fraction(c), Fraction(s), given_degrees=given)
            return cls(float(x), float(y), math.radians(float(d)) or 0.0, given_degrees=given)
        x, y = float(_number(x, "pose x")), float(_number(y, "pose y"))
        return cls(x, y, math.radians(d), given_degrees=given)

    def __iter__(self) -> Iterator[float | Fraction]:
        """``x, y, theta``."""
        return iter((self.x, self.y, self.theta))

    def __len__(self) -> int:
        return 3

    def __getitem__(self, index: int | slice) -> Any:
        """``(x, y, theta)[index]``: a pose reads like the triple it was written as."""
        return (self.x, self.y, self.theta)[index]

    @property
    def is_exact(self) -> bool:
        """True when all four stored numbers are Fractions."""
        return isinstance(self.cos, Fraction) and isinstance(self.x, Fraction)

    @property
    def degrees(self) -> float | Fraction:
        """``theta`` in degrees (for robot programs and reports); exact when the pose came
        from an exact angle in degrees."""
        return self.given_degrees if self.given_degrees is not None else math.degrees(self.theta)

    @property
    def position(self) -> tuple[Number, Number]:
        """``(x, y)``."""
        return (self.x, self.y)

    def as_float(self) -> Pose:
        """The same pose in floats (``theta`` kept)."""
        return Pose(float(self.x), float(self.y), float(self.theta) or 0.0)

    def apply(self, point: Sequence[Any]) -> tuple[Number, Number]:
        """World coordinates of a point given in the body frame."""
        px, py = point
        return (self.cos * px - self.sin * py + self.x, self.sin * px + self.cos * py + self.y)

    def rotate(self, vector: Sequence[Any]) -> tuple[Number, Number]:
        """A body-frame direction rotated into the world frame."""
        vx, vy = vector
        return (self.cos * vx - self.sin * vy, self.sin * vx + self.cos * vy)

    def then(self, cos: Number, sin: Number, centre: Sequence[Any]) -> Pose:
        """This pose followed by the rotation ``(cos, sin)`` of the plane about *centre*."""
        cx, cy = centre
        dx, dy = self.x - cx, self.y - cy
        return Pose(
            cx + cos * dx - sin * dy,
            cy + sin * dx + cos * dy,
            0,
            cos * self.cos - sin * self.sin,
            sin * self.cos + cos * self.sin,
        )

    def shifted(self, dx: Number, dy: Number) -> Pose:
        """This pose followed by the translation ``(dx, dy)``."""
        if self.is_exact and is_exact_number(dx) and is_exact_number(dy):
            return Pose(self.x + dx, self.y + dy, 0, self.cos, self.sin)
        return Pose(float(self.x) + float(dx), float(self.y) + float(dy), self.theta or 0.0)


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


def _pose(value: Any, what: str = "pose") -> Pose:
    if not isinstance(value, Pose):
        raise InvalidInputError(f"{what} must be a Pose, got {type(value).__name__} {value!r}")
    return value


def apply_pose(pose: Pose, points: Sequence[Sequence[float]]) -> np.ndarray:
    """World coordinates of body points (an ``(n, 2)`` float array).

    >>> apply_pose(Pose(1.0, 0.0, math.pi / 2), [(1.0, 0.0)]).round(12).tolist()
    [[1.0, 1.0]]
    """
    p = _pose(pose)
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    c, s = float(p.cos), float(p.sin)
    return pts @ np.array([[c, -s], [s, c]]).T + np.array([float(p.x), float(p.y)])


def compose(a: Pose, b: Pose) -> Pose:
    """The float pose ``a ∘ b``: first ``b`` (in ``a``'s frame), then ``a``."""
    x, y = apply_pose(a, [(float(b.x), float(b.y))])[0]
    return Pose(float(x), float(y), float(a.theta + b.theta) or 0.0)


def invert(a: Pose) -> Pose:
    """The inverse float pose, so that ``compose(a, invert(a))`` is the identity."""
    x, y = -(_rot(-a.theta) @ np.array([float(a.x), float(a.y)]))
    return Pose(float(x), float(y), -float(a.theta) or 0.0)


def rotate_about(pose: Pose, centre: Sequence[float], angle: float) -> Pose:
    """The float pose after rotating the body by ``angle`` (radians, CCW) about a fixed
    ``centre``."""
    c = np.asarray(centre, dtype=float)
    x, y = _rot(angle) @ (np.array([float(pose.x), float(pose.y)]) - c) + c
    return Pose(float(x), float(y), float(pose.theta + angle) or 0.0)


def is_rotation(a: Pose, b: Pose) -> bool:
    """True when the angles of ``a`` and ``b`` differ by at least ROTATION_ANGLE_TOLERANCE."""
    return abs(normalise_angle(b.theta - a.theta)) >= ROTATION_ANGLE_TOLERANCE


def pole(a: Pose, b: Pose) -> tuple[tuple[float, float], float]:
    """The fixed point and signed angle of the displacement from ``a`` to ``b``, for any
    non-zero angle change (no tolerance: robot programs turn by what they say).

    Raises
    ------
    InvalidInputError
        The angles are equal: a translation has no fixed point.
    """
    angle = float(b.theta - a.theta)
    if normalise_angle(angle) == 0:
        raise InvalidInputError(f"poses {a} and {b} have the same angle: no rotation centre")
    r = _rot(angle)
    rhs = np.array([float(b.x), float(b.y)]) - r @ np.array([float(a.x), float(a.y)])
    cx, cy = np.linalg.solve(np.eye(2) - r, rhs)
    return (float(cx), float(cy)), angle


def rotation_between(a: Pose, b: Pose) -> tuple[tuple[float, float], float]:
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
    angle = b.theta - a.theta
    if not is_rotation(a, b):
        raise InvalidInputError(
            f"poses {tuple(a)} and {tuple(b)} differ by a translation (angle change "
            f"{angle:.2e} rad is below ROTATION_ANGLE_TOLERANCE={ROTATION_ANGLE_TOLERANCE}); "
            "there is no rotation centre"
        )
    return pole(a, b)


def interpolate_rotation(a: Pose, centre: Sequence[float], angle: float, steps: int) -> list[Pose]:
    """``steps + 1`` poses from ``a`` along the rotation by ``angle`` about ``centre``."""
    if steps < 1:
        raise InvalidInputError(f"steps must be at least 1, got {steps}")
    return [rotate_about(a, centre, angle * k / steps) for k in range(steps + 1)]
