"""Sliding planes of a spatial contact: ``K`` rational tangent directions about ``π/K`` apart.

The polyhedral friction cone of a contact has ``2K`` edges; its ``K`` sliding
planes are the planes through the normal and the tangent directions
``d_0, …, d_{K−1}``, the directions at the angles ``j·π/K`` from the first.  A
tangent row ``(d, p × d)`` only needs the *line* of ``d``, so the directions are
exact where the angles allow it and rational approximations elsewhere:

* ``u1 = n × e_k`` with ``e_k`` the axis of the smallest ``|n_k|`` (the last such
  axis on a tie: a normal ``(nx, ny, 0)`` gets the planar tangent ``(ny, −nx, 0)``),
  and ``u2 = n × u1 / |n|``, of the length of ``u1``, so that ``(u1, u2, n)`` is
  right-handed;
* the direction at angle ``θ`` is ``u1`` (``θ = 0``), ``u2`` (``θ = π/2``) or
  ``±u1 + q·u2`` with ``q`` rational, ``|q| = tan θ`` for ``θ < π/2`` (``+``) and
  ``tan(π − θ)`` beyond (``−``).  ``K = 1, 2, 4`` are exact (``u1``; ``u1, u2``;
  ``u1, u1 + u2, u2, u2 − u1``).  Any other ``K`` has irrational tangents
  ``tan(jπ/K)``: ``q`` is the simplest rational whose angle is within
  :data:`TANGENT_ANGLE_TOLERANCE` / 4 of ``jπ/K``;
* a normal of irrational length has an irrational ``u2``: its direction is exact
  (``n × u1``) where the direction stands alone (``K = 2``), and ``|n|`` is replaced
  by a rational within a relative ``TANGENT_ANGLE_TOLERANCE / 4`` where ``u2`` is
  combined with ``u1`` (which turns each direction by less than
  ``TANGENT_ANGLE_TOLERANCE / 8``).

So every direction is within :data:`TANGENT_ANGLE_TOLERANCE` of its exact angle
``j·π/K``, and the modes enumerated are *those of these rational directions*: a
configuration that is degenerate only for the exact irrational directions (a
contact feature exactly at 60° for ``K = 3``) is not degenerate for them.
"""

from __future__ import annotations

import math
from fractions import Fraction
from math import isqrt
from typing import Any

from apo_sym.errors import InvalidInputError
from apo_sym.linalg import cross3, dot
from apo_sym.modes.matrix import simplest_rational

__all__ = ["PLANES_LIMIT", "TANGENT_ANGLE_TOLERANCE", "tangent_directions"]

#: Largest angle between a sliding plane's rational tangent direction and its exact
#: direction ``j·π/K`` from the first one (unit: radians).
TANGENT_ANGLE_TOLERANCE = 1e-6

#: Most sliding planes per contact.  Each plane is a tangent row per contact, and the
#: modes grow with them: two contacts with 32 planes have 8,206 modes (about 6 s).
PLANES_LIMIT = 32

Vec3 = tuple[Fraction, Fraction, Fraction]


def tangent_directions(normal: Any, planes: int) -> list[Vec3]:
    """Rational tangent directions of a spatial contact: ``planes`` lines, ``π/planes`` apart.

    Exact for ``planes`` = 1, 2, 4, within :data:`TANGENT_ANGLE_TOLERANCE` of the
    exact angles otherwise (the module docstring gives the construction).

    >>> [[int(v) for v in d] for d in tangent_directions((0, 0, 1), 2)]
    [[-1, 0, 0], [0, -1, 0]]
    >>> [[int(v) for v in d] for d in tangent_directions((0, 1, 0), 1)]
    [[1, 0, 0]]
    >>> import math
    >>> d = tangent_directions((0, 0, 1), 3)               # 0, 60 and 120 degrees
    >>> [round(math.degrees(math.atan2(-y, -x)), 4) for x, y, _ in d]
    [0.0, 60.0, 120.0]

    Raises
    ------
    InvalidInputError
        For a zero normal or a count of planes that is not an int from 1 to
        :data:`PLANES_LIMIT`.
    """
    from apo_sym.modes.contacts import exact_vector

    if isinstance(planes, bool) or not isinstance(planes, int) or not 1 <= planes <= PLANES_LIMIT:
        raise InvalidInputError(
            f"planes must be an int >= 1 and at most PLANES_LIMIT = {PLANES_LIMIT}, got {planes!r}"
        )
    n = exact_vector(normal, 3, "normal")
    if not any(n):
        raise InvalidInputError(f"a tangent plane needs a non-zero 3-D normal, got {normal}")
    smallest = min(abs(v) for v in n)
    axis = max(i for i in range(3) if abs(n[i]) == smallest)
    e = tuple(Fraction(int(i == axis)) for i in range(3))
    u1 = cross3(n, e)
    if planes == 1:
        return [u1]
    w = cross3(n, u1)  # the direction of u2, of length |n| · |u1|
    length = _rational_sqrt(dot(n, n))
    exact_u2 = tuple(v / length for v in w) if length is not None else None
    out = []
    for j in range(planes):
        if j == 0:
            out.append(u1)
        elif 2 * j == planes:
            out.append(exact_u2 if exact_u2 is not None else w)
        else:
            u2 = exact_u2 if exact_u2 is not None else tuple(v / _length(n) for v in w)
            sign, q = _slope(j, planes)
            out.append(tuple(sign * a + q * b for a, b in zip(u1, u2, strict=True)))
    return out


def _rational_sqrt(q: Fraction) -> Fraction | None:
    a, b = q.numerator, q.denominator
    ra, rb = isqrt(a), isqrt(b)
    return Fraction(ra, rb) if ra * ra == a and rb * rb == b else None


def _slope(j: int, planes: int) -> tuple[int, Fraction]:
    """``(±1, q)``: the direction at ``θ = jπ/planes`` is ``±u1 + q·u2`` (``0 < θ < π``)."""
    sign = 1 if 2 * j < planes else -1
    # the angle to the nearer end of the u1 line, in (0, π/2)
    num = j if sign > 0 else planes - j
    if 4 * num == planes:
        return sign, Fraction(1)  # 45 degrees: exact
    theta = math.pi * num / planes
    margin = TANGENT_ANGLE_TOLERANCE / 4  # the float tangent's error is far below this
    q = simplest_rational(Fraction(math.tan(theta - margin)), Fraction(math.tan(theta + margin)))
    return sign, q


def _length(n: tuple[Fraction, ...]) -> Fraction:
    """A rational within a relative ``TANGENT_ANGLE_TOLERANCE / 4`` of ``|n|`` (irrational).

    Checked exactly on squares; the normal is scaled to entries of at most 1 first
    (so no float overflows).
    """
    m = max(abs(v) for v in n)
    n2 = dot(n, n) / (m * m)  # in [1, 3]
    eps = Fraction(TANGENT_ANGLE_TOLERANCE) / 4
    lo2, hi2 = n2 * (1 - eps) ** 2, n2 * (1 + eps) ** 2
    guess = Fraction(math.sqrt(float(n2)))
    lo, hi = guess * (1 - eps / 2), guess * (1 + eps / 2)
    if not (lo * lo >= lo2 and hi * hi <= hi2):  # never: the float root is far better
        raise InvalidInputError(f"cannot bound the length of the normal {n}")
    return m * simplest_rational(lo, hi)
