"""Compact mode lists: sign arrays and witnesses of the modes of one component.

A :class:`Block` holds ``M`` modes of one component as NumPy arrays (kept flags,
tangent signs, dimensions, witnesses in the component's coordinates), not as
``M`` Python objects; the modes of decoupled components are their product, kept
as the blocks themselves.  Integers stay exact: arrays are ``int64`` where every
value and every sum fits, Python integers (``object`` arrays) otherwise.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import chain
from math import gcd

import numpy as np

IntVec = tuple[int, ...]
#: Bound below which sums and products of int64 entries are exact.
_INT64_SAFE = 2**62


@dataclass(frozen=True)
class Block:
    """``M`` modes of one component (its ``m`` contacts, ``k`` tangent rows each)."""

    #: ``(M, m)`` bool: contact kept.
    kept: np.ndarray
    #: ``(M, m·k)`` int8: the sign of each tangent row (0 for a separating contact).
    tangents: np.ndarray
    #: ``(M,)`` int64: the dimension of each mode's cell.
    dims: np.ndarray
    #: ``(M, d_c)``: a witness of each mode in the component's coordinates.
    y: np.ndarray
    #: The witnesses were already checked exactly (by the compiled kernel).
    checked: bool = False

    def __len__(self) -> int:
        return len(self.dims)

    def take(self, index: np.ndarray) -> Block:
        return Block(self.kept[index], self.tangents[index], self.dims[index], self.y[index])

    def ordered(self) -> Block:
        """The modes by dimension, then number of separating contacts, then the kept
        contacts (the first contact's kept modes first, and so on), else as they came:
        an order that does not depend on how the faces were found."""
        m = self.kept.shape[1]
        separating = m - np.count_nonzero(self.kept, axis=1)
        if m <= 63:  # the separating contacts as one number, the first the most significant
            weights = np.left_shift(np.uint64(1), np.arange(m - 1, -1, -1, dtype=np.uint64))
            columns = [(~self.kept).astype(np.uint64) @ weights]
        else:
            columns = [~self.kept[:, j] for j in range(m - 1, -1, -1)]
        order = np.lexsort([*columns, separating, self.dims])
        out = self.take(order)
        return Block(out.kept, out.tangents, out.dims, out.y, self.checked)

    @staticmethod
    def join(blocks: Sequence[Block]) -> Block:
        """The modes of several blocks of one component, in order."""
        ys = [b.y for b in blocks]
        if any(y.dtype == object for y in ys):
            ys = [y.astype(object) for y in ys]
        return Block(
            np.concatenate([b.kept for b in blocks]),
            np.concatenate([b.tangents for b in blocks]),
            np.concatenate([b.dims for b in blocks]),
            np.concatenate(ys),
        )


def exact_array(rows: Sequence[Sequence[int]], width: int, terms: int = 1) -> np.ndarray:
    """Integer rows as an array: int64 when sums of *terms* of them stay exact, else objects."""
    if not len(rows):
        return np.zeros((0, width), dtype=np.int64)
    try:
        out = np.array(rows, dtype=np.int64).reshape(len(rows), width)
    except OverflowError:
        out = None
    if out is not None and out.size:
        big = max(int(out.max()), -int(out.min()))
        if big * max(terms, 1) < _INT64_SAFE:
            return out
    elif out is not None:
        return out
    return np.array([list(r) for r in rows], dtype=object).reshape(len(rows), width)


def products(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a @ b`` exactly: in int64 when no sum can overflow, else with Python integers."""
    if a.size == 0 or b.size == 0:
        return np.zeros((a.shape[0], b.shape[1]), dtype=np.int64)
    if a.dtype != object and b.dtype != object:
        big_a = int(np.abs(a).max())
        big_b = int(np.abs(b).max())
        if max(big_a, 1) * max(big_b, 1) * max(a.shape[1], 1) < _INT64_SAFE:
            return a @ b
    return a.astype(object) @ b.astype(object)


def primitive_rows(x: np.ndarray) -> np.ndarray:
    """Each row divided by the gcd of its entries (zero rows unchanged)."""
    if x.size == 0:
        return x
    if x.dtype != object:
        g = np.gcd.reduce(x, axis=1)
        g[g == 0] = 1
        return x // g[:, None]
    out = x.copy()
    for i, row in enumerate(out):
        g = gcd(*row)
        if g > 1:
            out[i] = [v // g for v in row]
    return out


def witnesses(
    cells: Sequence[tuple[Sequence[int], Sequence[IntVec]]], vectors: list[IntVec], dim: int
) -> np.ndarray:
    """The primitive sum of each cell's rays (pool indices into *vectors*) and lines."""
    n = len(cells)
    if dim == 0 or n == 0:
        return np.zeros((n, dim), dtype=np.int64)
    id_lists = [ids for ids, _ in cells]
    lengths = np.fromiter(map(len, id_lists), dtype=np.int64, count=n)
    terms = int(lengths.max()) + max(len(lines) for _, lines in cells)
    pool = exact_array(vectors, dim, terms=terms)
    groups: dict[int, tuple[list[IntVec], list[int]]] = {}  # cells share their lists of lines
    for row, (_, lines) in enumerate(cells):
        if lines:
            groups.setdefault(id(lines), (lines, []))[1].append(row)
    sums = {key: [sum(c) for c in zip(*lines, strict=True)] for key, (lines, _) in groups.items()}
    big_line = max((abs(v) for s in sums.values() for v in s), default=0)
    if pool.dtype == object or big_line * terms >= _INT64_SAFE:
        return _witnesses_slowly(cells, vectors, dim)
    flat = np.fromiter(chain.from_iterable(id_lists), dtype=np.int64, count=int(lengths.sum()))
    out = np.zeros((n, dim), dtype=np.int64)
    nonempty = lengths > 0
    if flat.size:
        starts = np.concatenate([[0], np.cumsum(lengths)[:-1]])[nonempty]
        out[nonempty] = np.add.reduceat(pool[flat], starts, axis=0)
    for key, (_, rows) in groups.items():
        out[rows] += np.array(sums[key], dtype=np.int64)
    return primitive_rows(out)


def _witnesses_slowly(
    cells: Sequence[tuple[Sequence[int], Sequence[IntVec]]], vectors: list[IntVec], dim: int
) -> np.ndarray:
    rows = []
    for ids, lines in cells:
        total = [0] * dim
        for g in [*(vectors[i] for i in ids), *lines]:
            total = [a + b for a, b in zip(total, g, strict=True)]
        g = gcd(*total)
        rows.append([v // g for v in total] if g > 1 else total)
    return exact_array(rows, dim, terms=1)
