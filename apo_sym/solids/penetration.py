"""Exact penetration tests and depths for convex pieces (the separating-axis test).

Two convex polyhedra ``P`` and ``Q`` have disjoint interiors iff some plane separates
them, and then one parallel to a face of ``P``, a face of ``Q``, or an edge of each
does: the facets of the Minkowski difference ``Q − P`` have exactly those normals.
So, over the candidate axes ``m`` (face normals and non-zero edge-pair cross
products, integers), the pieces **penetrate** iff every axis shows a positive overlap
``min(max_Q m·q − min_P m·p, max_P m·p − min_Q m·q) > 0`` — touching (overlap 0) is
not penetration.

The **penetration depth** (the shortest translation of ``P`` that separates the
pieces) is the distance from the origin to the boundary of ``Q − P``, attained at a
facet normal, hence ``min over m of overlap(m) / |m|``.  Its square is rational, and
:func:`penetration` returns it exactly (:attr:`Penetration.depth_squared`) with the
axis to move along.  For solids (unions of pieces) the reported depth is the largest
over pairs of pieces — a lower bound of the translation separating the unions.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from apo_sym.linalg import cross3, primitive_int
from apo_sym.solids.polyhedra import ConvexPolyhedron, Solid, as_solid, common_integer_vertices

__all__ = ["Penetration", "candidate_axes", "penetrates", "penetration", "penetration_depth"]


@dataclass(frozen=True)
class Penetration:
    """How deep a moving piece penetrates a fixed one.

    Attributes
    ----------
    depth_squared
        The exact square of the penetration depth (scene units²).
    direction
        The integer axis ``m``: translating the moving body by ``depth · m / |m|``
        separates the two pieces (they then touch).
    moving_piece, fixed_piece
        Indices of the pieces in their solids.
    """

    depth_squared: Fraction
    direction: tuple[int, int, int]
    moving_piece: int
    fixed_piece: int

    @property
    def depth(self) -> float:
        """The depth (scene units), rounded to a float."""
        return math.sqrt(self.depth_squared)


def candidate_axes(p: ConvexPolyhedron, q: ConvexPolyhedron) -> Iterator[tuple[int, int, int]]:
    """The separating-axis candidates of two pieces: face normals of both, then the
    primitive cross products of their edge pairs (zero ones skipped; repeats possible).

    >>> from apo_sym.solids.polyhedra import box
    >>> len(set(candidate_axes(box((0, 0, 0), (1, 1, 1)), box((2, 0, 0), (3, 1, 1)))))
    6
    """
    for f in (*p.faces, *q.faces):
        yield f.normal
    for k in range(len(p.edges)):
        e = p.edge_vector(k)
        for j in range(len(q.edges)):
            c = cross3(e, q.edge_vector(j))
            if any(c):
                m = primitive_int([int(x * _den(c)) for x in c])
                yield (m[0], m[1], m[2])


def _den(v: Iterable[Any]) -> int:
    return math.lcm(*(Fraction(x).denominator for x in v))


def _pair(p: ConvexPolyhedron, q: ConvexPolyhedron, depth: bool) -> tuple[Fraction, tuple] | None:
    """None if the interiors are disjoint; else ``(depth², axis)`` (``(0, axis)`` when
    *depth* is False: only the test is wanted)."""
    (vp, vq), den = common_integer_vertices(p, q)
    best: tuple[Fraction, tuple] | None = None
    seen: set[tuple[int, int, int]] = set()
    for m in candidate_axes(p, q):
        if m in seen:
            continue
        seen.add(m)
        sp = [m[0] * v[0] + m[1] * v[1] + m[2] * v[2] for v in vp]
        sq = [m[0] * w[0] + m[1] * w[1] + m[2] * w[2] for w in vq]
        up = max(sq) - min(sp)  # move p along +m by this (scaled) amount to separate
        down = max(sp) - min(sq)  # or along −m
        if up <= 0 or down <= 0:
            return None
        if depth:
            n2 = m[0] * m[0] + m[1] * m[1] + m[2] * m[2]
            for amount, axis in ((up, m), (down, (-m[0], -m[1], -m[2]))):
                d2 = Fraction(amount * amount, n2 * den * den)
                if best is None or d2 < best[0]:
                    best = (d2, axis)
    return best if depth else (Fraction(0), (0, 0, 0))


def _pieces(a: Any, b: Any) -> tuple[Solid, Solid]:
    return as_solid(a, "moving"), as_solid(b, "fixed")


def _boxes_overlap(p: ConvexPolyhedron, q: ConvexPolyhedron) -> bool:
    """Do the closed bounding boxes overlap with positive volume (else no penetration)?"""
    for i in range(3):
        if min(v[i] for v in p.vertices) >= max(w[i] for w in q.vertices):
            return False
        if min(w[i] for w in q.vertices) >= max(v[i] for v in p.vertices):
            return False
    return True


def penetrates(a: Any, b: Any) -> bool:
    """True when the interiors of *a* and *b* (solids or convex pieces) intersect (exact).

    >>> from apo_sym.solids.polyhedra import box
    >>> table = box((-5, -5, -1), (5, 5, 0))
    >>> penetrates(box((0, 0, 0), (1, 1, 1)), table)            # resting: touching only
    False
    >>> penetrates(box((0, 0, Fraction(-1, 10**9)), (1, 1, 1)), table)
    True
    """
    sa, sb = _pieces(a, b)
    return any(_boxes_overlap(p, q) and _pair(p, q, False) is not None
               for p in sa.pieces for q in sb.pieces)  # fmt: skip


def penetration(a: Any, b: Any) -> Penetration | None:
    """The deepest penetration of a piece of *a* into a piece of *b*, or None (exact).

    >>> from apo_sym.solids.polyhedra import box
    >>> sunk = penetration(box((0, 0, Fraction(-1, 4)), (1, 1, 1)), box((-5, -5, -1), (5, 5, 0)))
    >>> sunk.depth_squared, sunk.direction
    (Fraction(1, 16), (0, 0, 1))
    """
    sa, sb = _pieces(a, b)
    worst: Penetration | None = None
    for i, p in enumerate(sa.pieces):
        for j, q in enumerate(sb.pieces):
            if not _boxes_overlap(p, q):
                continue
            found = _pair(p, q, True)
            if found is not None and (worst is None or found[0] > worst.depth_squared):
                worst = Penetration(found[0], found[1], i, j)
    return worst


def penetration_depth(a: Any, b: Any) -> float:
    """The depth of :func:`penetration` as a float (0.0 when the interiors are disjoint)."""
    found = penetration(a, b)
    return 0.0 if found is None else found.depth
