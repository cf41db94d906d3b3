"""Classification of spatial contact configurations into spatial contact states.

The decision is the signature ``(R, L, P, Λ)`` (see :mod:`apo_sym.spatial.states`),
computed by exact tests whose cost grows polynomially with the number of contacts:

* ``R`` and ``P`` are ranks, by exact fraction-free elimination of integer rows;
* the rows inside the lineality space of ``K = cone(rows)`` are the support of a
  maximal non-negative dependence ``Σ λ_i r_i = 0`` (Farkas: ``r_i ∈ lin K`` iff
  ``−r_i ∈ K``), found by exact linear programs in ``7`` variables (cddlib's GMP
  simplex): maximise ``s ≤ 1`` subject to ``r_i · x ≥ s`` for the undecided rows and
  ``r_j · x = 0`` for the rows already proved closed.  If ``s > 0`` no undecided
  row is closed; if ``s = 0`` the dual solution is a non-negative dependence, and
  the rows it uses are closed.  The lineality space is a subspace, so every row in
  the span of the closed rows is closed too (no LP needed), and each LP but the
  last raises the rank of that span: at most 7 LPs for any number of rows
  (positive multiples of one row are given once).  ``L`` is the rank of the closed
  rows, and the same for the normals (LPs in 4 variables) gives ``Λ``.

What reaches cddlib is normalised first (:func:`normalised_rows`), by changes that
leave the state unchanged exactly: each row (homogeneous) becomes its primitive
integer multiple, and the moment coordinates of all rows are divided by their
common factor (``x ↦ diag(I, cI) x`` maps ``A*``, ``T`` and their faces onto
themselves for every ``c > 0``).  A configuration at coordinates ``10**30`` and the
same one at ``1`` thus give cddlib the same LPs.  Entries longer than
:data:`LP_ENTRY_BITS` after that are refused.  The LPs are solved by cddlib's
criss-cross method: its default dual simplex in GMP mode (cddlib 0.94m) starts
from a floating-point solve, which on entries far beyond the float's 53 bits of
precision corrupts the heap (``free(): invalid size``).

Those support sets are also the contacts every feasible motion keeps closed (the
implicit equalities of ``A*``, :attr:`SpatialClassification.maintained`, as in the
plane) and the contacts every feasible translation keeps closed (the implicit
equalities of ``A* ∩ T``).  :func:`classify_by_double_description`
recomputes everything from cddlib's double description of the two cones; the tests
compare the two.

Float input is decided with a tolerance by :mod:`apo_sym.spatial.tolerance` (the same
decision as :func:`apo_sym.spatial.classify_batch`), or with ``tol=0`` exactly at the
floats' binary values (``Fraction(x)``).  :attr:`SpatialClassification.exact` says which
kind of input it was.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cached_property

import cdd
import cdd.gmp

from apo_sym.core.cone import Cone, polyhedral_cone
from apo_sym.errors import ApoSymError, InvalidInputError
from apo_sym.spatial.contact import SpatialContact, SpatialContactLike, as_spatial_contacts
from apo_sym.spatial.states import SpatialSignature, SpatialState, spatial_state

__all__ = [
    "LP_ENTRY_BITS",
    "SpatialClassification",
    "classify",
    "classify_by_double_description",
    "decide_rows",
    "exact_rank",
    "lineality_support",
    "normalised_rows",
    "signature_of_rows",
    "translation_equalities",
    "twist_cones",
]

Vector = tuple[Fraction, ...]

#: Longest entry (unit: bits) of a normalised row passed to cddlib's exact LPs; a
#: longer one is refused (:class:`~apo_sym.errors.InvalidInputError`) rather than left
#: to run for minutes.  4096 bits is about 1233 decimal digits.
LP_ENTRY_BITS: int = 4096


def _primitive(row: Sequence[Fraction | int]) -> tuple[int, ...]:
    """The primitive integer vector on the ray of *row* (zero stays zero)."""
    if all(type(x) is int for x in row):
        ints = list(row)
    else:
        fractions = [Fraction(x) for x in row]
        den = math.lcm(*(x.denominator for x in fractions))
        ints = [int(x * den) for x in fractions]
    g = math.gcd(*ints) or 1
    return tuple(v // g for v in ints)


def normalised_rows(rows: Sequence[Sequence[Fraction]], split: int = 3) -> list[tuple[int, ...]]:
    """Primitive integer rows with the common factor of the coordinates from *split* on
    removed: the same state, the same supports, bounded entries for cddlib.

    Each row is scaled by a positive number (rows are homogeneous), and the coordinates
    ``split:`` of every row by one positive number (``x ↦ diag(I, cI) x``).

    >>> S = 10**30
    >>> normalised_rows([(0, 0, 1, S, 0, 0), (1, 0, 0, 0, 2 * S, -S)])
    [(0, 0, 1, 1, 0, 0), (1, 0, 0, 0, 2, -1)]

    Raises
    ------
    InvalidInputError
        If an entry is still longer than :data:`LP_ENTRY_BITS` bits.
    """
    ints = _normalise(rows, split)
    longest = max((abs(v).bit_length() for r in ints for v in r), default=0)
    if longest > LP_ENTRY_BITS:
        raise InvalidInputError(
            f"a contact row has an entry of {longest} bits after normalisation; the exact "
            f"spatial classifier takes at most LP_ENTRY_BITS = {LP_ENTRY_BITS} bits"
        )
    return ints


def _normalise(rows: Sequence[Sequence[Fraction | int]], split: int = 3) -> list[tuple[int, ...]]:
    """:func:`normalised_rows` without the bound (the batch classifier's float rows)."""
    ints = [_primitive(r) for r in rows]
    common = math.gcd(*(v for r in ints for v in r[split:]))
    if common > 1:
        ints = [_primitive((*r[:split], *(w // common for w in r[split:]))) for r in ints]
    return ints


class _Span:
    """An integer echelon basis of the span of the vectors added so far (exact, no
    fractions: each reduction is a cross-multiplication followed by a gcd division)."""

    __slots__ = ("rows",)

    def __init__(self) -> None:
        self.rows: list[tuple[int, tuple[int, ...]]] = []  # (pivot column, row)

    def reduce(self, v: Sequence[int]) -> tuple[int, ...]:
        """*v* less its component in the span (zero iff *v* lies in it), up to scale."""
        w = list(v)
        for col, b in self.rows:
            if w[col]:
                p, q = b[col], w[col]
                w = [p * x - q * y for x, y in zip(w, b, strict=True)]
                g = math.gcd(*w)
                w = [x // g for x in w] if g > 1 else w
        return tuple(w)

    def add(self, v: Sequence[int]) -> bool:
        """Add *v*; True if it was independent of the span (the rank grew)."""
        w = self.reduce(v)
        col = next((i for i, x in enumerate(w) if x), None)
        if col is None:
            return False
        self.rows.append((col, w))
        return True

    def __contains__(self, v: Sequence[int]) -> bool:
        return not any(self.reduce(v))


def _integer_rows(vectors: Iterable[Sequence[Fraction | int]]) -> list[tuple[int, ...]]:
    """Each vector as the primitive integer vector on its ray (its support, span and
    rank unchanged)."""
    return [_primitive(v) for v in vectors]


def exact_rank(vectors: Sequence[Sequence[Fraction]]) -> int:
    """Rank of rational vectors, exactly (fraction-free elimination on integer rows).

    >>> exact_rank([(1, 2, 3), (2, 4, 6), (0, 0, 1)])
    2
    >>> exact_rank([(Fraction(1, 3), 1), (1, 3)]), exact_rank([])
    (1, 0)
    """
    span = _Span()
    return sum(span.add(v) for v in dict.fromkeys(_integer_rows(vectors)))


def lineality_support(vectors: Sequence[Sequence[Fraction]]) -> frozenset[int]:
    """Indices of the vectors lying in the lineality space of the cone they generate.

    Small exact LPs in ``dim + 1`` variables (see the module docstring): each either
    finds a point where every undecided row is strictly positive, or, by LP duality,
    a non-negative dependence that proves some undecided rows closed.  Zero vectors
    are always in it.

    The rows are homogeneous: positive multiples of one row are one constraint, given
    to the LPs once.  The lineality space is a subspace, so every row in the span of
    the rows proved closed is closed too, without an LP; the closed rows enter the next
    LP as a basis of their span.  Each LP but the last thus raises that span's rank:
    at most ``dim + 1`` LPs, however many rows.

    >>> sorted(lineality_support([(1, 0), (-1, 0), (0, 1)]))
    [0, 1]
    >>> sorted(lineality_support([(1, 1), (2, 2), (-1, -1), (0, 0), (1, 0)]))
    [0, 1, 2, 3]
    """
    ints = _integer_rows(vectors)
    if not ints:
        return frozenset()
    dim = len(ints[0])
    groups: dict[tuple[int, ...], list[int]] = {}
    for i, v in enumerate(ints):
        groups.setdefault(v, []).append(i)
    closed = {v for v in groups if not any(v)}
    undecided = [v for v in groups if any(v)]
    span = _Span()
    while undecided:
        proved = _lineality_lp(undecided, [b for _, b in span.rows], dim)
        if not proved:
            break  # every undecided row is positive somewhere on the cone: none is closed
        for v in proved:
            span.add(v)
        closed |= proved
        undecided = [v for v in undecided if v not in proved]
        closed |= {v for v in undecided if v in span}
        undecided = [v for v in undecided if v not in closed]
    return frozenset(i for v in closed for i in groups[v])


def _lineality_lp(
    undecided: list[tuple[int, ...]], basis: list[tuple[int, ...]], dim: int
) -> set[tuple[int, ...]]:
    """The undecided rows one exact LP proves closed (none: no undecided row is)."""
    # Variables (x, s): r_i · x − s ≥ 0 (undecided), b · x = 0 (closed span), 1 − s ≥ 0.
    array = [[0, *v, -1] for v in undecided]
    array += [[0, *b, 0] for b in basis]
    array.append([1] + [0] * dim + [-1])
    mat = cdd.gmp.matrix_from_array(
        array,
        lin_set=set(range(len(undecided), len(undecided) + len(basis))),
        rep_type=cdd.RepType.INEQUALITY,
        obj_type=cdd.LPObjType.MAX,
        obj_func=[0] * (dim + 1) + [1],
    )
    lp = cdd.gmp.linprog_from_matrix(mat)
    cdd.gmp.linprog_solve(lp, cdd.LPSolverType.CRISS_CROSS)  # exact only: module text
    if lp.status != cdd.LPStatusType.OPTIMAL:  # pragma: no cover - x = s = 0 is feasible
        raise ApoSymError(f"lineality LP ended with status {lp.status!r}")
    if lp.obj_value > 0:
        return set()
    proved = {undecided[k] for k, y in lp.dual_solution if k < len(undecided) and y != 0}
    if not proved:  # pragma: no cover - LP duality guarantees a dependence
        raise ApoSymError("lineality LP gave no dual certificate")
    return proved


def signature_of_rows(rows: Sequence[Sequence[Fraction]]) -> SpatialSignature:
    """The signature ``(R, L, P, Λ)`` of exact 6-D rows (first three entries: normals).

    >>> signature_of_rows([(0, 0, 1, 0, 0, 0), (0, 0, -1, 0, 0, 0)])
    SpatialSignature(rank=1, lineality=1, normal_rank=1, normal_lineality=1)
    """
    return decide_rows(normalised_rows(rows))[0]


def decide_rows(
    rows: Sequence[Sequence[int]],
) -> tuple[SpatialSignature, frozenset[int], frozenset[int]]:
    """Signature, closed rows and closed normals of integer 6-D rows ``(n, p × n)``.

    The closed rows are the contacts every feasible motion keeps closed; the closed
    normals (the first three entries) those every feasible translation keeps closed.

    >>> sig, closed, closed_t = decide_rows([(0, 0, 1, 0, 0, 0), (0, 0, -1, 0, 0, 0)])
    >>> sig.lineality, sorted(closed), sorted(closed_t)
    (1, [0, 1], [0, 1])
    """
    normals = [r[:3] for r in rows]
    closed = lineality_support(rows)
    closed_t = lineality_support(normals)
    sig = SpatialSignature(
        exact_rank(rows),
        exact_rank([rows[i] for i in sorted(closed)]),
        exact_rank(normals),
        exact_rank([normals[i] for i in sorted(closed_t)]),
    )
    return sig, closed, closed_t


@dataclass(frozen=True)
class SpatialClassification:
    """The result of :func:`classify`, in the vocabulary of the planar
    :class:`~apo_sym.core.classification.Classification`.

    Attributes
    ----------
    state
        The spatial contact state.
    signature
        ``(R, L, P, Λ)``.
    maintained
        Indices of the contacts that every feasible motion keeps closed, in order.
    maintained_by_translations
        Indices of the contacts that every feasible translation keeps closed, in order.
    exact
        True when every input coordinate was exact (float input is decided with the
        tolerance of :mod:`apo_sym.spatial.tolerance`, or at its binary values).
    contacts
        The validated contacts, in input order.
    """

    state: SpatialState
    signature: SpatialSignature
    maintained: tuple[int, ...]
    maintained_by_translations: tuple[int, ...]
    exact: bool
    contacts: tuple[SpatialContact, ...] = field(default=(), repr=False)

    @property
    def name(self) -> str:
        """The state's name, e.g. ``"A2"``."""
        return self.state.name

    @property
    def rank(self) -> int:
        """Rank ``R`` of the contact rows, ``6 − lineality_dim(A*)``."""
        return self.signature.rank

    @property
    def lineality(self) -> int:
        """Dimension ``L`` of the lineality space of the rows' cone, ``6 − dim A*``."""
        return self.signature.lineality

    @property
    def astar_face_dims(self) -> tuple[int, ...]:
        """Face dimensions of ``A* ⊂ R⁶``."""
        return self.signature.astar_face_dims

    @property
    def t_face_dims(self) -> tuple[int, ...]:
        """Face dimensions of ``A* ∩ T ⊂ R³``."""
        return self.signature.t_face_dims

    @cached_property
    def _cones(self) -> tuple[Cone, Cone]:
        return twist_cones(self.contacts)

    @property
    def astar(self) -> Cone:
        """The cone ``A*`` of feasible twists ``(v, ω)`` (computed on first use)."""
        return self._cones[0]

    @property
    def translations(self) -> Cone:
        """The cone ``A* ∩ T`` of feasible pure translations (embedded with ``ω = 0``)."""
        return self._cones[1]

    def __str__(self) -> str:
        return self.name


def _result(
    sig: SpatialSignature,
    maintained: Iterable[int],
    maintained_by_translations: Iterable[int],
    contacts: tuple[SpatialContact, ...],
) -> SpatialClassification:
    return SpatialClassification(
        state=spatial_state(sig),
        signature=sig,
        maintained=tuple(sorted(maintained)),
        maintained_by_translations=tuple(sorted(maintained_by_translations)),
        exact=all(c.exact for c in contacts),
        contacts=contacts,
    )


def classify(
    contacts: Iterable[SpatialContactLike], *, tol: float | None = None
) -> SpatialClassification:
    """Classify spatial contacts into their spatial contact state.

    Parameters
    ----------
    contacts
        :class:`~apo_sym.spatial.SpatialContact` objects or ``(point, normal)`` pairs.
        With int, Fraction or sympy rational coordinates the decision is exact; if any
        coordinate is a float the float classifier decides.
    tol
        Tolerance of the float classifier (default
        :data:`~apo_sym.spatial.tolerance.DEFAULT_SPATIAL_TOLERANCE`; its meaning is in
        :mod:`apo_sym.spatial.tolerance`); ``0`` decides floats exactly at their binary
        values.  Unused for exact input.

    Returns
    -------
    SpatialClassification

    Examples
    --------
    A box resting on a table by three of its bottom corners:

    >>> c = classify([((0, 0, 0), (0, 0, 1)), ((1, 0, 0), (0, 0, 1)), ((0, 1, 0), (0, 0, 1))])
    >>> c.name, c.rank, c.astar_face_dims, c.t_face_dims, c.maintained
    ('A2', 3, (3, 4, 5, 6), (2, 3), ())

    The same box with a fourth contact pushing down from above at the fourth corner (outside the
    triangle of the other three, so it does not clamp)

    >>> c = classify([((0, 0, 0), (0, 0, 1)), ((1, 0, 0), (0, 0, 1)),
    ...               ((0, 1, 0), (0, 0, 1)), ((1, 1, 1), (0, 0, -1))])
    >>> c.name, c.maintained, c.maintained_by_translations
    ('C7', (), (0, 1, 2, 3))

    Measured coordinates: one normal 1e-9 off vertical is read as vertical, while
    ``tol=0`` decides the floats as they are.

    >>> box = [((0.0, 0.0, 0.0), (0.0, 0.0, 1.0)), ((2.0, 0.0, 0.0), (1e-9, 0.0, 1.0)),
    ...        ((0.0, 2.0, 0.0), (0.0, 0.0, 1.0))]
    >>> classify(box).signature, classify(box, tol=0).signature.normal_rank
    (SpatialSignature(rank=3, lineality=0, normal_rank=1, normal_lineality=0), 2)
    """
    if tol is not None:  # validated even where exact input leaves it unused
        from apo_sym.core import check_tol

        tol = check_tol(tol)
    cs = as_spatial_contacts(contacts)
    if tol != 0 and not all(c.exact for c in cs):
        from apo_sym.spatial.batch import classify_floats

        return classify_floats(cs, tol)
    sig, closed, closed_t = decide_rows(normalised_rows([c.row for c in cs]))
    return _result(sig, closed, closed_t, cs)


#: Equalities ``ω = 0`` of the translation subspace ``T`` in twist coordinates ``(v, ω)``.
translation_equalities: tuple[Vector, ...] = tuple(
    tuple(Fraction(int(i == j)) for j in range(6)) for i in range(3, 6)
)


def classify_by_double_description(
    contacts: Iterable[SpatialContactLike],
) -> SpatialClassification:
    """The same result as :func:`classify`, from cddlib's double description of the cones.

    ``A*`` and ``A* ∩ T`` are computed as cones of R⁶ (generators and implicit
    equalities, :func:`apo_sym.core.cone.polyhedral_cone`).

    >>> classify_by_double_description([((0, 0, 0), (0, 0, 1))]).name
    'A'
    """
    cs = as_spatial_contacts(contacts)
    astar, trans = twist_cones(cs)
    # A* ∩ T lives in the 3-space T: shift its face dimensions by nothing (it is a
    # cone of R⁶ contained in T, so its dimensions are those in T ≅ R³).
    sig = SpatialSignature.from_face_dims(astar.face_dims, trans.face_dims)
    return _result(sig, astar.implicit_equalities, trans.implicit_equalities, cs)


def twist_cones(contacts: Iterable[SpatialContact]) -> tuple[Cone, Cone]:
    """The exact cones ``A* ⊂ R⁶`` and ``A* ∩ T`` of validated contacts (cddlib).

    >>> astar, translations = twist_cones([SpatialContact((0, 0, 0), (0, 0, 1))])
    >>> astar.face_dims, translations.face_dims
    ((5, 6), (2, 3))
    """
    rows = [c.row for c in contacts]
    astar = polyhedral_cone(rows, ambient_dim=6)
    translations = polyhedral_cone(rows, equalities=translation_equalities, ambient_dim=6)
    return astar, translations
