"""The 18 planar contact states of Paul & Ikeuchi (Table 1, Figure 20) as data.

A state is the pair (face dimensions of the feasible-twist cone ``A*``, face
dimensions of ``A* ∩ T``), where ``T = {ω = 0}`` is the plane of pure
translations.  The *letter* of a name is the type of ``A* ∩ T`` (the translational
freedom): S whole plane, A half-plane, B wedge, C line, D half-line, E origin only;
F is no motion at all.  The subscripts follow the order of Table 1's rows.

The face-dimension table is certain (it follows from the paper's text); the
assignment of subscripts to rows is this project's reconstruction, since the
paper's Figure 20 and its labelled table were lost from the available text.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

__all__ = ["STATE_TABLE", "State", "StateInfo", "state_from_face_dims"]


@dataclass(frozen=True)
class StateInfo:
    """One row of Table 1: rank of the contact rows and the two face-dimension sets."""

    rank: int
    astar_face_dims: tuple[int, ...]
    t_face_dims: tuple[int, ...]
    description: str

    @property
    def lineality_dim(self) -> int:
        """``d = 3 − rank``: the dimension of the smallest face of ``A*``."""
        return 3 - self.rank

    @property
    def min_contacts(self) -> int:
        """Fewest contacts realising the state: ``rank + [dim A* < 3]`` (Figure 21's levels).

        A pointed part of rank ``r`` needs ``r`` independent rows; a cone ``A*`` of
        dimension below 3 has rows whose cone contains a line, which needs one row
        more.  Theorem C of ``apo-sym prove`` proves this bound and exhibits a witness
        of that size for every state (``proofs/theorem_c.json``).

        >>> State.F.info.min_contacts, State.B1.info.min_contacts, State.S.info.min_contacts
        (4, 3, 0)
        """
        return self.rank + (1 if max(self.astar_face_dims) < 3 else 0)


class State(Enum):
    """The 18 contact states, in the order of Table 1's rows.

    >>> State.A1.info.rank, State.A1.info.t_face_dims
    (2, (1, 2))
    >>> State("E3").name
    'E3'
    """

    S = "S"
    C = "C"
    A = "A"
    E = "E"
    C1 = "C1"
    D = "D"
    C2 = "C2"
    C3 = "C3"
    A1 = "A1"
    B = "B"
    F = "F"
    E1 = "E1"
    D1 = "D1"
    E2 = "E2"
    D2 = "D2"
    E3 = "E3"
    D3 = "D3"
    B1 = "B1"

    @property
    def info(self) -> StateInfo:
        """This state's row of Table 1."""
        return STATE_TABLE[self]

    @property
    def letter(self) -> str:
        """The translational-freedom type: one of S, A, B, C, D, E, F."""
        return self.value[0]

    def __str__(self) -> str:
        return self.value


def _row(rank: int, astar: str, t: str, description: str) -> StateInfo:
    return StateInfo(rank, tuple(map(int, astar)), tuple(map(int, t)), description)


STATE_TABLE: dict[State, StateInfo] = {
    State.S: _row(0, "3", "2", "no contact: free to translate and rotate"),
    State.C: _row(1, "2", "1", "A* is a plane: slide along one line, rotate about centres on it"),
    State.A: _row(1, "23", "12", "A* is a half-space: a single contact"),
    State.E: _row(2, "1", "0", "A* is a line outside T: rotation about one centre, both ways"),
    State.C1: _row(2, "1", "1", "A* is a line in T: translation along one line only"),
    State.D: _row(2, "12", "01", "half-plane whose edge leaves T: translation one way"),
    State.C2: _row(2, "12", "1", "half-plane bounded by a translation line"),
    State.C3: _row(2, "123", "1", "dihedral wedge; translations form a line"),
    State.A1: _row(2, "123", "12", "dihedral wedge; translations form a half-plane"),
    State.B: _row(2, "123", "012", "dihedral wedge; translations form a wedge"),
    State.F: _row(3, "0", "0", "no freedom"),
    State.E1: _row(3, "01", "0", "a ray outside T: rotation one way about one centre"),
    State.D1: _row(3, "01", "01", "a ray in T: one translation direction only"),
    State.E2: _row(3, "012", "0", "a 2-D sector meeting T only at the origin"),
    State.D2: _row(3, "012", "01", "a 2-D sector meeting T in a ray"),
    State.E3: _row(3, "0123", "0", "pointed solid cone meeting T only at the origin"),
    State.D3: _row(3, "0123", "01", "pointed solid cone touching T along a ray"),
    State.B1: _row(3, "0123", "012", "pointed solid cone cut by T in a wedge"),
}

_BY_FACES = {(i.astar_face_dims, i.t_face_dims): s for s, i in STATE_TABLE.items()}


def state_from_face_dims(
    astar_face_dims: tuple[int, ...], t_face_dims: tuple[int, ...]
) -> State | None:
    """The state with these face-dimension sets, or None if no contact configuration has them.

    >>> state_from_face_dims((1, 2, 3), (0, 1, 2))
    <State.B: 'B'>
    >>> state_from_face_dims((2, 3), (2,)) is None   # needs a contact at infinity
    True
    """
    return _BY_FACES.get((tuple(astar_face_dims), tuple(t_face_dims)))
