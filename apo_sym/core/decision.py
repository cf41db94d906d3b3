"""The contact state as a function of the signs of a few minors: the compiled decision.

This module turns the cone analysis of :mod:`apo_sym.core.classification` into a fixed,
loop-free decision procedure.  It is exact here (Python integers); the numeric
classifier (:mod:`apo_sym.core.numeric`) runs the *same* procedure on floats, with a
tolerance deciding when a minor counts as zero.

Derivation
----------
Let the contact rows be ``r_1 … r_m`` in twist space ``R³`` and ``n_i`` their
first two entries (the normals).  ``A* = {x : r_i · x ≥ 0}`` is the dual of the
cone ``K = cone(r_1 … r_m)``, and ``A* ∩ T`` is, in the coordinates ``(vx, vy)``
of ``T = {ω = 0}``, the dual of the plane cone ``N = cone(n_1 … n_m)``.

1. *Faces of a dual cone.*  For a cone ``K`` in ``Rᵈ`` the lineality space of
   ``K*`` is ``K^⊥`` (dimension ``d − rank K``) and the linear hull of ``K*`` is
   ``(lin K)^⊥`` (dimension ``d − dim lin K``), where ``lin K = K ∩ −K``.  By
   Tucker–Goldman ``K*`` has faces of every dimension in between.  Hence

   * faces of ``A*``:      ``3 − R … 3 − L`` with ``R = rank(r)``, ``L = dim lin K``;
   * faces of ``A* ∩ T``:  ``2 − P … 2 − Λ`` with ``P = rank(n)``, ``Λ = dim lin N``.

   The state is a function of the **signature** ``(R, L, P, Λ)``
   (:data:`SIGNATURES`, derived from :data:`~apo_sym.core.states.STATE_TABLE`).

2. *Lineality by positive circuits.*  ``r_i ∈ lin K`` iff ``−r_i ∈ K`` iff some
   non-negative dependence ``Σ λ_j r_j = 0`` has ``λ_i > 0`` (write ``−r_i`` as a
   non-negative combination and move it across: no theorem is needed).  By the
   conformal decomposition of a non-negative kernel vector, ``i`` then lies in a
   **positive circuit**: a minimal set ``C`` of rows with ``Σ_{j∈C} λ_j r_j = 0``,
   all ``λ_j > 0`` (a minimal dependent set has at most ``rank + 1`` elements, so
   ``|C| ≤ 4``).  So ``lin K`` is spanned by
   the union ``Z`` of the positive circuits, and ``L = rank(Z)``.  The rows in
   ``Z`` are exactly the implicit equalities of ``A*``: the contacts every
   feasible motion keeps closed (:attr:`Decision.maintained`).

3. *Positive circuits as signs of minors.*  In ``R³`` (``×`` the cross product,
   ``D_ijk = det(r_i, r_j, r_k)``, ``X_ij = r_i × r_j``):

   * ``{i, j}``: ``X_ij = 0`` and ``r_i · r_j < 0`` (opposite rows);
   * ``{i, j, k}``: ``D_ijk = 0``, no ``X`` of the three pairs is zero, and the
     cyclic crosses ``X_ij, X_jk, X_ki`` point the same way (pairwise positive
     dot products): ``0`` is then inside the triangle of the three rows in
     their plane (Cramer's rule in the plane);
   * ``{i, j, k, l}`` (``i<j<k<l``): ``D_jkl, −D_ikl, D_ijl, −D_ijk`` are non-zero
     and of one sign (Cramer's rule for ``r_i = −Σ λ r``).

   In the plane of normals the same with ``c_ij = n_i × n_j`` (the third entry
   of ``X_ij``): ``{i, j}`` when ``c_ij = 0`` and ``n_i · n_j < 0``; ``{i, j, k}``
   when ``c_ij, c_jk, c_ki`` are non-zero and of one sign.

4. *Ranks by minors.*  ``R = 3`` iff some ``D ≠ 0``, else ``2`` iff some ``X ≠ 0``,
   else ``1`` iff there is a row.  ``L`` is the rank of the rows in ``Z`` computed
   the same way (a 4-circuit gives ``3`` and a 3-circuit ``≥ 2`` at once).  ``P``
   and ``Λ`` likewise with ``c_ij``.

Scaling a row by a positive number and applying an invertible linear map to
twist space change no sign that matters here, so integer rows (denominators
cleared row by row, see :func:`integer_row_function`) decide exactly.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache
from itertools import combinations
from typing import Any, NamedTuple

from apo_sym.core.states import STATE_TABLE, State, StateInfo
from apo_sym.errors import ApoSymError, InvalidContactError
from apo_sym.linalg import cross2, cross3, integer_row

__all__ = [
    "EXACT_QUADRUPLE_LIMIT",
    "SIGNATURES",
    "Decision",
    "Signature",
    "decide_rows",
    "decide_rows_lp",
    "integer_row_function",
    "signature_of",
    "state_from_signature",
]


class Signature(NamedTuple):
    """``(R, L, P, Λ)``: the four integers that fix the pair (type of ``A*``, type of ``A* ∩ T``).

    ``rank`` is the rank of the rows, ``lineality`` the dimension of ``lin cone(rows)``,
    ``normal_rank`` the rank of the normals and ``normal_lineality`` the dimension of
    ``lin cone(normals)``; ``A*`` has faces of the dimensions ``3 − R … 3 − L`` and
    ``A* ∩ T`` of ``2 − P … 2 − Λ`` (step 1 of the derivation).  A named tuple: it
    compares, sorts and hashes as the plain tuple of the four numbers.

    >>> s = Signature(2, 0, 1, 0)
    >>> s.astar_face_dims, s.t_face_dims, s.state
    ((1, 2, 3), (1, 2), <State.A1: 'A1'>)
    >>> s == (2, 0, 1, 0), Signature(1, 1, 0, 0).state is None
    (True, True)
    """

    rank: int
    lineality: int
    normal_rank: int
    normal_lineality: int

    @property
    def astar_face_dims(self) -> tuple[int, ...]:
        """Face dimensions of ``A*``: ``3 − R … 3 − L``."""
        return tuple(range(3 - self.rank, 3 - self.lineality + 1))

    @property
    def t_face_dims(self) -> tuple[int, ...]:
        """Face dimensions of ``A* ∩ T``: ``2 − P … 2 − Λ``."""
        return tuple(range(2 - self.normal_rank, 2 - self.normal_lineality + 1))

    @property
    def state(self) -> State | None:
        """The contact state with this signature, or None when no state has it."""
        return SIGNATURES.get(self)

    def as_list(self) -> list[int]:
        """``[R, L, P, Λ]``."""
        return list(self)


def signature_of(info: StateInfo) -> Signature:
    """The signature a state's row of Table 1 forces (step 1 of the derivation).

    >>> signature_of(State.A1.info)
    Signature(rank=2, lineality=0, normal_rank=1, normal_lineality=0)
    """
    return Signature(
        info.rank,
        3 - max(info.astar_face_dims),
        2 - min(info.t_face_dims),
        2 - max(info.t_face_dims),
    )


#: Signature -> state, for the 18 states; every other signature is unrealisable.
SIGNATURES: dict[tuple[int, int, int, int], State] = {
    signature_of(i): s for s, i in STATE_TABLE.items()
}


def state_from_signature(signature: Sequence[int]) -> State:
    """The state with this signature.

    >>> state_from_signature((3, 0, 2, 0))
    <State.B1: 'B1'>
    """
    key = tuple(signature)
    state = SIGNATURES.get(Signature(*key)) if len(key) == 4 else None
    if state is None:
        raise ApoSymError(f"signature {key} belongs to no contact state")
    return state


@dataclass(frozen=True)
class Decision:
    """Outcome of :func:`decide_rows`: the signature and the circuit supports.

    Attributes
    ----------
    signature
        ``(R, L, P, Λ)``.
    maintained
        Rows in a positive circuit of the rows (implicit equalities of ``A*``).
    maintained_by_translations
        Rows whose normal is in a positive circuit of the normals (implicit
        equalities of ``A* ∩ T``).
    """

    signature: Signature
    maintained: tuple[int, ...]
    maintained_by_translations: tuple[int, ...]

    @property
    def state(self) -> State:
        """The contact state."""
        return state_from_signature(self.signature)


@cache
def integer_row_function() -> Callable:
    """Compile the contact row with cleared denominators from the screw derivation.

    Returns ``f(p1, e1, p2, e2, n1, d1, n2, d2)`` giving the list of integers proportional (by
    the positive factor ``e1 e2 d1 d2``) to the row of the contact
    ``p = (p1/e1, p2/e2)``, ``n = (n1/d1, n2/d2)``.

    >>> integer_row_function()(1, 2, 0, 1, 0, 1, 3, 1)   # p = (1/2, 0), n = (0, 3)
    [0, 6, 3]
    """
    import sympy as sp  # loaded on first compile, not at import

    from apo_sym.core.screw import NX, NY, PX, PY, contact_row_expr

    syms = sp.symbols("p1 e1 p2 e2 n1 d1 n2 d2", integer=True)
    p1, e1, p2, e2, n1, d1, n2, d2 = syms
    scale = e1 * e2 * d1 * d2
    subs = {PX: p1 / e1, PY: p2 / e2, NX: n1 / d1, NY: n2 / d2}
    row = [sp.expand(sp.cancel(entry.subs(subs) * scale)) for entry in contact_row_expr()]
    assert all(entry.is_polynomial(*syms) for entry in row)
    return sp.lambdify(syms, row, modules=[{}])


@cache
def _subsets(m: int) -> tuple[list, list, list, dict, dict]:
    """Index tables of the pairs, triples and quadruples of ``m`` rows.

    A triple ``(i, j, k)`` carries the numbers of its pairs ``ij, jk, ik``; a
    quadruple carries the numbers of its 3-subsets ``jkh, ikh, ijh, ijk``.  Then
    the maps from a pair and from a triple to its number.
    """
    pairs = list(combinations(range(m), 2))
    triples = list(combinations(range(m), 3))
    pair_no = {p: n for n, p in enumerate(pairs)}
    triple_no: dict[tuple[int, ...], int] = {t: n for n, t in enumerate(triples)}
    triple_rows = [
        (t, pair_no[t[0], t[1]], pair_no[t[1], t[2]], pair_no[t[0], t[2]]) for t in triples
    ]
    quads = [
        (q, *(triple_no[q[:s] + q[s + 1 :]] for s in range(4))) for q in combinations(range(m), 4)
    ]
    return pairs, triple_rows, quads, pair_no, triple_no


def _rank3(members: list[int], det: list[int], triple_no: dict) -> bool:
    """Do three of *members* have a non-zero determinant?"""
    return any(det[triple_no[t]] for t in combinations(members, 3))


def _rank2(members: list[int], independent: Sequence, pair_no: dict) -> bool:
    """Are two of *members* independent (``independent`` is truthy per pair)?"""
    return any(independent[pair_no[p]] for p in combinations(members, 2))


def _dot3(a: Sequence[int], b: Sequence[int]) -> int:
    # Unrolled on purpose (not apo_sym.linalg.dot): on coplanar rows, contacts along one
    # edge, every triple reaches the circuit test, and decide_rows is 1.3x (m = 4) to
    # 1.7x (m = 10) slower with the general product (measured with time.process_time).
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def decide_rows(rows: Sequence[Sequence[int]]) -> Decision:
    """Decide the signature of exact contact rows by the signs of their minors.

    Parameters
    ----------
    rows
        Rows ``(nx, ny, c)`` with int (or Fraction) entries and non-zero normal
        part; positive multiples of the contact rows give the same decision.

    Raises
    ------
    InvalidContactError
        If a row has a zero normal part: ``(0, 0, c)`` is a contact at infinity and
        ``(0, 0, 0)`` no constraint at all; neither is a contact row.

    Examples
    --------
    Resting on two vertices of a table (A1), then pushed down by a third
    contact from above on the same vertical line as the first (C2):

    >>> d = decide_rows([(0, 1, 0), (0, 1, 3)])
    >>> d.state, tuple(d.signature), d.maintained
    (<State.A1: 'A1'>, (2, 0, 1, 0), ())
    >>> d = decide_rows([(0, 1, 0), (0, 1, 3), (0, -1, 0)])
    >>> d.state, d.maintained, d.maintained_by_translations
    (<State.C2: 'C2'>, (0, 2), (0, 1, 2))
    >>> decide_rows([(0, 0, 1)])
    Traceback (most recent call last):
    ...
    apo_sym.errors.InvalidContactError: row 0 (0, 0, 1) has a zero normal part: not a contact row
    """
    _check_contact_rows(rows)
    m = len(rows)
    if m > EXACT_QUADRUPLE_LIMIT:
        return decide_rows_lp(rows)
    pairs, triples, quads, pair_no, triple_no = _subsets(m)
    cross: list[tuple[int, int, int]] = []
    nsign: list[int] = []  # sign of n_i × n_j, per pair
    parallel: list[bool] = []  # X_ij = 0, per pair
    circ: set[int] = set()  # union of positive circuits of the rows
    circ_n: set[int] = set()  # ... of the normals
    for p in pairs:
        a0, a1, a2 = rows[p[0]]
        b0, b1, b2 = rows[p[1]]
        x = (a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0)
        cross.append(x)
        nsign.append((x[2] > 0) - (x[2] < 0))
        zero = False
        if x[2] == 0:
            ndot = a0 * b0 + a1 * b1
            if ndot < 0:
                circ_n.update(p)
            if x[0] == 0 and x[1] == 0:
                zero = True
                if ndot + a2 * b2 < 0:
                    circ.update(p)
        parallel.append(zero)
    det: list[int] = []  # sign of D_ijk, per triple
    big = False  # some 3-circuit: L >= 2
    big_n = False  # some 3-circuit of the normals: Λ = 2
    for t, ij, jk, ik in triples:
        xjk = cross[jk]
        r = rows[t[0]]
        d = r[0] * xjk[0] + r[1] * xjk[1] + r[2] * xjk[2]
        det.append((d > 0) - (d < 0))
        if (
            d == 0
            and not (parallel[ij] or parallel[jk] or parallel[ik])
            and _dot3(cross[ij], xjk) > 0
            and _dot3(xjk, cross[ik]) < 0
            and _dot3(cross[ik], cross[ij]) < 0
        ):
            circ.update(t)
            big = True
        s = nsign[ij]
        if s and s == nsign[jk] == -nsign[ik]:
            circ_n.update(t)
            big_n = True
    rank = 3 if any(det) else 2 if not all(parallel) else min(m, 1)
    full = False  # some 4-circuit: L = 3
    if rank == 3:
        for q, jkh, ikh, ijh, ijk in quads:
            s = det[jkh]
            if s and s == -det[ikh] == det[ijh] == -det[ijk]:
                circ.update(q)
                full = True
    keep, keep_n = sorted(circ), sorted(circ_n)
    if full or (len(keep) >= 3 and _rank3(keep, det, triple_no)):
        lin = 3
    elif big or (len(keep) >= 2 and _rank2(keep, [not z for z in parallel], pair_no)):
        lin = 2
    else:
        lin = min(len(keep), 1)
    rank_n = 2 if any(nsign) else min(m, 1)
    if big_n or (len(keep_n) >= 2 and _rank2(keep_n, nsign, pair_no)):
        lin_n = 2
    else:
        lin_n = min(len(keep_n), 1)
    return Decision(Signature(rank, lin, rank_n, lin_n), tuple(keep), tuple(keep_n))


# --- many contacts: one exact LP and two angular sorts instead of all quadruples -------------

#: Above this many rows :func:`decide_rows` uses :func:`decide_rows_lp` (chosen by timing:
#: the quadruple enumeration grows as m⁴, the LP route as m log m plus one small LP).
EXACT_QUADRUPLE_LIMIT: int = 10


def _half(v: Sequence[int]) -> int:
    return 0 if v[1] > 0 or (v[1] == 0 and v[0] > 0) else 1


def _angle_order(u: tuple[int, Sequence[int]], v: tuple[int, Sequence[int]]) -> int:
    hu, hv = _half(u[1]), _half(v[1])
    if hu != hv:
        return hu - hv
    return -cross2(u[1], v[1])  # counter-clockwise first; parallel ones tie


def _plane_lineality(vectors: Sequence[Sequence[int]]) -> tuple[int, int, list[int]]:
    """``(rank, dim lin cone, rows in lin cone)`` of exact vectors in the plane.

    Zero vectors lie in every lineality space.  Otherwise: if all vectors lie in a
    closed half-plane ``{v : v · y ≥ 0}``, the positive dependences use only the
    vectors on its boundary line (dot with ``y``), which lie in the lineality space
    exactly when both directions of that line occur; if no such half-plane exists
    the cone is the plane.  The half-plane is found from the angular order: a gap of
    at least π between consecutive directions.
    """
    from functools import cmp_to_key

    zero = [i for i, v in enumerate(vectors) if not (v[0] or v[1])]
    items = [(i, v) for i, v in enumerate(vectors) if v[0] or v[1]]
    if not items:
        return 0, 0, zero
    first = items[0][1]
    if all(cross2(first, v) == 0 for _, v in items):
        both = any(first[0] * v[0] + first[1] * v[1] < 0 for _, v in items)
        return 1, int(both), sorted(zero + [i for i, _ in items]) if both else zero
    ordered = sorted(items, key=cmp_to_key(_angle_order))
    for (_, u), (_, w) in zip(ordered, ordered[1:] + ordered[:1], strict=True):
        turn = cross2(u, w)
        if turn < 0 or (turn == 0 and u[0] * w[0] + u[1] * w[1] < 0):
            # every vector v has w × v >= 0: the boundary line is the line of w
            line = [(i, v) for i, v in items if cross2(w, v) == 0]
            both = any(w[0] * v[0] + w[1] * v[1] < 0 for _, v in line)
            return 2, int(both), sorted(zero + [i for i, _ in line]) if both else zero
    return 2, 2, list(range(len(vectors)))


def _rank_rows(rows: Sequence[Sequence[int]]) -> int:
    """Exact rank of rows in R³ (at most one pass for each of the three steps).

    Kept beside :func:`apo_sym.linalg.int_rank`, which eliminates every row of a rank-
    deficient set: with it :func:`decide_rows_lp` is 1.5x to 1.9x slower on coplanar
    rows (m = 11 … 200, measured), the common case of many contacts along one edge.
    """
    first = next((r for r in rows if any(r)), None)
    if first is None:
        return 0
    second = None
    for r in rows:
        x = cross3(first, r)
        if any(x):
            second = x
            break
    if second is None:
        return 1
    return 3 if any(_dot3(second, r) for r in rows) else 2


def _feasible_direction(rows: list[list[int]]) -> list[Any] | None:
    """A non-zero ``x`` with ``row · x ≥ 0`` for every row, or None if only ``x = 0``.

    One exact LP (cddlib, GMP): maximise ``(Σ rows) · x`` over ``rows · x ≥ 0`` and the
    box ``|x_k| ≤ 1``.  Its optimum is 0 exactly when every row vanishes on the whole
    cone ``{x : rows · x ≥ 0}``; then, the rows spanning R³, the cone is ``{0}``.
    """
    import cdd
    import cdd.gmp

    total = [sum(r[k] for r in rows) for k in range(3)]
    box = [[1, -1, 0, 0], [1, 1, 0, 0], [1, 0, -1, 0], [1, 0, 1, 0], [1, 0, 0, -1], [1, 0, 0, 1]]
    lp = cdd.gmp.linprog_from_array(
        [[0, *r] for r in rows] + box + [[0, *total]], obj_type=cdd.LPObjType.MAX
    )
    cdd.gmp.linprog_solve(lp)
    if lp.status != cdd.LPStatusType.OPTIMAL:
        raise ApoSymError(f"the exact LP of the lineality test ended with status {lp.status!r}")
    if lp.obj_value == 0:
        return None
    return list(lp.primal_solution)


def _check_contact_rows(rows: Sequence[Sequence[int]]) -> None:
    for i, row in enumerate(rows):
        if len(row) != 3:
            raise InvalidContactError(f"row {i} {tuple(row)} needs three entries (nx, ny, c)")
        if row[0] == 0 and row[1] == 0:
            raise InvalidContactError(
                f"row {i} {tuple(row)} has a zero normal part: not a contact row"
            )


def decide_rows_lp(rows: Sequence[Sequence[int]]) -> Decision:
    """The same decision as :func:`decide_rows`, without enumerating subsets of rows.

    For many rows (:data:`EXACT_QUADRUPLE_LIMIT`).  Exact throughout:

    * ``R`` and ``L``: if ``x ≠ 0`` has ``rows · x ≥ 0`` (one exact LP, or the normal
      of the plane of the rows when ``R < 3``), a non-negative dependence cannot use
      a row with ``row · x > 0``, so the positive circuits are those of the rows in
      the plane ``x^⊥``, a problem in the plane (an angular sort); if no such ``x``
      exists, ``lin K = R³``.
    * ``P`` and ``Λ``: the same problem in the plane for the normals.

    Examples
    --------
    >>> rows = [(0, 1, 0), (0, 1, 3), (0, -1, 0)]
    >>> decide_rows_lp(rows) == decide_rows(rows)
    True
    >>> decide_rows_lp(rows).state, decide_rows_lp(rows * 100).state
    (<State.C2: 'C2'>, <State.C2: 'C2'>)

    Raises
    ------
    InvalidContactError
        For a row with a zero normal part, as :func:`decide_rows`.
    """
    _check_contact_rows(rows)
    ints = [list(integer_row(r)) for r in rows]
    rank_n, lin_n, keep_n = _plane_lineality([(r[0], r[1]) for r in ints])
    rank_r = _rank_rows(ints)
    if rank_r == 0:
        keep = list(range(len(ints)))
        lin = 0
    else:
        x: Sequence[Any] | None
        if rank_r == 3:
            x = _feasible_direction(ints)
        else:  # the rows lie in a plane (or on a line): its normal
            x = _plane_normal(ints)
        if x is None:
            keep = list(range(len(ints)))
        else:
            axis = next(k for k in range(3) if x[k] != 0)
            drop = [k for k in range(3) if k != axis]
            on = [i for i, r in enumerate(ints) if _dot3(r, x) == 0]
            _, _, sub = _plane_lineality([(ints[i][drop[0]], ints[i][drop[1]]) for i in on])
            keep = [on[s] for s in sub]
        lin = _rank_rows([ints[i] for i in keep])
    return Decision(Signature(rank_r, lin, rank_n, lin_n), tuple(keep), tuple(keep_n))


def _plane_normal(rows: Sequence[Sequence[int]]) -> tuple[int, int, int]:
    first = next(r for r in rows if any(r))
    for r in rows:
        x = cross3(first, r)
        if any(x):
            return x
    # all rows on one line: any vector orthogonal to it
    return next(x for x in (cross3(first, e) for e in ((1, 0, 0), (0, 1, 0))) if any(x))
