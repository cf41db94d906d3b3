"""Mode input matrices: float snapping and validation."""

from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym.errors import InvalidInputError
from apo_sym.modes import (
    SNAP_TOLERANCE,
    enumerate_modes,
    simplest_rational,
)
from apo_sym.modes.reference import brute_force_modes

from ..support.modes import (
    keys,
)


def test_floats_are_snapped_to_the_geometry_meant():
    N = [[0, -1, 0], [0, -1, -0.9999999999999889], [2.2e-14, -1, -0.5000000000000001]]
    ms = enumerate_modes(N)
    exact = enumerate_modes([[0, -1, 0], [0, -1, -1], [0, -1, Fraction(-1, 2)]])
    assert keys(ms) == keys(exact)
    assert {(e.row, e.col) for e in ms.snapped} == {(1, 2), (2, 0), (2, 2)}
    assert "simplest ratio" in ms.rule and exact.rule == "exact input"
    binary = enumerate_modes(N, snap=None)
    assert binary.rule == "exact binary value of each float" and not binary.snapped
    assert keys(binary) != keys(exact)  # the floats' own, non-degenerate geometry


def test_simplest_rational():
    assert simplest_rational(Fraction(1, 3) - Fraction(1, 10**9), Fraction(1, 3)) == Fraction(1, 3)
    assert simplest_rational(Fraction(7, 2), Fraction(7, 2)) == Fraction(7, 2)
    assert SNAP_TOLERANCE == 1e-9


@pytest.mark.parametrize(
    ("N", "T", "match"),
    [
        ([], None, "at least one"),
        ([[1, 0], [1]], None, "one length"),
        ([[1, float("nan")]], None, "finite"),
        ([[1, 0]], [[1, 0, 0]], "2 entries"),
        ([[1, 0], [0, 1]], [[1, 0]], "multiple"),
        ([["a", 0]], None, "number"),
    ],
)
def test_bad_matrices(N, T, match):
    with pytest.raises(InvalidInputError, match=match):
        enumerate_modes(N, T)


def test_large_and_small_floats_keep_their_proportions():
    """Integer-valued floats of 1e10 are those integers; 1e-200 rows are their proportions."""
    floats = [[-1e10, 0.0, 1e10], [-1e10, -1e10, 0.0], [-2e10, -1e10, 1e10]]
    ints = [[int(v) for v in r] for r in floats]
    assert len(enumerate_modes(floats)) == len(enumerate_modes(ints)) == 4
    assert keys(enumerate_modes(floats)) == keys(enumerate_modes(ints))
    assert not enumerate_modes(floats).snapped
    tiny = [[v * 1e-210 for v in r] for r in floats]  # not exact: ratios snap back
    assert keys(enumerate_modes(tiny)) == keys(enumerate_modes(ints))


def test_huge_exact_rows_are_exact():
    s = 10**20
    rows = [[s, 1, 0], [0, s, 1], [1, 0, s], [-s, -s, -s]]
    scaled = [[v * 10**40 for v in r] for r in rows]
    assert keys(enumerate_modes(rows)) == keys(enumerate_modes(scaled))
    le = [[-v for v in r] for r in rows]  # brute force takes rows x >= 0
    assert keys(enumerate_modes(rows)) == set(brute_force_modes(le))
    assert keys(enumerate_modes(rows[:3])) == set(brute_force_modes(le[:3]))


#: Integer rows whose floats are exact at every power-of-two and power-of-ten scale used.
int_rows = st.integers(1, 3).flatmap(
    lambda d: st.lists(
        st.lists(st.integers(-1000, 1000), min_size=d, max_size=d).filter(any),
        min_size=1,
        max_size=4,
    )
)
row_scales = st.one_of(
    st.builds(lambda e: Fraction(2) ** e, st.integers(-60, 60)),
    st.builds(lambda e: Fraction(10) ** e, st.integers(0, 12)),
)


@given(int_rows, st.data())
def test_float_input_with_an_exact_rational_value_gives_the_exact_answer(rows, data):
    """Each row scaled by its own power of two or ten: exact floats, so an exact answer."""
    scales = data.draw(st.lists(row_scales, min_size=len(rows), max_size=len(rows)))
    exact = [[v * s for v in r] for r, s in zip(rows, scales, strict=True)]
    floats = [[float(v) for v in r] for r in exact]
    assert [[Fraction(f) for f in r] for r in floats] == exact
    ms = enumerate_modes(floats)
    assert keys(ms) == keys(enumerate_modes(exact)) == keys(enumerate_modes(rows))
    assert not ms.snapped  # nothing was moved: the floats were the numbers meant


@given(int_rows, st.data())
def test_snapping_is_invariant_under_positive_row_scaling(rows, data):
    """Rows made of thirds and sevenths (inexact floats), scaled by any positive factor."""
    factors = data.draw(
        st.lists(
            st.floats(1e-30, 1e30).filter(lambda f: f > 0),
            min_size=len(rows),
            max_size=len(rows),
        )
    )
    exact = [[Fraction(v, 21) for v in r] for r in rows]
    floats = [[f * float(v) for v in r] for r, f in zip(exact, factors, strict=True)]
    assert keys(enumerate_modes(floats)) == keys(enumerate_modes(exact))


def test_the_simplest_rational_of_a_subnormal_point_interval():
    x = Fraction(5e-324)
    assert simplest_rational(x, x) == x  # a continued fraction of ~1000 terms, no recursion
    assert enumerate_modes([[5e-324, -1.0]], snap=0).rows == ((Fraction(5e-324), Fraction(-1)),)
