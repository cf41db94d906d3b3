"""A screw's penetration depth proved to stay within an allowance over the whole motion.

Where rounding leaves a part touching along a screw (the robot's rounded numbers
put it a hair into its support), :func:`~apo_sym.solids.screw_motion_is_free`
cannot prove the motion free, and it is not: the question is whether the
penetration depth stays at most an allowance ``ε`` at *every* pose of the motion.
:func:`screw_depth_within` proves that exactly, or says it could not.

For convex pieces ``P(u)`` (moving) and ``Q`` (fixed) the depth is the distance from
the origin to the boundary of ``Q − P(u)``, so for *any* axis ``m``
``depth(u) ≤ (max_Q m·q − min_P(u) m·p) / |m|``, and depth ``≤ ε`` follows from one
axis with ``m · x(u) ≥ max_Q m·q − ε|m|`` for every moving vertex ``x(u)``.  On a
sub-interval ``[ua, ub]`` of the Cayley parameter the axis is held fixed:

* a **face of Q** (or a coordinate axis) is fixed in the world: every moving vertex
  must stay beyond the plane ``m · x = max_Q m·q − ε|m|``;
* a **face of P** turns with the part; its normal keeps its length (the rotations
  are orthogonal), so in the part's start frame the obstacle's vertices, moving with
  the inverse motion, must stay beyond ``m · w = max_P m·p − ε|m|``.

Either is a gap of a point on a helix to a fixed plane, whose exact polynomial test
(the gap times ``1 + u²|d|²``) is :mod:`apo_sym.solids.sweep`'s; ``ε|m|`` enters
through a rational lower bound of ``|m|``, which only makes the test stricter (exact
rational arithmetic throughout, but for the constant-pitch path's enclosure of its
advance, :data:`~apo_sym.solids.ATAN_ENCLOSURE_TOLERANCE`, as in the sweep).  Per
sub-interval the face axes are ranked by their slack at the exact midpoint pose and the
best :data:`DEPTH_PROOF_AXES` are tried, then as many edge-pair axes (below); an
interval none proves has its exact depth at the midpoint measured (beyond ``ε``
refutes the motion) and is halved, at most :data:`MAX_DEPTH_PROOF_DEPTH` times and
:data:`MAX_DEPTH_PROOF_INTERVALS` intervals in all.  The exact depths at the start
and the end are measured first.

When no face axis bounds the depth, an **edge pair** may: the axis ``M(u) = f × R̃(u) e`` through
an edge ``f`` of Q and turning with an edge ``e`` of P (``R̃ = (1 + u²|d|²) R``,
quadratic in ``u``, :mod:`apo_sym.solids.turning`), whose length varies with ``u``.
With ``w*`` the support vertex of Q along it at the midpoint, three polynomial
conditions, each decided exactly on ``[ua, ub]``
(:func:`~apo_sym.solids.polynomials.nonnegative_on`), bound the depth by ``ε``:
``M · (w* − w) ≥ 0`` for every vertex ``w`` of Q (``w*`` stays the support);
``|M|² ≥ L²`` for a rational ``L²`` (a quarter of its midpoint value; so ``M`` never
vanishes and ``|M| ≥ L``, a rational lower bound of ``√L²``); and
``D M · (x(u) − w*) + ε L D ≥ 0`` for every moving vertex (``D = 1 + u²|d|²``; the
turning plane's quartic, affine in the advance fraction, so taken at both of its
bounding polynomials).  Then ``min_P M·x ≥ max_Q M·q − ε|M|``, no square and no sign
condition needed.  An interval no axis proves is never passed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from apo_sym.errors import InvalidInputError
from apo_sym.exact import as_rational
from apo_sym.linalg import dot
from apo_sym.solids.penetration import penetration
from apo_sym.solids.polyhedra import ConvexPolyhedron, as_solid
from apo_sym.solids.polynomials import nonnegative_on
from apo_sym.solids.sweep import Screw, _exact_gap_holds, _Motion, _sqrt_bounds
from apo_sym.solids.turning import _add, _cross_const, _dot, _eval, _scale, _Setting

__all__ = [
    "DEPTH_PROOF_AXES",
    "MAX_DEPTH_PROOF_DEPTH",
    "MAX_DEPTH_PROOF_INTERVALS",
    "ScrewDepthProof",
    "screw_depth_within",
]

#: Axes (count) tried exactly on one sub-interval, the best by their slack at its midpoint.
DEPTH_PROOF_AXES = 4
#: Most times (count) a sub-interval of the screw is halved before the proof gives up.
MAX_DEPTH_PROOF_DEPTH = 12
#: Most sub-intervals (count, summed over pairs of pieces) one proof examines.
MAX_DEPTH_PROOF_INTERVALS = 4096
_START_STEP = math.pi / 8  # initial sub-intervals of at most this angle (radians)

Axis = tuple[int, int, int]


@dataclass(frozen=True)
class ScrewDepthProof:
    """The outcome of :func:`screw_depth_within`.

    Attributes
    ----------
    proved
        True: the depth is ``≤`` the allowance at every pose of the motion (exact).
    deepest
        The deepest penetration (scene units) at the exact poses measured (the start,
        the end and the midpoints of sub-intervals that had to be halved): a lower
        bound of the motion's worst.
    share
        Where that was (share of the screw's turn angle, 0 to 1).
    intervals
        Sub-intervals examined.
    """

    proved: bool
    deepest: float
    share: float
    intervals: int


def _axes(p: ConvexPolyhedron, q: ConvexPolyhedron) -> tuple[list[Axis], list[Axis]]:
    """World-fixed (faces of *q*, coordinate axes) and body-fixed (faces of *p*) axes."""
    unit = [(1, 0, 0), (0, 1, 0), (0, 0, 1)]
    world = [f.normal for f in q.faces] + unit + [(-a, -b, -c) for a, b, c in unit]
    body = [f.normal for f in p.faces] + [(-a, -b, -c) for a, b, c in (f.normal for f in p.faces)]
    return list(dict.fromkeys(world)), list(dict.fromkeys(body))


class _Pair:
    """One moving piece (at the screw's start) against one fixed piece."""

    def __init__(self, motion: _Motion, p: ConvexPolyhedron, q: ConvexPolyhedron,
                 eps: Fraction) -> None:  # fmt: skip
        self.motion, self.p, self.q, self.eps = motion, p, q, eps
        self.world, self.body = _axes(p, q)
        self.reach = {m: eps * _sqrt_bounds(Fraction(dot(m, m)))[0]
                      for m in (*self.world, *self.body)}  # fmt: skip

    def ranked(self, u: Fraction) -> list[tuple[float, str, Axis]]:
        """Candidate axes by their slack (scene units) at the exact pose at *u*, best first."""
        pose = self.motion.pose_at(u)
        moved, seen = self.p.transformed(pose), self.q.transformed(pose.inverse())
        out = []
        for side, axes, mover, still in (("world", self.world, moved, self.q),
                                         ("body", self.body, seen, self.p)):  # fmt: skip
            for m in axes:
                low, high = (min(dot(m, x) for x in mover.vertices),
                             max(dot(m, w) for w in still.vertices))  # fmt: skip
                gap = low - high
                slack = float(gap + self.reach[m]) / math.sqrt(dot(m, m))
                if slack >= 0:
                    out.append((slack, side, m))
        return sorted(out, key=lambda t: -t[0])

    def holds(self, side: str, m: Axis, ua: Fraction, ub: Fraction) -> bool:
        """Does the axis bound the depth by the allowance on all of ``[ua, ub]``?"""
        if side == "world":
            c = max(dot(m, w) for w in self.q.vertices) - self.reach[m]
            points, sign = self.p.vertices, 1
        else:
            c = max(dot(m, x) for x in self.p.vertices) - self.reach[m]
            points, sign = self.q.vertices, -1
        return all(_exact_gap_holds(self.motion, m, c, x, sign, ua, ub) for x in points)

    def edge_axes_hold(self, ua: Fraction, ub: Fraction) -> bool:
        """Does an axis through a fixed edge and turning with a moving edge bound the
        depth by the allowance on all of ``[ua, ub]`` (module text)?"""
        m = self.motion
        s = m.screw
        setting = _Setting(s.axis_point, s.axis_direction, s.advance, self.p, (ua, ub),
                           m.fraction_polynomials(ua, ub))  # fmt: skip
        mid = (ua + ub) / 2
        moved = [[float(c) for c in v] for v in self.p.transformed(m.pose_at(mid)).vertices]
        fixed = [[float(c) for c in w] for w in self.q.vertices]
        ranked = []
        fv = self.q.vertices
        for i, j in self.q.edges:
            f = tuple(fv[j][k] - fv[i][k] for k in range(3))
            for e in setting.edges:
                normal = _cross_const(f, e)
                at = [float(_eval(c, mid)) for c in normal]
                size = math.sqrt(sum(c * c for c in at))
                if size == 0:
                    continue
                for sign in (1, -1):
                    n = [sign * c / size for c in at]
                    tops = [sum(a * b for a, b in zip(n, w, strict=True)) for w in fixed]
                    low = min(sum(a * b for a, b in zip(n, x, strict=True)) for x in moved)
                    slack = low - max(tops) + float(self.eps)
                    if slack >= 0:
                        ranked.append((slack, sign, normal, tops.index(max(tops))))
        ranked.sort(key=lambda t: -t[0])
        return any(self._edge_axis_holds(setting, sign, normal, fv[k], mid)
                   for _, sign, normal, k in ranked[:DEPTH_PROOF_AXES])  # fmt: skip

    def _edge_axis_holds(self, setting: _Setting, sign: int, normal, top, mid) -> bool:
        """The exact test of one turning axis ``M(u)``: the fixed vertex *top* stays the
        support of Q along it, ``|M|`` stays above a rational ``L``, and every moving
        vertex has ``D M · (x(u) − top) + ε L D ≥ 0`` (``D = 1 + u²|d|²``)."""
        big = tuple(_scale(c, Fraction(sign)) for c in normal)
        span = setting.span
        if not all(nonnegative_on(g, *span) for g in setting.fixed_gaps(big, top, self.q.vertices)):
            return False
        square = _dot(big, big)
        floor = _eval(square, mid) / 4
        if floor <= 0 or not nonnegative_on(_add(square, (-floor,)), *span):
            return False
        lift = _scale(setting.denominator, self.eps * _sqrt_bounds(floor)[0])
        return all(nonnegative_on(_add(g, lift), *span) for g in setting.moving_gaps(big, top))

    def depth_at(self, u: Fraction) -> float:
        found = penetration(self.p.transformed(self.motion.pose_at(u)), self.q)
        return 0.0 if found is None else found.depth


def _turned(motion: _Motion, u: Fraction) -> float:
    """The share of the screw's turn (angle) done at the Cayley parameter *u*."""
    end = motion.screw.angle
    return 2 * math.atan(float(u) * math.sqrt(float(motion.dd))) / end if end else 0.0


def _allowance(value: Any) -> Fraction:
    eps = as_rational(value, "penetration allowance")
    if eps < 0:
        raise InvalidInputError(f"the penetration allowance must be non-negative, got {eps}")
    return eps


def screw_depth_within(moving: Any, obstacle: Any, screw: Screw, allowance: Any) -> ScrewDepthProof:
    """Prove that *moving* (at its current pose), moved by *screw*, penetrates *obstacle*
    by at most *allowance* (scene units) at every pose of the motion (module text).

    ``proved`` True is a proof; False means the depth at an exact pose exceeds the
    allowance (``deepest`` says by how much) or no proof was found within the bounds.

    >>> from apo_sym.solids.polyhedra import box
    >>> table = box((-5, -5, -1), (5, 5, 0))
    >>> sunk = box((0, 0, Fraction(-1, 100)), (1, 1, 1))           # 0.01 into the table
    >>> spin = Screw((Fraction(1, 2), Fraction(1, 2), 0), (0, 0, 1), Fraction(1, 2))
    >>> screw_depth_within(sunk, table, spin, Fraction(1, 50)).proved
    True
    >>> tip = Screw((1, 0, 0), (0, 1, 0), Fraction(-1, 4))           # tipped into the table
    >>> r = screw_depth_within(sunk, table, tip, Fraction(1, 50))
    >>> r.proved, r.deepest > 0.02
    (False, True)
    """
    if not isinstance(screw, Screw):
        raise InvalidInputError(f"screw must be a Screw, got {type(screw).__name__}")
    solid, fixed = as_solid(moving, "moving"), as_solid(obstacle, "obstacle")
    eps = _allowance(allowance)
    motion = _Motion.of(screw)
    u_end = motion.screw.half_turn
    pairs = [_Pair(motion, p, q, eps) for p in solid.pieces for q in fixed.pieces]
    deepest, where = 0.0, 0.0
    for pair in pairs:  # the ends first: a deep end refutes before any proof is tried
        for u in (Fraction(0), u_end):
            d = pair.depth_at(u)
            if d > deepest:
                deepest, where = d, _turned(motion, u)
    if deepest > eps or u_end == 0:
        return ScrewDepthProof(deepest <= eps, deepest, where, 0)
    n = max(1, math.ceil(motion.screw.angle / _START_STEP))
    stack = [(pair, u_end * k / n, u_end * (k + 1) / n, 0) for pair in pairs for k in range(n)]
    count = 0
    while stack:
        pair, ua, ub, level = stack.pop()
        count += 1
        mid = (ua + ub) / 2
        ranked = pair.ranked(mid)[:DEPTH_PROOF_AXES]
        if any(pair.holds(side, m, ua, ub) for _, side, m in ranked):
            continue
        if pair.edge_axes_hold(ua, ub):
            continue
        d = pair.depth_at(mid)  # not proved here: is it refuted?
        if d > deepest:
            deepest, where = d, _turned(motion, mid)
        if d > eps:
            return ScrewDepthProof(False, deepest, where, count)
        if level >= MAX_DEPTH_PROOF_DEPTH or count >= MAX_DEPTH_PROOF_INTERVALS:
            return ScrewDepthProof(False, deepest, where, count)
        stack += [(pair, ua, mid, level + 1), (pair, mid, ub, level + 1)]
    return ScrewDepthProof(True, deepest, where, count)
