"""Exact contact and tangent matrices: the gate from user input into exact integers.

Exact entries (int, Fraction, sympy rationals, finite Decimal, NumPy integers)
are taken as they are.  Float entries are made exact by one of two stated rules:

``snap=SNAP_TOLERANCE`` (the default): simplest ratios
    Let ``s`` be the largest magnitude of the float's *row* (the exact value of
    each entry; ``scale="matrix"``: of the whole matrix).  The float ``x`` becomes
    ``s · q``, where ``q`` is the *simplest* rational (smallest denominator, then
    smallest magnitude) within ``SNAP_TOLERANCE`` of the ratio ``x / s``.  Stored
    matrices carry round-off where the geometry is degenerate (``0.4999999999999889``
    for 1/2, ``2.2e-14`` for 0); this rule recovers the geometry meant.
``snap=None``
    each float is its exact binary value, ``Fraction(x)``.

Why ratios: contact and tangent rows are homogeneous (scaling a row by a positive
number changes no mode), so the rule looks only at the proportions of a row.
Scaling a row by a power of two changes no snapped ratio, and any other positive
factor only moves the floats by round-off, which the tolerance absorbs: the row
``(-1e10, 0, 1e10)`` is ``1e10 · (-1, 0, 1)`` exactly, as is ``(-1, 0, 1)``.  A float
whose ratio to ``s`` is a fraction ``a/b`` with ``b² < 1 / SNAP_TOLERANCE``
(``b ≤ 31622``) is never moved, since no simpler rational lies that close to it:
integer-valued floats of such rows, dyadic fractions and their power-of-two
multiples are taken exactly.  The snapped rows are proportional to what was meant;
``s`` keeps their scale.

Every entry that the rule moved (``Fraction(x) != snapped``) is recorded.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Any, Literal

from apo_sym.errors import InvalidInputError
from apo_sym.exact import as_rational, is_exact_number

__all__ = [
    "SNAP_TOLERANCE",
    "ExactMatrix",
    "SnappedEntry",
    "as_exact_matrix",
    "simplest_rational",
]

#: Relative tolerance of the default float → rational rule: the ratio of a float to the
#: largest magnitude of its row may move by at most this much (unit: dimensionless,
#: relative).
SNAP_TOLERANCE = 1e-9


@dataclass(frozen=True)
class SnappedEntry:
    """One float entry the snapping rule moved: ``matrix[row][col]`` from ``value`` to ``exact``."""

    matrix: str
    row: int
    col: int
    value: float
    exact: Fraction


@dataclass(frozen=True)
class ExactMatrix:
    """Rows as exact Fractions, with the rule that made them exact."""

    rows: tuple[tuple[Fraction, ...], ...]
    rule: str
    snapped: tuple[SnappedEntry, ...]
    had_floats: bool
    #: The rows as Python integers when every entry was one (no Fractions needed).
    integers: tuple[tuple[int, ...], ...] | None = None


def simplest_rational(lo: Fraction, hi: Fraction) -> Fraction:
    """The rational with the smallest denominator in the closed interval ``[lo, hi]``.

    Among those, the one of smallest magnitude (0 when the interval holds 0).

    >>> simplest_rational(Fraction(49, 100), Fraction(51, 100))
    Fraction(1, 2)
    >>> simplest_rational(Fraction(-1, 10**12), Fraction(1, 10**12))
    Fraction(0, 1)
    >>> simplest_rational(Fraction(-52, 100), Fraction(-48, 100))
    Fraction(-1, 2)
    """
    if lo > hi:
        raise InvalidInputError(f"empty interval [{lo}, {hi}]")
    if lo <= 0 <= hi:
        return Fraction(0)
    if hi < 0:
        return -simplest_rational(-hi, -lo)
    return _simplest_positive(lo, hi)


def _simplest_positive(lo: Fraction, hi: Fraction) -> Fraction:
    # Stern–Brocot descent by continued fractions (0 < lo <= hi), as a loop: the
    # expansion of a subnormal float has more terms than Python's recursion limit.
    terms: list[int] = []
    while True:
        floor = math.floor(lo)
        if floor == lo:
            q = Fraction(floor)
            break
        if floor + 1 <= hi:
            q = Fraction(floor + 1)
            break
        # lo and hi share the integer part: go on with the reciprocals of the rests.
        terms.append(floor)
        lo, hi = 1 / (hi - floor), 1 / (lo - floor)
    for a in reversed(terms):
        q = a + 1 / q
    return q


def _is_float(value: Any) -> bool:
    if isinstance(value, bool):
        return False
    if isinstance(value, numbers.Real) and not is_exact_number(value):
        return True
    return type(value).__module__.startswith("sympy") and getattr(value, "is_Float", False)


def _entries(data: Any, name: str) -> list[list[Any]]:
    if type(data) in (list, tuple):
        pass
    elif hasattr(data, "tolist"):
        data = data.tolist()
    if isinstance(data, (str, bytes)) or not isinstance(data, (list, tuple, Sequence)):
        raise InvalidInputError(f"{name} must be a 2-D array of numbers, got {type(data).__name__}")
    rows = []
    for i, row in enumerate(data):
        if type(row) in (list, tuple):  # without the ABC check
            rows.append(list(row))
            continue
        if isinstance(row, (str, bytes)) or not isinstance(row, Sequence):
            raise InvalidInputError(f"{name} row {i} must be a sequence of numbers, got {row!r}")
        rows.append(list(row))
    return rows


def as_exact_matrix(
    data: Any,
    name: str,
    *,
    width: int | None = None,
    snap: float | None = SNAP_TOLERANCE,
    scale: Literal["row", "matrix"] = "row",
) -> ExactMatrix:
    """Rows of *data* as exact Fractions (see the module docstring for the float rule).

    Parameters
    ----------
    data
        A 2-D array-like (nested sequences or a NumPy array).
    name
        Name of the matrix, used in messages and in :class:`SnappedEntry`.
    width
        Required row length (``None``: all rows of one length).
    snap
        The relative tolerance of the simplest-ratio rule, or ``None`` for the floats'
        exact binary values.
    scale
        ``"row"``: ratios to the largest magnitude of each row (homogeneous rows);
        ``"matrix"``: to the largest magnitude of the whole matrix (coordinates of
        points, whose common scale is what a similarity may change).

    Examples
    --------
    >>> m = as_exact_matrix([[0.4999999999999889, 2.2e-14, -1.0]], "N")
    >>> m.rows
    ((Fraction(1, 2), Fraction(0, 1), Fraction(-1, 1)),)
    >>> [(e.row, e.col) for e in m.snapped]
    [(0, 0), (0, 1)]
    >>> as_exact_matrix([[0.5, 1]], "N", snap=None).rows
    ((Fraction(1, 2), Fraction(1, 1)),)

    The rule looks at proportions, so a row's scale does not matter:

    >>> as_exact_matrix([[2e10, -1e10 * (1 + 1e-12), 0.0]], "N").rows
    ((Fraction(20000000000, 1), Fraction(-10000000000, 1), Fraction(0, 1)),)
    """
    if (
        snap is not None
        and not (type(snap) is float and 0 <= snap < 1)
        and (
            isinstance(snap, bool)
            or not isinstance(snap, numbers.Real)
            or not math.isfinite(snap)
            or not 0 <= snap < 1
        )
    ):
        raise InvalidInputError(f"snap must be None or a tolerance in [0, 1), got {snap!r}")
    if scale not in ("row", "matrix"):
        raise InvalidInputError(f'scale must be "row" or "matrix", got {scale!r}')
    raw = _entries(data, name)
    values, floats, integers = [], [], 0
    for i, row in enumerate(raw):
        if width is not None and len(row) != width:
            raise InvalidInputError(f"{name} row {i} must have {width} entries, got {len(row)}")
        if width is None and values and len(row) != len(values[0]):
            raise InvalidInputError(f"{name} rows must have one length; row {i} has {len(row)}")
        if set(map(type, row)) == _INT:  # the common exact case, without the ABC checks
            values.append(list(map(_int_fraction, row)))
            floats.append([False] * len(row))
            integers += 1
            continue
        entries = [_exact_entry(v, f"{name}[{i}][{j}]") for j, v in enumerate(row)]
        values.append([v for v, _ in entries])
        floats.append([f for _, f in entries])
    had_floats = any(any(f) for f in floats)
    moved: list[SnappedEntry] = []
    if had_floats and snap is not None:
        moved = _snap(values, floats, name, Fraction(snap), scale)
    if not had_floats:
        rule = "exact input"
    elif snap is None:
        rule = "exact binary value of each float"
    else:
        of = "its row" if scale == "row" else "the matrix"
        rule = f"simplest ratio within {snap:g} to the largest magnitude of {of}"
    whole = tuple(map(tuple, raw)) if integers == len(raw) else None
    return ExactMatrix(tuple(map(tuple, values)), rule, tuple(moved), had_floats, whole)


_INT = {int}
#: Fractions of integers, shared (immutable): rows repeat a few small values.
_int_fraction = lru_cache(maxsize=4096)(Fraction)


def _exact_entry(value: Any, what: str) -> tuple[Fraction, bool]:
    """The exact value of one entry, and whether it was a float."""
    if not _is_float(value):
        return as_rational(value, what), False
    try:
        f = float(value)
    except (OverflowError, ValueError, TypeError):
        f = math.nan
    if not math.isfinite(f):
        raise InvalidInputError(f"{what} must be finite, got {value!r}")
    return Fraction(f), True


def _snap(
    values: list[list[Fraction]],
    floats: list[list[bool]],
    name: str,
    tol: Fraction,
    scale: str,
) -> list[SnappedEntry]:
    """Snap the float entries of *values* in place (ratios to the scale); the moved ones."""
    whole = max((abs(v) for row in values for v in row), default=Fraction(0))
    moved = []
    memo: dict[tuple[Fraction, Fraction], Fraction] = {}  # rows repeat their values
    for i, (row, is_float) in enumerate(zip(values, floats, strict=True)):
        if not any(is_float):
            continue
        s = whole if scale == "matrix" else max(abs(v) for v in row)
        if s == 0:
            continue
        try:
            s_float = float(s)
        except OverflowError:  # an exact entry beyond floats: every float is ~0 of it
            s_float = math.inf
        for j, f in enumerate(is_float):
            if not f or not row[j]:
                continue
            x = row[j]
            # Round-off far inside the tolerance snaps to 0, an entry of the row's scale is
            # its own ratio ±1: both without Fractions (float error is far below the margin).
            if abs(float(x)) < 0.25 * float(tol) * s_float:
                moved.append(SnappedEntry(name, i, j, float(x), Fraction(0)))
                row[j] = Fraction(0)
                continue
            if abs(x) == s:
                continue
            q = memo.get((x, s))
            if q is None:
                ratio = x / s
                q = memo[(x, s)] = s * simplest_rational(ratio - tol, ratio + tol)
            if q != x:
                moved.append(SnappedEntry(name, i, j, float(x), q))
                row[j] = q
    return moved
