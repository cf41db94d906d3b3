"""Turning planes: a screw-moving convex piece kept off a fixed one, decided exactly.

A plane fixed in the world or to the body cannot separate an edge of the moving piece
from an edge of the obstacle that it touches and leaves by turning (an edge-edge
contact opened by a rotation, or kept on the screw axis): the plane through both
edges turns with the moving edge.  :func:`turning_plane_separates` follows that
plane.  With the Cayley parameter ``u`` (the rotation of the quaternion
``(1, u d)``, ``R(u) = R̃(u) / D(u)``, ``D = 1 + u²|d|²`` and ``R̃`` quadratic in
``u``), the plane through a point ``a`` of the fixed edge ``f`` and parallel to the
moving edge ``R(u) e`` has the normal ``M(u) = f × R̃(u) e`` (up to the positive
factor ``D``), and

* a fixed vertex ``w`` is on its near side when ``M(u) · (w − a) ≤ 0``, a quadratic
  in ``u``;
* a moving vertex ``x(u) = R(u)(x₀ − c) + c + λ(u) k d`` (``c`` on the axis, ``k``
  the advance, ``λ`` the motion's fraction, increasing in ``u``) is on its far side
  when ``M · R̃ (x₀ − c) + D M · (c − a) + λ k D (M · d) ≥ 0`` (the gap times
  ``D²``), a quartic in ``u`` and affine in ``λ``, so it holds for every ``λ`` in an
  enclosure ``[λa, λb]`` iff it holds at both ends.

Every condition is the sign of a rational polynomial on ``[ua, ub]``, decided by
:func:`apo_sym.solids.polynomials.nonnegative_on` (no rounding).  Where ``M`` vanishes
(the edges parallel at an isolated ``u``) the plane is degenerate, but the interiors
are disjoint at every other ``u`` of the interval and meeting interiors is an open
condition, so they are disjoint there too; a normal that vanishes identically
certifies nothing and is skipped.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from apo_sym.solids.polyhedra import ConvexPolyhedron
from apo_sym.solids.polynomials import nonnegative_on

__all__ = ["turning_plane_separates"]

Poly = tuple[Fraction, ...]
PolyVec = tuple[Poly, Poly, Poly]


def _add(*ps: Poly) -> Poly:
    n = max(len(p) for p in ps)
    return tuple(sum((p[i] for p in ps if i < len(p)), Fraction(0)) for i in range(n))


def _mul(p: Poly, q: Poly) -> Poly:
    out = [Fraction(0)] * (len(p) + len(q) - 1)
    for i, x in enumerate(p):
        if x:
            for j, y in enumerate(q):
                out[i + j] += x * y
    return tuple(out)


def _scale(p: Poly, k: Fraction) -> Poly:
    return tuple(k * c for c in p)


def _eval(p: Poly, x: Fraction) -> Fraction:
    out = Fraction(0)
    for c in reversed(p):
        out = out * x + c
    return out


def _rotation_numerator(d: Sequence[Fraction]) -> tuple[PolyVec, PolyVec, PolyVec]:
    """``R̃(u)``: the rotation matrix of the quaternion ``(1, u d)`` times ``1 + u²|d|²``."""
    x, y, z = d
    z0 = Fraction(0)
    return (
        ((Fraction(1), z0, x * x - y * y - z * z), (z0, -2 * z, 2 * x * y), (z0, 2 * y, 2 * x * z)),
        ((z0, 2 * z, 2 * x * y), (Fraction(1), z0, y * y - x * x - z * z), (z0, -2 * x, 2 * y * z)),
        ((z0, -2 * y, 2 * x * z), (z0, 2 * x, 2 * y * z), (Fraction(1), z0, z * z - x * x - y * y)),
    )


def _apply(rot: tuple[PolyVec, PolyVec, PolyVec], v: Sequence[Fraction]) -> PolyVec:
    return tuple(_add(*(_scale(rot[i][j], v[j]) for j in range(3))) for i in range(3))  # type: ignore[return-value]


def _cross_const(f: Sequence[Fraction], e: PolyVec) -> PolyVec:
    """``f × e(u)`` for a constant ``f``."""
    return (
        _add(_scale(e[2], f[1]), _scale(e[1], -f[2])),
        _add(_scale(e[0], f[2]), _scale(e[2], -f[0])),
        _add(_scale(e[1], f[0]), _scale(e[0], -f[1])),
    )


def _dot_const(m: PolyVec, v: Sequence[Fraction]) -> Poly:
    return _add(*(_scale(m[i], Fraction(v[i])) for i in range(3)))


def _dot(m: PolyVec, v: PolyVec) -> Poly:
    return _add(*(_mul(m[i], v[i]) for i in range(3)))


class _Setting:
    """The motion's polynomials, shared by every candidate plane of one interval."""

    def __init__(self, c, d, advance, moving: ConvexPolyhedron, span, lam) -> None:
        self.c, self.d, self.advance, self.span, self.lam = c, d, advance, span, lam
        self.rot = _rotation_numerator(d)
        self.denominator: Poly = (Fraction(1), Fraction(0), sum(x * x for x in d))
        rel = [tuple(Fraction(v[i]) - c[i] for i in range(3)) for v in moving.vertices]
        self.turned = [_apply(self.rot, r) for r in rel]  # R̃ (x₀ − c)
        verts = moving.vertices
        self.edges = [
            _apply(self.rot, [Fraction(verts[j][k]) - Fraction(verts[i][k]) for k in range(3)])
            for i, j in moving.edges
        ]
        ua, ub = span
        self.points = (ua, (ua + ub) / 2, ub)

    def fixed_gaps(self, m: PolyVec, a: Sequence[Fraction], fixed: Sequence) -> list[Poly]:
        """``−m(u) · (w − a)`` per fixed vertex ``w``: ``≥ 0`` on the plane's near side."""
        return [_scale(_dot_const(m, [Fraction(w[i]) - a[i] for i in range(3)]), Fraction(-1))
                for w in fixed]  # fmt: skip

    def moving_gaps(self, m: PolyVec, a: Sequence[Fraction]) -> list[Poly]:
        """``D² m · (x(u) − a)`` per moving vertex, at both bounds of ``λ(u)`` (affine in
        ``λ``, so both ``≥ 0`` imply the gap's)."""
        shift = _mul(self.denominator, _dot_const(m, [self.c[i] - a[i] for i in range(3)]))
        axial = _mul(self.denominator, _scale(_dot_const(m, self.d), self.advance))
        lams = [_mul(axial, lam) for lam in self.lam] if any(axial) else [()]
        out = []
        for t in self.turned:
            base = _add(_dot(m, t), shift)
            out += [_add(base, extra) for extra in lams]
        return out


