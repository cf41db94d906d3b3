"""Planar vertex-on-line contacts and their validation.

A :class:`Contact` is a point ``p`` and a normal ``n`` pointing from the
environment into the manipulated object (the direction the object may move
away).  Coordinates are stored exactly (:class:`~fractions.Fraction`) when all
four are exact, otherwise as finite floats; :attr:`Contact.exact` says which.

Mixed contacts: a contact with any float coordinate is a *numeric* contact, and
its exact coordinates are rounded to the nearest float (as ``float(x)`` does);
so are the exact contacts of a configuration that has a float contact.
An exact coordinate too large for a float (``10**400``) cannot be rounded and
gives an :class:`~apo_sym.errors.InvalidContactError`; write all four
coordinates exactly to keep such a contact on the exact path.

Points and normals are finite ordered pairs: sets and mappings (no order) are
refused, and an iterator is read no further than its third item.  A NumPy
masked array of contacts (shape ``(m, 2, 2)``) is honoured: a fully masked
contact is absent, a partly masked one is refused.
"""

from __future__ import annotations

import itertools
import math
import numbers
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence, Set, Sized
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, TypeVar

from apo_sym.errors import ApoSymError, InexactInputError, InvalidContactError
from apo_sym.exact import as_rational, is_exact_number, parse_rational, rational_str

__all__ = [
    "CONTACT_ITERATOR_LIMIT",
    "Contact",
    "ContactLike",
    "as_contacts",
    "as_float",
    "contact_row",
    "read_contacts",
    "read_coordinates",
]

#: Most contacts read from an iterable without a length (a generator): an endless
#: iterator (``itertools.repeat(c)``) is refused after this many, not read forever.
CONTACT_ITERATOR_LIMIT = 100_000

Number = Fraction | float
T = TypeVar("T")


def _coerce_number(value: Any, what: str) -> Number:
    if is_exact_number(value):
        try:
            return as_rational(value, what)
        except ApoSymError as exc:
            raise InvalidContactError(str(exc)) from None
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        pass
    elif type(value).__module__.startswith("sympy") and getattr(value, "is_Float", False):
        pass
    else:
        raise InvalidContactError(
            f"{what} must be a number, got {type(value).__name__} {_short(value)}"
        )
    try:
        out = float(value)
    except (OverflowError, ValueError, TypeError):
        out = math.nan
    if not math.isfinite(out):
        raise InvalidContactError(f"{what} must be finite, got {_short(value)}")
    return out


def as_float(value: Number, what: str) -> float:
    """An exact coordinate of a numeric contact, rounded to the nearest float.

    >>> as_float(Fraction(1, 2), "x")
    0.5

    Raises
    ------
    InvalidContactError
        For a value too large for a float (``10**400``), instead of OverflowError.
    """
    try:
        return float(value)
    except OverflowError:
        raise InvalidContactError(
            f"{what} = {_short(value)} is too large for a float, and the contact or its "
            "configuration has a float coordinate (numeric); give every coordinate exactly"
        ) from None


def _short(value: Any, limit: int = 60) -> str:
    """``repr(value)`` cut to *limit* characters (huge numbers make one short line)."""
    try:
        out = str(value) if isinstance(value, Fraction) else repr(value)
    except ValueError:  # an int of more digits than Python prints
        return f"<{type(value).__name__} of more than {sys.get_int_max_str_digits()} digits>"
    return out if len(out) <= limit else f"{out[: limit - 5]}...{out[-1]} ({len(out)} characters)"


def _unordered(value: Any) -> bool:
    return isinstance(value, (Set, Mapping))


