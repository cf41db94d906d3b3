"""Exact classification of a contact configuration into one of the 18 states.

``classify`` builds each contact's row from the screw derivation, computes the
feasible-twist cone ``A*`` and its intersection with ``T = {ω = 0}`` exactly with
cddlib, and looks the pair of face-dimension sets up in Table 1.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from .cone import Cone, Vector, polyhedral_cone
from .contact import Contact, ContactLike, as_contacts
from .errors import ApoSymError, InexactInputError
from .states import State, state_from_face_dims

__all__ = ["OMEGA_ZERO", "Classification", "classify", "twist_cones"]

#: The equality ``ω = 0`` that cuts twist space down to the translation plane ``T``.
OMEGA_ZERO: Vector = (0, 0, 1)


@dataclass(frozen=True)
class Classification:
    """The result of :func:`classify`.

    Attributes
    ----------
    state
        The contact state.
    contacts
        The validated contacts, in input order.
    astar
        The cone ``A*`` of feasible twists ``(vx, vy, ω)``.
    translations
        The cone ``A* ∩ T`` of feasible pure translations (embedded with ``ω = 0``).
    exact
        True: computed in exact rational arithmetic.
    """

    state: State
    contacts: tuple[Contact, ...]
    astar: Cone
    translations: Cone
    exact: bool = True

    @property
    def name(self) -> str:
        """The state's name, e.g. ``"A1"``."""
        return self.state.value

    @property
    def rank(self) -> int:
        """Rank of the contact rows, ``3 − lineality_dim(A*)``."""
        return 3 - self.astar.lineality_dim

    @property
    def astar_face_dims(self) -> tuple[int, ...]:
        """Face dimensions of ``A*``."""
        return self.astar.face_dims

    @property
    def t_face_dims(self) -> tuple[int, ...]:
        """Face dimensions of ``A* ∩ T``."""
        return self.translations.face_dims

    @property
    def maintained(self) -> tuple[int, ...]:
        """Indices of the contacts that every feasible motion keeps closed."""
        return tuple(sorted(self.astar.implicit_equalities))

    @property
    def maintained_by_translations(self) -> tuple[int, ...]:
        """Indices of the contacts that every feasible translation keeps closed."""
        return tuple(sorted(self.translations.implicit_equalities))

    def __str__(self) -> str:
        return self.name


def twist_cones(contacts: tuple[Contact, ...]) -> tuple[Cone, Cone]:
    """The exact cones ``A*`` and ``A* ∩ T`` of validated exact contacts."""
    rows = [c.row for c in contacts]
    astar = polyhedral_cone(rows, ambient_dim=3)
    translations = polyhedral_cone(rows, equalities=[OMEGA_ZERO], ambient_dim=3)
    return astar, translations


def classify(contacts: Iterable[ContactLike]) -> Classification:
    """Classify a planar contact configuration exactly.

    Parameters
    ----------
    contacts
        :class:`~apo_sym.Contact` objects or ``((px, py), (nx, ny))`` pairs with int,
        Fraction or sympy rational coordinates.  Normals point from the environment
        into the manipulated object.  An empty iterable is state S.

    Returns
    -------
    Classification

    Raises
    ------
    InvalidContactError
        For malformed contacts (zero normal, NaN/inf, wrong shape, non-numbers).
    InexactInputError
        For float coordinates.

    Examples
    --------
    An L-shaped part resting on a table on two vertices:

    >>> r = classify([((0, 0), (0, 1)), ((3, 0), (0, 1))])
    >>> r.name, r.rank, r.astar_face_dims, r.t_face_dims
    ('A1', 2, (1, 2, 3), (1, 2))
    >>> classify([]).name
    'S'
    """
    validated = as_contacts(contacts)
    inexact = [i for i, c in enumerate(validated) if not c.exact]
    if inexact:
        raise InexactInputError(
            f"contact {inexact[0]} has float coordinates; the exact classifier takes int, "
            "Fraction or sympy Rational coordinates"
        )
    astar, translations = twist_cones(validated)
    state = state_from_face_dims(astar.face_dims, translations.face_dims)
    if state is None:  # pragma: no cover - excluded by Theorem B for non-zero normals
        raise ApoSymError(
            f"face dimensions {astar.face_dims} / {translations.face_dims} match no state"
        )
    return Classification(state, validated, astar, translations)
