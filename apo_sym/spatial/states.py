"""The spatial contact states: candidates, the lemmas that cut them down, and names.

A spatial contact state is the pair (face dimensions of ``A* ⊂ R⁶``, face dimensions
of ``A* ∩ T ⊂ R³``), ``T = {ω = 0}``.  Both are read off the **signature**
``(R, L, P, Λ)``: the rank ``R`` of the contact rows and the dimension ``L`` of the
lineality space of the cone they generate, and the same two numbers ``P, Λ`` for the
normals.  By cone duality ``A*`` has faces of dimensions ``6 − R … 6 − L`` and
``A* ∩ T`` of dimensions ``3 − P … 3 − Λ``; conversely the two face sets give back
the signature, so a state *is* a signature.

Of the ``28 × 10 = 280`` pairs of cone types, the lemmas of :data:`GENERAL_LEMMAS`
(true for any rows of ``R⁶``) leave 130 and the lemmas of :data:`CONTACT_LEMMAS`
(true for rows of actual contacts, ``(n, p × n)`` with ``n ≠ 0``) leave
:data:`SPATIAL_STATES`.  That each of these is realised by a polyhedral scene, and
that the 35 others are realised by rows once pure moments ``(0, m)`` ("contacts at
infinity") are admitted, is proved by the certificates of ``apo-sym prove --spatial``
(see the docs page *Spatial contact states*).

Naming rule
-----------
The **letter** is always the type of ``A* ∩ T`` (the translational freedom), as in the
plane.  A planar configuration embedded in space leaves translation along ``z`` free,
so the planar letters name the translation cones that contain a line:
``S`` all of R³, ``A`` half-space, ``C`` plane, ``B`` dihedral wedge, ``D`` half-plane,
``E`` line.  The pointed translation cones get new letters: ``G`` solid pointed
cone, ``H`` planar sector, ``J`` ray, ``K`` the origin only (no motion at all,
``A* = {0}``, is a ``K`` state).

A name shared with the plane denotes the same state: the image of a planar state under
the embedding (:func:`planar_to_spatial`) carries the planar name whenever its letter
is the planar letter, which holds for all planar states but ``F`` (no planar motion,
whose image still translates along ``z``: an ``E`` state).  The other states of a
letter are numbered after the highest planar subscript of that letter, in table order
(increasing rank ``R``, then increasing dimension of ``A*``); a letter with no planar
state starts with no subscript.  The state with no subscript is always the state of
contacts whose lines pass through one point (``R = P``), so a translation-only
configuration of normals maps to the bare letter.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

from apo_sym.core.decision import signature_of
from apo_sym.core.states import STATE_TABLE, State
from apo_sym.errors import InvalidInputError

__all__ = [
    "CONTACT_LEMMAS",
    "GENERAL_LEMMAS",
    "SPATIAL_STATES",
    "TRANSLATION_LETTERS",
    "SpatialSignature",
    "SpatialState",
    "candidate_signatures",
    "contact_lemmas_violated",
    "general_lemmas_violated",
    "planar_to_spatial",
    "spatial_state",
    "translation_type_to_spatial",
]


@dataclass(frozen=True, order=True)
class SpatialSignature:
    """``(R, L, P, Λ)``: rank and lineality dimension of the rows, then of the normals.

    Iterating gives the four numbers in that order.
    """

    rank: int
    lineality: int
    normal_rank: int
    normal_lineality: int

    def __iter__(self) -> Iterator[int]:
        return iter((self.rank, self.lineality, self.normal_rank, self.normal_lineality))

    @property
    def astar_face_dims(self) -> tuple[int, ...]:
        """Face dimensions of ``A* ⊂ R⁶``: ``6 − R … 6 − L``."""
        return tuple(range(6 - self.rank, 6 - self.lineality + 1))

    @property
    def t_face_dims(self) -> tuple[int, ...]:
        """Face dimensions of ``A* ∩ T ⊂ R³``: ``3 − P … 3 − Λ``."""
        return tuple(range(3 - self.normal_rank, 3 - self.normal_lineality + 1))

    @classmethod
    def from_face_dims(
        cls, astar_face_dims: tuple[int, ...], t_face_dims: tuple[int, ...]
    ) -> SpatialSignature:
        """The signature with the given face-dimension sets (consecutive integers).

        >>> SpatialSignature.from_face_dims((5, 6), (2, 3))
        SpatialSignature(rank=1, lineality=0, normal_rank=1, normal_lineality=0)
        """
        a, t = tuple(astar_face_dims), tuple(t_face_dims)
        ok = (
            a
            and t
            and a == tuple(range(a[0], a[-1] + 1))
            and t == tuple(range(t[0], t[-1] + 1))
            and 0 <= a[0] <= a[-1] <= 6
            and 0 <= t[0] <= t[-1] <= 3
        )
        if not ok:
            raise InvalidInputError(f"not face-dimension sets of cones in R^6, R^3: {a}, {t}")
        return cls(6 - a[0], 6 - a[-1], 3 - t[0], 3 - t[-1])


#: Letter of each cone type ``(lineality dim, dim)`` of ``A* ∩ T ⊂ R³``.
TRANSLATION_LETTERS: dict[tuple[int, int], str] = {
    (3, 3): "S",
    (2, 3): "A",
    (2, 2): "C",
    (1, 3): "B",
    (1, 2): "D",
    (1, 1): "E",
    (0, 3): "G",
    (0, 2): "H",
    (0, 1): "J",
    (0, 0): "K",
}

_TRANSLATION_WORDS = {
    "S": "translations: all of R^3",
    "A": "translations: a half-space",
    "C": "translations: a plane",
    "B": "translations: a dihedral wedge",
    "D": "translations: a half-plane",
    "E": "translations: a line",
    "G": "translations: a pointed solid cone",
    "H": "translations: a planar sector",
    "J": "translations: a ray",
    "K": "no translation",
}


def candidate_signatures() -> tuple[SpatialSignature, ...]:
    """All 280 pairs (cone type in R⁶, cone type in R³) as signatures.

    >>> len(candidate_signatures())
    280
    """
    return tuple(
        SpatialSignature(r, lo, p, lam)
        for r in range(7)
        for lo in range(r + 1)
        for p in range(4)
        for lam in range(p + 1)
    )


#: Lemmas true for *any* finite set of rows in R⁶ (``π`` drops the moment part).
GENERAL_LEMMAS: dict[str, str] = {
    "span": "P <= R <= P + 3: pi maps span K onto span N with a kernel inside "
    "ker pi = {(0, m)}, of dimension 3",
    "subspace": "L = R implies Λ = P: if K is a subspace, so is its image N = pi(K)",
    "lineality": "Λ >= L - (R - P): pi(lin K) lies in lin N and loses at most R - P dimensions",
    "injective": "R = P implies L = Λ: pi is injective on span K and maps K onto N",
}

#: Lemmas true for rows of contacts, ``(n, p × n)`` with ``n ≠ 0``.
CONTACT_LEMMAS: dict[str, str] = {
    "no normal": "P = 0 implies R = 0: every contact row has a non-zero normal",
    "parallel lines": "P = 1 implies R <= 3: lines of one direction u have moments "
    "orthogonal to u, so their rows lie in a 3-dimensional subspace",
    "closed contacts": "Λ = 0 implies L = 0, and Λ = 1 implies L <= 3: lin K is "
    "generated by the rows inside it, whose normals lie in lin N",
}

_GENERAL: dict[str, Callable[[SpatialSignature], bool]] = {
    "span": lambda s: s.normal_rank <= s.rank <= s.normal_rank + 3,
    "subspace": lambda s: s.lineality != s.rank or s.normal_lineality == s.normal_rank,
    "lineality": lambda s: s.normal_lineality >= s.lineality - (s.rank - s.normal_rank),
    "injective": lambda s: s.rank != s.normal_rank or s.lineality == s.normal_lineality,
}

_LINE_RANK = {0: 0, 1: 3, 2: 5, 3: 6}  # largest rank of lines with directions in a k-space

_CONTACT: dict[str, Callable[[SpatialSignature], bool]] = {
    "no normal": lambda s: s.normal_rank > 0 or s.rank == 0,
    "parallel lines": lambda s: s.normal_rank != 1 or s.rank <= 3,
    "closed contacts": lambda s: s.lineality <= _LINE_RANK[s.normal_lineality],
}


def general_lemmas_violated(sig: SpatialSignature) -> tuple[str, ...]:
    """Labels of the :data:`GENERAL_LEMMAS` that rule *sig* out (empty: a candidate).

    >>> general_lemmas_violated(SpatialSignature(1, 0, 1, 1))
    ('injective',)
    """
    return tuple(k for k, ok in _GENERAL.items() if not ok(sig))


def contact_lemmas_violated(sig: SpatialSignature) -> tuple[str, ...]:
    """Labels of the :data:`CONTACT_LEMMAS` that rule *sig* out for contact rows.

    >>> contact_lemmas_violated(SpatialSignature(4, 0, 1, 0))
    ('parallel lines',)
    """
    return tuple(k for k, ok in _CONTACT.items() if not ok(sig))


@dataclass(frozen=True)
class SpatialState:
    """One spatial contact state: its name, signature and face-dimension sets.

    >>> s = spatial_state(SpatialSignature(6, 6, 3, 3))
    >>> s.name, s.astar_face_dims, s.t_face_dims, s.description
    ('K12', (0,), (0,), 'no motion at all')
    """

    name: str
    signature: SpatialSignature

    @property
    def letter(self) -> str:
        """The translational letter: the type of ``A* ∩ T``."""
        return self.name[0]

    @property
    def astar_face_dims(self) -> tuple[int, ...]:
        """Face dimensions of ``A*``."""
        return self.signature.astar_face_dims

    @property
    def t_face_dims(self) -> tuple[int, ...]:
        """Face dimensions of ``A* ∩ T``."""
        return self.signature.t_face_dims

    @property
    def description(self) -> str:
        """A short description in words."""
        r, lo, _, _ = self.signature
        words = _TRANSLATION_WORDS[TRANSLATION_LETTERS[_t_type(self.signature)]]
        if lo == 6:  # A* = {0}
            return "no motion at all"
        if r == 0:
            return "no contact: free motion"
        return f"A* of dimension {6 - lo} with lineality {6 - r}; {words}"


def _t_type(sig: SpatialSignature) -> tuple[int, int]:
    return (3 - sig.normal_rank, 3 - sig.normal_lineality)


def _table_key(s: SpatialSignature) -> tuple[int, int, int, int]:
    """Table order: rank, then faces of ``A*`` (decreasing ``L``), then of ``A* ∩ T``."""
    return (s.rank, -s.lineality, s.normal_rank, -s.normal_lineality)


def _planar_signatures() -> dict[str, SpatialSignature]:
    """The spatial signature of every planar state's embedding, by planar name."""
    return {
        state.value: SpatialSignature(*signature_of(info)) for state, info in STATE_TABLE.items()
    }


