import math
from decimal import Decimal
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp

from apo_sym import InexactInputError, InvalidInputError
from apo_sym.exact import as_rational, parse_rational, rational_str


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        (3, Fraction(3)),
        (Fraction(2, 6), Fraction(1, 3)),
        (sp.Rational(-3, 5), Fraction(-3, 5)),
        (sp.Integer(7), Fraction(7)),
        (np.int64(4), Fraction(4)),
        (Decimal("0.125"), Fraction(1, 8)),
    ],
)
def test_exact_numbers_convert_without_rounding(value, expected):
    out = as_rational(value)
    assert out == expected and isinstance(out, Fraction)


@pytest.mark.parametrize("value", [0.5, np.float64(0.5), sp.Float(0.5), math.nan, math.inf])
def test_floats_are_refused_not_rounded(value):
    with pytest.raises(InexactInputError, match="must be exact"):
        as_rational(value, "x")


@pytest.mark.parametrize("value", ["1", None, [1], True, complex(1, 2), Decimal("NaN")])
def test_non_numbers_are_refused(value):
    with pytest.raises(InvalidInputError, match="must be"):
        as_rational(value)


@pytest.mark.parametrize(
    ("text", "expected"),
    [("3/5", Fraction(3, 5)), (" -2 ", Fraction(-2)), ("0.1", Fraction(1, 10))],
)
def test_parse_rational(text, expected):
    assert parse_rational(text) == expected


@pytest.mark.parametrize("text", ["", "1e3", "inf", "nan", "1/0", "1/2/3", "abc", "0x10"])
def test_parse_rational_rejects(text):
    with pytest.raises(InvalidInputError, match="not an exact rational"):
        parse_rational(text, "px")


def test_parse_rational_needs_a_string():
    with pytest.raises(InvalidInputError, match="must be a string"):
        parse_rational(3)


def test_rational_str_round_trips():
    for q in [Fraction(3, 5), Fraction(-7), Fraction(0)]:
        assert parse_rational(rational_str(q)) == q
