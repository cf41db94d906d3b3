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
4. **Witnesses** (``_witnesses``): the sum of a cell's rays and lines, checked
   exactly against every row before it is returned.

The modes, the mode set and its graph (the facet relation between the modes) are here.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace
from fractions import Fraction
from functools import cached_property
from typing import Any, Literal, overload

from apo_sym.errors import InvalidInputError
from apo_sym.linalg import dot, integer_row
from apo_sym.modes._components import Factors, decompose, product
from apo_sym.modes._lattice import component_modes
from apo_sym.modes._witnesses import check_modes, signs
from apo_sym.modes.matrix import SNAP_TOLERANCE, SnappedEntry, as_exact_matrix

__all__ = ["Mode", "ModeSet", "enumerate_modes", "mode_signs", "modes_of_rows"]

IntVec = tuple[int, ...]
_SIGN_CHAR = {1: "+", -1: "-", 0: "0"}


@dataclass(frozen=True)
class Mode:
    """One contact mode.

    Attributes
    ----------
    contacts
        One character per contact: ``'0'`` kept, ``'-'`` separating (modus convention).
    tangents
        Per contact, the signs (``1``, ``-1``, ``0``) of its tangent rows at the
        witness; ``()`` for a separating contact or when there are no tangents.
    witness
        A twist realising the mode: a primitive integer vector, checked exactly.
    dim
        Dimension of the mode's cell (a relatively open polyhedral cone).
    state
        For planar cs modes made by :func:`apo_sym.modes.contact_modes`: the contact
        state (of the 18) of the kept contacts; otherwise ``None``.
    """

    contacts: str
    tangents: tuple[tuple[int, ...], ...]
    witness: IntVec
    dim: int
    state: str | None = None

    @property
    def kept(self) -> tuple[int, ...]:
        """Indices of the kept contacts."""
        return tuple(i for i, c in enumerate(self.contacts) if c == "0")

    @property
    def separating(self) -> tuple[int, ...]:
        """Indices of the separating contacts."""
        return tuple(i for i, c in enumerate(self.contacts) if c == "-")

    @property
    def key(self) -> tuple[str, tuple[tuple[int, ...], ...]]:
        """``(contacts, tangents)``: what identifies the mode."""
        return (self.contacts, self.tangents)

    @property
    def string(self) -> str:
        """The modus string: the cs string, then ``+``/``-``/``0`` for the kept contacts' tangents.

        >>> Mode("0-", ((1, 0), ()), (1, 0, 0), 2).string
        '0-+0'
        """
        return self.contacts + "".join(_SIGN_CHAR[s] for t in self.tangents for s in t)

    def __str__(self) -> str:
        return self.string


