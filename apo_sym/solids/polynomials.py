"""Exact signs of rational polynomials on intervals (Sturm sequences, square-free parts).

The screw sweep's turning-plane certificate (:mod:`apo_sym.solids.turning`) reduces
"this gap stays non-negative for every ``u`` in ``[a, b]``" to the sign of a
polynomial with rational coefficients on a rational interval.  That is decided here
without rounding:

* :func:`count_real_roots` counts the distinct real roots in ``[a, b]`` by Sturm's
  theorem (the sequence of ``p / gcd(p, p')``, so the count is of distinct roots);
* :func:`nonnegative_on` factors ``p = c · O · E²`` square-free (Yun's algorithm:
  ``O`` holds the roots of odd multiplicity, where ``p`` changes sign), so ``p ≥ 0``
  on ``[a, b]`` iff ``O`` has no root inside ``(a, b)`` and ``c · O`` is positive at
  the midpoint.

A polynomial is a sequence of coefficients, constant term first.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from itertools import pairwise
from typing import Any

from apo_sym.errors import InvalidInputError
from apo_sym.exact import as_rational

__all__ = ["count_real_roots", "nonnegative_on"]

Poly = tuple[Fraction, ...]


def _poly(coefficients: Sequence[Any]) -> Poly:
    try:
        items = list(coefficients)
    except TypeError:
        raise InvalidInputError("a polynomial is a sequence of coefficients") from None
    return _trim(tuple(as_rational(c, "polynomial coefficient") for c in items))


def _interval(a: Any, b: Any) -> tuple[Fraction, Fraction]:
    lo, hi = as_rational(a, "interval end"), as_rational(b, "interval end")
    if lo > hi:
        raise InvalidInputError(f"the interval [{lo}, {hi}] is empty")
    return lo, hi


def _trim(p: Poly) -> Poly:
    n = len(p)
    while n and p[n - 1] == 0:
        n -= 1
    return p[:n]


def _eval(p: Poly, x: Fraction) -> Fraction:
    out = Fraction(0)
    for c in reversed(p):
        out = out * x + c
    return out


def _derivative(p: Poly) -> Poly:
    return _trim(tuple(i * p[i] for i in range(1, len(p))))


def _divmod(p: Poly, q: Poly) -> tuple[Poly, Poly]:
    """Quotient and remainder of ``p / q`` (``q`` non-zero)."""
    rem, quot = list(p), [Fraction(0)] * max(len(p) - len(q) + 1, 0)
    for i in range(len(p) - len(q), -1, -1):
        f = rem[i + len(q) - 1] / q[-1]
        quot[i] = f
        for j, c in enumerate(q):
            rem[i + j] -= f * c
    return _trim(tuple(quot)), _trim(tuple(rem[: len(q) - 1]))


def _monic(p: Poly) -> Poly:
    return tuple(c / p[-1] for c in p)


def _gcd(p: Poly, q: Poly) -> Poly:
    while q:
        p, q = q, _divmod(p, q)[1]
    return _monic(p) if p else p


def _sub(p: Poly, q: Poly) -> Poly:
    n = max(len(p), len(q))
    return _trim(tuple((p[i] if i < len(p) else 0) - (q[i] if i < len(q) else 0) for i in range(n)))


def _sign_changes(seq: Sequence[Poly], x: Fraction) -> int:
    signs = [v for v in (_eval(p, x) for p in seq) if v != 0]
    return sum((a > 0) != (b > 0) for a, b in pairwise(signs))


def _sturm(p: Poly) -> list[Poly]:
    seq = [p, _derivative(p)]
    while seq[-1]:
        seq.append(tuple(-c for c in _divmod(seq[-2], seq[-1])[1]))
    return seq[:-1]


def _square_free(p: Poly) -> Poly:
    g = _gcd(p, _derivative(p))
    return _divmod(p, g)[0] if len(g) > 1 else p


def _roots_in(p: Poly, a: Fraction, b: Fraction) -> int:
    """Distinct roots of the non-zero *p* in ``[a, b]``."""
    if len(p) <= 1:
        return 0
    s = _square_free(p)
    seq = _sturm(s)
    inner = _sign_changes(seq, a) - _sign_changes(seq, b)  # roots in (a, b]
    return inner + (_eval(s, a) == 0)


def count_real_roots(coefficients: Sequence[Any], a: Any, b: Any) -> int:
    """The number of distinct real roots of the polynomial in ``[a, b]`` (exact).

    >>> count_real_roots([-2, 0, 1], 0, 2)            # u² − 2: √2 only
    1
    >>> count_real_roots([1, -2, 1], 0, 1)            # (u − 1)²: one root, at the end
    1
    >>> count_real_roots([0], 0, 1)
    Traceback (most recent call last):
    ...
    apo_sym.errors.InvalidInputError: the zero polynomial has every number as a root
    """
    p = _poly(coefficients)
    lo, hi = _interval(a, b)
    if not p:
        raise InvalidInputError("the zero polynomial has every number as a root")
    return _roots_in(p, lo, hi)


def _odd_part(p: Poly) -> Poly:
    """The product of the square-free factors of odd multiplicity (Yun's algorithm)."""
    g = _gcd(p, _derivative(p))
    b, c = (_divmod(p, g)[0], _divmod(_derivative(p), g)[0]) if len(g) > 1 else (p, _derivative(p))
    d, odd, i = _sub(c, _derivative(b)), (Fraction(1),), 1
    while len(b) > 1:
        a = _gcd(b, d)
        b, c = _divmod(b, a)[0], _divmod(d, a)[0]
        d = _sub(c, _derivative(b))
        if i % 2:
            odd = _mul(odd, a)
        i += 1
    return _monic(odd)


def _mul(p: Poly, q: Poly) -> Poly:
    out = [Fraction(0)] * (len(p) + len(q) - 1)
    for i, x in enumerate(p):
        for j, y in enumerate(q):
            out[i + j] += x * y
    return tuple(out)


def nonnegative_on(coefficients: Sequence[Any], a: Any, b: Any) -> bool:
    """True when the polynomial is ``≥ 0`` at every point of ``[a, b]`` (exact).

    >>> nonnegative_on([1, -2, 1], 0, 2)      # (u − 1)² touches 0 inside: still ≥ 0
    True
    >>> nonnegative_on([-1, 0, 1], 0, 2)      # u² − 1 is negative on [0, 1)
    False
    >>> nonnegative_on([0, 0, 0, 1], 0, 1), nonnegative_on([0, 0, 0, 1], -1, 0)
    (True, False)
    """
    p = _poly(coefficients)
    lo, hi = _interval(a, b)
    if not p:
        return True
    if _eval(p, lo) < 0 or _eval(p, hi) < 0:
        return False
    if len(p) == 1 or lo == hi:
        return True
    odd = _odd_part(p)
    mid = (lo + hi) / 2
    if len(odd) > 1 and _roots_in(odd, lo, hi) > (_eval(odd, lo) == 0) + (_eval(odd, hi) == 0):
        return False  # p changes sign inside
    return p[-1] * _eval(odd, mid) > 0
