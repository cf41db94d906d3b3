"""Modes of point contacts, planar ``((px, py), (nx, ny))`` or spatial (3-D points and normals).

Rows follow the project's conventions (:doc:`/conventions`, :doc:`/modes`):

* planar: the contact row ``(nx, ny, px·ny − py·nx)`` on twists ``(vx, vy, ω)``;
  with friction one tangent ``t = (ny, −nx)`` turned into a row the same way, so
  ``+`` (letter ``r``) means the object's contact point slides along ``+t``;
* spatial: the row ``(n, p × n)`` on twists ``(v, ω)`` (the point velocity is
  ``v + ω × p``); with friction ``planes = K`` tangent rows ``(d_j, p × d_j)``
  for directions ``d_j`` in the tangent plane, ``K`` lines through the normal
  (the polyhedral friction cone's sliding planes), see
  :func:`~apo_sym.modes.tangent_directions`.

Normals point from the environment into the object.  Float coordinates are made
exact by the rule of :func:`apo_sym.modes.matrix.as_exact_matrix`: each normal by
its own proportions (a normal is a direction), the points by their ratios to the
largest coordinate of the configuration (a uniform scaling of the scene changes no
mode).  The contacts are read as :func:`apo_sym.classify` reads them
(:func:`apo_sym.core.contact.as_contacts` for planar contacts: a contact with a float
coordinate is numeric, an endless iterator is refused).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable, Mapping, Sequence, Set, Sized
from fractions import Fraction
from typing import Any

from apo_sym.core.contact import CONTACT_ITERATOR_LIMIT, Contact, as_contacts, read_coordinates
from apo_sym.errors import ApoSymError, InvalidContactError, InvalidInputError
from apo_sym.exact import as_rational
from apo_sym.linalg import cross2, cross3, dot
from apo_sym.modes.enumeration import ModeSet, modes_of_rows
from apo_sym.modes.matrix import SNAP_TOLERANCE, as_exact_matrix
from apo_sym.modes.tangents import PLANES_LIMIT, tangent_directions

__all__ = [
    "contact_modes",
    "exact_vector",
    "planar_rows",
    "spatial_rows",
]

Row = tuple[Fraction, ...]


def exact_vector(value: Any, dimension: int, what: str) -> tuple[Fraction, ...]:
    """The *dimension* coordinates of *value* as exact rationals, read boundedly.

    A float is its exact binary value (these rows are built from coordinates
    already made exact; no rounding happens here).

    >>> exact_vector(iter([1, Fraction(1, 2), 0.25]), 3, "point")
    (Fraction(1, 1), Fraction(1, 2), Fraction(1, 4))

    Raises
    ------
    InvalidContactError
        For anything but *dimension* numbers (an endless iterator among them).
    InvalidInputError
        For a coordinate that is not a finite number.
    """
    return tuple(_exact(v, what) for v in read_coordinates(value, dimension, what))


def _exact(value: Any, what: str) -> Fraction:
    kind = type(value)
    binary = isinstance(value, float) or (
        kind.__module__ == "numpy" and kind.__name__.startswith("float")
    )
    if binary and math.isfinite(value):
        return Fraction(float(value))
    return as_rational(value, what)


def _bounded(values: Any, what: str) -> list[Any]:
    """At most PLANES_LIMIT items of *values* (explicit tangent directions)."""
    if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
        raise InvalidInputError(f"{what} must be a list of 3-vectors, got {type(values).__name__}")
    items = list(itertools.islice(values, PLANES_LIMIT + 1))
    if len(items) > PLANES_LIMIT:
        raise InvalidInputError(f"more than PLANES_LIMIT = {PLANES_LIMIT} {what}")
    return items


def planar_rows(point: Any, normal: Any) -> tuple[tuple[Fraction, ...], tuple[Fraction, ...]]:
    """The planar contact row and tangent row of exact coordinates.

    >>> [[int(v) for v in r] for r in planar_rows((1, 0), (0, 1))]
    [[0, 1, 1], [1, 0, 0]]

    Raises
    ------
    InvalidInputError
        For a point or normal that is not two finite numbers.
    """
    px, py = exact_vector(point, 2, "point")
    nx, ny = exact_vector(normal, 2, "normal")
    tx, ty = ny, -nx
    return (nx, ny, cross2((px, py), (nx, ny))), (tx, ty, cross2((px, py), (tx, ty)))


def spatial_rows(
    point: Any, normal: Any, planes: int = 0, *, directions: Sequence[Any] | None = None
) -> tuple[tuple[Fraction, ...], list]:
    """The spatial contact row ``(n, p × n)`` and ``planes`` tangent rows ``(d, p × d)``.

    The directions ``d`` are :func:`~apo_sym.modes.tangent_directions` of the normal,
    or the given *directions* (exact 3-vectors orthogonal to the normal; *planes* is
    then ignored): another enumerator's tangent frame.

    >>> row, tangents = spatial_rows((1, 0, 0), (0, 0, 1), 1)
    >>> [int(v) for v in row], [[int(v) for v in t] for t in tangents]
    ([0, 0, 1, 0, -1, 0], [[-1, 0, 0, 0, 0, 0]])
    >>> [[int(v) for v in t] for t in spatial_rows((0, 0, 1), (1, 0, 0), directions=[(0, 0, 1)])[1]]
    [[0, 0, 1, 0, 0, 0]]

    Raises
    ------
    InvalidInputError
        For a point or normal that is not three finite numbers, or a direction that
        is not a 3-vector orthogonal to the normal.
    """
    p = exact_vector(point, 3, "point")
    n = exact_vector(normal, 3, "normal")
    row = (*n, *cross3(p, n))
    if directions is not None:
        chosen = []
        for d in _bounded(directions, "tangent directions"):
            d = exact_vector(d, 3, "tangent direction")
            if not any(d) or dot(d, n) != 0:
                raise InvalidInputError(
                    f"a tangent direction must be a non-zero 3-vector orthogonal to the "
                    f"normal {tuple(map(str, n))}, got {tuple(map(str, d))}"
                )
            chosen.append(d)
    else:
        chosen = tangent_directions(n, planes) if planes else []
    return row, [(*d, *cross3(p, d)) for d in chosen]


def _split_contacts(contacts: Any) -> tuple[list[Any], list[Any], int]:
    """Points, normals and the dimension (2 or 3) of contact-like input, read boundedly.

    Planar input is read by :func:`apo_sym.core.contact.as_contacts`, the reader of
    :func:`apo_sym.classify` (Contact objects, pairs, masked arrays; an endless
    iterator is refused after ``CONTACT_ITERATOR_LIMIT`` items); the first item
    decides between planar and spatial.
    """
    if isinstance(contacts, (str, bytes, Contact, Set, Mapping)) or not isinstance(
        contacts, Iterable
    ):
        raise InvalidContactError(
            f"contacts must be an iterable of contacts, in order (a list or tuple), "
            f"got {type(contacts).__name__}"
        )
    if type(contacts).__module__.startswith("numpy.ma"):  # masked arrays are planar
        return _planar_contacts(contacts)
    it = iter(contacts)
    head = list(itertools.islice(it, 1))
    if not head:
        raise InvalidContactError("contact_modes needs at least one contact")
    first = _pair(head[0], 0)  # read once: the item may hold iterators
    # A sized input stays sized (as_contacts bounds only iterators without a length).
    items: Iterable[Any] = (
        [first, *it] if isinstance(contacts, Sized) else itertools.chain([first], it)
    )
    if isinstance(first, Contact) or len(first[0]) == 2:
        return _planar_contacts(items)
    return _spatial_contacts(items)


def _pair(item: Any, index: int) -> tuple[list[Any], list[Any]] | Contact:
    """A contact item as ``(point, normal)`` lists, each read no further than 4 entries."""
    if isinstance(item, Contact):
        return item
    try:
        if isinstance(item, (str, bytes, Set, Mapping)) or not isinstance(item, Iterable):
            raise InvalidContactError(f"expected a (point, normal) pair, got {item!r}")
        parts = list(itertools.islice(item, 3))
        if len(parts) != 2:
            got = "more than 2" if len(parts) == 3 else str(len(parts))
            raise InvalidContactError(f"expected a (point, normal) pair, got {got} items")
        point, normal = (_coordinates(v) for v in parts)
    except ApoSymError as exc:
        raise type(exc)(f"contact {index}: {exc}") from None
    return point, normal


def _coordinates(value: Any) -> list[Any]:
    if isinstance(value, (str, bytes, Set, Mapping)) or not isinstance(value, Iterable):
        raise InvalidContactError("point and normal must be sequences of numbers")
    coords = list(itertools.islice(value, 4))
    if len(coords) not in (2, 3):
        got = "more than 3" if len(coords) == 4 else str(len(coords))
        raise InvalidContactError(f"a point or normal must have 2 or 3 coordinates, got {got}")
    return coords


def _planar_contacts(items: Any) -> tuple[list[Any], list[Any], int]:
    planar = as_contacts(items)
    if not planar:
        raise InvalidContactError("contact_modes needs at least one contact")
    return [list(c.point) for c in planar], [list(c.normal) for c in planar], 2


def _spatial_contacts(items: Iterable[Any]) -> tuple[list[Any], list[Any], int]:
    points, normals = [], []
    # The bound of the planar reader (CONTACT_ITERATOR_LIMIT), for spatial contacts.
    for index, item in enumerate(itertools.islice(items, CONTACT_ITERATOR_LIMIT + 1)):
        if index == CONTACT_ITERATOR_LIMIT:
            raise InvalidContactError(
                f"the contacts iterator gave more than CONTACT_ITERATOR_LIMIT = "
                f"{CONTACT_ITERATOR_LIMIT} items (endless?); pass a list"
            )
        pair = _pair(item, index)
        if isinstance(pair, Contact) or len(pair[0]) != 3 or len(pair[1]) != 3:
            raise InvalidContactError(
                f"contact {index}: contacts mix planar (2-D) and spatial (3-D) coordinates"
            )
        points.append(pair[0])
        normals.append(pair[1])
    return points, normals, 3


def contact_modes(
    contacts: Iterable[Any],
    *,
    friction: bool = False,
    planes: int | None = None,
    include_zero: bool = True,
    include_separating: bool = True,
    snap: float | None = SNAP_TOLERANCE,
    cs: str | None = None,
) -> ModeSet:
    """The contact modes of planar or spatial point contacts, exactly, with witnesses.

    Parameters
    ----------
    contacts
        Planar: :class:`~apo_sym.Contact` objects or ``((px, py), (nx, ny))`` pairs
        (twists ``(vx, vy, ω)``).  Spatial: ``((px, py, pz), (nx, ny, nz))`` pairs
        (twists ``(v, ω)``).
    friction
        Also split kept contacts into sticking and sliding (ss modes).
    planes
        Spatial only: sliding planes per contact, ``1 <= K <= PLANES_LIMIT`` (default 2 with
        friction; exact directions for 1, 2 and 4, rational ones within
        :data:`~apo_sym.modes.tangents.TANGENT_ANGLE_TOLERANCE` of ``π/K`` apart
        otherwise: :func:`~apo_sym.modes.tangent_directions`).  Giving it implies
        ``friction``.
    include_zero, include_separating, snap, cs
        As for :func:`~apo_sym.modes.enumerate_modes` (*cs*: only the sliding modes
        of that cs mode, computed on demand).

    Returns
    -------
    ModeSet
        Rows in the project's ``"ge"`` convention.  For planar contacts each mode's
        :attr:`~apo_sym.modes.Mode.state` names the contact state of its kept
        contacts, and with friction :meth:`~apo_sym.modes.ModeSet.letters` gives the
        s/f/r/l strings.

    Examples
    --------
    A box on a table on two vertices:

    >>> ms = contact_modes([((0, 0), (0, 1)), ((1, 0), (0, 1))])
    >>> [(m.contacts, m.state) for m in ms]
    [('00', 'A1'), ('0-', 'A'), ('-0', 'A'), ('--', 'S')]
    >>> sorted(contact_modes([((0, 0), (0, 1)), ((1, 0), (0, 1))], friction=True).letters())
    ['ff', 'fs', 'll', 'ls', 'rr', 'rs', 'sf', 'sl', 'sr', 'ss']

    A cube on a table (4 vertex contacts) with 2 sliding planes:

    >>> cube = [((x, y, 0), (0, 0, 1)) for x in (0, 1) for y in (0, 1)]
    >>> len(contact_modes(cube)), len(contact_modes(cube, planes=2))
    (10, 196)
    """
    if not isinstance(friction, bool):
        raise InvalidInputError(f"friction must be True or False, got {friction!r}")
    points, normals, dim = _split_contacts(contacts)
    pm = as_exact_matrix(points, "points", snap=snap, scale="matrix")
    nm = as_exact_matrix(normals, "normals", snap=snap)
    for i, nv in enumerate(nm.rows):
        if not any(nv):
            raise InvalidContactError(f"contact {i}: normal must be non-zero, got {normals[i]}")
    rule = pm.rule if pm.had_floats else nm.rule
    snapped = pm.snapped + nm.snapped
    if dim == 2:
        rows, tangents, states = _planar_problem(pm.rows, nm.rows, friction, planes)
    else:
        rows, tangents = _spatial_problem(pm.rows, nm.rows, friction, planes)
        states = None
    return modes_of_rows(
        rows,
        tangents,
        feasible="ge",
        include_zero=include_zero,
        include_separating=include_separating,
        rule=rule,
        snapped=snapped,
        states=states,
        cs=cs,
    )


def _planar_problem(
    points: Sequence[Sequence[Fraction]],
    normals: Sequence[Sequence[Fraction]],
    friction: bool,
    planes: int | None,
) -> tuple[list[Row], list[Row], Callable[[str], str]]:
    """Rows, tangent rows (with friction) and the state namer of exact planar contacts."""
    if planes is not None:
        raise InvalidInputError("planes applies to spatial contacts only (planar: one tangent)")
    pairs = [planar_rows(p, n) for p, n in zip(points, normals, strict=True)]
    tangents = [t for _, t in pairs] if friction else []
    return [r for r, _ in pairs], tangents, _state_namer(list(zip(points, normals, strict=True)))


def _spatial_problem(
    points: Sequence[Sequence[Fraction]],
    normals: Sequence[Sequence[Fraction]],
    friction: bool,
    planes: int | None,
) -> tuple[list[Row], list[Row]]:
    """Rows and ``planes`` tangent rows per contact (2 by default with friction), exact."""
    if planes is not None:
        if isinstance(planes, bool) or not isinstance(planes, int) or planes < 1:
            raise InvalidInputError(f"planes must be an int >= 1, got {planes!r}")
        friction = True
    k = (2 if planes is None else planes) if friction else 0
    rows, tangents = [], []
    for p, n in zip(points, normals, strict=True):
        r, ts = spatial_rows(p, n, k)
        rows.append(r)
        tangents.extend(ts)
    return rows, tangents


def _state_namer(exact: list[tuple[Any, Any]]) -> Callable[[str], str]:
    """The name of the contact state of a cs string's kept contacts (cached per string)."""
    from apo_sym.core.classification import classify

    cache: dict[str, str] = {}

    def name(cs: str) -> str:
        if cs not in cache:
            kept = [(p, n) for (p, n), c in zip(exact, cs, strict=True) if c == "0"]
            cache[cs] = classify(kept).name
        return cache[cs]

    return name
