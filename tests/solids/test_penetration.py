"""The separating-axis test and exact depths, against exact LPs and Minkowski differences."""

from __future__ import annotations

from fractions import Fraction

import cdd
import cdd.gmp
from hypothesis import assume, given
from hypothesis import strategies as st

from apo_sym.linalg import dot
from apo_sym.solids.penetration import penetrates, penetration, penetration_depth
from apo_sym.solids.polyhedra import ConvexPolyhedron, Solid, box
from apo_sym.solids.poses import SpatialPose

from .test_polyhedra import clouds, spans_space

shifts = st.tuples(*[st.integers(-8, 8).map(lambda k: Fraction(k, 2))] * 3)


def lp_interiors_meet(p, q):
    """Exact LP (cddlib GMP): max s with n·x + s ≤ d for every face of both, s ≤ 1."""
    rows = [
        [f.offset, *(-Fraction(x) for x in f.normal), Fraction(-1)] for f in (*p.faces, *q.faces)
    ]
    rows.append([Fraction(1), 0, 0, 0, Fraction(-1)])
    mat = cdd.gmp.matrix_from_array(
        rows,
        rep_type=cdd.RepType.INEQUALITY,
        obj_type=cdd.LPObjType.MAX,
        obj_func=[0, 0, 0, 0, 1],
    )
    lp = cdd.gmp.linprog_from_matrix(mat)
    cdd.gmp.linprog_solve(lp, cdd.LPSolverType.CRISS_CROSS)
    if lp.status != cdd.LPStatusType.OPTIMAL:
        return False  # empty intersection
    return lp.obj_value > 0


def minkowski_depth_squared(p, q):
    """Squared distance from 0 to the boundary of ``q − p`` (cddlib hull of differences)."""
    diff = [
        [1, *(a - b for a, b in zip(w, v, strict=True))] for w in q.vertices for v in p.vertices
    ]
    mat = cdd.gmp.matrix_from_array(diff, rep_type=cdd.RepType.GENERATOR)
    ineq = cdd.gmp.copy_inequalities(cdd.gmp.polyhedron_from_matrix(mat))
    # rows b + a·x ≥ 0 with 0 inside: distance of 0 to the plane is b / |a|
    return min(Fraction(r[0]) ** 2 / sum(Fraction(x) ** 2 for x in r[1:]) for r in ineq.array)


@given(clouds, clouds, shifts)
def test_separating_axes_agree_with_an_exact_lp(a, b, t):
    assume(spans_space(a) and spans_space(b))
    p = ConvexPolyhedron(a).transformed(SpatialPose(translation=t))
    q = ConvexPolyhedron(b)
    assert penetrates(p, q) == lp_interiors_meet(p, q)
    found = penetration(p, q)
    assert (found is not None) == penetrates(p, q)
    if found is not None:
        assert found.depth_squared == minkowski_depth_squared(p, q)
        # moving p by the depth along the axis leaves the two touching, not penetrating
        m = found.direction
        s = max(dot(m, w) for w in q.vertices) - min(dot(m, v) for v in p.vertices)
        moved = p.transformed(SpatialPose(translation=tuple(s * x / dot(m, m) for x in m)))
        assert s * s / dot(m, m) == found.depth_squared
        assert not penetrates(moved, q)


def test_touching_is_not_penetrating_and_unions():
    table = box((-5, -5, -1), (5, 5, 0))
    assert not penetrates(box((0, 0, 0), (1, 1, 1)), table)
    edge_on = ConvexPolyhedron([(0, 0, 0), (1, 0, 1), (-1, 0, 1), (0, 1, 0), (1, 1, 1), (-1, 1, 1)])
    assert not penetrates(edge_on, table) and penetration_depth(edge_on, table) == 0.0
    ell = Solid("ell", (box((0, 0, 0), (2, 1, 1)), box((0, 1, 0), (1, 2, 1))))
    sunk = ell.transformed(SpatialPose(translation=(0, 0, Fraction(-1, 3))))
    found = penetration(sunk, table)
    assert found.depth_squared == Fraction(1, 9) and found.direction == (0, 0, 1)
    assert abs(penetration_depth(sunk, table) - 1 / 3) < 1e-15
