"""The screw derivation, the compiled rows, and the sign convention settled by finite motions."""

import math
from fractions import Fraction

import numpy as np
import sympy as sp
from hypothesis import assume, given
from hypothesis import strategies as st

from apo_sym import Contact
from apo_sym.core import screw as S

from ..support.strategies import nonzero2, rationals, vec2

SYMS = (S.PX, S.PY, S.NX, S.NY)


def test_line_screw_is_a_zero_pitch_plucker_line():
    s = S.line_screw(sp.Matrix([S.PX, S.PY, 0]), sp.Matrix([S.NX, S.NY, 0]))
    # A line screw is self-reciprocal: s0 · s1 = 0 (pitch zero).
    assert sp.simplify(s[:3, 0].dot(s[3:, 0])) == 0
    assert list(s) == [S.NX, S.NY, 0, 0, 0, S.PX * S.NY - S.PY * S.NX]


def test_reciprocal_product_is_symmetric():
    a = sp.Matrix(sp.symbols("a1:7"))
    b = sp.Matrix(sp.symbols("b1:7"))
    assert sp.expand(S.reciprocal_product(a, b) - S.reciprocal_product(b, a)) == 0


def test_planar_row_equals_point_velocity_along_normal():
    # n · (v + ω ẑ × p) is the physical rate of separation at the contact point.
    row = S.contact_row_expr()
    vel = S.point_velocity(sp.Matrix([S.PX, S.PY]))
    separation = sp.expand(S.NX * vel[0] + S.NY * vel[1])
    assert sp.expand(row.dot(sp.Matrix([S.VX, S.VY, S.W])) - separation) == 0


@given(p=vec2, n=vec2)
def test_compiled_rows_equal_the_symbolic_derivation(p, n):
    assume(any(n))
    contact = Contact(point=p, normal=n)
    expected = [e.subs(dict(zip(SYMS, (*p, *n), strict=True))) for e in S.contact_row_expr()]
    assert [sp.Rational(x.numerator, x.denominator) for x in contact.row] == expected
    numeric = S.contact_row_function("numpy")(*(np.array([float(v)]) for v in (*p, *n)))
    assert np.allclose(np.ravel(numeric), [float(e) for e in expected])


def test_rotation_twist_and_centre_are_inverse():
    centre = S.rotation_centre_expr()
    for ccw in (True, False):
        tw = S.rotation_twist_expr(ccw)
        back = centre.subs({S.VX: tw[0], S.VY: tw[1], S.W: tw[2]})
        assert sp.simplify(back - sp.Matrix([S.RX, S.RY])) == sp.zeros(2, 1)


def test_finite_flow_of_the_rotation_twist_fixes_its_centre():
    theta = sp.Symbol("theta", real=True)
    r = (sp.Rational(3, 2), sp.Rational(-1, 3))
    for ccw in (True, False):
        vx, vy, w = S.rotation_twist_expr(ccw).subs({S.RX: r[0], S.RY: r[1]})
        X = sp.Matrix([[0, -w, vx], [w, 0, vy], [0, 0, 0]])
        moved = sp.simplify((X * theta).exp() * sp.Matrix([r[0], r[1], 1]))
        assert moved == sp.Matrix([r[0], r[1], 1])
        # ...and turns the body in the named sense: the point r + (1, 0) moves to +y for CCW.
        probe = (X * sp.Rational(1, 10)).exp() * sp.Matrix([r[0] + 1, r[1], 1])
        assert (probe[1] - r[1] > 0) == ccw


# --- the sign question, settled by finite motions of a polygon ------------------------


def _rotate(points, centre, angle):
    c, s = math.cos(angle), math.sin(angle)
    return [
        (
            centre[0] + c * (x - centre[0]) - s * (y - centre[1]),
            centre[1] + s * (x - centre[0]) + c * (y - centre[1]),
        )
        for x, y in points
    ]


def _row_value(row_expr, twist_expr, p, n, r):
    subs = dict(zip(SYMS, (*p, *n), strict=True)) | {S.RX: r[0], S.RY: r[1]}
    return row_expr.subs(subs).dot(twist_expr.subs(subs))


def test_spec_example_contact_at_origin_rotated_ccw_about_1_0():
    # Square resting on the table y = 0; its vertex (0, 0) is a contact with normal (0, 1).
    square = [(0, 0), (1, 0), (1, 1), (0, 1)]
    moved = _rotate(square, (1, 0), 1e-3)
    assert moved[0][1] < 0  # the vertex goes into the table: CCW about (1, 0) is infeasible
    ours = _row_value(S.contact_row_expr(), S.rotation_twist_expr(True), (0, 0), (0, 1), (1, 0))
    paper = _row_value(
        S.paper_contact_row_expr(), S.paper_rotation_twist_expr(True), (0, 0), (0, 1), (1, 0)
    )
    assert ours < 0  # this project: infeasible, as the finite motion shows
    assert paper > 0  # the paper's eqs. 6-7 call it feasible


@given(
    apex=vec2,
    base=st.tuples(rationals, rationals).filter(lambda b: b[0] < b[1]),
    tilt=rationals,
    centre=vec2,
    ccw=st.booleans(),
)
def test_rows_predict_finite_rotations_of_a_resting_triangle(apex, base, tilt, centre, ccw):
    """Triangle resting on a tilted line on two vertices: the row test equals the motion."""
    assume(apex[1] > 0)
    normal = (-tilt, Fraction(1))  # the table's normal (not unit)
    along = (Fraction(1), tilt)
    verts = [
        (base[0] * along[0], base[0] * along[1]),
        (base[1] * along[0], base[1] * along[1]),
        (apex[0] * along[0] + apex[1] * normal[0], apex[0] * along[1] + apex[1] * normal[1]),
    ]
    twist = S.rotation_twist_expr(ccw)
    values = [_row_value(S.contact_row_expr(), twist, v, normal, centre) for v in verts[:2]]
    assume(all(abs(v) > Fraction(1, 20) for v in values))
    angle = 1e-5 * (1 if ccw else -1)
    moved = _rotate([tuple(map(float, v)) for v in verts], tuple(map(float, centre)), angle)
    gaps = [normal[0] * x + normal[1] * y for x, y in moved]  # signed height above the table
    penetrates = min(gaps) < 0
    assert penetrates == any(v < 0 for v in values)
    # The paper's convention gets every one of these strict cases backwards.
    paper = S.paper_rotation_twist_expr(ccw)
    paper_row = S.paper_contact_row_expr()
    paper_values = [_row_value(paper_row, paper, v, normal, centre) for v in verts[:2]]
    assert [p > 0 for p in paper_values] == [v < 0 for v in values]


@given(p=vec2, n=st.data(), v=vec2)
def test_rows_predict_finite_translations(p, n, v):
    normal = nonzero2(n.draw)
    value = Contact(p, normal).row[0] * v[0] + Contact(p, normal).row[1] * v[1]
    step = Fraction(1, 1000)  # a finite translation, computed exactly
    moved = (p[0] + step * v[0], p[1] + step * v[1])
    gap = normal[0] * (moved[0] - p[0]) + normal[1] * (moved[1] - p[1])
    assert (gap > 0) == (value > 0) and (gap < 0) == (value < 0)
