"""Exact convex hulls, solids and primitives, against brute force on small integer points."""

from __future__ import annotations

import itertools
from fractions import Fraction

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from apo_sym.errors import DegenerateInputError, InvalidGeometryError, InvalidInputError
from apo_sym.solids.polyhedra import ConvexPolyhedron, Solid, box, convex_hull, prism
from apo_sym.solids.poses import SpatialPose

coord = st.integers(-3, 3)
point = st.tuples(coord, coord, coord)
clouds = st.lists(point, min_size=4, max_size=7, unique=True)


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b, strict=True))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(x * y for x, y in zip(a, b, strict=True))


def spans_space(pts):
    base = pts[0]
    return any(dot(sub(a, base), cross(sub(b, base), sub(c, base)))
               for a, b, c in itertools.combinations(pts[1:], 3))  # fmt: skip


def brute_facets(pts):
    """Every plane through three points with all points on one side: (primitive n, d)."""
    from math import gcd

    out = set()
    for a, b, c in itertools.combinations(pts, 3):
        n = cross(sub(b, a), sub(c, a))
        if not any(n):
            continue
        for s in (1, -1):
            m = tuple(s * x for x in n)
            d = dot(m, a)
            if all(dot(m, p) <= d for p in pts):
                g = gcd(*m)
                out.add((tuple(x // g for x in m), Fraction(d, g)))
    return out


def in_hull_of(p, others):
    """Is p a convex combination of at most four of *others* (Carathéodory, exact)?"""
    for k in range(1, 5):
        for sub_pts in itertools.combinations(others, k):
            if _in_simplex(p, sub_pts):
                return True
    return False


def _in_simplex(p, simplex):
    """Exact barycentric test: p in the simplex (affinely independent vertices only)."""
    s0 = simplex[0]
    cols = [sub(s, s0) for s in simplex[1:]]
    if not cols:
        return tuple(p) == tuple(s0)
    # normal equations G l = b (G the Gram matrix), solved exactly
    g = [[Fraction(dot(a, b)) for b in cols] for a in cols]
    b = [Fraction(dot(a, sub(p, s0))) for a in cols]
    n = len(cols)
    for c in range(n):
        piv = next((r for r in range(c, n) if g[r][c]), None)
        if piv is None:
            return False  # a degenerate simplex: its faces are tried too
        g[c], g[piv], b[c], b[piv] = g[piv], g[c], b[piv], b[c]
        for r in range(n):
            if r != c and g[r][c]:
                f = g[r][c] / g[c][c]
                g[r] = [x - f * y for x, y in zip(g[r], g[c], strict=True)]
                b[r] -= f * b[c]
    lam = [b[r] / g[r][r] for r in range(n)]
    q = tuple(s0[i] + sum(lam[k] * cols[k][i] for k in range(n)) for i in range(3))
    return q == tuple(p) and all(x >= 0 for x in lam) and sum(lam) <= 1


@settings(max_examples=30)  # the brute force is cubic in the points
@given(clouds)
def test_hull_matches_brute_force(pts):
    assume(spans_space(pts))
    hull = ConvexPolyhedron(pts)
    assert {(f.normal, f.offset) for f in hull.faces} == brute_facets(pts)
    extreme = {tuple(Fraction(x) for x in p) for p in pts
               if not in_hull_of(p, [q for q in pts if q != p])}  # fmt: skip
    assert set(hull.vertices) == extreme
    v, e, f = len(hull.vertices), len(hull.edges), len(hull.faces)
    assert v - e + f == 2  # Euler
    for face in hull.faces:
        ring = [hull.vertices[i] for i in face.vertices]
        assert all(dot(face.normal, x) == face.offset for x in ring)
        newell = [sum(cross(ring[i], ring[(i + 1) % len(ring)])[k] for i in range(len(ring)))
                  for k in range(3)]  # fmt: skip
        assert dot(newell, face.normal) > 0 and not any(cross(newell, face.normal))
    for k, (i, j) in enumerate(hull.edges):
        assert sum({i, j} <= set(fc.vertices) for fc in hull.faces) == 2
        assert hull.edge_vector(k) == sub(hull.vertices[j], hull.vertices[i])


@given(clouds, st.tuples(*[st.integers(-4, 4)] * 4).filter(any), point)
def test_transformed_moves_every_field(pts, q, t):
    assume(spans_space(pts))
    hull = ConvexPolyhedron(pts)
    pose = SpatialPose.from_quaternion(*q, translation=t)
    moved = hull.transformed(pose)
    rebuilt = ConvexPolyhedron(moved.vertices)
    assert {(f.normal, f.offset) for f in moved.faces} == {
        (f.normal, f.offset) for f in rebuilt.faces
    }
    assert moved.vertices == tuple(pose.apply(v) for v in hull.vertices)
    assert moved.edges == hull.edges


def test_primitives():
    cube = box((0, 0, 0), (2, 2, 2))
    assert cube.contains((1, 1, 1)) and not cube.contains((3, 1, 1))
    assert convex_hull([*cube.vertices, (1, 1, 1)]) == cube
    notch = prism([(0, 0), (4, 0), (4, 4), (2, 2), (0, 4)], 1)
    assert len(notch.pieces) == 3
    # the pieces tile the outline: their volumes add up to area × height = 12
    assert sum(_volume(p) for p in notch.pieces) == 12
    assert (
        prism([(0, 0), (0, 1), (1, 0)], Fraction(1, 2)).pieces[0].contains((0, 0, Fraction(1, 2)))
    )


def _volume(p):
    total = Fraction(0)
    for f in p.faces:
        ring = [p.vertices[i] for i in f.vertices]
        for i in range(1, len(ring) - 1):
            total += dot(ring[0], cross(ring[i], ring[i + 1]))
    return total / 6


def test_bad_input_is_refused_clearly():
    with pytest.raises(DegenerateInputError, match="4 points"):
        ConvexPolyhedron([(0, 0, 0), (1, 0, 0), (0, 1, 0)])
    with pytest.raises(DegenerateInputError, match="one plane"):
        ConvexPolyhedron([(0, 0, 0), (1, 0, 0), (0, 1, 0), (5, 5, 0), (1, 1, 0)])
    with pytest.raises(InvalidInputError, match="exact"):
        ConvexPolyhedron([(0.5, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)])
    with pytest.raises(InvalidInputError, match="3 coordinates"):
        ConvexPolyhedron([(0, 0), (1, 0), (0, 1), (1, 1)])
    with pytest.raises(DegenerateInputError, match="lower < upper"):
        box((0, 0, 0), (1, 0, 1))
    with pytest.raises(DegenerateInputError, match="height"):
        prism([(0, 0), (1, 0), (0, 1)], 0)
    with pytest.raises(DegenerateInputError, match="zero area"):
        prism([(0, 0), (1, 0), (2, 0)], 1)
    with pytest.raises(InvalidGeometryError, match="pieces"):
        Solid("empty", ())
    with pytest.raises(AttributeError):
        box((0, 0, 0), (1, 1, 1)).vertices = ()
