"""Exact enumeration of contact modes: faces of ``A*`` and their sliding/sticking cells.

Conventions (:doc:`/modes`).  ``n`` contacts with rows ``N`` (``N x ≤ 0`` feasible
with ``feasible="le"``, ``N x ≥ 0`` with ``"ge"``) and optional tangent rows ``T``
(``k`` per contact, rows ``i·k … i·k+k−1`` of contact ``i``).  A **mode** is a sign
pattern realised by some twist ``x``: each contact is kept (``N_i x = 0``, ``'0'``)
or separating (``'-'``, in the modus convention), and each tangent row of a kept
contact has a sign ``+``, ``-`` or ``0`` (``T_ij x``).

Algorithm (all exact, integer arithmetic, no LP):

1. **Decomposition.**  The rows (normals and tangents) are split into the
   connected components of their linear matroid, merged so that a contact's rows
   stay together.  Components whose spans meet only in 0 are independent: the
   modes are the product of the components' modes.  Each component is solved in
   coordinates ``y = B x`` of its own row basis ``B`` (full rank, smaller).
2. **cs modes** are the non-empty faces of the cone ``{y : N y ≥ 0}`` (``A*``):
   one exact double description (:func:`apo_sym.core.cone.polyhedral_cone`,
   cddlib), the incidences of rows and extreme rays as bit masks, and the face
   lattice by closure (a face is the set of rays tight on a set of rows; joins by
   intersecting masks).  The witness of a face is the sum of its rays and lines.
3. **ss modes** of a cs face ``F``: its generators are refined by the tangent rows of
   its kept contacts one at a time.  A cell is a relatively open cone kept as the
   extreme rays and lines of its closure, each ray with the bit mask of the rows
   it makes tight.  A row positive (negative) on some generator and negative
   (positive) on another splits the cell into three; the new rays are the
   combinations of adjacent ray pairs (double-description step, adjacency by the
   combinatorial test on the masks).  The witness of a cell is the sum of its rays
   and lines (a point of its relative interior).
4. Every witness is checked exactly against every row before it is returned.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace
from fractions import Fraction
from functools import cached_property
from typing import Any, Literal, overload

import cdd
import cdd.gmp

from apo_sym.errors import InvalidInputError, VerificationError
from apo_sym.linalg import (
    component_basis,
    dot,
    int_rank,
    integer_row,
    null_space,
    primitive_int,
    right_inverse,
)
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


@dataclass
class _Problem:
    """A component: rows in its own coordinates (integers), contacts it owns."""

    contacts: list[int]  # global contact indices, in order
    normals: list[IntVec]  # one per contact
    tangents: list[list[IntVec]]  # k per contact
    dim: int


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
    for name, flag in (("include_zero", include_zero), ("include_separating", include_separating)):
        if not isinstance(flag, bool):
            raise InvalidInputError(f"{name} must be True or False, got {flag!r}")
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
    """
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

    Raises
    ------
    InvalidInputError
        When *x* is infeasible (some ``rows · x < 0``).

    >>> mode_signs([(0, 1, 0), (0, 1, 1)], [(1, 0, 0), (1, 0, 0)], 1, (1, 0, 0))
    ('00', ((1,), (1,)))
    """
    cs = []
    tan = []
    for i, r in enumerate(rows):
        v = dot(r, x)
        if v < 0:
            raise InvalidInputError(f"twist {tuple(x)} violates contact {i}")
        cs.append("0" if v == 0 else "-")
        if v == 0:
            tan.append(tuple(_sgn(dot(tangents[i * k + j], x)) for j in range(k)))
        else:
            tan.append(())
    return "".join(cs), tuple(tan)


def _row_values(rows: list[IntVec], points: list[IntVec]) -> list[list[int]]:
    """``rows · point`` for every point, exactly (int64 NumPy when no product can overflow)."""
    if not rows or not points:
        return [[] for _ in points]
    import numpy as np

    d = len(rows[0])
    big_r = max(abs(v) for r in rows for v in r)
    big_p = max((abs(v) for p in points for v in p), default=0)
    if big_r * big_p * max(d, 1) < 2**62:
        out = np.array(points, dtype=np.int64) @ np.array(rows, dtype=np.int64).T
        return out.tolist()
    return [[dot(r, p) for r in rows] for p in points]


def _sgn(v: int) -> int:
    return (v > 0) - (v < 0)


# --- the algorithm ----------------------------------------------------------------------


def _enumerate(
    rows: list[IntVec], tangents: list[IntVec], n: int, k: int, d: int
) -> tuple[list[Mode], _Factors]:
    """The modes, and their factors: the components' own modes and each mode's parts."""
    problems, lift, den = _decompose(rows, tangents, n, k, d)
    # Directions no row sees: added to every witness (no sign changes), so a mode of
    # positive dimension has a non-zero witness.
    rank = sum(p.dim for p in problems)
    kernel = null_space(rows + tangents, d) if rank < d else []
    shift = tuple(den * sum(col) for col in zip(*kernel, strict=True)) if kernel else None
    per_problem = [_solve(p, k) for p in problems]
    # Product of the components' modes; each part is (cs chars, tangent signs, y, dim).
    order = [c for p in problems for c in p.contacts]
    identity = order == list(range(n))
    position = [0] * n
    for i, c in enumerate(order):
        position[c] = i
    free = d - sum(p.dim for p in problems)  # directions no row sees
    combos: list[tuple] = [((), (), (), 0, ())]
    for part in per_problem:
        combos = [
            ((*cs, m[0]), (*tan, *m[1]), (*y, *m[2]), dim + m[3], (*parts, j))
            for cs, tan, y, dim, parts in combos
            for j, m in enumerate(part)
        ]
    out: list[Mode] = []
    index_of: list[tuple[int, ...]] = []
    for cs_parts, tan, y, dim, parts in combos:
        index_of.append(parts)
        cs_chars = "".join(cs_parts)
        x = tuple(dot(row, y) for row in lift)
        x = primitive_int(tuple(a + b for a, b in zip(x, shift, strict=True)) if shift else x)
        if identity:
            out.append(Mode(cs_chars, tan, x, dim + free))
        else:
            contacts = "".join([cs_chars[position[c]] for c in range(n)])
            out.append(Mode(contacts, tuple(tan[position[c]] for c in range(n)), x, dim + free))
    order_ = sorted(range(len(out)), key=lambda i: (out[i].dim, out[i].contacts.count("-")))
    out = [out[i] for i in order_]
    index_of = [index_of[i] for i in order_]
    _check(out, rows, tangents, k)
    local = [[Mode(m[0], m[1], m[2], m[3]) for m in part] for part in per_problem]
    return out, _Factors(local, index_of)


@dataclass(frozen=True)
class _Factors:
    """The product structure of a mode set: each component's modes, each mode's parts."""

    components: list[list[Mode]]
    parts: list[tuple[int, ...]]

    def select(self, keep: list[int]) -> _Factors:
        return _Factors(self.components, [self.parts[i] for i in keep])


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


def _check(modes: list[Mode], rows: list[IntVec], tangents: list[IntVec], k: int) -> None:
    """Re-check every witness exactly against every row, and that no mode repeats."""
    seen = set()
    values = _row_values(rows + tangents, [m.witness for m in modes])
    n = len(rows)
    for m, vals in zip(modes, values, strict=True):
        if any(v < 0 for v in vals[:n]):
            raise VerificationError(f"witness {m.witness} of mode {m.string} is infeasible")
        cs = "".join("0" if v == 0 else "-" for v in vals[:n])
        tan = tuple(
            tuple(_sgn(v) for v in vals[n + i * k : n + (i + 1) * k]) if c == "0" else ()
            for i, c in enumerate(cs)
        )
        got = (cs, tan)
        if got != m.key:
            raise VerificationError(
                f"witness {m.witness} of mode {m.string} realises {got}, not the mode"
            )
        if m.key in seen:
            raise VerificationError(f"mode {m.string} enumerated twice")
        seen.add(m.key)


def _decompose(
    rows: list[IntVec], tangents: list[IntVec], n: int, k: int, d: int
) -> tuple[list[_Problem], list[IntVec], int]:
    """Components of the row matroid (merged per contact), each in its own coordinates."""
    all_rows = list(rows) + list(tangents)
    owner = list(range(n)) + [i // k for i in range(len(tangents))] if k else list(range(n))
    basis, expr = component_basis(all_rows)
    parent = list(range(n))

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for i, e in expr.items():
        for j in e:
            ra, rb = find(owner[i]), find(owner[j])
            if ra != rb:
                parent[ra] = rb
    groups: dict[int, list[int]] = {}
    for c in range(n):
        groups.setdefault(find(c), []).append(c)
    problems = []
    lift_rows: list[IntVec] = []
    basis_set = set(basis)
    for contacts in groups.values():
        mine = set(contacts)
        gbasis = [b for b in basis if owner[b] in mine]
        index = {b: j for j, b in enumerate(gbasis)}

        def coords(i: int, index=index) -> IntVec:
            vec = [Fraction(0)] * len(index)
            for j, c in expr[i].items():
                vec[index[j]] = c
            return integer_row(tuple(vec)) if vec else ()

        normals = [coords(c) for c in contacts]
        tans = [[coords(n + c * k + j) for j in range(k)] for c in contacts]
        problems.append(_Problem(contacts, normals, tans, len(gbasis)))
        lift_rows.extend(all_rows[b] for b in gbasis)
    assert len(lift_rows) == len(basis_set)
    # x = M y / den solves (stacked bases) x = y; positive scaling keeps every sign.
    if not lift_rows:
        return problems, [() for _ in range(d)], 1
    inv, den = right_inverse(lift_rows)
    return problems, [tuple(r) for r in inv], den


def _solve(p: _Problem, k: int) -> list[tuple[str, tuple[tuple[int, ...], ...], IntVec, int]]:
    """Modes of one component: (cs chars, tangent signs per contact, witness y, dim)."""
    m = len(p.contacts)
    if p.dim == 0:
        return [("0" * m, tuple((0,) * k for _ in range(m)), (), 0)]
    lines, rays = _double_description(p.normals, p.dim)
    full = (1 << m) - 1
    zmask = [sum(1 << i for i, r in enumerate(p.normals) if dot(r, g) == 0) for g in rays]
    faces = _faces(zmask, len(rays), full)
    out = []
    ranks: list[int] = []
    for emask, rmask, parent in faces:
        face_rays = [rays[j] for j in range(len(rays)) if rmask >> j & 1]
        if parent < 0:
            ranks.append(0)
        elif rmask.bit_count() == faces[parent][1].bit_count() + 1:
            ranks.append(ranks[parent] + 1)  # one ray more than a proper subface
        else:
            ranks.append(int_rank(face_rays))
        dim = len(lines) + ranks[-1]
        cs = "".join("0" if emask >> i & 1 else "-" for i in range(m))
        if k == 0:
            out.append((cs, tuple(() for _ in range(m)), _sum(face_rays + lines, p.dim), dim))
            continue
        masks = [zmask[j] for j in range(len(rays)) if rmask >> j & 1]
        kept = [i for i in range(m) if emask >> i & 1]
        for signs, y, cdim in _refine(p, k, kept, lines, face_rays, masks, dim):
            tan = tuple(signs[i] if i in signs else () for i in range(m))
            out.append((cs, tan, y, cdim))
    return out


def _double_description(rows: list[IntVec], dim: int) -> tuple[list[IntVec], list[IntVec]]:
    """Lines and extreme rays of ``{y : rows · y ≥ 0}`` as primitive integer vectors.

    cddlib's exact double description (``cdd.gmp``) on integer rows, read as in
    :func:`apo_sym.core.cone.polyhedral_cone` (apex skipped, the empty system is the
    whole space).
    """
    nonzero = [r for r in rows if any(r)]
    if not nonzero:
        return [tuple(int(i == j) for j in range(dim)) for i in range(dim)], []
    mat = cdd.gmp.matrix_from_array([[0, *r] for r in nonzero], rep_type=cdd.RepType.INEQUALITY)
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    lines, rays = [], []
    for index, (t, *v) in enumerate(gen.array):
        if t != 0 or not any(v):
            continue
        if all(x.denominator == 1 for x in v):
            vec = primitive_int(tuple(int(x.numerator) for x in v))
        else:
            vec = primitive_int(integer_row(v))
        (lines if index in gen.lin_set else rays).append(vec)
    return lines, rays


def _sum(vectors: list[IntVec], dim: int) -> IntVec:
    if not vectors:
        return (0,) * dim
    return primitive_int(tuple(sum(c) for c in zip(*vectors, strict=True)))


def _faces(zmask: list[int], nrays: int, full: int) -> list[tuple[int, int, int]]:
    """All faces as (equality mask over rows, ray mask, index of a subface it was reached from).

    By closure from the lineality face (subface index -1): each face joined with each
    ray outside it.  A face is determined by its equality set, so a join already seen
    is skipped before its closure is computed.
    """
    order = [(full, 0, -1)]
    seen = {full}
    frontier = [0]
    while frontier:
        nxt = []
        for index in frontier:
            emask, rmask, _ = order[index]
            for j in range(nrays):
                if rmask >> j & 1:
                    continue
                e2 = emask & zmask[j]
                if e2 in seen:
                    continue
                seen.add(e2)
                r2 = 0
                for h, zh in enumerate(zmask):
                    if zh & e2 == e2:
                        r2 |= 1 << h
                order.append((e2, r2, index))
                nxt.append(len(order) - 1)
        frontier = nxt
    return order


def _refine(
    p: _Problem,
    k: int,
    kept: list[int],
    lines: list[IntVec],
    rays: list[IntVec],
    masks: list[int],
    dim: int,
) -> list[tuple[dict[int, tuple[int, ...]], IntVec, int]]:
    """Cells of a cs face cut by the kept contacts' tangent rows (see the module docstring)."""
    m = len(p.contacts)
    # cell: (signs per kept contact so far, lines, rays, masks, dim)
    cells: list[tuple[tuple[int, ...], list[IntVec], list[IntVec], list[int], int]] = [
        ((), lines, rays, masks, dim)
    ]
    bit = m  # tangent row bits follow the normal-row bits
    for c in kept:
        for j in range(k):
            t = p.tangents[c][j]
            b = 1 << bit
            bit += 1
            nxt = []
            for cell in cells:
                nxt.extend(_split(cell, t, b))
            cells = nxt
    out = []
    for signs, lines_, rays_, _masks, cdim in cells:
        per = {}
        for a, c in enumerate(kept):
            per[c] = signs[a * k : (a + 1) * k]
        out.append((per, _sum(rays_ + lines_, p.dim), cdim))
    return out


