"""Exact contact and tangent matrices: the gate from user input into exact integers.

Exact entries (int, Fraction, sympy rationals, finite Decimal, NumPy integers)
are taken as they are.  Float entries are made exact by one of two stated rules:

``snap=SNAP_TOLERANCE`` (the default)
    each float ``x`` of a row becomes the *simplest* rational (smallest
    denominator, then smallest numerator) within ``SNAP_TOLERANCE × s`` of
    ``x``, where ``s`` is the largest magnitude in that row.  Stored matrices
    carry round-off where the geometry is degenerate (``0.4999999999999889``
    for 1/2, ``2.2e-14`` for 0); this rule recovers the geometry meant.
``snap=None``
    each float is its exact binary value, ``Fraction(x)``.

Every entry that the rule moved (``Fraction(x) != snapped``) is recorded.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from apo_sym.errors import InvalidInputError
from apo_sym.exact import as_rational, is_exact_number

__all__ = [
    "SNAP_TOLERANCE",
    "ExactMatrix",
    "SnappedEntry",
    "as_exact_matrix",
    "simplest_rational",
]

#: Relative tolerance of the default float → rational rule: a float may move by at most
#: this fraction of the largest magnitude in its row (unit: dimensionless, relative).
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
    # Stern–Brocot descent by continued fractions (0 < lo <= hi).
    floor = math.floor(lo)
    if floor == lo:
        return Fraction(floor)
    if floor + 1 <= hi:
        return Fraction(floor + 1)
    # lo and hi share the integer part: recurse on the reciprocals of the fractional parts.
    rest = _simplest_positive(1 / (hi - floor), 1 / (lo - floor))
    return floor + 1 / rest


def _is_float(value: Any) -> bool:
    if isinstance(value, bool):
        return False
    if isinstance(value, numbers.Real) and not is_exact_number(value):
        return True
    return type(value).__module__.startswith("sympy") and getattr(value, "is_Float", False)


def _entries(data: Any, name: str) -> list[list[Any]]:
    if hasattr(data, "tolist") and not isinstance(data, (list, tuple)):
        data = data.tolist()
    if isinstance(data, (str, bytes)) or not isinstance(data, Sequence):
        raise InvalidInputError(f"{name} must be a 2-D array of numbers, got {type(data).__name__}")
    rows = []
    for i, row in enumerate(data):
        if isinstance(row, (str, bytes)) or not isinstance(row, Sequence):
            raise InvalidInputError(f"{name} row {i} must be a sequence of numbers, got {row!r}")
        rows.append(list(row))
    return rows


def as_exact_matrix(
    data: Any, name: str, *, width: int | None = None, snap: float | None = SNAP_TOLERANCE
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
        The relative tolerance of the simplest-rational rule, or ``None`` for the floats'
        exact binary values.

    Examples
    --------
    >>> m = as_exact_matrix([[0.4999999999999889, 2.2e-14, -1.0]], "N")
    >>> m.rows
    ((Fraction(1, 2), Fraction(0, 1), Fraction(-1, 1)),)
    >>> [(e.row, e.col) for e in m.snapped]
    [(0, 0), (0, 1)]
    >>> as_exact_matrix([[0.5, 1]], "N", snap=None).rows
    ((Fraction(1, 2), Fraction(1, 1)),)
    """
    if snap is not None and (
        isinstance(snap, bool)
        or not isinstance(snap, numbers.Real)
        or not math.isfinite(snap)
        or not 0 <= snap < 1
    ):
        raise InvalidInputError(f"snap must be None or a tolerance in [0, 1), got {snap!r}")
    raw = _entries(data, name)
    out, moved, had_floats = [], [], False
    for i, row in enumerate(raw):
        if width is not None and len(row) != width:
            raise InvalidInputError(f"{name} row {i} must have {width} entries, got {len(row)}")
        if width is None and out and len(row) != len(out[0]):
            raise InvalidInputError(f"{name} rows must have one length; row {i} has {len(row)}")
        floats = [_is_float(v) for v in row]
        values = []
        for j, (v, is_f) in enumerate(zip(row, floats, strict=True)):
            if is_f:
                f = float(v)
                if not math.isfinite(f):
                    raise InvalidInputError(f"{name}[{i}][{j}] must be finite, got {f!r}")
                values.append(Fraction(f))
            else:
                try:
                    values.append(as_rational(v, f"{name}[{i}][{j}]"))
                except InvalidInputError:
                    raise
        if any(floats):
            had_floats = True
            if snap is not None:
                scale = max((abs(v) for v in values), default=Fraction(0))
                width_ = scale * Fraction(snap)
                for j, is_f in enumerate(floats):
                    if not is_f:
                        continue
                    q = simplest_rational(values[j] - width_, values[j] + width_)
                    if q != values[j]:
                        moved.append(SnappedEntry(name, i, j, float(values[j]), q))
                        values[j] = q
        out.append(tuple(values))
    if not had_floats:
        rule = "exact input"
    elif snap is None:
        rule = "exact binary value of each float"
    else:
        rule = f"simplest rational within {snap:g} x the row's largest magnitude"
    return ExactMatrix(tuple(out), rule, tuple(moved), had_floats)
