"""Swept-motion checks: translations exactly, screw motions by certified intervals.

**Translations.**  A convex piece ``P`` translated by ``v`` sweeps exactly
``conv(P ∪ (P + v))``, so :func:`translation_is_free` is exact: the sweep of each
moving piece is tested against every obstacle piece with the separating-axis test
(:func:`~apo_sym.solids.penetration.penetrates`; touching, as in a slide, is free).

**Screw motions.**  A :class:`Screw` turns the body about a line (point ``c``,
direction ``d``) by ``θ = 2 atan(u |d|)``, ``|θ| < π``, and advances it by
``advance · d`` along the line, in proportion to the angle (constant pitch); its end
pose is exact and rational.  :func:`screw_motion_is_free` proves that no moving piece
penetrates an obstacle piece at *any* angle of the motion, not only at samples:

* the angle range is cut into intervals at rational ``u`` (exact sample poses on the
  motion's rotation; the axial part is placed within ``2⁻³⁹ · |advance · d|`` of the
  screw, which the bounds below include);
* on an interval, a pair of pieces is *certified* by a plane that separates them
  throughout: a world-fixed plane (from a face of the obstacle, a face of the
  moving piece or an edge pair) with every moving vertex on its far side, or a plane
  fixed to the body with every obstacle vertex, moving relatively, on its far side.
  A vertex at distance ``r`` from the axis moves on a helix, so its signed distance
  ``g(θ)`` to the plane (times ``|m|``) has ``|g''| ≤ |m⊥| r`` (``m⊥`` the normal's
  part across the axis).  The vertex stays on its side if ``min(g(θa), g(θb)) ≥
  |m⊥| r Δθ² / 8`` (linear interpolation), or if a Taylor bound from either end with
  the exact derivative there does (a contact point on the axis, a face turning about
  one of its edges: ``g(θa) = 0`` and ``g'(θa) ≥ 0``);
* where those bounds fail (a contact kept closed off the axis or opened only at
  second order: ``g(0) = g'(0) = 0``, which no bound by ``|g''|`` certifies), the gap
  is taken exactly: with ``u = tan(θ/2) / |d|`` the rotation is rational in ``u``, so
  ``(1 + u²|d|²) g`` is the quadratic ``G0 + 2Bu + Ku²`` (``r = x₀ − c``,
  ``G0 = g(0)``, ``B = ±m · (d × r)``, ``K = |d|²(m · c − const − m · r) +
  2 (d · r)(m · d)``; the sign ``−`` for points moving with the inverse motion) plus
  the axial term ``A λ(u) (1 + u²|d|²)``, ``A = ±advance (m · d)``, ``λ = θ/θ_end``
  increasing in ``u``.  The quadratic's minimum on ``[ua, ub]`` is exact (its ends
  and, for ``K > 0``, its vertex), and the axial term is bounded from below at one
  end of the interval by ``t − t³/3 ≤ atan t ≤ t``, so the test is exact rational
  arithmetic but for the enclosure of ``θ_end``; it needs no rounded pose;
* the start pose and each interval's end pose are tested exactly first (a
  penetration there blocks the motion); a pair that is not certified has its interval
  halved, up to :data:`MAX_SWEEP_DEPTH` times and :data:`MAX_SWEEP_INTERVALS`
  intervals.

So ``True`` is a proof (exact arithmetic throughout; only ``atan`` of the sample
angles is taken in floats, widened by :data:`ATAN_ENCLOSURE_TOLERANCE`), and ``False`` means a
penetration at an exact pose of the motion or a sweep the refinement could not
certify — stricter than the planar check (:mod:`apo_sym.geometry.simulate`), which
samples the sweep in floats and accepts a penetration shallower than its chord
tolerance.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from apo_sym.errors import InvalidGeometryError, InvalidInputError
from apo_sym.exact import as_rational, is_exact_number
from apo_sym.linalg import cross3, dot, primitive_int
from apo_sym.solids.penetration import penetrates
from apo_sym.solids.polyhedra import ConvexPolyhedron, Solid, as_solid, common_integer_vertices
from apo_sym.solids.polynomials import nonnegative_on
from apo_sym.solids.poses import POSE_DENOMINATOR, SpatialPose, Vector3
from apo_sym.solids.turning import turning_plane_separates

__all__ = [
    "ATAN_ENCLOSURE_TOLERANCE",
    "MAX_SWEEP_DEPTH",
    "MAX_SWEEP_INTERVALS",
    "SCREW_MAGNITUDE_LIMIT",
    "SCREW_PATHS",
    "SWEEP_RATIO_DENOMINATOR",
    "Screw",
    "screw_is_free",
    "screw_motion_is_free",
    "swept_by_translation",
    "translation_is_free",
    "translation_vector",
]

#: Float ``atan`` values of sample angles are widened by this relative amount before
#: they enter a bound (unit: dimensionless; IEEE ``atan`` is good to a few ulps, 1e-16).
ATAN_ENCLOSURE_TOLERANCE = 1e-12
#: The axial position of a screw's sample pose is its fraction of the motion rounded
#: to a multiple of ``1 / SWEEP_RATIO_DENOMINATOR`` (unit: fraction of the advance);
#: the bounds allow ``2⁻³⁹`` for rounding and float error together.
SWEEP_RATIO_DENOMINATOR = 2**40
_RATIO_ERROR = Fraction(1, 2**39)
#: Most times one interval of a screw motion is halved before the check gives up.
MAX_SWEEP_DEPTH = 10
#: Most intervals (summed over pairs of pieces) a screw check examines.
MAX_SWEEP_INTERVALS = 4096
#: The screw paths: the advance in proportion to the angle or to the Cayley parameter.
SCREW_PATHS = ("angle", "cayley")
#: Largest magnitude of a motion's exact data (a translation direction's coordinates; a
#: screw's axis point and direction coordinates, half-turn, advance; unitless bound):
#: the sweep measures angles in floats.
SCREW_MAGNITUDE_LIMIT = 10**100
_START_STEP = math.pi / 8  # initial intervals of at most this angle (radians)


def _vec(value: Any, what: str) -> Vector3:
    try:
        items = tuple(value)
    except TypeError:
        raise InvalidInputError(f"{what} must be three numbers, got {value!r}"[:200]) from None
    if len(items) != 3:
        raise InvalidInputError(f"{what} must have 3 coordinates, got {len(items)}")
    x, y, z = (as_rational(v, what) for v in items)
    return (x, y, z)


def _number(value: Any, what: str) -> float:
    if isinstance(value, bool) or (
        not isinstance(value, (int, float, Fraction)) and not (is_exact_number(value))
    ):
        raise InvalidInputError(f"{what} must be a number, got {value!r}"[:200])
    try:
        out = float(value)
    except OverflowError:  # an exact number beyond the float range
        raise InvalidInputError(f"{what} is too large for a float, got {value!r}"[:200]) from None
    if not math.isfinite(out):
        raise InvalidInputError(f"{what} must be finite, got {value!r}")
    return out


def _bounded(value: Fraction, what: str) -> Fraction:
    if abs(value) > SCREW_MAGNITUDE_LIMIT:
        raise InvalidInputError(f"{what} beyond SCREW_MAGNITUDE_LIMIT = 1e100: no motion needs it")
    return value


def _sqrt_bounds(x: Fraction, bits: int = 40) -> tuple[Fraction, Fraction]:
    """Rational lower and upper bounds of ``√x`` (equal when exact), ``x ≥ 0``."""
    a, b = x.numerator, x.denominator
    ra, rb = math.isqrt(a), math.isqrt(b)
    if ra * ra == a and rb * rb == b:
        return Fraction(ra, rb), Fraction(ra, rb)
    s = math.isqrt(a * b << (2 * bits))
    return Fraction(s, b << bits), Fraction(s + 1, b << bits)


def _obstacles(value: Any) -> list[Solid]:
    if isinstance(value, (Solid, ConvexPolyhedron)):
        return [as_solid(value, "obstacle")]
    try:
        items = list(value)
    except TypeError:
        raise InvalidInputError("obstacles must be a Solid or a sequence of solids") from None
    return [as_solid(v, f"obstacle {i}") for i, v in enumerate(items)]


# --- translations ------------------------------------------------------------------------


def translation_vector(direction: Sequence[Any], distance: Any) -> Vector3:
    """The executed translation ``s · direction`` of length *distance* (scene units).

    ``s = distance / |direction|`` exactly when both are rational; otherwise ``s`` is
    rounded so that the vector is within ``1 / POSE_DENOMINATOR`` of the exact one.  The
    direction is kept exactly.

    >>> translation_vector((3, 4, 0), 10)
    (Fraction(6, 1), Fraction(8, 1), Fraction(0, 1))
    >>> [float(x) for x in translation_vector((1, 1, 0), math.sqrt(2))]
    [1.0, 1.0, 0.0]
    """
    d = tuple(_bounded(x, "a translation direction coordinate")
              for x in _vec(direction, "translation direction"))  # fmt: skip
    if not any(d):
        raise InvalidGeometryError("translation direction must be non-zero")
    length = _number(distance, "translation distance")
    if length < 0:
        raise InvalidInputError(f"translation distance must be non-negative, got {distance!r}")
    lo, hi = _sqrt_bounds(Fraction(dot(d, d)))
    if lo == hi and is_exact_number(distance):
        s = as_rational(distance, "translation distance") / lo
    else:
        fine = POSE_DENOMINATOR * math.ceil(hi)
        s = Fraction(round(Fraction(length) / hi * fine), fine)  # exact: no float overflow
    return (s * d[0], s * d[1], s * d[2])


def swept_by_translation(moving: Any, vector: Sequence[Any]) -> Solid:
    """The region *moving* sweeps when translated by *vector*: one hull per piece (exact).

    >>> from apo_sym.solids.polyhedra import box
    >>> len(swept_by_translation(box((0, 0, 0), (1, 1, 1)), (1, 1, 1)).pieces[0].vertices)
    14
    """
    solid = as_solid(moving, "moving")
    v = _vec(vector, "translation vector")
    if not any(v):
        return solid
    shift = SpatialPose(translation=v)
    hulls = tuple(ConvexPolyhedron([*p.vertices, *p.transformed(shift).vertices])
                  for p in solid.pieces)  # fmt: skip
    return Solid(solid.name, hulls)


def translation_is_free(
    moving: Any, obstacles: Any, direction: Sequence[Any], distance: Any
) -> bool:
    """True when translating *moving* by *distance* along *direction* penetrates no obstacle
    at any point of the motion (exact; touching and sliding are free).

    >>> from apo_sym.solids.polyhedra import box
    >>> table, cube = box((-5, -5, -1), (5, 5, 0)), box((0, 0, 0), (1, 1, 1))
    >>> translation_is_free(cube, table, (1, 0, 0), 2)       # a slide
    True
    >>> translation_is_free(cube, table, (1, 0, -1), 1)      # down into the table
    False
    """
    swept = swept_by_translation(moving, translation_vector(direction, distance))
    return not any(penetrates(swept, o) for o in _obstacles(obstacles))


# --- screw motions -----------------------------------------------------------------------


@dataclass(frozen=True)
class Screw:
    """A screw motion: turn about the line through ``axis_point`` along ``axis_direction``
    by ``2 atan(half_turn · |axis_direction|)`` (right-handed about the direction), while
    advancing by ``advance · axis_direction`` in proportion to the angle (constant
    pitch; ``path="angle"``) or to the Cayley parameter ``u`` of the rotation by the
    quaternion ``(1, u · axis_direction)`` (``path="cayley"``: every pose of the motion
    is rational in ``u``, and its first and second derivatives at the start are the
    constant-pitch screw's, since ``θ = 2|d|u + O(u³)``).

    ``half_turn`` and ``advance`` are exact; the end pose (:meth:`pose`, the same for
    both paths) is the exact rotation by the quaternion ``(1, half_turn ·
    axis_direction)`` about the line, then the advance.  :meth:`from_angle` converts an
    angle and a pitch.

    >>> s = Screw((0, 0, 0), (0, 0, 1), 1)          # tan(θ/2) = 1: a quarter turn
    >>> round(math.degrees(s.angle), 9), s.pose().apply((1, 0, 0))
    (90.0, (Fraction(0, 1), Fraction(1, 1), Fraction(0, 1)))
    """

    axis_point: Vector3
    axis_direction: Vector3
    half_turn: Fraction
    advance: Fraction = Fraction(0)
    path: str = "angle"

    def __post_init__(self) -> None:
        if self.path not in SCREW_PATHS:
            raise InvalidInputError(f"screw path must be one of {SCREW_PATHS}, got {self.path!r}")
        point = _vec(self.axis_point, "screw axis point")
        d = _vec(self.axis_direction, "screw axis direction")
        if not any(d):
            raise InvalidGeometryError("screw axis direction must be non-zero")
        for c in (*point, *d):
            _bounded(c, "a screw axis coordinate")
        object.__setattr__(self, "axis_point", point)
        object.__setattr__(self, "axis_direction", d)
        u = _bounded(as_rational(self.half_turn, "screw half-turn"), "the screw half-turn")
        object.__setattr__(self, "half_turn", u)
        advance = _bounded(as_rational(self.advance, "screw advance"), "the screw advance")
        object.__setattr__(self, "advance", advance)

    @classmethod
    def from_angle(cls, axis_point: Sequence[Any], axis_direction: Sequence[Any], pitch: Any,
                   angle: Any) -> Screw:  # fmt: skip
        """The screw turning by *angle* radians (``|angle| < π``) with *pitch* scene units
        of advance along the unit axis per radian; both are rounded so that
        ``tan(angle / 2)`` and the advance are within ``1 / POSE_DENOMINATOR`` (the axis
        is kept exactly).

        >>> Screw.from_angle((0, 0, 0), (0, 0, 2), 0, math.pi / 2).half_turn
        Fraction(1, 2)
        """
        d = _vec(axis_direction, "screw axis direction")
        if not any(d):
            raise InvalidGeometryError("screw axis direction must be non-zero")
        a, h = _number(angle, "screw angle"), _number(pitch, "screw pitch")
        if not abs(a) < math.pi:
            raise InvalidInputError(f"screw angle must lie in (-π, π), got {a!r}; split the motion")
        norm = math.sqrt(float(dot(d, d)))
        fine = POSE_DENOMINATOR * math.ceil(norm)
        u = Fraction(round(math.tan(a / 2) / norm * fine), fine)
        executed = 2 * math.atan(float(u) * norm)
        advance = Fraction(round(h * executed / norm * fine), fine)
        return cls(_vec(axis_point, "screw axis point"), d, u, advance)

    @property
    def angle(self) -> float:
        """The rotation angle (radians, right-handed about the axis direction)."""
        norm = math.sqrt(float(dot(self.axis_direction, self.axis_direction)))
        return 2 * math.atan(float(self.half_turn) * norm)

    @property
    def pitch(self) -> float:
        """Advance along the unit axis per radian (scene units; on the Cayley path, the
        average over the motion); 0.0 for a pure rotation."""
        d = math.sqrt(float(dot(self.axis_direction, self.axis_direction)))
        return float(self.advance) * d / self.angle if self.half_turn else 0.0

    def pose(self) -> SpatialPose:
        """The exact end pose of the motion (a body at the identity moves to it)."""
        return _screw_pose(self, self.half_turn, Fraction(1))


def _screw_pose(s: Screw, u: Fraction, ratio: Fraction) -> SpatialPose:
    d = s.axis_direction
    turn = SpatialPose.from_quaternion(1, u * d[0], u * d[1], u * d[2]).about(s.axis_point)
    t = turn.translation
    a = ratio * s.advance
    return SpatialPose(turn.rotation, (t[0] + a * d[0], t[1] + a * d[1], t[2] + a * d[2]))


@dataclass(frozen=True)
class _Motion:
    """A screw normalised to a positive angle, with the rational bounds the proofs need."""

    screw: Screw
    dd: Fraction  # |d|²
    d_lo: Fraction
    d_hi: Fraction
    theta_lo: Fraction  # enclosure of the end angle
    theta_hi: Fraction

    @classmethod
    def of(cls, screw: Screw) -> _Motion:
        if screw.half_turn < 0:  # a negative turn about d is a positive one about −d
            d = screw.axis_direction
            screw = Screw(screw.axis_point, (-d[0], -d[1], -d[2]), -screw.half_turn,
                          -screw.advance, screw.path)  # fmt: skip
        dd = Fraction(dot(screw.axis_direction, screw.axis_direction))
        lo, hi = _sqrt_bounds(dd)
        theta = screw.angle
        return cls(screw, dd, lo, hi, Fraction(theta * (1 - ATAN_ENCLOSURE_TOLERANCE)),
                   Fraction(theta * (1 + ATAN_ENCLOSURE_TOLERANCE)))  # fmt: skip

    def pose_at(self, u: Fraction) -> SpatialPose:
        s = self.screw
        if s.path == "cayley":
            return _screw_pose(s, u, u / s.half_turn)
        if u == s.half_turn:
            ratio = Fraction(1)
        elif u == 0:
            ratio = Fraction(0)
        else:
            norm = math.sqrt(float(self.dd))
            r = 2 * math.atan(float(u) * norm) / s.angle
            ratio = Fraction(round(r * SWEEP_RATIO_DENOMINATOR), SWEEP_RATIO_DENOMINATOR)
        return _screw_pose(s, u, ratio)

    def fraction_at(self, u: Fraction) -> tuple[Fraction, Fraction]:
        """An enclosure of the motion's fraction ``λ(u) = θ(u) / θ_end`` (``atan`` in
        floats, widened by the relative enclosure; exact at the start and the end)."""
        if self.screw.path == "cayley":
            return (u / self.screw.half_turn,) * 2
        if u == 0 or u == self.screw.half_turn:
            return (Fraction(0),) * 2 if u == 0 else (Fraction(1),) * 2
        widen = ATAN_ENCLOSURE_TOLERANCE
        lo = Fraction(2 * math.atan(float(u * self.d_lo)) * (1 - widen)) / self.theta_hi
        hi = Fraction(2 * math.atan(float(u * self.d_hi)) * (1 + widen)) / self.theta_lo
        return max(Fraction(0), lo), min(Fraction(1), hi)

    def fraction_polynomials(self, ua: Fraction, ub: Fraction) -> tuple[tuple, tuple]:
        """Linear polynomials below and above ``λ(u)`` on ``[ua, ub]``: ``λ`` is concave
        (``atan`` is, for ``u ≥ 0``), so above the chord of the lower end bounds and below
        its tangent at ``ua`` (slope ``2|d| / ((1 + ua²|d|²) θ_end)``)."""
        if self.screw.path == "cayley":
            return ((Fraction(0), 1 / self.screw.half_turn),) * 2
        (lo_a, hi_a), (lo_b, _) = self.fraction_at(ua), self.fraction_at(ub)
        chord = (lo_b - lo_a) / (ub - ua)
        slope = 2 * self.d_hi / ((1 + ua * ua * self.dd) * self.theta_lo)
        return (lo_a - chord * ua, chord), (hi_a - slope * ua, slope)

    def derivative_bounds(
        self, m: Sequence[Any], x: Sequence[Fraction]
    ) -> tuple[Fraction, Fraction]:
        """Bounds of ``d/dθ (m · x(θ))`` for a point moving with the screw, at *x*."""
        s = self.screw
        rel = [x[i] - s.axis_point[i] for i in range(3)]
        n1 = Fraction(dot(m, cross3(s.axis_direction, rel)))  # m · (d × (x − c)), over |d|
        n2 = Fraction(dot(m, s.axis_direction)) * s.advance  # axial rate, over θ_end
        t1 = sorted((n1 / self.d_lo, n1 / self.d_hi))
        t2 = sorted((n2 / self.theta_lo, n2 / self.theta_hi)) if n2 else [Fraction(0)] * 2
        return t1[0] + t2[0], t1[1] + t2[1]


def _exact_gap_holds(motion: _Motion, m: tuple[int, int, int], c: Fraction, x0: Sequence,
                     sign: int, ua: Fraction, ub: Fraction) -> bool:  # fmt: skip
    """Does the point starting at *x0* keep ``m · x ≥ c`` for every ``u`` in ``[ua, ub]``?

    Exact (see the module docstring): ``(1 + u²|d|²) g(u)`` is the quadratic
    ``G0 + 2Bu + Ku²`` plus the axial term ``A λ(u) (1 + u²|d|²)``, bounded from below
    by the monotone ``λ`` (rotation fraction of the motion) at an end of the interval."""
    s = motion.screw
    d, dd = s.axis_direction, motion.dd
    r = [Fraction(x0[i]) - s.axis_point[i] for i in range(3)]
    e = dot(m, s.axis_point) - c
    mr, md = dot(m, r), Fraction(dot(m, d))
    g0 = e + mr
    b = sign * Fraction(dot(m, cross3(d, r)))
    k = dd * e - dd * mr + 2 * dot(d, r) * md
    a = sign * s.advance * md
    if s.path == "cayley":  # λ = u / u_end: the gap times (1 + u²|d|²) is a cubic
        w = a / s.half_turn
        return nonnegative_on((g0, 2 * b + w, k, w * dd), ua, ub)
    low = min(g0 + 2 * b * u + k * u * u for u in (ua, ub))
    if k > 0 and ua * k < -b < ub * k:
        low = min(low, g0 - b * b / k)
    if a > 0:  # λ(ua) ≥ 2(t − t³/3)/θ_end with t = ua |d| (atan t ≥ t − t³/3)
        t = ua * motion.d_lo
        low += a * max(Fraction(0), 2 * (t - t**3 / 3) / motion.theta_hi) * (1 + ua * ua * dd)
    elif a < 0:  # λ(ub) ≤ min(1, 2 ub |d| / θ_end) (atan t ≤ t)
        lam = min(Fraction(1), 2 * ub * motion.d_hi / motion.theta_lo)
        low += a * lam * (1 + ub * ub * dd)
    return low >= 0


def _stays_on_side(motion: _Motion, m: tuple[int, int, int], c: Fraction, xa: list, xb: list,
                   sign: int, dtheta: Fraction, rounded: tuple[bool, bool],
                   x0: Sequence, span: tuple[Fraction, Fraction]) -> bool:  # fmt: skip
    """Do the points (at xa, xb at the interval's ends) keep ``m · x ≥ c`` throughout?

    *sign* is +1 for points moving with the screw and −1 for points moving with its
    inverse (obstacle vertices seen from the body); *rounded* says which end pose has
    its axial position rounded (the interior samples; the start and end are exact);
    *x0* are the points at the start of the motion and *span* the interval in ``u``,
    for the exact test (:func:`_exact_gap_holds`) where the interval bounds fail."""
    s = motion.screw
    md = Fraction(dot(m, s.axis_direction))
    m_perp2 = dot(m, m) - md * md / motion.dd
    slack = abs(md * s.advance) * _RATIO_ERROR
    slack_a, slack_b = (slack if r else 0 for r in rounded)
    for a, b, start in zip(xa, xb, x0, strict=True):
        ga, gb = dot(m, a) - c - slack_a, dot(m, b) - c - slack_b
        if s.path == "cayley":  # exact poses, exact polynomial gap
            if ga < 0 or gb < 0 or not _exact_gap_holds(motion, m, c, start, sign, *span):
                return False
            continue
        if ga < 0 or gb < 0:
            if _exact_gap_holds(motion, m, c, start, sign, *span):
                continue
            return False
        rel = [a[i] - s.axis_point[i] for i in range(3)]
        along = dot(rel, s.axis_direction)
        r2 = dot(rel, rel) - along * along / motion.dd
        k = _sqrt_bounds(Fraction(m_perp2 * r2))[1]  # |g''| ≤ |m⊥| r
        if min(ga, gb) >= k * dtheta * dtheta / 8:
            continue
        lo_a, _ = motion.derivative_bounds(m, a)
        _, hi_b = motion.derivative_bounds(m, b)
        if sign < 0:  # the inverse motion: derivatives change sign
            lo_a = -motion.derivative_bounds(m, a)[1]
            hi_b = -motion.derivative_bounds(m, b)[0]
        if ga + lo_a * dtheta - k * dtheta * dtheta / 2 >= 0:
            continue
        if gb - hi_b * dtheta - k * dtheta * dtheta / 2 >= 0:
            continue
        if _exact_gap_holds(motion, m, c, start, sign, *span):
            continue
        return False
    return True


def _normals(p: ConvexPolyhedron, q: ConvexPolyhedron, vp: list, vq: list) -> list:
    """Candidate plane normals: the axes, the faces and the edge pairs (both signs), the
    edge pairs from the integer-scaled vertices *vp*, *vq* (the same directions)."""
    out: list[tuple[int, int, int]] = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0),
                                       (0, 0, 1), (0, 0, -1)]  # fmt: skip
    for f in (*p.faces, *q.faces):
        out += [f.normal, (-f.normal[0], -f.normal[1], -f.normal[2])]
    for i, j in p.edges:
        e = (vp[j][0] - vp[i][0], vp[j][1] - vp[i][1], vp[j][2] - vp[i][2])
        for k, h in q.edges:
            c = cross3(e, (vq[h][0] - vq[k][0], vq[h][1] - vq[k][1], vq[h][2] - vq[k][2]))
            if any(c):
                m = primitive_int(c)
                out += [m, (-m[0], -m[1], -m[2])]
    return list(dict.fromkeys(out))


def _beyond(m: tuple[int, int, int], static: list, xa: list, xb: list) -> bool:
    """Integer pre-test: are the moving points at both ends on the far side of the
    static points along *m* (necessary for a certificate)?"""
    c = max(m[0] * w[0] + m[1] * w[1] + m[2] * w[2] for w in static)
    return all(m[0] * x[0] + m[1] * x[1] + m[2] * x[2] >= c for x in (*xa, *xb))


def _certified(motion: _Motion, p0: ConvexPolyhedron, q: ConvexPolyhedron, a: SpatialPose,
               b: SpatialPose, dtheta: Fraction, rounded: tuple[bool, bool],
               span: tuple[Fraction, Fraction]) -> bool:  # fmt: skip
    """Is there a plane separating the moving piece from the obstacle over the interval?"""
    pa, pb = p0.transformed(a), p0.transformed(b)
    (ipa, ipb, iq), _ = common_integer_vertices(pa, pb, q)
    for m in _normals(pa, q, ipa, iq):  # world-fixed planes: the moving vertices stay beyond
        if not _beyond(m, iq, ipa, ipb):
            continue
        c = max(dot(m, w) for w in q.vertices)
        ends = (list(pa.vertices), list(pb.vertices))
        if _stays_on_side(motion, m, c, *ends, 1, dtheta, rounded, p0.vertices, span):
            return True
    ia, ib = a.inverse(), b.inverse()
    qa, qb = q.transformed(ia), q.transformed(ib)
    (ip0, iqa, iqb), _ = common_integer_vertices(p0, qa, qb)
    for m in _normals(p0, qa, ip0, iqa):  # body-fixed planes: the obstacle's vertices stay beyond
        if not _beyond(m, ip0, iqa, iqb):
            continue
        c = max(dot(m, v) for v in p0.vertices)
        ends = (list(qa.vertices), list(qb.vertices))
        if _stays_on_side(motion, m, c, *ends, -1, dtheta, rounded, q.vertices, span):
            return True
    s = motion.screw  # an edge pair's plane turning with the motion (exact polynomials)
    lam = motion.fraction_polynomials(*span)
    return turning_plane_separates(s.axis_point, s.axis_direction, s.advance, p0, q, span, lam)


def screw_motion_is_free(moving: Any, obstacles: Any, screw: Screw) -> bool:
    """True when the screw motion of *moving* (from its current pose) provably penetrates
    no obstacle at any angle; False when it penetrates at an exact pose of the motion,
    or when the refinement could not certify it (see the module docstring).

    >>> from apo_sym.solids.polyhedra import box
    >>> table, cube = box((-5, -5, -1), (5, 5, 0)), box((0, 0, 0), (1, 1, 1))
    >>> tip = Screw((1, 0, 0), (0, 1, 0), Fraction(1, 4))   # tip up about the edge x = 1
    >>> into = Screw((1, 0, 0), (0, 1, 0), Fraction(-1, 4))  # the other way: into the table
    >>> screw_motion_is_free(cube, table, tip), screw_motion_is_free(cube, table, into)
    (True, False)
    """
    if not isinstance(screw, Screw):
        raise InvalidInputError(f"screw must be a Screw, got {type(screw).__name__}")
    solid, obstacle_list = as_solid(moving, "moving"), _obstacles(obstacles)
    if screw.half_turn == 0:
        v = tuple(screw.advance * x for x in screw.axis_direction)
        swept = swept_by_translation(solid, v)
        return not any(penetrates(swept, o) for o in obstacle_list)
    if any(penetrates(solid, o) for o in obstacle_list):
        return False  # the motion starts penetrating
    motion = _Motion.of(screw)
    u_end = motion.screw.half_turn
    n = max(1, math.ceil(motion.screw.angle / _START_STEP))
    stack = [(p, q, u_end * k / n, u_end * (k + 1) / n, 0)
             for p in solid.pieces for o in obstacle_list for q in o.pieces
             for k in range(n)]  # fmt: skip
    poses: dict[Fraction, SpatialPose] = {}
    budget = MAX_SWEEP_INTERVALS
    while stack:
        p, q, ua, ub, depth = stack.pop()
        budget -= 1
        if budget < 0:
            return False  # not certified within the budget
        a = poses.setdefault(ua, motion.pose_at(ua))
        b = poses.setdefault(ub, motion.pose_at(ub))
        dtheta = 2 * motion.d_hi * (ub - ua)  # dθ/du = 2|d| / (1 + u²|d|²) ≤ 2|d|
        if penetrates(p.transformed(b), q):  # cheap (integers): blocked at an exact pose
            return False
        rounded = (ua not in (0, u_end), ub not in (0, u_end))
        if motion.screw.path == "cayley":
            rounded = (False, False)
        if _certified(motion, p, q, a, b, dtheta, rounded, (ua, ub)):
            continue
        if depth >= MAX_SWEEP_DEPTH:
            return False
        mid = (ua + ub) / 2
        stack += [(p, q, ua, mid, depth + 1), (p, q, mid, ub, depth + 1)]
    return True


def screw_is_free(moving: Any, obstacles: Any, axis_point: Sequence[Any],
                  axis_direction: Sequence[Any], pitch: Any, angle: Any) -> bool:  # fmt: skip
    """:func:`screw_motion_is_free` for the screw of :meth:`Screw.from_angle`: turn by
    *angle* radians about the axis with *pitch* (scene units per radian; 0 for a pure
    rotation).

    >>> from apo_sym.solids.polyhedra import box
    >>> table, cube = box((-5, -5, -1), (5, 5, 0)), box((0, 0, 0), (1, 1, 1))
    >>> screw_is_free(cube, table, (0, 0, 0), (0, 0, 1), 0, 1.0)   # spin on the table
    True
    """
    screw = Screw.from_angle(axis_point, axis_direction, pitch, angle)
    return screw_motion_is_free(moving, obstacles, screw)
