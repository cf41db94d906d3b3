"""Planar vertex-on-line contacts and their validation.

A :class:`Contact` is a point ``p`` and a normal ``n`` pointing from the
environment into the manipulated object (the direction the object may move
away).  Coordinates are stored exactly (:class:`~fractions.Fraction`) when all
four are exact, otherwise as finite floats; :attr:`Contact.exact` says which.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from apo_sym.errors import ApoSymError, InexactInputError, InvalidContactError
from apo_sym.exact import as_rational, is_exact_number, parse_rational, rational_str

__all__ = ["Contact", "ContactLike", "as_contacts", "contact_row"]

Number = Fraction | float


def _coerce_number(value: Any, what: str) -> Number:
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


def _coerce_pair(value: Any, what: str) -> tuple[Any, Any]:
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise InvalidContactError(
            f"{what} must be a pair of numbers (x, y), got {type(value).__name__} {value!r}"
        )
    items = tuple(value)
    if len(items) != 2:
        raise InvalidContactError(f"{what} must have 2 coordinates (x, y), got {len(items)}")
    return items


@dataclass(frozen=True, slots=True)
class Contact:
    """A vertex-on-line contact: ``point`` and outward ``normal`` (need not be unit).

    Parameters
    ----------
    point, normal
        Pairs of numbers.  int, Fraction and sympy rationals are kept exact; if any
        of the four coordinates is a float, all are stored as floats.

    Examples
    --------
    >>> from fractions import Fraction
    >>> c = Contact(point=(1, Fraction(1, 2)), normal=(0, 2))
    >>> c.exact, c.row
    (True, (Fraction(0, 1), Fraction(2, 1), Fraction(2, 1)))
    >>> Contact(point=(0, 0), normal=(0, 0))
    Traceback (most recent call last):
    ...
    apo_sym.errors.InvalidContactError: contact normal must be non-zero, got (0, 0)
    """

    point: tuple[Number, Number]
    normal: tuple[Number, Number]

    def __post_init__(self) -> None:
        px, py = _coerce_pair(self.point, "contact point")
        nx, ny = _coerce_pair(self.normal, "contact normal")
        values = [
            _coerce_number(v, f"contact {name}")
            for v, name in ((px, "point x"), (py, "point y"), (nx, "normal x"), (ny, "normal y"))
        ]
        if not all(isinstance(v, Fraction) for v in values):
            values = [float(v) for v in values]
        if values[2] == 0 and values[3] == 0:
            raise InvalidContactError(f"contact normal must be non-zero, got ({nx}, {ny})")
        object.__setattr__(self, "point", (values[0], values[1]))
        object.__setattr__(self, "normal", (values[2], values[3]))

    @property
    def exact(self) -> bool:
        """True when the coordinates are exact rationals."""
        return isinstance(self.point[0], Fraction)

    @property
    def row(self) -> tuple[Number, Number, Number]:
        """The contact row ``(nx, ny, px·ny − py·nx)``: feasible twists satisfy ``row · x ≥ 0``."""
        return contact_row(self)

    def flipped(self) -> Contact:
        """The same contact with its normal reversed."""
        return Contact(self.point, (-self.normal[0], -self.normal[1]))

    def as_list(self) -> list[Number]:
        """``[px, py, nx, ny]``."""
        return [*self.point, *self.normal]

    def as_strings(self) -> list[str]:
        """``[px, py, nx, ny]`` as exact rational strings: the certificates' contact format.

        >>> Contact((Fraction(1, 2), 0), (0, 3)).as_strings()
        ['1/2', '0', '0', '3']

        Raises
        ------
        InexactInputError
            For a float contact: certificates hold exact coordinates only.
        """
        if not self.exact:
            raise InexactInputError(f"a certificate needs an exact contact, got {self}")
        return [rational_str(x) for x in self.as_list()]

    @classmethod
    def from_strings(cls, item: Any) -> Contact:
        """The reader of :meth:`as_strings`: ``[px, py, nx, ny]`` rational strings.

        >>> Contact.from_strings(["1/2", "0", "0", "3"]) == Contact((Fraction(1, 2), 0), (0, 3))
        True

        Raises
        ------
        InvalidContactError
            If *item* is not four rational strings (or numbers) making a valid contact.
        """
        if not isinstance(item, (list, tuple)) or len(item) != 4:
            raise InvalidContactError(f"a witness contact is [px, py, nx, ny], got {item!r}")
        px, py, nx, ny = (parse_rational(str(v), "witness coordinate") for v in item)
        return cls((px, py), (nx, ny))


ContactLike = Contact | Sequence[Sequence[Any]]


def contact_row(contact: Contact) -> tuple[Number, Number, Number]:
    """The row of *contact*, evaluated with the function compiled from the screw derivation."""
    from apo_sym.core.screw import contact_row_function

    a, b, c = contact_row_function("exact")(*contact.point, *contact.normal)
    return (a, b, c)


def as_contacts(contacts: Iterable[ContactLike]) -> tuple[Contact, ...]:
    """Validate an iterable of contacts or ``((px, py), (nx, ny))`` pairs.

    Raises
    ------
    InvalidContactError
        Naming the offending item's index.
    """
    if isinstance(contacts, (str, bytes, Contact)) or not isinstance(contacts, Iterable):
        raise InvalidContactError(
            f"contacts must be an iterable of contacts, got {type(contacts).__name__}"
        )
    out = []
    for index, item in enumerate(contacts):
        if isinstance(item, Contact):
            out.append(item)
            continue
        try:
            if isinstance(item, (str, bytes)) or not isinstance(item, Iterable):
                raise InvalidContactError(
                    f"expected Contact or ((px, py), (nx, ny)), got {type(item).__name__}"
                )
            parts = tuple(item)
            if len(parts) != 2:
                raise InvalidContactError(
                    f"expected a (point, normal) pair, got {len(parts)} items"
                )
            out.append(Contact(point=parts[0], normal=parts[1]))
        except ApoSymError as exc:
            raise type(exc)(f"contact {index}: {exc}") from None
    return tuple(out)
