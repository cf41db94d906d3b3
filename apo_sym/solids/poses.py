"""Exact rigid motions of space: the one :class:`SpatialPose` type.

A :class:`SpatialPose` maps a body point ``p`` to ``R p + t`` with ``R`` a rational
rotation matrix (``RᵀR = I``, ``det R = +1``, every entry a
:class:`~fractions.Fraction`) and ``t`` a rational translation.  Rational rotations
are exactly those of rational quaternions: ``q = (w, x, y, z) ≠ 0`` gives
``R = M(q) / |q|²`` with ``M`` quadratic in ``q`` (Euler–Rodrigues), so
:meth:`SpatialPose.from_quaternion` is exact for any non-zero rational ``q`` (the
Cayley form ``q = (1, u)`` is the rotation about ``u`` by ``2 atan |u|``).

Floats become exact only at the edges (:meth:`SpatialPose.from_axis_angle_float`,
:meth:`SpatialPose.from_float`): the quaternion is rounded to a rational one and the
translation to a multiple of ``1 / POSE_DENOMINATOR``; the result is an exact pose,
within a stated distance of the float one.

Examples
--------
>>> quarter = SpatialPose.from_quaternion(1, 0, 0, 1)       # 90° about z
>>> quarter.apply((1, 0, 0))
(Fraction(0, 1), Fraction(1, 1), Fraction(0, 1))
>>> quarter.compose(quarter.inverse()) == SpatialPose.identity()
True
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from apo_sym.errors import InexactInputError, InvalidGeometryError, InvalidInputError
from apo_sym.exact import as_rational, is_exact_number
from apo_sym.linalg import cross3, dot

__all__ = [
    "POSE_DENOMINATOR",
    "ROTATION_MATRIX_TOLERANCE",
    "Matrix3",
    "SpatialPose",
    "Vector3",
]

Vector3 = tuple[Fraction, Fraction, Fraction]
Matrix3 = tuple[Vector3, Vector3, Vector3]

#: Float poses become exact on this grid (unit: 1/denominator): quaternion components
#: of the unit quaternion and translation coordinates are rounded to the nearest
#: multiple of ``1 / POSE_DENOMINATOR``.  A point at distance ``r`` from the origin
#: then moves at most ``4 r / POSE_DENOMINATOR`` plus ``√3 / (2 POSE_DENOMINATOR)``
#: (scene units) from where the float pose puts it.
POSE_DENOMINATOR = 2**24
#: A float rotation matrix must satisfy ``|RᵀR − I| ≤`` this entrywise, and have
#: determinant within this of +1 (unit: dimensionless).
ROTATION_MATRIX_TOLERANCE = 1e-9


def _exact(value: Any, what: str) -> Fraction:
    if isinstance(value, float) or (
        isinstance(value, numbers.Real)
        and not is_exact_number(value)
        and not isinstance(value, bool)
    ):
        raise InexactInputError(
            f"{what} must be exact (int or Fraction), got {value!r}; "
            "convert floats with SpatialPose.from_float or from_axis_angle_float"
        )
    return as_rational(value, what)


def _vector(value: Any, what: str) -> Vector3:
    try:
        items = tuple(value)
    except TypeError:
        raise InvalidInputError(f"{what} must be three numbers, got {value!r}"[:200]) from None
    if len(items) != 3:
        raise InvalidInputError(f"{what} must have 3 coordinates, got {len(items)}")
    x, y, z = (_exact(v, f"{what} coordinate") for v in items)
    return (x, y, z)


def _float(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidInputError(f"{what} must be a number, got {value!r}"[:200])
    try:
        out = float(value)
    except OverflowError:  # an exact number beyond the float range
        raise InvalidInputError(f"{what} is too large for a float, got {value!r}"[:200]) from None
    if not math.isfinite(out):
        raise InvalidInputError(f"{what} must be finite, got {value!r}")
    return out


def _grid(value: float) -> Fraction:
    scaled = value * POSE_DENOMINATOR
    if not math.isfinite(scaled):  # a finite float near the top of the range: exactly
        return Fraction(round(Fraction(value) * POSE_DENOMINATOR), POSE_DENOMINATOR)
    return Fraction(round(scaled), POSE_DENOMINATOR)


def _edge_vector(value: Any, what: str) -> Vector3:
    """Three numbers, exact ones kept and floats rounded to the grid of POSE_DENOMINATOR."""
    items = tuple(value)
    if len(items) != 3:
        raise InvalidInputError(f"{what} must have 3 coordinates, got {len(items)}")
    x, y, z = (
        as_rational(v, what) if is_exact_number(v) else _grid(_float(v, what)) for v in items
    )
    return (x, y, z)


def _transpose(m: Sequence[Sequence[Fraction]]) -> Matrix3:
    return tuple(tuple(m[j][i] for j in range(3)) for i in range(3))  # type: ignore[return-value]


def _mat_vec(m: Matrix3, v: Sequence[Fraction]) -> Vector3:
    return (dot(m[0], v), dot(m[1], v), dot(m[2], v))


def _mat_mul(a: Matrix3, b: Matrix3) -> Matrix3:
    bt = _transpose(b)
    return tuple(tuple(dot(row, col) for col in bt) for row in a)  # type: ignore[return-value]


_I: Matrix3 = tuple(tuple(Fraction(int(i == j)) for j in range(3)) for i in range(3))  # type: ignore[assignment]


@dataclass(frozen=True)
class SpatialPose:
    """The rigid motion ``p ↦ R p + t`` with exact rational ``R`` and ``t``.

    Parameters
    ----------
    rotation
        A 3×3 matrix of exact numbers (int, Fraction, sympy Rational) with ``RᵀR = I``
        and ``det R = +1``, checked exactly.
    translation
        Three exact numbers.

    Raises
    ------
    InexactInputError
        A float entry (use :meth:`from_float`).
    InvalidGeometryError
        ``R`` is not orthogonal, or is a reflection.

    Examples
    --------
    >>> SpatialPose(((0, -1, 0), (1, 0, 0), (0, 0, 1)), (1, 2, 3)).apply((1, 0, 0))
    (Fraction(1, 1), Fraction(3, 1), Fraction(3, 1))
    >>> SpatialPose(((1, 0, 0), (0, 1, 0), (0, 0, -1)))
    Traceback (most recent call last):
    ...
    apo_sym.errors.InvalidGeometryError: rotation has determinant -1: a reflection, not a rotation
    """

    rotation: Matrix3 = _I
    translation: Vector3 = (Fraction(0), Fraction(0), Fraction(0))

    def __post_init__(self) -> None:
        try:
            rows = tuple(self.rotation)
        except TypeError:
            raise InvalidInputError("rotation must be a 3x3 matrix") from None
        if len(rows) != 3:
            raise InvalidInputError(f"rotation must have 3 rows, got {len(rows)}")
        r = tuple(_vector(row, "rotation row") for row in rows)
        if _mat_mul(_transpose(r), r) != _I:  # type: ignore[arg-type]
            raise InvalidGeometryError(f"rotation is not orthogonal: RᵀR ≠ I for {_show(r)}")
        det = dot(r[0], cross3(r[1], r[2]))
        if det != 1:
            raise InvalidGeometryError(
                f"rotation has determinant {det}: a reflection, not a rotation"
            )
        object.__setattr__(self, "rotation", r)
        object.__setattr__(self, "translation", _vector(self.translation, "translation"))

    @classmethod
    def identity(cls) -> SpatialPose:
        """The identity motion."""
        return cls()

    @classmethod
    def from_quaternion(
        cls, w: Any, x: Any, y: Any, z: Any, translation: Sequence[Any] = (0, 0, 0)
    ) -> SpatialPose:
        """The exact rotation of the rational quaternion ``(w, x, y, z)`` (any non-zero one;
        it need not be a unit quaternion), then the translation.

        The rotation is about the axis ``(x, y, z)`` by ``2 atan2(|(x, y, z)|, w)``.

        >>> SpatialPose.from_quaternion(1, 0, 0, 1).rotation[0]
        (Fraction(0, 1), Fraction(-1, 1), Fraction(0, 1))
        >>> SpatialPose.from_quaternion(0, 0, 0, 0)
        Traceback (most recent call last):
        ...
        apo_sym.errors.InvalidGeometryError: the quaternion (0, 0, 0, 0) has no rotation
        """
        q = [_exact(v, "quaternion component") for v in (w, x, y, z)]
        n = sum(c * c for c in q)
        if n == 0:
            raise InvalidGeometryError("the quaternion (0, 0, 0, 0) has no rotation")
        a, b, c, d = q
        m = (
            (a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)),
            (2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)),
            (2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d),
        )
        return cls(tuple(tuple(e / n for e in row) for row in m), translation)  # type: ignore[arg-type]

    @classmethod
    def from_axis_angle_float(
        cls,
        axis: Sequence[Any],
        angle: Any,
        translation: Sequence[Any] = (0, 0, 0),
        centre: Sequence[Any] | None = None,
    ) -> SpatialPose:
        """An exact pose close to the rotation by *angle* radians about *axis*.

        An exact (rational) *axis* is kept exactly: the quaternion is
        ``(w, s·axis)`` with ``w`` and ``s`` rounded to the grid of
        :data:`POSE_DENOMINATOR`, so only the angle is approximated.  A float axis is
        rounded with the quaternion.  With a *centre* the rotation is about the line
        through it (the centre stays fixed exactly); the translation (floats rounded to
        the grid) follows.

        >>> p = SpatialPose.from_axis_angle_float((0, 0, 1), math.pi / 2)
        >>> [float(v) for v in p.apply((1, 0, 0))]
        [0.0, 1.0, 0.0]
        """
        try:
            items = tuple(axis)
        except TypeError:
            raise InvalidInputError(
                f"rotation axis must be three numbers, got {axis!r}"[:200]
            ) from None
        exact_axis = len(items) == 3 and all(is_exact_number(v) for v in items)
        if exact_axis:
            exact = _vector(items, "rotation axis")
            big = max(abs(c) for c in exact)
            if big:  # the direction is all that counts: scaled exactly into [-1, 1]
                exact = (exact[0] / big, exact[1] / big, exact[2] / big)
            ax = [float(c) for c in exact]
        else:
            ax = [_float(v, "rotation axis coordinate") for v in items]
        if len(ax) != 3 or not any(ax):
            raise InvalidGeometryError(f"rotation axis must be a non-zero 3-vector, got {axis!r}")
        big_float = max(abs(v) for v in ax)
        ax = [v / big_float for v in ax]  # no overflow or underflow in the norm
        half = _float(angle, "rotation angle") / 2
        norm = math.sqrt(sum(v * v for v in ax))
        if exact_axis:
            # s on a grid finer by ⌈|axis|⌉, so that s·axis is within the grid's step
            fine = POSE_DENOMINATOR * math.ceil(norm)
            s = Fraction(round(math.sin(half) / norm * fine), fine)
            q = [_grid(math.cos(half)), s * exact[0], s * exact[1], s * exact[2]]
        else:
            q = [_grid(math.cos(half)), *(_grid(math.sin(half) * v / norm) for v in ax)]
        if not any(q):  # pragma: no cover - cos and sin never both round to 0
            q = [Fraction(1), Fraction(0), Fraction(0), Fraction(0)]
        pose = cls.from_quaternion(q[0], q[1], q[2], q[3])
        if centre is not None:
            pose = pose.about(_vector(centre, "rotation centre"))
        shift = _edge_vector(translation, "translation")
        return _trusted(
            pose.rotation, tuple(a + b for a, b in zip(pose.translation, shift, strict=True))
        )

    @classmethod
    def from_float(
        cls, rotation: Sequence[Sequence[Any]], translation: Sequence[Any]
    ) -> SpatialPose:
        """An exact pose close to a float rotation matrix and translation.

        The matrix must be a rotation within :data:`ROTATION_MATRIX_TOLERANCE`; its
        quaternion (Shepperd's method) and the translation are rounded to the grid of
        :data:`POSE_DENOMINATOR`.

        >>> c = math.cos(0.3); s = math.sin(0.3)
        >>> p = SpatialPose.from_float(((c, -s, 0), (s, c, 0), (0, 0, 1)), (0.5, 0, 0))
        >>> p.translation[0], abs(float(p.rotation[0][0]) - c) < 1e-6
        (Fraction(1, 2), True)
        """
        try:
            m = [[_float(v, "rotation entry") for v in row] for row in rotation]
        except TypeError:  # not rows of numbers
            raise InvalidInputError(
                f"rotation must be a 3x3 matrix, got {rotation!r}"[:200]
            ) from None
        if len(m) != 3 or any(len(row) != 3 for row in m):
            raise InvalidInputError("rotation must be a 3x3 matrix")
        for i in range(3):
            for j in range(3):
                e = sum(m[k][i] * m[k][j] for k in range(3)) - (i == j)
                if abs(e) > ROTATION_MATRIX_TOLERANCE:
                    raise InvalidGeometryError(f"float rotation is not orthogonal (error {e:.2e})")
        det = dot(m[0], cross3(m[1], m[2]))
        if abs(det - 1) > ROTATION_MATRIX_TOLERANCE:
            raise InvalidGeometryError(f"float rotation has determinant {det:.6g}, not +1")
        w, x, y, z = (_grid(c) for c in _quaternion_of(m))
        return cls.from_quaternion(w, x, y, z, translation=_edge_vector(translation, "translation"))

    def apply(self, point: Sequence[Any]) -> Vector3:
        """World coordinates ``R p + t`` of a body point (exact)."""
        p = _vector(point, "point")
        x, y, z = _mat_vec(self.rotation, p)
        tx, ty, tz = self.translation
        return (x + tx, y + ty, z + tz)

    def apply_vector(self, vector: Sequence[Any]) -> Vector3:
        """A body-frame direction rotated into the world frame, ``R v`` (exact)."""
        return _mat_vec(self.rotation, _vector(vector, "vector"))

    def compose(self, other: SpatialPose) -> SpatialPose:
        """``self ∘ other``: first *other*, then *self* (``p ↦ self(other(p))``)."""
        if not isinstance(other, SpatialPose):
            raise InvalidInputError(f"compose takes a SpatialPose, got {type(other).__name__}")
        r = _mat_mul(self.rotation, other.rotation)
        t = self.apply(other.translation)
        return _trusted(r, t)

    def inverse(self) -> SpatialPose:
        """The inverse motion ``p ↦ Rᵀ (p − t)``."""
        rt = _transpose(self.rotation)
        t = _mat_vec(rt, self.translation)
        return _trusted(rt, (-t[0], -t[1], -t[2]))

    def about(self, centre: Sequence[Any]) -> SpatialPose:
        """The same rotation about the line through *centre* (which stays fixed), then
        this pose's translation: ``p ↦ R (p − c) + c + t``."""
        c = _vector(centre, "centre")
        rc = _mat_vec(self.rotation, c)
        return _trusted(self.rotation, tuple(c[i] - rc[i] + self.translation[i] for i in range(3)))

    @property
    def is_identity(self) -> bool:
        """True for the identity motion."""
        return self.rotation == _I and not any(self.translation)


def _trusted(r: Any, t: Any) -> SpatialPose:
    """A pose from a product of rotations (orthogonal by construction: not rechecked)."""
    pose = object.__new__(SpatialPose)
    object.__setattr__(pose, "rotation", tuple(tuple(row) for row in r))
    object.__setattr__(pose, "translation", tuple(t))
    return pose


def _show(r: Any) -> str:
    return "(" + ", ".join("(" + ", ".join(str(v) for v in row) + ")" for row in r) + ")"


def _quaternion_of(m: list[list[float]]) -> tuple[float, float, float, float]:
    """The unit quaternion of a float rotation matrix (Shepperd: the largest pivot)."""
    tr = m[0][0] + m[1][1] + m[2][2]
    options = [tr, m[0][0], m[1][1], m[2][2]]
    k = max(range(4), key=lambda i: options[i])
    if k == 0:
        w = math.sqrt(max(0.0, 1 + tr)) / 2
        q = (w, (m[2][1] - m[1][2]) / (4 * w), (m[0][2] - m[2][0]) / (4 * w),
             (m[1][0] - m[0][1]) / (4 * w))  # fmt: skip
    else:
        i = k - 1
        j, h = (i + 1) % 3, (i + 2) % 3
        v = [0.0, 0.0, 0.0]
        v[i] = math.sqrt(max(0.0, 1 + m[i][i] - m[j][j] - m[h][h])) / 2
        v[j] = (m[j][i] + m[i][j]) / (4 * v[i])
        v[h] = (m[h][i] + m[i][h]) / (4 * v[i])
        w = (m[h][j] - m[j][h]) / (4 * v[i])
        q = (w, v[0], v[1], v[2])
    return q
