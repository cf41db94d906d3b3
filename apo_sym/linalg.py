"""Exact linear algebra on integer and rational vectors: the one home (no tolerance anywhere).

Every layer of the package takes its products, ranks and normalisations from here:
dot and cross products, exact rank, primitive integer vectors, the rational
half-angle rotation, and for the mode enumerator integer scaling of rows, matroid
components of a vector configuration, a right inverse and a null space.  Nothing
here imports anything of the package but :mod:`apo_sym.errors`.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from math import gcd, lcm
from operator import mul
from typing import Any, overload

from apo_sym.errors import InvalidInputError

__all__ = [
    "component_basis",
    "cos_sin_from_half_tan",
    "cross2",
    "cross3",
    "dot",
    "int_rank",
    "integer_row",
    "null_space",
    "primitive",
    "primitive_int",
    "rank",
    "right_inverse",
]

IntVec = tuple[int, ...]


def dot(a: Sequence[Any], b: Sequence[Any]) -> Any:
    """The exact dot product of two equally long vectors (ints give an int).

    >>> dot((Fraction(1, 2), 3), (4, Fraction(1, 3)))
    Fraction(3, 1)
    >>> dot((1, 2, 3), (4, 5, 6))
    32
    """
    if len(a) != len(b):
        raise InvalidInputError(f"dot product of vectors of lengths {len(a)} and {len(b)}")
    return sum(map(mul, a, b))  # map: 2.4x faster than a generator on 3-vectors


def cross2(a: Sequence[Any], b: Sequence[Any]) -> Any:
    """The scalar cross product ``a_x b_y − a_y b_x`` of two plane vectors.

    >>> cross2((1, 0), (0, 1))
    1
    """
    return a[0] * b[1] - a[1] * b[0]


def cross3(a: Sequence[Any], b: Sequence[Any]) -> tuple[Any, Any, Any]:
    """The cross product of two vectors of R³.

    >>> cross3((1, 0, 0), (0, 1, 0))
    (0, 0, 1)
    """
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@overload
def cos_sin_from_half_tan(t: int | Fraction) -> tuple[Fraction, Fraction]: ...
@overload
def cos_sin_from_half_tan(t: float) -> tuple[float, float]: ...
def cos_sin_from_half_tan(t: int | Fraction | float) -> tuple[Any, Any]:
    """``(cos θ, sin θ)`` of the angle ``θ = 2 atan t``: rational for rational ``t``.

    The half-angle (Weierstrass) form keeps rotations exact: ``t = 1/2`` is
    ``cos θ = 3/5``, ``sin θ = 4/5``.  An int gives Fractions, a float floats.

    >>> cos_sin_from_half_tan(Fraction(1, 2))
    (Fraction(3, 5), Fraction(4, 5))
    """
    if isinstance(t, int):
        t = Fraction(t)
    d = 1 + t * t
    return (1 - t * t) / d, 2 * t / d


def primitive(v: Sequence[Any]) -> tuple[Fraction, ...]:
    """Scale a non-zero rational vector to the primitive integer vector on its ray.

    The entries are returned as :class:`~fractions.Fraction` with denominator 1
    (use :func:`primitive_int` for plain ints).

    >>> primitive((Fraction(1, 2), Fraction(-3, 4)))
    (Fraction(2, 1), Fraction(-3, 1))
    """
    ints = primitive_int(integer_row(v))
    if not any(ints):
        raise InvalidInputError("cannot normalise the zero vector")
    return tuple(Fraction(i) for i in ints)


def rank(vectors: Sequence[Sequence[Any]]) -> int:
    """Exact rank of rational vectors (0 for an empty list), by fraction-free elimination.

    >>> rank([(1, 2, 3), (2, 4, 6), (0, 0, Fraction(1, 2))])
    2
    """
    return int_rank([integer_row(v) for v in vectors])


def integer_row(row: Sequence[Any]) -> IntVec:
    """The row times the positive lcm of its denominators (signs of ``row · x`` unchanged).

    >>> integer_row((Fraction(1, 2), Fraction(-1, 3), 0))
    (3, -2, 0)
    """
    if all(type(v) is int for v in row):
        return tuple(row)
    vals = [v if type(v) is Fraction else Fraction(v) for v in row]
    den = lcm(*(v.denominator for v in vals)) if vals else 1
    return tuple(v.numerator * (den // v.denominator) for v in vals)  # integers only


def primitive_int(v: Sequence[int]) -> IntVec:
    """Divide an integer vector by the gcd of its entries (the zero vector is returned as is).

    >>> primitive_int((4, -6, 0))
    (2, -3, 0)
    """
    g = gcd(*v) if v else 0
    return tuple(v) if g in (0, 1) else tuple(x // g for x in v)


def int_rank(vectors: Sequence[Sequence[int]]) -> int:
    """Exact rank of integer vectors by fraction-free elimination.

    Each vector is reduced against the echelon rows found so far, and the search stops
    at full column rank, so generic vectors cost a few reductions however many there are.

    >>> int_rank([(1, 2, 3), (2, 4, 6), (0, 0, 1)])
    2
    """
    basis: list[tuple[int, list[int]]] = []  # (pivot column, row): zero at earlier pivots
    for v in vectors:
        row = list(v)
        for col, b in basis:
            if row[col]:
                p, c = b[col], row[col]
                row = [p * y - c * x for x, y in zip(b, row, strict=True)]
        pivot = next((k for k, x in enumerate(row) if x), None)
        if pivot is None:
            continue
        g = gcd(*row)
        basis.append((pivot, [x // g for x in row] if g > 1 else row))
        if len(basis) == len(row):
            break
    return len(basis)


def component_basis(
    rows: Sequence[Sequence[int]],
) -> tuple[list[int], dict[int, dict[int, Fraction]]]:
    """A row basis and every row's expression in it.

    Returns ``(basis, expr)``: ``basis`` lists the indices of a maximal independent set
    of rows (greedy, in order); ``expr[i]`` maps basis indices to the coefficients with
    ``rows[i] = Σ expr[i][j] · rows[j]`` (for a basis row, ``{i: 1}``).  The non-zero
    coefficients of a non-basis row are its fundamental circuit, so the matroid's
    connected components are the classes of "appears in one expression".
    Fraction-free integer elimination.

    >>> basis, expr = component_basis([(1, 0), (0, 1), (2, 3)])
    >>> basis, expr[2]
    ([0, 1], {0: Fraction(2, 1), 1: Fraction(3, 1)})
    """
    # Each reduced vector b is kept with integer coefficients e, b = Σ e_j rows_j.
    reduced: list[tuple[int, list[int], dict[int, int]]] = []
    basis: list[int] = []
    expr: dict[int, dict[int, Fraction]] = {}
    for i, row in enumerate(rows):
        v = [int(x) for x in row]
        e: dict[int, int] = {i: 1}
        for pivot, b, be in reduced:
            if v[pivot]:
                bp, vp = b[pivot], v[pivot]
                v = [bp * x - vp * y for x, y in zip(v, b, strict=True)]
                e = {j: bp * e.get(j, 0) for j in set(e) | set(be)}
                for j, cj in be.items():
                    e[j] -= vp * cj
                g = gcd(*v, *e.values())
                if g > 1:
                    v = [x // g for x in v]
                    e = {j: c // g for j, c in e.items()}
        if any(v):
            pivot = next(k for k, x in enumerate(v) if x)
            reduced.append((pivot, v, e))
            basis.append(i)
            expr[i] = {i: Fraction(1)}
        else:
            # 0 = Σ e_j rows_j with e_i ≠ 0: rows_i = Σ −(e_j / e_i) rows_j.
            ei = e[i]
            expr[i] = {j: Fraction(-c, ei) for j, c in e.items() if j != i and c}
    return basis, expr


def _gauss_jordan(rows: list[list[int]], ncols: int) -> tuple[list[list[int]], list[int]]:
    """Fraction-free Gauss–Jordan on the first *ncols* columns of integer rows.

    Returns the non-zero reduced rows (row ``k`` has a non-zero pivot at column
    ``pivots[k]`` and zeros at every other pivot column) and the pivot columns.
    """
    rows = [list(r) for r in rows]
    pivots: list[int] = []
    r = 0
    for col in range(ncols):
        piv = next((i for i in range(r, len(rows)) if rows[i][col]), None)
        if piv is None:
            continue
        rows[r], rows[piv] = rows[piv], rows[r]
        p = rows[r]
        for i in range(len(rows)):
            if i != r and rows[i][col]:
                a, b = p[col], rows[i][col]
                new = [a * x - b * y for x, y in zip(rows[i], p, strict=True)]
                g = gcd(*new)
                rows[i] = [x // g for x in new] if g > 1 else new
        pivots.append(col)
        r += 1
        if r == len(rows):
            break
    return rows[:r], pivots


def right_inverse(matrix: Sequence[Sequence[int]]) -> tuple[list[list[int]], int]:
    """An integer matrix ``M`` and ``den > 0`` with ``A · (M / den) = I`` for full-row-rank ``A``.

    ``A`` is ``p × d`` with rank ``p``; ``M`` is ``d × p``, zero outside ``p`` pivot
    columns.

    >>> A = [[1, 1, 0], [0, 2, 0]]
    >>> M, den = right_inverse(A)
    >>> [[sum(a * m for a, m in zip(row, col)) for col in zip(*M)] for row in A], den
    ([[2, 0], [0, 2]], 2)
    """
    p = len(matrix)
    if p == 0:
        return [], 1
    d = len(matrix[0])
    aug = [[int(x) for x in r] + [int(i == j) for j in range(p)] for i, r in enumerate(matrix)]
    rows, pivots = _gauss_jordan(aug, d)
    if len(pivots) < p:
        raise ValueError("right_inverse needs a matrix of full row rank")
    # Row k reads  piv_k · x[pivots[k]] + (free columns) = row_k[d:] · y;  free x = 0.
    den = lcm(*(abs(row[c]) for row, c in zip(rows, pivots, strict=True)))
    out = [[0] * p for _ in range(d)]
    for row, col in zip(rows, pivots, strict=True):
        f = den // row[col]  # signed: divides by the pivot with its sign
        out[col] = [x * f for x in row[d:]]
    return out, den


def null_space(matrix: Sequence[Sequence[int]], d: int) -> list[IntVec]:
    """A basis of ``{x : A x = 0}`` as primitive integer vectors (``d`` columns).

    >>> null_space([[1, 1, 0]], 3)
    [(-1, 1, 0), (0, 0, 1)]
    """
    rows, pivots = _gauss_jordan([[int(x) for x in r] for r in matrix if any(r)], d)
    out = []
    for f in (c for c in range(d) if c not in pivots):
        den = lcm(*(abs(row[c]) for row, c in zip(rows, pivots, strict=True))) if rows else 1
        v = [0] * d
        v[f] = den
        for row, col in zip(rows, pivots, strict=True):
            v[col] = -row[f] * den // row[col]
        out.append(primitive_int(tuple(v)))
    return out
