"""Mode input matrices: float snapping and validation."""

from __future__ import annotations

from fractions import Fraction

import pytest

from apo_sym.errors import InvalidInputError
from apo_sym.modes import (
    SNAP_TOLERANCE,
    enumerate_modes,
    simplest_rational,
)

from ..support.modes import (
    keys,
)


def test_floats_are_snapped_to_the_geometry_meant():
    N = [[0, -1, 0], [0, -1, -0.9999999999999889], [2.2e-14, -1, -0.5000000000000001]]
    ms = enumerate_modes(N)
    exact = enumerate_modes([[0, -1, 0], [0, -1, -1], [0, -1, Fraction(-1, 2)]])
    assert keys(ms) == keys(exact)
    assert {(e.row, e.col) for e in ms.snapped} == {(1, 2), (2, 0), (2, 2)}
    assert "simplest rational" in ms.rule and exact.rule == "exact input"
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
