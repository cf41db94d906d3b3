"""The naive exact method: every sign vector decided by one exact LP (``cdd.gmp``).

Independent of :func:`~apo_sym.modes.enumerate_modes` (no double description, no
face lattice, no refinement): the reference the test suite and the benchmark
compare it with.  Exponential in the number of rows; small cases only.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from itertools import product

import cdd
import cdd.gmp

from apo_sym.errors import InvalidInputError

__all__ = ["brute_force_modes", "cell_witness", "lp_refinement_modes"]


def cell_witness(
    zero: Sequence[Sequence[Fraction]], positive: Sequence[Sequence[Fraction]], d: int
) -> tuple[Fraction, ...] | None:
    """A point with ``z · x = 0`` for every ``z`` in *zero* and ``p · x > 0`` for every *p*.

    One exact LP: maximise ``s`` subject to the equalities, ``p · x ≥ s`` and
    ``s ≤ 1``; the cell is non-empty iff the optimum is positive.  ``None`` when empty.

    >>> cell_witness([(0, 1)], [(1, 0)], 2)
    (Fraction(1, 1), Fraction(0, 1))
    >>> cell_witness([], [(1, 0), (-1, 0)], 2) is None
    True
    """
    if not positive:
        return tuple(Fraction(0) for _ in range(d))
    array = [[0, *p, -1] for p in positive]
    array += [[0, *z, 0] for z in zero] + [[0, *(-v for v in z), 0] for z in zero]
    array.append([1, *([0] * d), -1])
    array.append([0, *([0] * d), 1])  # objective: maximise s
    lp = cdd.gmp.linprog_from_array(array, cdd.LPObjType.MAX)
    cdd.gmp.linprog_solve(lp)
    if lp.status != cdd.LPStatusType.OPTIMAL or lp.obj_value <= 0:
        return None
    return tuple(Fraction(v) for v in lp.primal_solution[:d])


def _shape(
    rows: Sequence[Sequence[Fraction]], tangents: Sequence[object], k: int, what: str
) -> tuple[int, int]:
    """``(n, d)``: the number of contacts and the twist dimension, after checking the counts."""
    n = len(rows)
    if n == 0:
        raise InvalidInputError(f"{what} needs at least one row")
    if len(tangents) != n * k:
        raise InvalidInputError(f"expected {n * k} tangent rows, got {len(tangents)}")
    return n, len(rows[0])


def brute_force_modes(
    rows: Sequence[Sequence[Fraction]],
    tangents: Sequence[Sequence[Fraction]] = (),
    k: int = 0,
) -> dict[tuple[str, tuple[tuple[int, ...], ...]], tuple[Fraction, ...]]:
    """Every mode of ``rows x ≥ 0`` (and tangent rows, *k* per contact) by exhaustion.

    Returns a dict from the mode key ``(contacts, tangents)`` (as
    :attr:`apo_sym.modes.Mode.key`) to a witness.  Tries every cs string and, for its
    kept contacts, every tangent sign vector: ``Σ_kept 3^(k·kept)`` LPs.

    >>> sorted(brute_force_modes([(0, 1, 0), (0, 1, 1)]))[:2]
    [('--', ((), ())), ('-0', ((), ()))]
    """
    n, d = _shape(rows, tangents, k, "brute_force_modes")
    out = {}
    for cs in product("0-", repeat=n):
        kept = [i for i, c in enumerate(cs) if c == "0"]
        zero_n = [rows[i] for i in kept]
        pos_n = [rows[i] for i, c in enumerate(cs) if c == "-"]
        for signs in product((1, 0, -1), repeat=k * len(kept)):
            zero, pos = list(zero_n), list(pos_n)
            tan: list[tuple[int, ...]] = [() for _ in range(n)]
            for a, i in enumerate(kept):
                s_i = signs[a * k : (a + 1) * k]
                tan[i] = tuple(s_i)
                for j, s in enumerate(s_i):
                    t = tangents[i * k + j]
                    if s == 0:
                        zero.append(t)
                    else:
                        pos.append(tuple(s * v for v in t))
            w = cell_witness(zero, pos, d)
            if w is not None:
                out[("".join(cs), tuple(tan))] = w
    return out


def lp_refinement_modes(
    rows: Sequence[Sequence[Fraction]],
    tangents: Sequence[Sequence[Fraction]] = (),
    k: int = 0,
) -> dict[tuple[str, tuple[tuple[int, ...], ...]], tuple[Fraction, ...]]:
    """Every mode by sign-vector refinement with one exact LP per candidate cell.

    The contacts' rows are taken one at a time (each contact's tangent rows right
    after its normal, when it is kept): a cell, a sign vector on the rows taken so
    far, is extended by each sign the next row may take, and kept when an exact LP
    (:func:`cell_witness`) finds a point.  An infeasible prefix prunes all its
    extensions.  No double description, no face lattice: an independent method,
    polynomial in the output for these sizes.  Same result format as
    :func:`brute_force_modes`.

    >>> sorted(lp_refinement_modes([(0, 1, 0), (0, 1, 1)])) == sorted(
    ...     brute_force_modes([(0, 1, 0), (0, 1, 1)]))
    True
    """
    n, d = _shape(rows, tangents, k, "lp_refinement_modes")
    rows = [tuple(Fraction(v) for v in r) for r in rows]
    tangents = [tuple(Fraction(v) for v in t) for t in tangents]
    # cell: (cs chars, tangent signs per contact so far, zero rows, positive rows)
    cells = [("", (), [], [])]
    for i in range(n):
        nxt = []
        for cs, tan, zero, pos in cells:
            for c in "0-":
                z = [*zero, rows[i]] if c == "0" else zero
                p = pos if c == "0" else [*pos, rows[i]]
                if cell_witness(z, p, d) is None:
                    continue
                branch = [(cs + c, (*tan, ()), z, p)]
                if c == "0":
                    for j in range(k):
                        t = tangents[i * k + j]
                        grown = []
                        for cs2, tan2, z2, p2 in branch:
                            for s in (1, 0, -1):
                                z3 = [*z2, t] if s == 0 else z2
                                p3 = p2 if s == 0 else [*p2, tuple(s * v for v in t)]
                                if cell_witness(z3, p3, d) is not None:
                                    grown.append((cs2, (*tan2[:-1], (*tan2[-1], s)), z3, p3))
                        branch = grown
                nxt.extend(branch)
        cells = nxt
    out = {}
    for cs, tan, zero, pos in cells:
        w = cell_witness(zero, pos, d)
        assert w is not None
        out[(cs, tan)] = w
    return out