def _coerce_pair(value: Any, what: str) -> tuple[Any, Any]:
    x, y = read_coordinates(value, 2, what)
    return x, y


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
            names = ("point x", "point y", "normal x", "normal y")
            values = [as_float(v, f"contact {n}") for v, n in zip(values, names, strict=True)]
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

    def as_floats(self) -> tuple[float, float, float, float]:
        """``(px, py, nx, ny)`` as floats: how a numeric configuration sees this contact.

        >>> Contact((Fraction(1, 2), 0), (0, 3)).as_floats()
        (0.5, 0.0, 0.0, 3.0)

        Raises
        ------
        InvalidContactError
            For an exact coordinate too large for a float (e.g. ``10**400``).
        """
        names = ("point x", "point y", "normal x", "normal y")
        px, py, nx, ny = (
            as_float(v, f"contact {n}") for v, n in zip(self.as_list(), names, strict=True)
        )
        return (px, py, nx, ny)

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
        return [rational_str(Fraction(x)) for x in self.as_list()]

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
        Naming the offending item's index; also for sets and mappings (their order
        is undefined) and for iterators longer than :data:`CONTACT_ITERATOR_LIMIT`.
    """
    return read_contacts(contacts, Contact, kind=Contact)


def read_contacts(
    contacts: Any, make: Callable[[Any, Any], T], *, kind: type | tuple[type, ...] = ()
) -> tuple[T, ...]:
    """The one bounded reader of contact-like input, for every entry point.

    Reads *contacts* (a list, tuple, array or bounded iterator of ``(point, normal)``
    pairs, or of instances of *kind*, which pass through) and builds each pair with
    ``make(point, normal)``; an error of ``make`` is re-raised naming the item's index.
    Nothing unbounded is consumed: an iterator of contacts stops after
    :data:`CONTACT_ITERATOR_LIMIT` items and an item after 3 parts (see
    :func:`read_coordinates` for the coordinates).

    >>> read_contacts([((0, 0), (0, 1))], lambda p, n: (tuple(p), tuple(n)))
    (((0, 0), (0, 1)),)

    Raises
    ------
    InvalidContactError
        Naming the offending item's index; also for sets and mappings (their order
        is undefined) and for iterators longer than :data:`CONTACT_ITERATOR_LIMIT`.
    """
    if isinstance(contacts, (str, bytes)) or (kind and isinstance(contacts, kind)):
        raise InvalidContactError(
            "contacts must be an iterable of contacts, in order (a list or tuple), "
            f"got {type(contacts).__name__}"
        )
    if not isinstance(contacts, Iterable) or _unordered(contacts):
        raise InvalidContactError(
            f"contacts must be an iterable of contacts, in order (a list or tuple), "
            f"got {type(contacts).__name__}"
        )
    if _is_masked(contacts):
        contacts = _unmasked(contacts)
    if not isinstance(contacts, Sized):
        contacts = tuple(itertools.islice(contacts, CONTACT_ITERATOR_LIMIT + 1))
        if len(contacts) > CONTACT_ITERATOR_LIMIT:
            raise InvalidContactError(
                f"the contacts iterator gave more than CONTACT_ITERATOR_LIMIT = "
                f"{CONTACT_ITERATOR_LIMIT} items (endless?); pass a list"
            )
    out: list[T] = []
    for index, item in enumerate(contacts):
        if kind and isinstance(item, kind):
            out.append(item)  # type: ignore[arg-type]  # an instance of ``kind`` is a T
            continue
        try:
            if (
                isinstance(item, (str, bytes))
                or not isinstance(item, Iterable)
                or _unordered(item)
                or _is_masked(item)
            ):
                raise InvalidContactError(
                    f"expected {_kind_name(kind)} or a (point, normal) pair, got "
                    f"{type(item).__name__}"
                )
            parts = tuple(itertools.islice(item, 3))
            if len(parts) != 2:
                raise InvalidContactError(
                    "expected a (point, normal) pair, got "
                    + ("more than 2 items" if len(parts) == 3 else f"{len(parts)} items")
                )
            out.append(make(parts[0], parts[1]))
        except ApoSymError as exc:
            raise type(exc)(f"contact {index}: {exc}") from None
    return tuple(out)


def _kind_name(kind: type | tuple[type, ...]) -> str:
    kinds = kind if isinstance(kind, tuple) else (kind,)
    return " or ".join(k.__name__ for k in kinds) or "a contact"


def read_coordinates(value: Any, dimension: int, what: str) -> tuple[Any, ...]:
    """The *dimension* coordinates of a point or normal, read boundedly (at most one
    more than *dimension* items of an iterator are consumed).

    >>> read_coordinates(iter([1, 2, 3]), 3, "point")
    (1, 2, 3)

    Raises
    ------
    InvalidContactError
        For a string, a set or mapping, a non-iterable, or the wrong number of items.
    """
    names = "(x, y)" if dimension == 2 else "(x, y, z)"
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable) or _unordered(value):
        shape = "an ordered pair of" if dimension == 2 else f"an ordered sequence of {dimension}"
        raise InvalidContactError(
            f"{what} must be {shape} numbers {names}, got {type(value).__name__} {_short(value)}"
        )
    items = tuple(itertools.islice(value, dimension + 1))
    if len(items) != dimension:
        got = f"more than {dimension}" if len(items) > dimension else str(len(items))
        raise InvalidContactError(f"{what} must have {dimension} coordinates {names}, got {got}")
    return items


def _is_masked(value: Any) -> bool:
    return type(value).__module__.startswith("numpy.ma")


def _unmasked(contacts: Any) -> list[Any]:
    """The contacts of a masked array: fully masked contacts are absent."""
    import numpy as np

    data = np.ma.getdata(contacts)
    mask = np.ma.getmaskarray(contacts)
    if data.ndim != 3 or data.shape[1:] != (2, 2):
        raise InvalidContactError(
            f"a masked array of contacts must have shape (m, 2, 2), got {data.shape}"
        )
    out = []
    for index, (row, hidden) in enumerate(zip(data.tolist(), mask, strict=True)):
        if hidden.all():
            continue
        if hidden.any():
            raise InvalidContactError(
                f"contact {index}: partly masked (mask it whole to leave the contact out)"
            )
        out.append(row)
    return out
