"""Exact enumeration of contact modes: faces of ``A*`` and their sliding/sticking cells.

Conventions (:doc:`/modes`).  ``n`` contacts with rows ``N`` (``N x ≤ 0`` feasible
with ``feasible="le"``, ``N x ≥ 0`` with ``"ge"``) and optional tangent rows ``T``
(``k`` per contact, rows ``i·k … i·k+k−1`` of contact ``i``).  A **mode** is a sign
pattern realised by some twist ``x``: each contact is kept (``N_i x = 0``, ``'0'``)
or separating (``'-'``, in the modus convention), and each tangent row of a kept
contact has a sign ``+``, ``-`` or ``0`` (``T_ij x``).

Algorithm (all exact, integer arithmetic, no LP), one private module per step:

1. **Decomposition** (``_components``): the rows split into the connected
   components of their linear matroid, a contact's rows kept together; the modes
   are the product of the components' modes, each solved in coordinates of its own
   row basis.
2. **cs modes** (``_lattice``): the non-empty faces of ``A* = {y : N y ≥ 0}``, from
   one exact double description (cddlib) and the face lattice by closure on
   row/ray incidence masks.
3. **ss modes** (``_refinement``): each face cut into its sliding/sticking cells by
   the kept contacts' tangent rows, one row at a time (double-description steps).
4. **Witnesses** (``_blocks``, ``_witnesses``): the sum of a cell's rays and lines,
   checked exactly against the component's rows; lifted to twist space and checked
   against every row when a mode is built.

The modes of a component are kept as sign arrays (``_blocks``), those of the whole
configuration as their product (:class:`~apo_sym.modes.ModeSet`, in
:mod:`apo_sym.modes.modeset`); :func:`count_modes` and :func:`iter_modes` count and
stream them face by face without keeping them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from operator import attrgetter, neg
from typing import Any, Literal

import numpy as np

from apo_sym.errors import InvalidInputError
from apo_sym.linalg import dot, integer_row
from apo_sym.modes._blocks import Block
from apo_sym.modes._components import Component, Decomposition, decompose
from apo_sym.modes._lattice import compiled_cs_modes, face_blocks, kernel_rows
from apo_sym.modes._witnesses import check_block, signs
from apo_sym.modes.matrix import SNAP_TOLERANCE, SnappedEntry, as_exact_matrix
from apo_sym.modes.modeset import CHUNK, ModeSet, Product, make_product

__all__ = [
    "count_modes",
    "enumerate_modes",
    "iter_modes",
    "mode_signs",
    "modes_of_rows",
]

IntVec = tuple[int, ...]


def enumerate_modes(
    N: Any,
    T: Any = None,
    *,
    feasible: Literal["le", "ge"] = "le",
    include_zero: bool = True,
    include_separating: bool = True,
    snap: float | None = SNAP_TOLERANCE,
    cs: str | None = None,
) -> ModeSet:
    """Enumerate the contact modes of contact rows *N* (and tangent rows *T*) exactly.

    Parameters
    ----------
    N
        ``(n, d)`` array-like of contact rows; ``d`` is any twist dimension (3 planar,
        6 spatial, ``6 b`` for ``b`` stacked bodies).
    T
        ``(n·k, d)`` tangent rows, rows ``i·k … i·k+k−1`` of contact ``i``; ``None`` for
        cs modes only.
    feasible
        ``"le"``: ``N x ≤ 0`` is feasible (modus, contact_modes); ``"ge"``: ``N x ≥ 0``
        (this project's contact rows).
    include_zero
        List the mode of the zero twist (every contact kept and, with tangents, every
        tangent sign 0).
    include_separating
        List the all-separating mode when it is feasible.
    snap
        Rule for float entries: the relative tolerance of the simplest-ratio rule
        (default :data:`~apo_sym.modes.matrix.SNAP_TOLERANCE`), or ``None`` for the
        floats' exact binary values.  Exact entries are never changed.
    cs
        Only the modes of this cs mode (a string of ``0`` kept and ``-`` separating,
        one per contact): its sliding/sticking modes, computed from one double
        description of that face alone (no face lattice).

    Returns
    -------
    ModeSet

    Raises
    ------
    InvalidInputError
        For malformed matrices (shapes, non-numbers, NaN/inf) or a bad option.
    VerificationError
        If a witness failed its exact re-check (a bug; never expected).

    Examples
    --------
    A planar body on two table vertices, ``N x ≤ 0`` rows (``−(nx, ny, px ny − py nx)``):

    >>> ms = enumerate_modes([[0, -1, 0], [0, -1, -1]])
    >>> [(m.contacts, m.dim) for m in ms]
    [('00', 1), ('0-', 2), ('-0', 2), ('--', 3)]
    >>> ms[1].witness
    (1, 0, 1)

    With the tangent rows ``(1, 0, 0)`` of both contacts, the ten frictional modes,
    three of them with both contacts kept:

    >>> len(enumerate_modes([[0, -1, 0], [0, -1, -1]], [[1, 0, 0], [1, 0, 0]]))
    10
    >>> enumerate_modes([[0, -1, 0], [0, -1, -1]], [[1, 0, 0], [1, 0, 0]], cs="00").strings()
    ['0000', '00++', '00--']
    """
    problem = _exact_problem(N, T, feasible, snap)
    if problem.integers is not None and not problem.tangents and cs is None:
        sign = -1 if feasible == "le" else 1
        ge_rows = [r if sign > 0 else tuple(map(neg, r)) for r in problem.integers]
        product = _compiled(ge_rows, include_zero, include_separating, None)
        if product is not None:
            return ModeSet(problem.rows, (), feasible, 0, problem.rule, problem.snapped, product)
    return modes_of_rows(
        problem.rows,
        problem.tangents,
        feasible=feasible,
        include_zero=include_zero,
        include_separating=include_separating,
        rule=problem.rule,
        snapped=problem.snapped,
        cs=cs,
    )


@dataclass(frozen=True)
class _Problem:
    rows: tuple[tuple[Fraction, ...], ...]
    tangents: tuple[tuple[Fraction, ...], ...]
    rule: str
    snapped: tuple[SnappedEntry, ...]
    #: The contact rows as Python integers when they were given so.
    integers: tuple[tuple[int, ...], ...] | None = None


def _exact_problem(N: Any, T: Any, feasible: str, snap: float | None) -> _Problem:
    """The rows and tangent rows of the input made exact, with the rule and what it moved."""
    if feasible not in ("le", "ge"):
        raise InvalidInputError(f'feasible must be "le" or "ge", got {feasible!r}')
    nm = as_exact_matrix(N, "N", snap=snap)
    n = len(nm.rows)
    if n == 0:
        raise InvalidInputError("N must have at least one contact row")
    d = len(nm.rows[0])
    if d == 0:
        raise InvalidInputError("N rows must have at least one entry")
    tm = None
    k = 0
    if T is not None:
        tm = as_exact_matrix(T, "T", width=d, snap=snap)
        if len(tm.rows) % n:
            raise InvalidInputError(
                f"T must have a multiple of n = {n} rows (k per contact), got {len(tm.rows)}"
            )
        k = len(tm.rows) // n
        if k == 0:
            tm = None
    rule = nm.rule if tm is None else _join_rule(nm.rule, tm.rule)
    snapped = nm.snapped + (tm.snapped if tm else ())
    return _Problem(nm.rows, tm.rows if tm else (), rule, snapped, nm.integers)


def modes_of_rows(
    rows: Sequence[Sequence[Fraction]],
    tangents: Sequence[Sequence[Fraction]] = (),
    *,
    feasible: Literal["le", "ge"] = "ge",
    include_zero: bool = True,
    include_separating: bool = True,
    rule: str = "exact input",
    snapped: tuple[SnappedEntry, ...] = (),
    states: Callable[[str], str] | None = None,
    cs: str | None = None,
) -> ModeSet:
    """:func:`enumerate_modes` of rows already exact (Fractions), recording *rule*.

    *states*, if given, maps a cs string to the name of the contact state of its kept
    contacts (planar contacts).

    Raises
    ------
    InvalidInputError
        When *include_zero* or *include_separating* is not a bool, or *cs* is not a
        cs mode.
    """
    product = None
    if not tangents and cs is None:
        sign = -1 if feasible == "le" else 1
        product = _compiled(
            [_integers(r, sign) for r in rows], include_zero, include_separating, states
        )
    if product is None:
        setup = _setup(rows, tangents, feasible, include_zero, include_separating, cs)
        blocks = [
            _component(c, setup.k, only).ordered()
            for c, only in zip(setup.dec.components, setup.only, strict=True)
        ]
        product = setup.product(blocks, include_zero, include_separating, states)
    k = len(tangents) // len(rows)
    return ModeSet(
        tuple(tuple(r) for r in rows),
        tuple(tuple(r) for r in tangents),
        feasible,
        k,
        rule,
        snapped,
        product,
    )


#: cs modes of one cone found directly (no decomposition) up to this many faces; beyond,
#: decoupled bodies are solved apart and their modes kept as a product.
DIRECT_FACES = 1 << 14


def _compiled(
    ge_rows: list[IntVec],
    include_zero: Any,
    include_separating: Any,
    states: Callable[[str], str] | None,
) -> Any:
    """The cs modes of integer ``≥ 0`` rows as one cone, from the compiled kernel, or None.

    No decomposition: the faces of ``{x : rows · x ≥ 0}`` in twist coordinates, the
    lineality (the twists no row sees) added to every witness and dimension.
    """
    _check_flags(include_zero, include_separating)
    d = len(ge_rows[0])
    array = kernel_rows(ge_rows, d)
    out = None if array is None else compiled_cs_modes(array, DIRECT_FACES)
    if out is None:
        return None
    block, lines = out
    n = len(ge_rows)
    # In the kernel's order the apex (every contact kept) is first and the cone itself
    # (all separating, when nothing is kept on it) last.
    excluded = [0] if not include_zero else []
    if not include_separating and not block.kept[-1].any():
        excluded.append(len(block) - 1)
    shift = None
    if lines:
        total = list(map(sum, zip(*lines, strict=True)))
        small = max(map(abs, total)) < 2**62
        shift = np.array(total, dtype=np.int64 if small else object)
    return Product(
        (block,),
        (tuple(range(n)),),
        tuple(excluded),
        _identity(d),
        shift,
        len(lines),
        array,  # products() takes Python integers where int64 sums could overflow
        n,
        0,
        states,
    )


@cache
def _identity(d: int) -> np.ndarray:
    out = np.eye(d, dtype=np.int64)
    out.flags.writeable = False  # shared between mode sets
    return out


def count_modes(
    N: Any,
    T: Any = None,
    *,
    feasible: Literal["le", "ge"] = "le",
    include_zero: bool = True,
    include_separating: bool = True,
    snap: float | None = SNAP_TOLERANCE,
    cs: str | None = None,
) -> int:
    """The number of modes :func:`enumerate_modes` would return, without keeping them.

    Each component's modes are enumerated face by face and checked, then dropped;
    decoupled components multiply.  Memory: one face's cells at a time.

    >>> count_modes([[0, -1, 0], [0, -1, -1]], [[1, 0, 0], [1, 0, 0]])
    10
    >>> count_modes([[1, 0, 0], [0, 1, 0], [0, 0, 1]] * 1, include_zero=False)
    7
    """
    problem = _exact_problem(N, T, feasible, snap)
    setup = _setup(problem.rows, problem.tangents, feasible, include_zero, include_separating, cs)
    total, all_separating = 1, True
    for c, only in zip(setup.dec.components, setup.only, strict=True):
        count, separating = 0, False
        for block in face_blocks(c, setup.k, only):
            _checked(block, c, setup.k)
            count += len(block)
            separating = separating or not block.kept.any(axis=1).all()
        total *= count
        all_separating = all_separating and separating
    return total - (not include_zero) - (not include_separating and all_separating)


def iter_modes(
    N: Any,
    T: Any = None,
    *,
    feasible: Literal["le", "ge"] = "le",
    include_zero: bool = True,
    include_separating: bool = True,
    snap: float | None = SNAP_TOLERANCE,
    cs: str | None = None,
    chunks: bool = False,
) -> Iterator[Any]:
    """The modes of :func:`enumerate_modes`, streamed in bounded memory.

    The component with the most contacts is enumerated face by face, the others are
    kept compact; each face's modes are yielded (with the other components' modes)
    before the next face is computed.  Order: face by face, so not the order of
    :func:`enumerate_modes`.

    Parameters
    ----------
    chunks
        Yield :class:`~apo_sym.modes.ModeChunk` arrays (no Mode objects, no
        witnesses) instead of :class:`~apo_sym.modes.Mode` objects.

    Other parameters are those of :func:`enumerate_modes`.

    >>> sorted(m.string for m in iter_modes([[0, -1, 0], [0, -1, -1]]))
    ['--', '-0', '0-', '00']
    """
    problem = _exact_problem(N, T, feasible, snap)
    setup = _setup(problem.rows, problem.tangents, feasible, include_zero, include_separating, cs)
    components = setup.dec.components
    big = max(range(len(components)), key=lambda i: len(components[i].contacts))
    kept = [
        None if i == big else _component(c, setup.k, only)
        for i, (c, only) in enumerate(zip(components, setup.only, strict=True))
    ]
    # The zero twist's and the all-separating mode lie in one face of the streamed
    # component each; they are left out when their face comes.
    for face in face_blocks(components[big], setup.k, setup.only[big]):
        _checked(face, components[big], setup.k)
        blocks = [face if b is None else b for b in kept]
        product = setup.product(blocks, include_zero, include_separating, None)
        for start in range(0, product.total, CHUNK):
            stop = min(start + CHUNK, product.total)
            if chunks:
                yield product.chunk(start, stop)
            else:
                yield from product.modes(start, stop)


@dataclass(frozen=True)
class _Setup:
    dec: Decomposition
    only: list[str | None]
    ge_rows: list[IntVec]
    t_rows: list[IntVec]
    n: int
    k: int

    def product(
        self,
        blocks: list[Block],
        include_zero: bool,
        include_separating: bool,
        states: Callable[[str], str] | None,
    ) -> Any:
        return make_product(
            blocks,
            [tuple(c.contacts) for c in self.dec.components],
            self.dec.lift,
            self.dec.shift,
            self.dec.free,
            self.ge_rows + self.t_rows,
            self.n,
            self.k,
            include_zero=include_zero,
            include_separating=include_separating,
            states=states,
        )


def _setup(
    rows: Sequence[Sequence[Fraction]],
    tangents: Sequence[Sequence[Fraction]],
    feasible: str,
    include_zero: Any,
    include_separating: Any,
    cs: Any,
) -> _Setup:
    """Integer ``≥ 0`` rows, their decomposition and the cs string of each component."""
    _check_flags(include_zero, include_separating)
    n = len(rows)
    d = len(rows[0])
    k = len(tangents) // n
    if cs is not None and (not isinstance(cs, str) or len(cs) != n or set(cs) - {"0", "-"}):
        raise InvalidInputError(f"cs must be a string of {n} characters 0 and -, got {cs!r}")
    sign = -1 if feasible == "le" else 1
    ge_rows = [_integers(r, sign) for r in rows]
    t_rows = [_integers(r, 1) for r in tangents]
    dec = decompose(ge_rows, t_rows, n, k, d)
    only = [None if cs is None else "".join(cs[i] for i in c.contacts) for c in dec.components]
    return _Setup(dec, only, ge_rows, t_rows, n, k)


def _check_flags(include_zero: Any, include_separating: Any) -> None:
    for name, flag in (("include_zero", include_zero), ("include_separating", include_separating)):
        if not isinstance(flag, bool):
            raise InvalidInputError(f"{name} must be True or False, got {flag!r}")


def _integers(row: Sequence[Fraction], sign: int) -> IntVec:
    """``sign · row`` as integers: the numerators when every entry is an integer."""
    if set(map(type, row)) == _FRACTION:  # the fields themselves, not the properties
        if set(map(_DENOMINATOR, row)) == _ONE:
            numerators = map(_NUMERATOR, row)
            return tuple(numerators if sign > 0 else map(neg, numerators))
    elif all(getattr(v, "denominator", 1) == 1 for v in row):
        return tuple(sign * v.numerator for v in row)
    return integer_row(tuple(sign * v for v in row))


_FRACTION, _ONE = {Fraction}, {1}
_DENOMINATOR, _NUMERATOR = attrgetter("_denominator"), attrgetter("_numerator")


def _component(p: Component, k: int, only: str | None) -> Block:
    """The modes of one component, face by face, each face's checked."""
    return Block.join([_checked(b, p, k) for b in face_blocks(p, k, only)])