def _subscript(name: str) -> int:
    return int(name[1:]) if name[1:] else 0


def _name_states(planar: dict[str, SpatialSignature]) -> tuple[SpatialState, ...]:
    """The states in table order, named by the rule of the module docstring."""
    sigs = sorted(
        (
            s
            for s in candidate_signatures()
            if not general_lemmas_violated(s) and not contact_lemmas_violated(s)
        ),
        key=_table_key,
    )
    letter = {s: TRANSLATION_LETTERS[_t_type(s)] for s in sigs}
    # a planar name is kept where its letter is the type of the image's A* ∩ T
    named = {sig: name for name, sig in planar.items() if name[0] == letter[sig]}
    following: dict[str, int] = {}  # the next subscript of each letter (0: no subscript)
    for name in named.values():
        following[name[0]] = max(following.get(name[0], 0), _subscript(name) + 1)
    for s in sigs:
        if s not in named:
            k = following.get(letter[s], 0)
            named[s] = f"{letter[s]}{k or ''}"
            following[letter[s]] = k + 1
    return tuple(SpatialState(named[s], s) for s in sigs)


_PLANAR_SIGNATURES = _planar_signatures()

#: The spatial contact states in table order (rank, then faces of ``A*``, then of ``A* ∩ T``).
SPATIAL_STATES: tuple[SpatialState, ...] = _name_states(_PLANAR_SIGNATURES)