def _split(cell, t: IntVec, b: int):
    signs, lines, rays, masks, dim = cell
    lv = [dot(t, g) for g in lines]
    if any(lv):
        piv = next(i for i, v in enumerate(lv) if v)
        l0, a0 = lines[piv], lv[piv]
        if a0 < 0:
            l0, a0 = tuple(-x for x in l0), -a0
        # Project along l0 onto t = 0 (positive multiples: every old sign is kept).
        new_lines = [
            primitive_int(tuple(a0 * x - v * y for x, y in zip(g, l0, strict=True)))
            for i, (g, v) in enumerate(zip(lines, lv, strict=True))
            if i != piv
        ]
        proj = []
        for g in rays:
            v = dot(t, g)
            proj.append(
                primitive_int(tuple(a0 * x - v * y for x, y in zip(g, l0, strict=True))) if v else g
            )
        # The line becomes a ray tight on every earlier constraint (all rows vanish on
        # lines), not on t.
        l0_mask = b - 1
        zero_masks = [mk | b for mk in masks]
        neg_l0 = tuple(-x for x in l0)
        return [
            ((*signs, 1), new_lines, [*proj, l0], [*zero_masks, l0_mask], dim),
            ((*signs, 0), new_lines, proj, zero_masks, dim - 1),
            ((*signs, -1), new_lines, [*proj, neg_l0], [*zero_masks, l0_mask], dim),
        ]
    vals = [dot(t, g) for g in rays]
    pos = [i for i, v in enumerate(vals) if v > 0]
    neg = [i for i, v in enumerate(vals) if v < 0]
    if not pos or not neg:
        new_masks = [mk | b if v == 0 else mk for mk, v in zip(masks, vals, strict=True)]
        s = 1 if pos else (-1 if neg else 0)
        return [((*signs, s), lines, rays, new_masks, dim)]
    zero = [i for i, v in enumerate(vals) if v == 0]
    new_rays, new_masks = [], []
    for i in pos:
        for j in neg:
            common = masks[i] & masks[j]
            if any(h != i and h != j and masks[h] & common == common for h in range(len(rays))):
                continue
            vi, vj = vals[i], -vals[j]
            g = primitive_int(tuple(vi * y + vj * x for x, y in zip(rays[i], rays[j], strict=True)))
            new_rays.append(g)
            new_masks.append(common | b)
    z_rays = [rays[i] for i in zero]
    z_masks = [masks[i] | b for i in zero]
    return [
        (
            (*signs, 1),
            lines,
            [rays[i] for i in pos] + z_rays + new_rays,
            [masks[i] for i in pos] + z_masks + new_masks,
            dim,
        ),
        ((*signs, 0), lines, z_rays + new_rays, z_masks + new_masks, dim - 1),
        (
            (*signs, -1),
            lines,
            [rays[i] for i in neg] + z_rays + new_rays,
            [masks[i] for i in neg] + z_masks + new_masks,
            dim,
        ),
    ]
