"""Exact convex polyhedra and solids (unions of convex pieces).

A :class:`ConvexPolyhedron` is the convex hull of finitely many exact points of R³,
computed exactly (cddlib's GMP double description) and stored as its

* **vertices** — the extreme points, sorted;
* **faces** — :class:`Face` ``(normal, offset, vertices)``: a primitive integer
  outward normal ``n`` and the rational offset ``d`` of the face plane
  ``n · x = d`` (the polyhedron is ``{x : n · x ≤ d}`` over all faces), with the
  face's vertex indices counter-clockwise seen from outside;
* **edges** — pairs ``(i, j)``, ``i < j``, of vertex indices.

Points that span less than R³ (flat or degenerate input) are refused with
:class:`~apo_sym.errors.DegenerateInputError`.  A :class:`Solid` is a named union of
convex pieces: a non-convex part is the union of a convex decomposition (pieces may
share faces).  :meth:`Solid.transformed` moves it by a
:class:`~apo_sym.solids.poses.SpatialPose`, exactly.

Examples
--------
>>> cube = box((0, 0, 0), (1, 1, 1))
>>> len(cube.vertices), len(cube.edges), len(cube.faces)
(8, 12, 6)
>>> cube.faces[0].normal, cube.faces[0].offset
((-1, 0, 0), Fraction(0, 1))
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import cdd
import cdd.gmp

from apo_sym.errors import DegenerateInputError, InvalidGeometryError, InvalidInputError
from apo_sym.exact import as_rational
from apo_sym.linalg import cross2, dot, integer_row, primitive_int, rank
from apo_sym.solids.poses import SpatialPose, Vector3

__all__ = [
    "MAX_HULL_POINTS",
    "ConvexPolyhedron",
    "Face",
    "Solid",
    "as_solid",
    "box",
    "common_integer_vertices",
    "convex_hull",
    "prism",
]

#: Most points a hull is computed from (more is refused, not left to run for minutes).
MAX_HULL_POINTS = 10_000


@dataclass(frozen=True)
class Face:
    """A face: the plane ``normal · x = offset`` (outward primitive integer normal) and
    the indices of its vertices, counter-clockwise seen from outside."""

    normal: tuple[int, int, int]
    offset: Fraction
    vertices: tuple[int, ...]


def _point(value: Any, what: str) -> Vector3:
    try:
        items = tuple(itertools.islice(value, 4))
    except TypeError:
        raise InvalidInputError(f"{what} must be three numbers, got {value!r}"[:200]) from None
    if len(items) != 3:
        raise InvalidInputError(f"{what} must have 3 coordinates, got {len(items)}")
    x, y, z = (as_rational(v, what) for v in items)
    return (x, y, z)


def _sub(a: Sequence[Fraction], b: Sequence[Fraction]) -> Vector3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _facets(points: Sequence[Vector3]) -> list[tuple[tuple[int, int, int], Fraction]]:
    """Outward primitive normals and offsets of the facets of ``conv(points)``."""
    mat = cdd.gmp.matrix_from_array([[1, *p] for p in points], rep_type=cdd.RepType.GENERATOR)
    # cddlib's random row order: its default order is quadratic-slow on points in convex
    # position (200 points on the moment curve: 4.5 s against 0.3 s); the hull is the same
    poly = cdd.gmp.polyhedron_from_matrix(mat, row_order=cdd.RowOrderType.RANDOM_ROW)
    ineq = cdd.gmp.copy_inequalities(poly)
    out = []
    for b, *a in ineq.array:  # b + a·x ≥ 0, i.e. (−a)·x ≤ b
        n = primitive_int(integer_row([-Fraction(x) for x in a]))
        k = next(i for i in range(3) if n[i])
        out.append(((n[0], n[1], n[2]), Fraction(b) * n[k] / -Fraction(a[k])))
    return out


def _incidence(
    points: Sequence[Vector3], planes: Sequence[tuple[tuple[int, int, int], Fraction]]
) -> list[list[int]]:
    """For each plane ``n · x = d``, the indices of the points on it (exact, on integers)."""
    den = math.lcm(*(Fraction(c).denominator for p in points for c in p))
    ints = [tuple(int(Fraction(c) * den) for c in p) for p in points]
    out = []
    for n, d in planes:
        dl = d * den  # an integer whenever a point lies on the plane
        out.append([i for i, p in enumerate(ints) if n[0] * p[0] + n[1] * p[1] + n[2] * p[2] == dl])
    return out


def _ccw(points: Sequence[Vector3], normal: Sequence[int]) -> list[int]:
    """Indices of coplanar *points* sorted counter-clockwise about *normal*."""
    k = max(range(3), key=lambda i: abs(normal[i]))
    keep = [i for i in range(3) if i != k]
    # (x, y), (x, z), (y, z) are oriented as +z, −y, +x: flip where that opposes the normal
    flip = (normal[k] < 0) != (k == 1)
    flat = [(p[keep[0]], p[keep[1]]) for p in points]
    cx = sum(p[0] for p in flat) / len(flat)
    cy = sum(p[1] for p in flat) / len(flat)
    rel = [(x - cx, y - cy) for x, y in flat]

    def half(v: tuple[Any, Any]) -> int:
        return 0 if (v[1] > 0 or (v[1] == 0 and v[0] > 0)) else 1

    def cmp(i: int, j: int) -> int:
        a, b = rel[i], rel[j]
        if half(a) != half(b):
            return half(a) - half(b)
        c = cross2(a, b)
        return -1 if c > 0 else 1 if c < 0 else 0

    order = sorted(range(len(points)), key=functools.cmp_to_key(cmp))
    return order[::-1] if flip else order


class ConvexPolyhedron:
    """The convex hull of exact points of R³ (see the module docstring for the fields).

    Raises
    ------
    DegenerateInputError
        Fewer than four points, or points on one plane.
    InvalidInputError
        A non-number or a float coordinate (convert floats at the edge), or more than
        :data:`MAX_HULL_POINTS` points.

    Examples
    --------
    >>> t = ConvexPolyhedron([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (0, 0, 0)])
    >>> len(t.vertices), len(t.faces), t.contains((0, 0, 0)), t.contains((1, 1, 1))
    (4, 4, True, False)
    >>> ConvexPolyhedron([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    apo_sym.errors.DegenerateInputError: the points lie on one plane: ...
    """

    __slots__ = ("edges", "faces", "vertices")

    vertices: tuple[Vector3, ...]
    faces: tuple[Face, ...]
    edges: tuple[tuple[int, int], ...]

    def __init__(self, points: Iterable[Any]) -> None:
        try:
            raw = list(itertools.islice(points, MAX_HULL_POINTS + 1))
        except TypeError:
            raise InvalidInputError("a polyhedron takes a sequence of 3-D points") from None
        if len(raw) > MAX_HULL_POINTS:
            raise InvalidInputError(f"more than MAX_HULL_POINTS = {MAX_HULL_POINTS} points")
        pts = sorted({_point(p, "polyhedron vertex") for p in raw})
        if len(pts) < 4:
            raise DegenerateInputError(
                f"a polyhedron needs 4 points not on a plane, got {len(pts)}"
            )
        if rank([_sub(p, pts[0]) for p in pts[1:]]) < 3:
            raise DegenerateInputError(
                "the points lie on one plane: a polyhedron needs 4 points not on a plane"
            )
        planes = _facets(pts)
        on = _incidence(pts, planes)
        at: list[list[int]] = [[] for _ in pts]
        for f, ids in enumerate(on):
            for i in ids:
                at[i].append(f)
        # a vertex is a point on three facets with independent normals
        verts = [i for i in range(len(pts)) if rank([planes[f][0] for f in at[i]]) == 3]
        index = {old: new for new, old in enumerate(verts)}
        vertices = tuple(pts[i] for i in verts)
        faces = []
        for (n, d), ids in zip(planes, on, strict=True):
            vs = [index[i] for i in ids if i in index]
            order = _ccw([vertices[i] for i in vs], n)
            faces.append(Face(n, d, tuple(vs[i] for i in order)))
        self._set(vertices, tuple(sorted(faces, key=lambda f: (f.normal, f.offset))))

    def _set(self, vertices: tuple[Vector3, ...], faces: tuple[Face, ...]) -> None:
        edges = set()
        for f in faces:
            for a, b in zip(f.vertices, f.vertices[1:] + f.vertices[:1], strict=True):
                edges.add((min(a, b), max(a, b)))
        object.__setattr__(self, "vertices", vertices)
        object.__setattr__(self, "faces", faces)
        object.__setattr__(self, "edges", tuple(sorted(edges)))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("a ConvexPolyhedron is immutable")

    def __repr__(self) -> str:
        return f"ConvexPolyhedron({len(self.vertices)} vertices, {len(self.faces)} faces)"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, ConvexPolyhedron) and set(self.vertices) == set(other.vertices)

    def __hash__(self) -> int:
        return hash(frozenset(self.vertices))

    def contains(self, point: Sequence[Any]) -> bool:
        """True when *point* lies in the closed polyhedron (exact)."""
        p = _point(point, "point")
        return all(dot(f.normal, p) <= f.offset for f in self.faces)

    def edge_vector(self, k: int) -> Vector3:
        """The direction ``vertices[j] − vertices[i]`` of edge ``k = (i, j)``."""
        i, j = self.edges[k]
        return _sub(self.vertices[j], self.vertices[i])

    def transformed(self, pose: SpatialPose) -> ConvexPolyhedron:
        """The polyhedron moved by *pose* (exact; vertex, face and edge indices kept)."""
        if not isinstance(pose, SpatialPose):
            raise InvalidInputError(f"transformed takes a SpatialPose, got {type(pose).__name__}")
        verts = tuple(pose.apply(v) for v in self.vertices)
        faces = []
        for f in self.faces:
            n = primitive_int(integer_row(pose.apply_vector(f.normal)))
            faces.append(Face((n[0], n[1], n[2]), dot(n, verts[f.vertices[0]]), f.vertices))
        out = object.__new__(ConvexPolyhedron)
        object.__setattr__(out, "vertices", verts)
        object.__setattr__(out, "faces", tuple(faces))
        object.__setattr__(out, "edges", self.edges)
        return out


@dataclass(frozen=True)
class Solid:
    """A named union of convex pieces (a non-convex part is a union of convex ones).

    >>> s = Solid("peg", (box((0, 0, 0), (1, 1, 3)),))
    >>> s.transformed(SpatialPose(translation=(0, 0, 1))).pieces[0].vertices[0]
    (Fraction(0, 1), Fraction(0, 1), Fraction(1, 1))
    """

    name: str
    pieces: tuple[ConvexPolyhedron, ...]

    def __post_init__(self) -> None:
        if isinstance(self.pieces, ConvexPolyhedron):
            object.__setattr__(self, "pieces", (self.pieces,))
        pieces = tuple(self.pieces)
        if not pieces or not all(isinstance(p, ConvexPolyhedron) for p in pieces):
            raise InvalidGeometryError(
                f"solid {self.name!r} needs one or more ConvexPolyhedron pieces"
            )
        object.__setattr__(self, "pieces", pieces)

    def transformed(self, pose: SpatialPose) -> Solid:
        """The solid moved by *pose* (exact)."""
        return Solid(self.name, tuple(p.transformed(pose) for p in self.pieces))


def as_solid(value: Any, name: str = "solid") -> Solid:
    """A :class:`Solid` from a solid or a single convex polyhedron."""
    if isinstance(value, Solid):
        return value
    if isinstance(value, ConvexPolyhedron):
        return Solid(name, (value,))
    raise InvalidInputError(f"expected a Solid or a ConvexPolyhedron, got {type(value).__name__}")


def convex_hull(points: Iterable[Any]) -> ConvexPolyhedron:
    """The exact convex hull of *points* (the same as ``ConvexPolyhedron(points)``).

    >>> len(convex_hull([(0, 0, 0), (2, 0, 0), (0, 2, 0), (0, 0, 2), (1, 0, 0)]).vertices)
    4
    """
    return ConvexPolyhedron(points)


def box(lower: Sequence[Any], upper: Sequence[Any]) -> ConvexPolyhedron:
    """The axis-aligned box with opposite corners *lower* and *upper* (exact).

    >>> box((0, 0, 0), (2, 1, 1)).contains((2, 1, 1))
    True
    """
    lo, hi = _point(lower, "box corner"), _point(upper, "box corner")
    if not all(a < b for a, b in zip(lo, hi, strict=True)):
        raise DegenerateInputError(f"box needs lower < upper in every coordinate, got {lo}, {hi}")
    return ConvexPolyhedron(itertools.product(*zip(lo, hi, strict=True)))


def _ear_triangles(poly: list[tuple[Fraction, Fraction]]) -> list[list[tuple[Fraction, Fraction]]]:
    """Triangles of a simple counter-clockwise polygon (ear clipping, exact)."""
    pts = list(poly)
    out = []
    while len(pts) > 3:
        for i in range(len(pts)):
            a, b, c = pts[i - 1], pts[i], pts[(i + 1) % len(pts)]
            ab, bc = (b[0] - a[0], b[1] - a[1]), (c[0] - b[0], c[1] - b[1])
            if cross2(ab, bc) <= 0:
                continue  # reflex (or straight) corner: not an ear
            if any(_in_triangle(p, a, b, c) for p in pts if p not in (a, b, c)):
                continue
            out.append([a, b, c])
            del pts[i]
            break
        else:
            raise InvalidGeometryError("prism outline is not a simple polygon")
    out.append(pts)
    return out


def _in_triangle(p, a, b, c) -> bool:
    def side(u, v):
        return cross2((v[0] - u[0], v[1] - u[1]), (p[0] - u[0], p[1] - u[1]))

    return side(a, b) >= 0 and side(b, c) >= 0 and side(c, a) >= 0


def _is_convex(poly: list[tuple[Fraction, Fraction]]) -> bool:
    n = len(poly)
    return all(
        cross2(
            (poly[i][0] - poly[i - 1][0], poly[i][1] - poly[i - 1][1]),
            (poly[(i + 1) % n][0] - poly[i][0], poly[(i + 1) % n][1] - poly[i][1]),
        )
        > 0
        for i in range(n)
    )


def prism(polygon: Sequence[Sequence[Any]], height: Any, name: str = "prism") -> Solid:
    """The right prism over a simple polygon of the plane ``z = 0``, from ``z = 0`` to
    ``z = height``: one piece if the polygon is convex, else one per ear-clipping
    triangle (a planar scene's part extruded, as the physics runs do).

    >>> prism([(0, 0), (2, 0), (2, 1), (0, 1)], 1).pieces[0].faces[-1].normal
    (1, 0, 0)
    >>> len(prism([(0, 0), (2, 0), (2, 2), (1, 1), (0, 2)], 1).pieces)  # a notch: 3 triangles
    3
    """
    h = as_rational(height, "prism height")
    if h <= 0:
        raise DegenerateInputError(f"prism height must be positive, got {h}")
    poly = []
    for v in polygon:
        x, y = (as_rational(c, "prism vertex") for c in v)
        poly.append((x, y))
    if len(poly) < 3:
        raise DegenerateInputError("prism outline needs at least 3 vertices")
    area2 = sum(cross2(poly[i - 1], poly[i]) for i in range(len(poly)))
    if area2 == 0:
        raise DegenerateInputError("prism outline has zero area")
    if area2 < 0:
        poly.reverse()
    parts = [poly] if _is_convex(poly) else _ear_triangles(poly)
    pieces = tuple(ConvexPolyhedron([(x, y, z) for x, y in part for z in (0, h)]) for part in parts)
    return Solid(name, pieces)


def common_integer_vertices(*pieces: ConvexPolyhedron) -> tuple[list[list[tuple[int, ...]]], int]:
    """The pieces' vertices as integers over one common denominator ``den``.

    Exact dot products with integer normals then stay in integers (much faster than
    Fractions); a comparison of ``m · v`` between pieces is unchanged by the scaling.

    >>> common_integer_vertices(box((0, 0, 0), (Fraction(1, 2), 1, 1)))[1]
    2
    """
    den = math.lcm(*(x.denominator for p in pieces for v in p.vertices for x in v))
    out = [[tuple(x.numerator * (den // x.denominator) for x in v) for v in p.vertices]
           for p in pieces]  # fmt: skip
    return out, den