_BY_SIGNATURE = {s.signature: s for s in SPATIAL_STATES}
_BY_NAME = {s.name: s for s in SPATIAL_STATES}


def spatial_state(key: SpatialSignature | str) -> SpatialState:
    """The state with a given signature or name.

    >>> spatial_state("A").signature
    SpatialSignature(rank=1, lineality=0, normal_rank=1, normal_lineality=0)
    """
    table = _BY_NAME if isinstance(key, str) else _BY_SIGNATURE
    try:
        return table[key if isinstance(key, str) else SpatialSignature(*key)]
    except (KeyError, TypeError) as exc:
        raise InvalidInputError(f"no spatial contact state {key!r}") from exc


def planar_to_spatial(planar_state: str | State) -> SpatialState:
    """The spatial state of a planar configuration embedded in space (``z = 0``, ``n_z = 0``).

    Embedding keeps all four invariants: the planar rows ``(a, b, c)`` become the
    rows ``(a, b, 0, 0, 0, c)``, and the normals ``(a, b)`` become ``(a, b, 0)``.

    >>> planar_to_spatial("A1").name, planar_to_spatial("F").name
    ('A1', 'E4')
    """
    try:
        sig = _PLANAR_SIGNATURES[str(planar_state)]
    except KeyError as exc:
        raise InvalidInputError(f"no planar contact state {planar_state!r}") from exc
    return spatial_state(sig)


def translation_type_to_spatial(face_dims: tuple[int, ...]) -> SpatialState:
    """The spatial state of contacts whose lines all pass through one point.

    Their rows are ``(n, 0)`` after moving the origin there, so ``A* = N* × R³``:
    the translation type with face dimensions *face_dims* (a cone of R³ generated
    by the normals) combined with free rotation about that point.

    >>> translation_type_to_spatial((0,)).name, translation_type_to_spatial((2, 3)).name
    ('K', 'A')
    """
    t = tuple(face_dims)
    sig = SpatialSignature.from_face_dims(tuple(range(3, 7)), t)
    p, lam = sig.normal_rank, sig.normal_lineality
    return spatial_state(SpatialSignature(p, lam, p, lam))