@dataclass(frozen=True)
class ModeSet(Sequence[Mode]):
    """The modes of a contact configuration, with the exact rows they were computed from.

    Attributes
    ----------
    modes
        The modes, cs faces in order of increasing dimension and, within a face,
        its cells in the order found.
    rows, tangent_rows
        The contact rows and tangent rows as exact Fractions, in the ``feasible``
        convention of the input.
    feasible
        ``"le"`` (``N x ≤ 0`` feasible) or ``"ge"``.
    k
        Tangent rows per contact (0: cs modes only).
    rule
        How the input was made exact (``"exact input"`` or the float rule).
    snapped
        The float entries the rule moved.
    """

    modes: tuple[Mode, ...]
    rows: tuple[tuple[Fraction, ...], ...]
    tangent_rows: tuple[tuple[Fraction, ...], ...]
    feasible: str
    k: int
    rule: str
    snapped: tuple[SnappedEntry, ...] = ()
    # The product structure (a private _components.Factors) that graph builds on.
    _factors: Any = field(default=None, repr=False, compare=False)

    @overload
    def __getitem__(self, index: int) -> Mode: ...
    @overload
    def __getitem__(self, index: slice) -> tuple[Mode, ...]: ...
    def __getitem__(self, index):
        return self.modes[index]

    def __len__(self) -> int:
        return len(self.modes)

    def __iter__(self) -> Iterator[Mode]:
        return iter(self.modes)

    @property
    def n_contacts(self) -> int:
        """Number of contacts."""
        return len(self.rows)

    @property
    def twist_dim(self) -> int:
        """Dimension ``d`` of twist space."""
        return len(self.rows[0]) if self.rows else len(self.modes[0].witness)

    def strings(self) -> list[str]:
        """The modus strings of the modes (:attr:`Mode.string`)."""
        return [m.string for m in self.modes]

    def letters(self) -> list[str]:
        """Planar frictional modes as MATLAB-convention letters, one per contact.

        ``s`` separating, ``f`` fixed (sticking), ``r`` sliding along ``+t``, ``l``
        along ``−t`` (``t = (ny, −nx)``).  Needs exactly one tangent row per contact.

        >>> from apo_sym.modes import contact_modes
        >>> sorted(contact_modes([((0, 0), (0, 1)), ((1, 0), (0, 1))], friction=True).letters())
        ['ff', 'fs', 'll', 'ls', 'rr', 'rs', 'sf', 'sl', 'sr', 'ss']
        """
        if self.k != 1:
            raise InvalidInputError(
                f"letters need one tangent row per contact (planar friction), got k={self.k}"
            )
        return [_letters(m) for m in self.modes]

    def find(self, key: str) -> Mode:
        """The mode with modus string *key*.

        Raises
        ------
        InvalidInputError
            When no mode has that string.
        """
        for m in self.modes:
            if m.string == key:
                return m
        raise InvalidInputError(f"no mode {key!r} in this set")

    @cached_property
    def graph(self) -> Any:
        """The face lattice of the modes as a :class:`networkx.DiGraph`.

        Nodes are mode indices (attributes ``mode``, ``string``, ``dim``); an edge
        ``a → b`` says that mode ``a``'s cell is a facet of mode ``b``'s closure
        (``a`` lies in the closure of ``b`` and has one dimension less): the
        transitions between modes by making or breaking one contact or starting or
        stopping one slip.

        Cost: quadratic in the number of modes of each independent component (see
        :func:`enumerate_modes`); the modes of decoupled components form a product,
        whose lattice is the product of theirs, built in time linear in its edges.
        """
        import networkx as nx

        g = nx.DiGraph()
        for i, m in enumerate(self.modes):
            g.add_node(i, mode=m, string=m.string, dim=m.dim)
        factors = self._factors
        if factors is None or len(factors.components) < 2:
            g.add_edges_from(_hasse_edges(self.modes, self.k))
            return g
        where = {parts: i for i, parts in enumerate(factors.parts)}
        for c, local in enumerate(factors.components):
            below: dict[int, list[int]] = {}
            for a, b in _hasse_edges(local, self.k):
                below.setdefault(b, []).append(a)
            for i, parts in enumerate(factors.parts):
                for a in below.get(parts[c], ()):
                    j = where.get((*parts[:c], a, *parts[c + 1 :]))
                    if j is not None:
                        g.add_edge(j, i)
        return g

    def adjacency(self) -> Any:
        """The mode adjacency graph: :attr:`graph` as an undirected :class:`networkx.Graph`."""
        return self.graph.to_undirected()


def _letters(m: Mode) -> str:
    out = []
    for c, t in zip(m.contacts, m.tangents, strict=True):
        if c == "-":
            out.append("s")
        else:
            out.append({0: "f", 1: "r", -1: "l"}[t[0]])
    return "".join(out)