def _checked(block: Block, p: Component, k: int) -> Block:
    """*block*, after checking every witness against the component's rows (own coordinates).

    Raises
    ------
    VerificationError
        For a witness of another mode, an infeasible one, or a mode found twice.
    """
    if not block.checked:
        check_block(block, p.normals, [t for ts in p.tangents for t in ts], k)
    return block


def _join_rule(a: str, b: str) -> str:
    return b if a == "exact input" else a


def mode_signs(
    rows: Sequence[Sequence[int]], tangents: Sequence[Sequence[int]], k: int, x: Sequence[int]
) -> tuple[str, tuple[tuple[int, ...], ...]]:
    """The mode (cs string, tangent signs) of twist *x* for ``rows x ≥ 0`` rows.

    *tangents* holds *k* rows per contact, rows ``i·k … i·k+k−1`` of contact ``i``.

    Raises
    ------
    InvalidInputError
        When *x* is infeasible (some ``rows · x < 0``).

    >>> mode_signs([(0, 1, 0), (0, 1, 1)], [(1, 0, 0), (1, 0, 0)], 1, (1, 0, 0))
    ('00', ((1,), (1,)))
    """
    values = [dot(r, x) for r in rows]
    for i, v in enumerate(values):
        if v < 0:
            raise InvalidInputError(f"twist {tuple(x)} violates contact {i}")
    return signs(values + [dot(t, x) for t in tangents], len(rows), k)
