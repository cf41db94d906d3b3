"""Exact convex decomposition of a closed triangle mesh, by a partition of its face planes.

:func:`convex_decomposition` splits the solid bounded by a closed, consistently
oriented, non-self-intersecting triangle mesh (checked by
:func:`~apo_sym.apo3d.mesh_pieces`) into convex pieces whose union is *exactly* that
solid, so contact detection on the pieces stays exact.  (The decompositions of
V-HACD and CoACD are approximate: their pieces do not union to the mesh.)

The method is a binary space partition by the mesh's face planes, in rational
arithmetic throughout:

1. Start from one convex cell, the exact convex hull of the mesh's vertices (it
   holds the solid; the bounding box would do, with more cells).
2. Split a cell by the plane of a triangle only when that triangle meets the cell's
   *interior*: the plane cuts the cell (vertices strictly on both sides) and the
   triangle clipped to the cell keeps a positive area.  Planes of triangles at
   **reflex edges** (where the surface turns inwards) are tried first: they are the
   cuts a decomposition needs, and the others are often never needed at all.
3. A cell that no triangle meets is wholly inside or wholly outside the solid: its
   interior is connected and misses the surface.  Which, is decided by the exact
   **winding number** of the mesh about the cell's centroid — signed crossings of a
   ray, over directions ``(1, k, k²)`` until one misses every edge and vertex (a
   plane holds at most two points of that curve, so few are tried).  Winding 1 is
   inside, 0 outside; anything else (nested shells oriented the same way, an
   inward shell) is refused.
4. Adjacent inside cells are merged greedily while their union is convex: two convex
   cells sharing a facet plane (with opposite normals) whose hull has exactly the
   volume of the two (so it adds nothing).

The work is bounded by :data:`MESH_PIECE_LIMIT` cells (refused beyond it); convex
meshes never get here (:func:`~apo_sym.apo3d.mesh_pieces` returns their hull).

Examples
--------
An L-shaped prism (the L has its inner corner at ``(1, 1)``), two convex pieces:

>>> L = [(0, 0), (3, 0), (3, 1), (1, 1), (1, 3), (0, 3)]
>>> v = [(x, y, z) for x, y in L for z in (0, 1)]
>>> tris = []
>>> for i in range(6):
...     a, b = 2 * i, 2 * ((i + 1) % 6)
...     tris += [(a, b, b + 1), (a, b + 1, a + 1)]
>>> tris += [(0, 6, 2), (0, 8, 6), (0, 10, 8), (2, 6, 4)]           # the bottom
>>> tris += [(1, 3, 7), (1, 7, 9), (1, 9, 11), (3, 5, 7)]           # the top
>>> pieces = convex_decomposition(v, tris)
>>> sorted(volume6(p) / 6 for p in pieces)
[Fraction(2, 1), Fraction(3, 1)]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from apo_sym.errors import InvalidGeometryError, VerificationError
from apo_sym.linalg import cross3, dot, integer_row, primitive_int
from apo_sym.solids import ConvexPolyhedron

__all__ = ["MESH_PIECE_LIMIT", "convex_decomposition", "volume6"]

#: Most convex cells the partition of a non-convex mesh may make (inside and outside
#: ones, before merging): more is refused, as exact contact detection on that many
#: pieces would be slow (a CAD part needs a handful).
MESH_PIECE_LIMIT = 64

Vec = tuple[Any, Any, Any]
Plane = tuple[tuple[int, ...], Any]  # (n, d): the plane n · x = d, d an int or a Fraction


def _sub(a: Sequence[Any], b: Sequence[Any]) -> Vec:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _lerp(p: Sequence[Any], q: Sequence[Any], t: Fraction) -> Vec:
    return (p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t, p[2] + (q[2] - p[2]) * t)


def volume6(poly: ConvexPolyhedron) -> Fraction:
    """Six times the exact volume of a convex polyhedron (divergence theorem on its faces).

    >>> from apo_sym.solids import box
    >>> volume6(box((0, 0, 0), (1, 2, 3)))
    Fraction(36, 1)
    """
    total = Fraction(0)
    for f in poly.faces:
        a = poly.vertices[f.vertices[0]]
        for k in range(1, len(f.vertices) - 1):
            b, c = poly.vertices[f.vertices[k]], poly.vertices[f.vertices[k + 1]]
            total += dot(a, cross3(b, c))
    return total


def _plane(tri: Sequence[Vec]) -> Plane:
    """The triangle's plane ``n · x = d``, *n* the primitive integer outward normal."""
    n = primitive_int(integer_row(cross3(_sub(tri[1], tri[0]), _sub(tri[2], tri[0]))))
    return n, dot(n, tri[0])  # an int for integer vertices: the cells' tests stay on ints