def enumerate_modes(
    N: Any,
    T: Any = None,
    *,
    feasible: Literal["le", "ge"] = "le",
    include_zero: bool = True,
    include_separating: bool = True,
    snap: float | None = SNAP_TOLERANCE,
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
        Rule for float entries: the relative tolerance of the simplest-rational rule
        (default :data:`~apo_sym.modes.matrix.SNAP_TOLERANCE`), or ``None`` for the
        floats' exact binary values.  Exact entries are never changed.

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

    With the tangent rows ``(1, 0, 0)`` of both contacts, the ten frictional modes:

    >>> len(enumerate_modes([[0, -1, 0], [0, -1, -1]], [[1, 0, 0], [1, 0, 0]]))
    10
    """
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
    return modes_of_rows(
        nm.rows,
        tm.rows if tm else (),
        feasible=feasible,
        include_zero=include_zero,
        include_separating=include_separating,
        rule=rule,
        snapped=snapped,
    )


def modes_of_rows(
    rows: Sequence[Sequence[Fraction]],
    tangents: Sequence[Sequence[Fraction]] = (),
    *,
    feasible: Literal["le", "ge"] = "ge",
    include_zero: bool = True,
    include_separating: bool = True,
    rule: str = "exact input",
    snapped: tuple[SnappedEntry, ...] = (),
    states: Any = None,
) -> ModeSet:
    """:func:`enumerate_modes` of rows already exact (Fractions), recording *rule*.

    *states*, if given, maps a cs string to the name of the contact state of its kept
    contacts (planar contacts).

    Raises
    ------
    InvalidInputError
        When *include_zero* or *include_separating* is not a bool.
    """
    for name, flag in (("include_zero", include_zero), ("include_separating", include_separating)):
        if not isinstance(flag, bool):
            raise InvalidInputError(f"{name} must be True or False, got {flag!r}")
    n = len(rows)
    d = len(rows[0])
    k = len(tangents) // n
    sign = -1 if feasible == "le" else 1
    ge_rows = [integer_row(tuple(sign * v for v in r)) for r in rows]
    t_rows = [integer_row(tuple(r)) for r in tangents]
    modes, factors = _enumerate(ge_rows, t_rows, n, k, d)
    keep = [
        i
        for i, m in enumerate(modes)
        if (include_zero or not _is_zero_mode(m)) and (include_separating or "0" in m.contacts)
    ]
    if len(keep) < len(modes):
        modes = [modes[i] for i in keep]
        factors = factors.select(keep)
    if states is not None:
        modes = [replace(m, state=states(m.contacts)) for m in modes]
    return ModeSet(
        tuple(modes),
        tuple(tuple(r) for r in rows),
        tuple(tuple(r) for r in tangents),
        feasible,
        k,
        rule,
        snapped,
        factors,
    )


def _join_rule(a: str, b: str) -> str:
    return b if a == "exact input" else a


def _is_zero_mode(m: Mode) -> bool:
    return "-" not in m.contacts and not any(s for t in m.tangents for s in t)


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


# --- the algorithm ----------------------------------------------------------------------


def _enumerate(
    rows: list[IntVec], tangents: list[IntVec], n: int, k: int, d: int
) -> tuple[list[Mode], Factors]:
    """The modes, checked, and their factors: the components' own modes and each mode's parts."""
    dec = decompose(rows, tangents, n, k, d)
    per_component = [component_modes(c, k) for c in dec.components]
    combined = product(per_component, dec, n)
    combined.sort(key=lambda m: (m[3], m[0].count("-")))  # stable: by dim, then separations
    modes = [Mode(cs, tan, x, dim) for cs, tan, x, dim, _ in combined]
    check_modes(modes, rows, tangents, k)
    local = [[Mode(*m) for m in part] for part in per_component]
    return modes, Factors(local, [parts for *_, parts in combined])


# --- the mode graph ----------------------------------------------------------------------


def _code(m: Mode, k: int) -> tuple[int, int, int, int]:
    """Bit masks (kept, tangent-defined, tangent-positive, tangent-negative) of a mode."""
    kept = defined = pos = neg = 0
    for i, (c, t) in enumerate(zip(m.contacts, m.tangents, strict=True)):
        if c == "0":
            kept |= 1 << i
            for j, s in enumerate(t):
                bit = 1 << (i * k + j)
                defined |= bit
                if s > 0:
                    pos |= bit
                elif s < 0:
                    neg |= bit
    return kept, defined, pos, neg


def _below(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> bool:
    """Is mode a in the closure of mode b?

    Contacts kept by b are kept by a, and where b defines a tangent sign, a's sign is
    0 or b's.
    """
    if b[0] & ~a[0]:
        return False
    return not (a[2] & b[1] & ~b[2]) and not (a[3] & b[1] & ~b[3])


def _hasse_edges(modes: Sequence[Mode], k: int) -> list[tuple[int, int]]:
    """Facet edges (a, b): a in the closure of b, one dimension less (pairwise test)."""
    coded = [_code(m, k) for m in modes]
    by_dim: dict[int, list[int]] = {}
    for i, m in enumerate(modes):
        by_dim.setdefault(m.dim, []).append(i)
    edges = []
    for dim, upper in by_dim.items():
        for b in upper:
            for a in by_dim.get(dim - 1, ()):
                if _below(coded[a], coded[b]):
                    edges.append((a, b))
    return edges
