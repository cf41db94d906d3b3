"""Witnesses of modes: a point inside each cell, and the exact check of every witness.

A cell (a relatively open polyhedral cone) is kept as the extreme rays and lines
of its closure; the sum of them is a point of its relative interior, its witness.
Every witness of a component is evaluated exactly on the component's rows (in its
own coordinates) and must realise its mode's signs; a witness lifted to twist space
is checked again against every row when the mode is built
(:mod:`apo_sym.modes.modeset`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from apo_sym.errors import VerificationError
from apo_sym.linalg import primitive_int
from apo_sym.modes._blocks import Block, exact_array, products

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


def check_block(block: Block, normals: list[IntVec], tangents: list[IntVec], k: int) -> None:
    """Check every witness of a block exactly against its rows, and that no mode repeats.

    *normals* are the ``≥ 0`` contact rows and *tangents* the ``k`` tangent rows per
    contact, in the coordinates of the block's witnesses.

    Raises
    ------
    VerificationError
        For an infeasible witness, a witness of another mode, or a repeated mode.
    """
    m = len(normals)
    if not len(block):
        return
    width = block.y.shape[1]
    rows = exact_array([*normals, *tangents], width)
    values = products(block.y, rows.T) if width else np.zeros((len(block), m + m * k), int)
    normal = values[:, :m]
    infeasible = np.flatnonzero((normal < 0).any(axis=1))
    if infeasible.size:
        i = int(infeasible[0])
        raise VerificationError(
            f"witness {_w(block, i)} of mode {_name(block, i, k)} is infeasible"
        )
    got_kept = normal == 0
    got_t = np.sign(values[:, m:]).astype(np.int8) * np.repeat(got_kept, k, axis=1)
    wrong = np.flatnonzero(
        (got_kept != block.kept).any(axis=1) | (got_t != block.tangents).any(axis=1)
    )
    if wrong.size:
        i = int(wrong[0])
        raise VerificationError(
            f"witness {_w(block, i)} of mode {_name(block, i, k)} realises another mode"
        )
    keys = np.ascontiguousarray(
        np.concatenate([block.kept.astype(np.int8), block.tangents], axis=1)
    )
    as_bytes = keys.view(np.dtype((np.void, keys.shape[1]))).ravel()
    unique, first = np.unique(as_bytes, return_index=True)
    if len(unique) != len(keys):
        i = int(np.setdiff1d(np.arange(len(keys)), first)[0])
        raise VerificationError(f"mode {_name(block, i, k)} enumerated twice")


def _w(block: Block, i: int) -> IntVec:
    return tuple(int(v) for v in block.y[i])


def _name(block: Block, i: int, k: int) -> str:
    kept = block.kept[i].tolist()
    t = block.tangents[i].tolist()
    signs_ = "".join(
        "+-0"[[1, -1, 0].index(t[c * k + j])] for c in range(len(kept)) if kept[c] for j in range(k)
    )
    return "".join("0" if c else "-" for c in kept) + signs_
