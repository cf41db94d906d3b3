"""Classification of a contact configuration into one of the 18 states.

``classify`` decides the state with the compiled decision procedure of
:mod:`apo_sym.core.decision`: the signature ``(R, L, P, Λ)`` (rank of the contact rows,
lineality of the cone they generate, the same two for the normals) read off the
signs of a few minors.

* **Exact input** (int, Fraction, sympy rationals): the minors are computed in
  integer arithmetic after clearing each row's denominators, so the answer is
  exact and never rounds.
* **Float input** (any float coordinate): the numeric classifier
  (:func:`apo_sym.classify_batch`) decides, with the named, scale-aware
  tolerance ``tol``; the result says ``exact=False``.  A configuration within
  ``tol`` of a degenerate one is given the degenerate state.

The cones ``A*`` and ``A* ∩ T`` are computed with cddlib (:func:`polyhedral_cone`)
only when first asked for, and then cached.  For float input they are the exact
cones of the floats' exact binary values (``Fraction(x)`` for every
coordinate): the true cones of the numbers given, which near a degeneracy can
differ from the tolerant state (that is what the tolerance is for).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cached_property
from typing import Any

from apo_sym.core.cone import Cone, polyhedral_cone
from apo_sym.core.contact import Contact, ContactLike, as_contacts
from apo_sym.core.decision import (
    SIGNATURES,
    Decision,
    Signature,
    decide_rows,
    integer_row_function,
)
from apo_sym.core.states import State
from apo_sym.errors import ApoSymError

__all__ = ["OMEGA_ZERO", "Classification", "classify", "compiled_decision", "twist_cones"]

#: The equality ``ω = 0`` that cuts twist space down to the translation plane ``T``.
OMEGA_ZERO: tuple[int, int, int] = (0, 0, 1)

Coordinates = tuple[Any, Any, Any, Any]  # (px, py, nx, ny)


@dataclass(frozen=True)
class Classification:
    """The result of :func:`classify`.

    Attributes
    ----------
    state
        The contact state.
    exact
        True: decided in exact arithmetic; False: by the numeric classifier.
    maintained
        Indices of the contacts that every feasible motion keeps closed.
    maintained_by_translations
        Indices of the contacts that every feasible translation keeps closed.
    tol
        The tolerance of a numeric decision (None when exact).
    """

    state: State
    exact: bool
    maintained: tuple[int, ...]
    maintained_by_translations: tuple[int, ...]
    tol: float | None = None
    _coordinates: tuple[Coordinates, ...] = field(default=(), repr=False)

    @cached_property
    def contacts(self) -> tuple[Contact, ...]:
        """The validated contacts, in input order."""
        return tuple(Contact((px, py), (nx, ny)) for px, py, nx, ny in self._coordinates)

    @cached_property
    def _cones(self) -> tuple[Cone, Cone]:
        return twist_cones(self.contacts)

    @property
    def astar(self) -> Cone:
        """The cone ``A*`` of feasible twists ``(vx, vy, ω)`` (computed on first use)."""
        return self._cones[0]

    @property
    def translations(self) -> Cone:
        """The cone ``A* ∩ T`` of feasible pure translations (embedded with ``ω = 0``)."""
        return self._cones[1]

    @property
    def name(self) -> str:
        """The state's name, e.g. ``"A1"``."""
        return self.state.value

    @property
    def rank(self) -> int:
        """Rank of the contact rows, ``3 − lineality_dim(A*)``."""
        return self.state.info.rank

    @property
    def astar_face_dims(self) -> tuple[int, ...]:
        """Face dimensions of ``A*``."""
        return self.state.info.astar_face_dims

    @property
    def t_face_dims(self) -> tuple[int, ...]:
        """Face dimensions of ``A* ∩ T``."""
        return self.state.info.t_face_dims

    def __str__(self) -> str:
        return self.name


def twist_cones(contacts: tuple[Contact, ...]) -> tuple[Cone, Cone]:
    """The exact cones ``A*`` and ``A* ∩ T`` of validated contacts.

    Float coordinates are taken at their exact binary values (``Fraction(x)``).
    """
    row = _exact_row_function()
    rows = [row(*(Fraction(v) for v in c.as_list())) for c in contacts]
    astar = polyhedral_cone(rows, ambient_dim=3)
    translations = polyhedral_cone(rows, equalities=[OMEGA_ZERO], ambient_dim=3)
    return astar, translations


def _exact_row_function() -> Callable[..., Any]:
    from apo_sym.core.screw import contact_row_function

    return contact_row_function("exact")


_SEQUENCES = (list, tuple)
_EXACT_TYPES = frozenset((int, Fraction))


def _plain_exact(contacts: Any) -> list[Coordinates] | None:
    """Coordinates of ``((px, py), (nx, ny))`` pairs of ints and Fractions, else None.

    A quick check of the common case; anything else (and every error) goes
    through :func:`~apo_sym.core.contact.as_contacts`.
    """
    if type(contacts) not in _SEQUENCES:
        return None
    out = []
    for item in contacts:
        if type(item) not in _SEQUENCES or len(item) != 2:
            return None
        point, normal = item
        if type(point) not in _SEQUENCES or type(normal) not in _SEQUENCES:
            return None
        if len(point) != 2 or len(normal) != 2:
            return None
        px, py = point
        nx, ny = normal
        if not {type(px), type(py), type(nx), type(ny)} <= _EXACT_TYPES or not (nx or ny):
            return None  # not plain exact, or a zero normal: the validator says why
        out.append((px, py, nx, ny))
    return out