def _holds(s: _Setting, polys: list[Poly]) -> bool:
    return all(nonnegative_on(p, *s.span) for p in polys)


def _refuted(s: _Setting, polys: list[Poly]) -> bool:
    """Negative at an exact sample point: the plane does not separate (cheap)."""
    return any(_eval(p, x) < 0 for p in polys for x in s.points)


def turning_plane_separates(axis_point: Sequence[Fraction], axis_direction: Sequence[Fraction],
                            advance: Fraction, moving: ConvexPolyhedron,
                            fixed: ConvexPolyhedron, span: tuple[Fraction, Fraction],
                            lam: tuple[Sequence, Sequence]) -> bool:  # fmt: skip
    """Does a plane through an edge of *fixed*, turning with an edge of *moving*, keep
    the two pieces apart for every Cayley parameter ``u`` in *span*?

    *moving* is at the start of the screw (rotation of ``(1, u d)`` about the line
    through *axis_point* along ``d`` = *axis_direction*, with the advance
    ``λ · advance · d``); *lam* are two polynomials (coefficients, constant first) below
    and above the motion's fraction ``λ(u)`` on *span*.
    ``True`` is a proof (exact); ``False`` means no such plane was found.

    >>> from apo_sym.solids.polyhedra import convex_hull
    >>> ridge = convex_hull([(-4, 0, 0), (4, 0, 0), (-4, -1, -1), (-4, 1, -1),
    ...                      (4, -1, -1), (4, 1, -1)])           # a ridge along x
    >>> cross = convex_hull([(0, -4, 0), (0, 4, 0), (-1, -4, 1), (1, -4, 1),
    ...                      (-1, 4, 1), (1, 4, 1)])             # on it, a ridge along y
    >>> q = Fraction(1, 4)
    >>> turning_plane_separates((0, 0, 0), (0, 0, 1), Fraction(0), cross, ridge, (0, q),
    ...                         ((0,), (0,)))                           # turned about z
    True
    >>> turning_plane_separates((0, 0, -1), (0, 1, 0), Fraction(0), cross, ridge, (0, q),
    ...                         ((0,), (0,)))                           # swung about a line below
    False
    """
    c = tuple(Fraction(x) for x in axis_point)
    d = tuple(Fraction(x) for x in axis_direction)
    bounds = tuple(tuple(Fraction(x) for x in p) for p in lam)
    s = _Setting(c, d, Fraction(advance), moving, span, bounds)
    fv = fixed.vertices
    for i, j in fixed.edges:
        a = tuple(Fraction(x) for x in fv[i])
        f = tuple(Fraction(fv[j][k]) - a[k] for k in range(3))
        for e in s.edges:
            m = _cross_const(f, e)
            if not any(any(p) for p in m):
                continue  # the edges stay parallel: no plane
            fixed_gaps = s.fixed_gaps(m, a, fv)
            mid = [_eval(p, s.points[1]) for p in fixed_gaps]
            if all(g <= 0 for g in mid):  # the fixed piece is on the other side: turn m over
                m = tuple(_scale(p, Fraction(-1)) for p in m)  # type: ignore[assignment]
                fixed_gaps = [_scale(p, Fraction(-1)) for p in fixed_gaps]
            elif any(g < 0 for g in mid):
                continue  # the plane cuts the fixed piece
            if _refuted(s, fixed_gaps):
                continue
            moving_gaps = s.moving_gaps(m, a)
            if not _refuted(s, moving_gaps) and _holds(s, fixed_gaps + moving_gaps):
                return True
    return False
