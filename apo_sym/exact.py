"""Exact rational coercion: the gate into the exact path.

The exact path accepts ``int``, :class:`fractions.Fraction`, any
:class:`numbers.Rational` (sympy's ``Integer``/``Rational`` included) and finite
:class:`decimal.Decimal`; it refuses floats rather than rounding them, in the
spirit of ``cdd.gmp``.  Strings are accepted only by :func:`parse_rational`, which
file readers use.

A Decimal's exponent is bounded by :data:`DECIMAL_EXPONENT_LIMIT`: the exact value
of ``Decimal("1E-99999999")`` has a hundred million digits, and computing it
would not finish.
"""

from __future__ import annotations

import numbers
from decimal import Decimal
from fractions import Fraction
from typing import Any

from apo_sym.errors import InexactInputError, InvalidInputError

__all__ = [
    "DECIMAL_EXPONENT_LIMIT",
    "as_rational",
    "is_exact_number",
    "parse_rational",
    "rational_str",
]

#: Largest decimal exponent (in absolute value) of a Decimal or a decimal string the
#: exact path takes: ``1E+4300`` and ``1E-4300`` are accepted, ``1E+4301`` is refused.
#: The same bound as Python's default limit on the digits of an int read from text.
DECIMAL_EXPONENT_LIMIT = 4300


def is_exact_number(value: Any) -> bool:
    """Return True if *value* is a number the exact path takes without rounding."""
    if isinstance(value, bool):
        return False
    if isinstance(value, numbers.Rational):
        return True
    return isinstance(value, Decimal) and value.is_finite()


def as_rational(value: Any, what: str = "value") -> Fraction:
    """Convert an exact number to :class:`~fractions.Fraction`, or raise.

    Parameters
    ----------
    value
        int, Fraction, sympy Rational, other ``numbers.Rational`` or finite Decimal.
    what
        Name of the quantity, used in error messages.

    Raises
    ------
    InexactInputError
        For floats (including numpy and sympy floats).
    InvalidInputError
        For bools, non-numbers and non-finite Decimals.

    Examples
    --------
    >>> import sympy
    >>> as_rational(sympy.Rational(3, 5))
    Fraction(3, 5)
    >>> as_rational(0.5, "px")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    apo_sym.errors.InexactInputError: px must be exact (int, Fraction or sympy Rational), ...
    """
    if isinstance(value, bool):
        raise InvalidInputError(f"{what} must be a number, got bool {value!r}")
    if isinstance(value, Fraction):
        return value
    if isinstance(value, numbers.Rational):
        return Fraction(int(value.numerator), int(value.denominator))
    if isinstance(value, Decimal):
        if not value.is_finite():
            raise InvalidInputError(f"{what} must be finite, got {value}")
        _check_exponent(value, what)
        return Fraction(value)
    if isinstance(value, numbers.Real) or _is_sympy_float(value):
        raise InexactInputError(
            f"{what} must be exact (int, Fraction or sympy Rational), "
            f"got {type(value).__name__} {value!r}"
        )
    raise InvalidInputError(f"{what} must be a number, got {type(value).__name__} {value!r}")


def _check_exponent(value: Decimal, what: str) -> None:
    if value.is_zero():
        return
    low, high = value.as_tuple().exponent, value.adjusted()
    assert isinstance(low, int)  # finite
    if max(-low, high) > DECIMAL_EXPONENT_LIMIT:
        raise InvalidInputError(
            f"{what}: the decimal exponent of {value:.6E} is out of range (exact numbers "
            f"from decimals are limited to exponents within ±{DECIMAL_EXPONENT_LIMIT})"
        )


def _is_sympy_float(value: Any) -> bool:
    return type(value).__module__.startswith("sympy") and getattr(value, "is_Float", False)


def parse_rational(text: str, what: str = "value") -> Fraction:
    """Parse an exact rational from a string such as ``"3/5"``, ``"-2"`` or ``"0.25"``.

    Decimal notation is exact (``"0.1"`` is 1/10).  Exponents, ``inf``, ``nan`` and
    digit separators (``"1_0"``) are refused, and so are numbers of more than
    :data:`DECIMAL_EXPONENT_LIMIT` digits.

    >>> parse_rational("3/5")
    Fraction(3, 5)
    >>> parse_rational("0.1")
    Fraction(1, 10)
    """
    if not isinstance(text, str):
        raise InvalidInputError(f"{what} must be a string, got {type(text).__name__}")
    s = text.strip()
    if not s or any(ch in s.lower() for ch in "einf_") or s.count("/") > 1:
        raise InvalidInputError(f"{what} is not an exact rational string: {_short(text)}")
    if len(s) > DECIMAL_EXPONENT_LIMIT + 2:
        raise InvalidInputError(
            f"{what} has {len(s)} characters; exact numbers in text are limited to "
            f"{DECIMAL_EXPONENT_LIMIT} digits"
        )
    try:
        return Fraction(s)
    except (ValueError, ZeroDivisionError):
        raise InvalidInputError(f"{what} is not an exact rational string: {_short(text)}") from None


def _short(text: str, limit: int = 60) -> str:
    """``repr(text)``, cut to *limit* characters: error messages stay one short line."""
    out = repr(text)
    return out if len(out) <= limit else f"{out[: limit - 5]}...{out[-1]} ({len(text)} characters)"


def rational_str(value: Fraction) -> str:
    """Format a Fraction as ``"p/q"`` (or ``"p"`` for integers), the certificate format.

    >>> rational_str(Fraction(6, 10))
    '3/5'
    """
    return str(Fraction(value))