def _reflex_planes(tris: list[tuple[Vec, Vec, Vec]], planes: list[Plane]) -> set[Plane]:
    """Planes of triangles at a reflex edge: a neighbour across it lies above the plane."""
    by_edge: dict[frozenset, list[int]] = {}
    for t, tri in enumerate(tris):
        for k in range(3):
            by_edge.setdefault(frozenset((tri[k], tri[k - 1])), []).append(t)
    out = set()
    for edge, ts in by_edge.items():
        for t in ts:
            n, d = planes[t]
            if any(dot(n, p) > d for u in ts for p in tris[u] if p not in edge):
                out.add(planes[t])
    return out


def _clip(poly: list[Vec], n: Sequence[int], d: Any) -> list[Vec]:
    """The convex polygon *poly* clipped to the half-space ``n · x ≤ d`` (exact)."""
    out = []
    s = [dot(n, p) - d for p in poly]
    for k, p in enumerate(poly):
        j = (k + 1) % len(poly)
        if s[k] <= 0:
            out.append(p)
        if s[k] * s[j] < 0:
            out.append(_lerp(p, poly[j], Fraction(s[k]) / (s[k] - s[j])))
    return out


def _int(x: Fraction) -> Fraction | int:
    return x.numerator if x.denominator == 1 else x


class _Scaled:
    """A cell on integers: its vertices and facet offsets times their common denominator
    (signs of ``n · x − d`` unchanged), and its bounding box, for the many plane tests."""

    __slots__ = ("faces", "hi", "lo", "q", "vertices")

    def __init__(self, cell: ConvexPolyhedron) -> None:
        self.q = math.lcm(*(c.denominator for v in cell.vertices for c in v))
        self.vertices = [tuple(int(c * self.q) for c in v) for v in cell.vertices]
        self.faces = [(f.normal, _int(f.offset * self.q)) for f in cell.faces]
        self.lo = [min(v[k] for v in self.vertices) for k in range(3)]
        self.hi = [max(v[k] for v in self.vertices) for k in range(3)]

    def cuts(self, plane: Plane) -> bool:
        """Whether *plane* has vertices of the cell strictly on both sides."""
        n, d = plane
        s = [dot(n, v) for v in self.vertices]
        return min(s) < d * self.q < max(s)

    def meets_interior(self, tri: tuple[Vec, Vec, Vec]) -> bool:
        """Whether a triangle whose plane cuts the cell meets its interior: clipped to
        the cell, it keeps a positive area (the plane's trace on the boundary has none)."""
        poly = [tuple(c * self.q for c in v) for v in tri]
        for k in range(3):
            if max(p[k] for p in poly) <= self.lo[k] or min(p[k] for p in poly) >= self.hi[k]:
                return False
        for n, d in self.faces:
            poly = _clip(poly, n, d)
            if len(poly) < 3:
                return False
        e = _sub(poly[1], poly[0])
        return any(cross3(e, _sub(p, poly[0])) != (0, 0, 0) for p in poly[2:])


def _split(cell: ConvexPolyhedron, plane: Plane) -> tuple[ConvexPolyhedron, ConvexPolyhedron]:
    """The two halves of *cell* on either side of a *plane* that cuts it."""
    n, d = plane
    s = [dot(n, v) - d for v in cell.vertices]
    cut = [_lerp(cell.vertices[i], cell.vertices[j], Fraction(s[i]) / (s[i] - s[j]))
           for i, j in cell.edges if s[i] * s[j] < 0]  # fmt: skip
    below = [v for v, x in zip(cell.vertices, s, strict=True) if x <= 0]
    above = [v for v, x in zip(cell.vertices, s, strict=True) if x >= 0]
    return ConvexPolyhedron(below + cut), ConvexPolyhedron(above + cut)


def _crossings(tris: Sequence[Sequence[Sequence[Any]]], p: Sequence[Any], r: Vec) -> int | None:
    """Signed crossings of the ray ``p + t r`` (t > 0) with the triangles (+1 leaving
    through an outward face), or None where the line meets an edge or a vertex."""
    w = 0
    for a, b, c in tris:
        pa, pb, pc = _sub(a, p), _sub(b, p), _sub(c, p)
        s = [dot(r, cross3(pa, pb)), dot(r, cross3(pb, pc)), dot(r, cross3(pc, pa))]
        if min(s) < 0 < max(s):
            continue  # the line misses the closed triangle
        if 0 in s:
            return None  # through an edge or a vertex, or in the triangle's plane
        n = cross3(_sub(b, a), _sub(c, a))
        nr, np_ = dot(n, r), dot(n, pa)
        if np_ == 0:
            return None  # p on the surface (never for a cell's centroid)
        if (np_ > 0) == (nr > 0):
            w += 1 if nr > 0 else -1
    return w


def _winding(tris: list[tuple[Vec, Vec, Vec]], p: Vec) -> int:
    """The exact winding number of the closed oriented mesh about *p* (off the surface)."""
    # on integers: everything times the common denominator q of p and the vertices
    q = math.lcm(*(Fraction(c).denominator for c in (*p, *(c for t in tris for v in t for c in v))))
    point = tuple(int(c * q) for c in p)
    scaled = [tuple(tuple(int(c * q) for c in v) for v in t) for t in tris]
    for k in range(1, 8 * len(tris) + 8):  # an edge, vertex or plane spoils at most two k
        w = _crossings(scaled, point, (1, k, k * k))
        if w is not None:
            return w
    raise VerificationError("no ray from a cell's centroid misses the mesh's edges")