def _integer_rows(coordinates: list[Coordinates]) -> list[list[int]]:
    row = integer_row_function()
    return [
        row(
            px.numerator,
            px.denominator,
            py.numerator,
            py.denominator,
            nx.numerator,
            nx.denominator,
            ny.numerator,
            ny.denominator,
        )
        for px, py, nx, ny in coordinates
    ]


def classify(contacts: Iterable[ContactLike], *, tol: float | None = None) -> Classification:
    """Classify a planar contact configuration.

    Parameters
    ----------
    contacts
        :class:`~apo_sym.Contact` objects or ``((px, py), (nx, ny))`` pairs.  Normals
        point from the environment into the manipulated object.  An empty iterable
        is state S.  With int, Fraction or sympy rational coordinates the decision
        is exact; if any coordinate is a float the numeric classifier decides.
    tol
        Tolerance of the numeric classifier (default
        :data:`apo_sym.core.numeric.DEFAULT_TOLERANCE`, see :mod:`apo_sym.core.numeric`); unused
        for exact input.

    Returns
    -------
    Classification

    Raises
    ------
    InvalidContactError
        For malformed contacts (zero normal, NaN/inf, wrong shape, non-numbers).
    InvalidInputError
        For a tolerance that is not 0 or a real number in ``[MIN_TOLERANCE, 1)``.

    Examples
    --------
    An L-shaped part resting on a table on two vertices:

    >>> r = classify([((0, 0), (0, 1)), ((3, 0), (0, 1))])
    >>> r.name, r.exact, r.rank, r.astar_face_dims, r.t_face_dims
    ('A1', True, 2, (1, 2, 3), (1, 2))
    >>> classify([]).name
    'S'

    The same with measured (float) coordinates, one vertex 1e-12 off the table:

    >>> r = classify([((0.0, 0.0), (0.0, 1.0)), ((3.0, 1e-12), (0.0, 1.0))])
    >>> r.name, r.exact, r.tol
    ('A1', False, 1e-09)
    """
    if tol is not None:  # validated even where exact input leaves it unused
        from apo_sym.core.numeric import check_tol

        tol = check_tol(tol)
    coordinates = _plain_exact(contacts)
    if coordinates is None:
        validated = as_contacts(contacts)
        coordinates = [(*c.point, *c.normal) for c in validated]
        if not all(c.exact for c in validated):
            return _classify_numeric(validated, tol)
    fast = _compiled(coordinates)
    if fast is not None:
        # the fields set directly: the same object the dataclass __init__ makes
        result = object.__new__(Classification)
        result.__dict__.update(
            state=SIGNATURES[fast[:4]],
            exact=True,
            maintained=_MASKS[fast[4]],
            maintained_by_translations=_MASKS[fast[5]],
            tol=None,
            _coordinates=tuple(coordinates),
        )
        return result
    decision = decide_rows(_integer_rows(coordinates))
    return Classification(
        decision.state,
        True,
        decision.maintained,
        decision.maintained_by_translations,
        None,
        tuple(map(tuple, coordinates)),
    )


_KERNEL: list[Any] = []  # the compiled kernel module (or None), imported on first use
_MASKS = tuple(tuple(i for i in range(10) if mask >> i & 1) for mask in range(1 << 10))


def _compiled(coordinates: list[Coordinates]) -> tuple[int, int, int, int, int, int] | None:
    if not _KERNEL:
        try:
            from apo_sym.core import _kernel
        except ImportError:
            _kernel = None  # type: ignore[assignment]
        _KERNEL.append(_kernel)
    kernel = _KERNEL[0]
    if kernel is None or len(coordinates) > kernel.EXACT_MAX_M:
        return None
    return kernel.decide_exact(coordinates)


def compiled_decision(coordinates: list[Coordinates]) -> Decision | None:
    """The decision of :func:`~apo_sym.core.decision.decide_rows` by the compiled kernel.

    For at most 10 exact contacts ``(px, py, nx, ny)`` (ints or Fractions) whose
    integer rows have entries below ``2**30``: all minors then fit in 128-bit
    integers and the kernel computes the same signs exactly.  None when it does
    not apply (or is not built); the caller then decides in Python integers.

    >>> d = compiled_decision([(0, 0, 0, 1), (Fraction(3, 5), 0, 0, 1)])
    >>> d is None or d == decide_rows([(0, 1, 0), (0, 5, 3)])
    True
    """
    out = _compiled(coordinates)
    if out is None:
        return None
    return Decision(Signature(*out[:4]), _MASKS[out[4]], _MASKS[out[5]])


def _classify_numeric(validated: tuple[Contact, ...], tol: float | None) -> Classification:
    import numpy as np

    from apo_sym.core.numeric import DEFAULT_TOLERANCE, STATE_CODES, decide_batch

    tol = DEFAULT_TOLERANCE if tol is None else tol
    rows = []
    for index, c in enumerate(validated):  # exact contacts of a float configuration round
        try:
            rows.append(c.as_floats())
        except ApoSymError as exc:
            raise type(exc)(f"contact {index}: {exc}") from None
    coords = np.array(rows, dtype=float).reshape(1, -1, 4)
    points, normals = coords[:, :, :2], coords[:, :, 2:]
    batch = decide_batch(points, normals, tol=tol)
    return Classification(
        STATE_CODES[batch.codes[0]],
        False,
        tuple(int(i) for i in np.flatnonzero(batch.maintained[0])),
        tuple(int(i) for i in np.flatnonzero(batch.maintained_by_translations[0])),
        float(tol),
        tuple((*c.point, *c.normal) for c in validated),
    )
