"""Witnesses of modes: a point inside each cell, and the exact re-check of every witness.

A cell (a relatively open polyhedral cone) is kept as the extreme rays and lines
of its closure; the sum of them is a point of its relative interior, its witness.
Before a mode set is returned every witness is evaluated exactly on every row and
must realise its mode's signs.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from apo_sym.errors import VerificationError
from apo_sym.linalg import dot, primitive_int

if TYPE_CHECKING:
    from apo_sym.modes.enumeration import Mode

IntVec = tuple[int, ...]
#: A mode as sign patterns: the cs string and, per contact, its tangent signs.
ModeKey = tuple[str, tuple[tuple[int, ...], ...]]


def interior_point(vectors: Sequence[IntVec], dim: int) -> IntVec:
    """The primitive sum of a cell's rays and lines: a point of its relative interior.

    >>> interior_point([(2, 0), (0, 4)], 2)
    (1, 2)
    >>> interior_point([], 3)
    (0, 0, 0)
    """
    if not vectors:
        return (0,) * dim
    return primitive_int(tuple(sum(c) for c in zip(*vectors, strict=True)))


def sign(v: Any) -> int:
    """``1``, ``-1`` or ``0``: the sign of an exact number."""
    return (v > 0) - (v < 0)


def signs(values: Sequence[Any], n: int, k: int) -> ModeKey:
    """The mode of a twist from its row values: *n* contact rows, then *k* tangent rows each.

    A contact is kept (``'0'``) where its value is 0, else separating (``'-'``);
    only kept contacts have tangent signs.  Feasibility is the caller's check.

    >>> signs([0, 2, -1, 5], 2, 1)
    ('0-', ((-1,), ()))
    """
    cs = "".join("0" if v == 0 else "-" for v in values[:n])
    tangents = tuple(
        tuple(sign(v) for v in values[n + i * k : n + (i + 1) * k]) if c == "0" else ()
        for i, c in enumerate(cs)
    )
    return cs, tangents


def row_values(rows: list[IntVec], points: list[IntVec]) -> list[list[int]]:
    """``rows · point`` for every point, exactly (int64 NumPy when no product can overflow)."""
    if not rows or not points:
        return [[] for _ in points]
    import numpy as np

    d = len(rows[0])
    big_r = max(abs(v) for r in rows for v in r)
    big_p = max((abs(v) for p in points for v in p), default=0)
    # Every entry and every sum of products must fit int64 (a zero witness says nothing
    # of the size of the rows, hence the max with 1).
    if max(big_r, 1) * max(big_p, 1) * max(d, 1) < 2**62:
        out = np.array(points, dtype=np.int64) @ np.array(rows, dtype=np.int64).T
        return out.tolist()
    return [[dot(r, p) for r in rows] for p in points]


def check_modes(modes: Sequence[Mode], rows: list[IntVec], tangents: list[IntVec], k: int) -> None:
    """Re-check every witness exactly against every row, and that no mode repeats.

    Raises
    ------
    VerificationError
        For an infeasible witness, a witness of another mode, or a repeated mode.
    """
    seen = set()
    values = row_values(rows + tangents, [m.witness for m in modes])
    n = len(rows)
    for m, vals in zip(modes, values, strict=True):
        if any(v < 0 for v in vals[:n]):
            raise VerificationError(f"witness {m.witness} of mode {m.string} is infeasible")
        got = signs(vals, n, k)
        if got != m.key:
            raise VerificationError(
                f"witness {m.witness} of mode {m.string} realises {got}, not the mode"
            )
        if m.key in seen:
            raise VerificationError(f"mode {m.string} enumerated twice")
        seen.add(m.key)
