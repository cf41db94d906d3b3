"""Exact polynomial signs against sympy's real roots (an independent implementation)."""

from __future__ import annotations

from fractions import Fraction
from itertools import pairwise

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from apo_sym.errors import InvalidInputError
from apo_sym.solids.polynomials import count_real_roots, nonnegative_on

U = sympy.Symbol("u")
rationals = st.fractions(min_value=-4, max_value=4, max_denominator=4)


@st.composite
def polynomials(draw):
    """Products of rational linear factors with multiplicities, and maybe u² − k: roots
    inside and at the ends of intervals, of odd and even multiplicity."""
    expr = sympy.Integer(draw(st.sampled_from([-3, -1, 1, 2])))
    for r in draw(st.lists(rationals, max_size=3)):
        expr *= (U - sympy.Rational(r.numerator, r.denominator)) ** draw(st.integers(1, 3))
    if draw(st.booleans()):
        expr *= U**2 - draw(st.integers(-1, 5))
    poly = sympy.Poly(sympy.expand(expr), U)
    coeffs = [Fraction(int(c.p), int(c.q)) for c in reversed(poly.all_coeffs())]
    return poly, coeffs


def _sympy_nonnegative(poly: sympy.Poly, a: Fraction, b: Fraction) -> bool:
    """≥ 0 at the ends, and between every two consecutive real roots inside (sympy)."""
    lo, hi = sympy.Rational(a.numerator, a.denominator), sympy.Rational(b.numerator, b.denominator)
    roots = [r for r in sympy.real_roots(poly)] if poly.degree() > 0 else []
    pts = sorted({lo, hi, *(r for r in roots if lo <= r <= hi)}, key=lambda r: float(r))
    mids = [(x + y) / 2 for x, y in pairwise(pts)]
    return all(sympy.simplify(poly.as_expr().subs(U, x)) >= 0 for x in [lo, hi, *mids])


@settings(max_examples=60)
@given(polynomials(), rationals, st.fractions(min_value=0, max_value=4, max_denominator=3))
def test_root_counts_and_signs_agree_with_sympy(pc, a, width):
    poly, coeffs = pc
    b = a + width
    lo, hi = sympy.Rational(a.numerator, a.denominator), sympy.Rational(b.numerator, b.denominator)
    assert count_real_roots(coeffs, a, b) == (poly.count_roots(lo, hi) if poly.degree() else 0)
    assert nonnegative_on(coeffs, a, b) == _sympy_nonnegative(poly, a, b)


def test_touching_zero_inside_and_crossing_it_at_an_end():
    assert nonnegative_on([0, 0, 1], -1, 1)  # u²: touches 0 at 0
    assert nonnegative_on([0, 1], 0, 1) and not nonnegative_on([0, 1], -1, 0)
    assert nonnegative_on([0, 0, 0, 1], 0, 2)  # u³ crosses 0 at the left end only
    assert not nonnegative_on([Fraction(-1, 10**9), 0, 1], -1, 1)  # u² − ε dips just below
    assert nonnegative_on([], 0, 1)  # the zero polynomial


def test_bad_input_is_refused_clearly():
    with pytest.raises(InvalidInputError, match="empty"):
        nonnegative_on([1], 1, 0)
    with pytest.raises(InvalidInputError, match="coefficients"):
        count_real_roots(3, 0, 1)
    with pytest.raises(InvalidInputError, match="zero polynomial"):
        count_real_roots([0, 0], 0, 1)
