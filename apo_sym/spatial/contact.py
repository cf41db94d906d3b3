"""Spatial point contacts ``(p, n)`` in R³ and their 6-D rows ``(n, p × n)``.

A :class:`SpatialContact` is a point and a normal pointing from the environment into
the manipulated object.  Vertex–face, face–vertex and edge–edge contacts all have this
form (for edge–edge, ``n`` is the oriented cross product of the two edge directions).
Coordinates are kept exact (:class:`~fractions.Fraction`) when all six are exact;
otherwise all six are stored as finite floats and :attr:`SpatialContact.exact` is False.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from apo_sym.core.contact import as_float, read_contacts, read_coordinates
from apo_sym.errors import InvalidContactError
from apo_sym.exact import as_rational, is_exact_number

__all__ = ["SpatialContact", "SpatialContactLike", "as_spatial_contacts", "spatial_row"]

Number = Fraction | float
SpatialContactLike = Any
"""A :class:`SpatialContact` or a pair ``(point, normal)`` of 3-sequences."""


def _number(value: Any, what: str) -> Number:
    if is_exact_number(value):
        return as_rational(value, what)
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        out = float(value)
    elif type(value).__module__.startswith("sympy") and getattr(value, "is_Float", False):
        out = float(value)
    else:
        raise InvalidContactError(f"{what} must be a number, got {type(value).__name__} {value!r}")
    if not math.isfinite(out):
        raise InvalidContactError(f"{what} must be finite, got {out!r}")
    return out


def _triple(value: Any, what: str) -> tuple[Any, Any, Any]:
    x, y, z = read_coordinates(value, 3, what)
    return x, y, z


def spatial_row(point: Sequence[Fraction], normal: Sequence[Fraction]) -> tuple[Fraction, ...]:
    """The exact row ``(n, p × n)`` of a contact (compiled from the sympy derivation).

    >>> [str(x) for x in spatial_row((0, 0, 1), (1, 0, 0))]
    ['1', '0', '0', '0', '1', '0']
    """
    from apo_sym.spatial.screw import spatial_row_function

    p = [Fraction(x) for x in point]
    n = [Fraction(x) for x in normal]
    return tuple(Fraction(v) for v in spatial_row_function()(*p, *n))


@dataclass(frozen=True, slots=True)
class SpatialContact:
    """A point contact in R³: ``point`` and ``normal`` (from environment into object).

    Parameters
    ----------
    point, normal
        Three numbers each.  int, Fraction and sympy rationals stay exact; if any of
        the six is a float, all six are stored as floats.

    Examples
    --------
    >>> c = SpatialContact((0, 0, 0), (0, 0, 1))
    >>> c.exact, [str(x) for x in c.row]
    (True, ['0', '0', '1', '0', '0', '0'])
    >>> SpatialContact((0, 0, 0), (0, 0, 0))
    Traceback (most recent call last):
    ...
    apo_sym.errors.InvalidContactError: contact normal must be non-zero, got (0, 0, 0)
    """

    point: tuple[Number, Number, Number]
    normal: tuple[Number, Number, Number]

    def __post_init__(self) -> None:
        p = _triple(self.point, "contact point")
        n = _triple(self.normal, "contact normal")
        values = [_number(v, "contact coordinate") for v in (*p, *n)]
        if not all(isinstance(v, Fraction) for v in values):  # 10**400 next to 0.5: refused
            values = [as_float(v, "contact coordinate") for v in values]
        if not any(values[3:]):
            shown = ", ".join(str(int(v)) if v == int(v) else str(v) for v in values[3:])
            raise InvalidContactError(f"contact normal must be non-zero, got ({shown})")
        object.__setattr__(self, "point", tuple(values[:3]))
        object.__setattr__(self, "normal", tuple(values[3:]))

    @property
    def exact(self) -> bool:
        """True when all six coordinates are exact rationals."""
        return isinstance(self.point[0], Fraction)

    @property
    def row(self) -> tuple[Fraction, ...]:
        """The exact 6-D row ``(n, p × n)``.

        Float coordinates enter with their exact binary values
        (``Fraction(0.1) == Fraction(3602879701896397, 36028797018963968)``): nothing is
        rounded after the input.
        """
        return spatial_row([Fraction(x) for x in self.point], [Fraction(x) for x in self.normal])

    def as_strings(self) -> list[str]:
        """The six coordinates as exact rational strings (floats by their binary value)."""
        out = []
        for v in (*self.point, *self.normal):
            f = Fraction(v)
            out.append(str(f.numerator) if f.denominator == 1 else f"{f.numerator}/{f.denominator}")
        return out


def as_spatial_contacts(contacts: Iterable[SpatialContactLike]) -> tuple[SpatialContact, ...]:
    """Coerce contacts or ``(point, normal)`` pairs to a tuple of :class:`SpatialContact`.

    >>> as_spatial_contacts([((0, 0, 0), (0, 0, 1))])[0].normal
    (Fraction(0, 1), Fraction(0, 1), Fraction(1, 1))
    """
    return read_contacts(contacts, SpatialContact, kind=SpatialContact)