def _leaves(tris: list[tuple[Vec, Vec, Vec]], hull: ConvexPolyhedron) -> list[ConvexPolyhedron]:
    """The cells of the partition of *hull* by the face planes (module text, step 2)."""
    planes = [_plane(t) for t in tris]
    groups: dict[Plane, list[int]] = {}
    for t, pl in enumerate(planes):
        groups.setdefault(pl, []).append(t)
    reflex = _reflex_planes(tris, planes)
    start = sorted(groups, key=lambda pl: pl not in reflex)  # reflex planes first
    stack, leaves, cells = [(hull, start)], [], 1
    while stack:
        cell, candidates = stack.pop()
        scaled = _Scaled(cell)
        live = [pl for pl in candidates if scaled.cuts(pl)
                and any(scaled.meets_interior(tris[t]) for t in groups[pl])]  # fmt: skip
        if not live:
            leaves.append(cell)
            continue
        cells += 1
        if cells > MESH_PIECE_LIMIT:
            raise InvalidGeometryError(
                f"the mesh needs more than MESH_PIECE_LIMIT = {MESH_PIECE_LIMIT} convex "
                "cells: simplify it, or give it as a union of convex pieces"
            )
        stack += [(half, live[1:]) for half in _split(cell, live[0])]
    return leaves


def _keys(p: ConvexPolyhedron) -> set[Plane]:
    return {(f.normal, f.offset) for f in p.faces}


def _union_is_convex(a: ConvexPolyhedron, b: ConvexPolyhedron, shared: Plane) -> bool:
    """Whether two convex cells on either side of their common facet plane *shared*
    (a's) have a convex union: exactly when each lies within every other facet
    half-space of the other (then the union is the intersection of those half-spaces;
    and a convex union meets each side of the plane in one cell)."""
    return all(
        dot(f.normal, v) <= f.offset
        for p, q in ((a, b), (b, a))
        for f in p.faces
        if (f.normal, f.offset) not in (shared, _flip(shared))
        for v in q.vertices
    )


def _flip(plane: Plane) -> Plane:
    n, d = plane
    return tuple(-x for x in n), -d


def _merge(cells: list[ConvexPolyhedron]) -> list[ConvexPolyhedron]:
    """Greedily merge cells sharing a facet plane while their union is convex (step 4)."""
    pieces = [(c, _keys(c)) for c in cells]
    changed = True
    while changed:
        changed = False
        i = 0
        while i < len(pieces):
            a, ka = pieces[i]
            flipped = {_flip(k) for k in ka}
            for j in range(i + 1, len(pieces)):
                b, kb = pieces[j]
                shared = flipped & kb
                if shared and _union_is_convex(a, b, _flip(next(iter(shared)))):
                    hull = ConvexPolyhedron(a.vertices + b.vertices)
                    if volume6(hull) != volume6(a) + volume6(b):  # an exact cross-check
                        raise VerificationError("a merged cell's hull is larger than the two")
                    pieces[i] = (hull, _keys(hull))
                    del pieces[j]
                    changed = True
                    break
            else:
                i += 1
    return [p for p, _ in pieces]


def convex_decomposition(
    vertices: Sequence[Vec], triangles: Sequence[Sequence[int]]
) -> tuple[ConvexPolyhedron, ...]:
    """Convex pieces, with disjoint interiors, whose union is the mesh's solid (exact).

    Parameters
    ----------
    vertices
        Exact (int or Fraction) points.
    triangles
        Vertex indices of a closed, consistently outward oriented mesh without
        self-intersections or degenerate triangles (as :func:`mesh_pieces` checks).

    Raises
    ------
    InvalidGeometryError
        More than :data:`MESH_PIECE_LIMIT` cells, or a region the mesh winds about
        other than once or not at all (shells nested the same way, or inward).

    Examples
    --------
    A convex mesh (a tetrahedron) is one piece, its hull:

    >>> v = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    >>> (piece,) = convex_decomposition(v, [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)])
    >>> volume6(piece)
    Fraction(1, 1)
    """
    tris = [(vertices[a], vertices[b], vertices[c]) for a, b, c in triangles]
    inside = []
    for cell in _leaves(tris, ConvexPolyhedron(vertices)):
        k = len(cell.vertices)
        centre = tuple(sum((v[i] for v in cell.vertices), Fraction(0)) / k for i in range(3))
        w = _winding(tris, (centre[0], centre[1], centre[2]))
        if w not in (0, 1):
            raise InvalidGeometryError(
                f"the mesh winds {w} times about a region (a cell of the partition): each "
                "shell must face outwards from the solid (an inner void's shell inwards)"
            )
        if w == 1:
            inside.append(cell)
    return tuple(_merge(inside))
