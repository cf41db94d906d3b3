"""cs modes of one component: the faces of its cone ``A* = {y : N y ≥ 0}``, face by face.

One exact double description gives the lines and extreme rays of ``A*``;
the incidences of rows and rays are bit masks, and the face lattice is built by
closure (a face is the set of rays tight on a set of rows; joins intersect the
masks).  The witness of a face is the sum of its rays and lines.  With tangent
rows each face is then cut into its sliding/sticking cells (``_refinement``).

Two routes give the same faces: the compiled kernel (``apo_sym/modes/_kernel.c``:
the double description, the lattice by covers and the checked witnesses in integer
arithmetic with overflow checks, for up to 64 rows) and cddlib's exact double
description (``cdd.gmp``) with the lattice here, taken where the kernel is absent or
declines (an overflow, more rows, a size limit).

The modes of a component come as one :class:`~apo_sym.modes._blocks.Block` per face
(:func:`face_blocks`), so that they can be counted or streamed without holding
them all.
"""

from __future__ import annotations

from collections.abc import Iterator

import cdd
import cdd.gmp
import numpy as np

from apo_sym.errors import InvalidInputError, VerificationError
from apo_sym.linalg import int_rank, integer_row, primitive_int
from apo_sym.modes._blocks import Block, witnesses
from apo_sym.modes._components import Component
from apo_sym.modes._refinement import refine

try:  # the compiled kernel (apo_sym/modes/_kernel.c), built by ``pip install``
    from apo_sym.modes import _kernel
except ImportError:  # pragma: no cover - the cddlib route answers alike
    _kernel = None

IntVec = tuple[int, ...]


#: Cells gathered into one block: the arrays of several small faces are made at once.
CELLS_PER_BLOCK = 8192


def face_blocks(p: Component, k: int, only: str | None = None) -> Iterator[Block]:
    """The modes of one component, face by face of its ``A*`` (refined by *k* tangent rows
    per contact), small faces gathered into blocks of about :data:`CELLS_PER_BLOCK` cells;
    with *only* (a cs string of the component's contacts), that face's.

    Raises
    ------
    InvalidInputError
        When *only* is not a cs mode of the component.
    """
    m = len(p.contacts)
    if p.dim == 0:
        if only is not None and "-" in only:
            raise InvalidInputError(f"contacts {_names(p, only)} cannot separate")
        batch = _Batch(p, k)
        batch.add((1 << m) - 1, [((0,) * (m * k), [], [], 0)], [])
        yield batch.block()
        return
    if only is not None:
        yield from _one_face(p, k, only)
        return
    if k == 0:  # one cell per face: all faces in one block, without a refinement
        compiled = _compiled_faces(p)
        if compiled is not None:
            yield compiled
            return
    lines, rays = double_description(p.normals, p.dim)
    zmask = [_tight(p.normals, g) for g in rays]
    lattice = faces(zmask, len(rays), (1 << m) - 1)
    if k == 0:
        yield _faces_block(p, lattice, _ranks(lattice, rays), lines, rays)
        return
    batch = _Batch(p, k)
    for (emask, rmask, _), rank in zip(lattice, _ranks(lattice, rays), strict=True):
        ids = [j for j in range(len(rays)) if rmask >> j & 1]
        _refine_into(batch, emask, lines, [rays[j] for j in ids], [zmask[j] for j in ids], rank)
        if len(batch) >= CELLS_PER_BLOCK:
            yield batch.block()
            batch = _Batch(p, k)
    if len(batch):
        yield batch.block()


def kernel_rows(rows: list[IntVec], width: int) -> np.ndarray | None:
    """*rows* as an int64 array for the kernel, or None when it is absent or cannot take them."""
    if _kernel is None or not 0 < len(rows) <= _kernel.MAX_ROWS or not 0 < width <= _kernel.MAX_DIM:
        return None
    try:
        return np.array(rows, dtype=np.int64).reshape(len(rows), width)
    except OverflowError:
        return None


def _compiled_faces(p: Component) -> Block | None:
    """The cs modes of all faces of a component from the compiled kernel, or None."""
    array = kernel_rows(p.normals, p.dim)
    out = None if array is None else compiled_cs_modes(array, MAX_COMPILED_FACES)
    if out is None:
        return None
    block, lines = out
    assert not lines  # a component is of full rank in its own coordinates
    return block


#: Faces the kernel builds before it gives up (then the route through cddlib answers).
MAX_COMPILED_FACES = 4_000_000


def compiled_cs_modes(rows: np.ndarray, max_faces: int) -> tuple[Block, list[IntVec]] | None:
    """The faces of ``{y : rows · y ≥ 0}`` from the compiled kernel, and its lines, or None.

    *rows* come from :func:`kernel_rows`.
    The block's dimensions are the ranks of the faces' rays (the lines not counted)
    and its witnesses the sums of their rays; the kernel checked every witness
    exactly against every row.  None when the kernel is absent or declines (more than
    64 rows, an overflow, more than *max_faces* faces).

    Raises
    ------
    VerificationError
        When the kernel found a witness that does not realise its face (a bug).
    """
    m, width = rows.shape
    try:
        out = _kernel.faces(rows.tobytes(), m, width, max_faces)
    except RuntimeError as error:
        raise VerificationError(f"compiled cs modes: {error}") from None
    if out is None:
        return None
    emasks, ranks, y, lines = out  # an empty array comes as None (the lines only)
    # bit i of a mask: bit i % 8 of its little-endian byte i // 8
    masks = np.frombuffer(emasks, dtype=np.uint64).astype("<u8").view(np.uint8).reshape(-1, 8)
    count = len(masks)
    kept = np.unpackbits(masks, axis=1, count=m, bitorder="little").view(bool)
    block = Block(
        kept,
        np.zeros((count, 0), dtype=np.int8),
        np.frombuffer(ranks, dtype=np.int64),
        np.frombuffer(y, dtype=np.int64).reshape(count, width),
        checked=True,
    )
    if not lines:
        return block, []
    return block, [
        tuple(g) for g in np.frombuffer(lines, dtype=np.int64).reshape(-1, width).tolist()
    ]


def _faces_block(
    p: Component,
    lattice: list[tuple[int, int, int]],
    ranks: list[int],
    lines: list[IntVec],
    rays: list[IntVec],
) -> Block:
    """The cs modes of all faces at once: kept flags, dimensions and witnesses as arrays."""
    m = len(p.contacts)
    count = len(lattice)
    kept = _bits([e for e, _, _ in lattice], m)
    members = _bits([r for _, r, _ in lattice], len(rays))
    dims = np.array(ranks, dtype=np.int64) + len(lines)
    cells = [(np.flatnonzero(row).tolist(), lines) for row in members]
    y = witnesses(cells, rays, p.dim)
    return Block(kept, np.zeros((count, 0), dtype=np.int8), dims, y)


def _bits(masks: list[int], width: int) -> np.ndarray:
    """``(len(masks), width)`` bool: bit ``j`` of each mask."""
    if width <= 62:
        values = np.array(masks, dtype=np.int64)
        return (values[:, None] >> np.arange(width, dtype=np.int64)) & 1 == 1
    return np.array([[bool(mk >> j & 1) for j in range(width)] for mk in masks], dtype=bool)


def _refine_into(
    batch: _Batch,
    emask: int,
    lines: list[IntVec],
    rays: list[IntVec],
    masks: list[int],
    rank: int,
) -> None:
    """Add one face's cells, cut by the kept contacts' tangent rows, to *batch*."""
    p, k = batch.p, batch.k
    m = len(p.contacts)
    kept = [i for i in range(m) if emask >> i & 1]
    rows = [p.tangents[c][j] for c in kept for j in range(k)]
    cells, pool = refine(rows, lines, rays, masks, len(lines) + rank, m)
    batch.add(emask, cells, pool.vectors)


class _Batch:
    """Cells of several faces of one component, made into one block at once."""

    def __init__(self, p: Component, k: int) -> None:
        self.p, self.k = p, k
        self.faces: list[tuple[int, int, int]] = []  # (emask, first cell, end)
        self.cells: list[tuple[list[int], list[IntVec]]] = []  # pool ids (offset), lines
        self.signs: list[tuple[int, ...]] = []
        self.dims: list[int] = []
        self.vectors: list[IntVec] = []

    def __len__(self) -> int:
        return len(self.cells)

    def add(self, emask: int, cells: list, vectors: list[IntVec]) -> None:
        offset, first = len(self.vectors), len(self.cells)
        self.vectors.extend(vectors)
        for signs, ids, lines, dim in cells:
            self.cells.append(([i + offset for i in ids] if offset else ids, lines))
            self.signs.append(signs)
            self.dims.append(dim)
        self.faces.append((emask, first, len(self.cells)))

    def block(self) -> Block:
        m, k = len(self.p.contacts), self.k
        count = len(self.cells)
        kept = np.zeros((count, m), dtype=bool)
        tangents = np.zeros((count, m * k), dtype=np.int8)
        for emask, first, end in self.faces:
            columns = [i for i in range(m) if emask >> i & 1]
            kept[first:end, columns] = True
            if k and columns and end > first:
                t_cols = [c * k + j for c in columns for j in range(k)]
                tangents[first:end, t_cols] = self.signs[first:end]
        dims = np.array(self.dims, dtype=np.int64)
        return Block(kept, tangents, dims, witnesses(self.cells, self.vectors, self.p.dim))


def _one_face(p: Component, k: int, cs: str) -> Iterator[Block]:
    """The face of one cs string, by one double description of it (no lattice): the
    compiled kernel's, else cddlib's."""
    m = len(p.contacts)
    kept = [i for i, c in enumerate(cs) if c == "0"]
    # the kept rows as equalities: each also negated (the kernel takes inequalities)
    rows = [*p.normals, *(tuple(-v for v in p.normals[i]) for i in kept)]
    lines, rays = double_description(rows, p.dim)
    zmask = [_tight(p.normals, g) for g in rays]
    emask = (1 << m) - 1
    for z in zmask:
        emask &= z
    for g in lines:  # lines are tight on every row; a non-zero row value is impossible
        assert _tight(p.normals, g) == (1 << m) - 1
    want = sum(1 << i for i in kept)
    if emask != want:
        forced = [i for i in range(m) if emask >> i & 1 and not want >> i & 1]
        raise InvalidInputError(
            f"contacts {', '.join(map(str, forced))} of this component are kept by every "
            f"motion that keeps the others of {cs!r}: not a cs mode"
        )
    batch = _Batch(p, k)
    _refine_into(batch, emask, lines, rays, zmask, int_rank(rays) if rays else 0)
    yield batch.block()


def _names(p: Component, cs: str) -> str:
    return ", ".join(str(p.contacts[i]) for i, c in enumerate(cs) if c == "-")


def _tight(rows: list[IntVec], g: IntVec) -> int:
    """The mask of the rows that vanish on *g*."""
    mask = 0
    for i, r in enumerate(rows):
        if not sum(a * b for a, b in zip(r, g, strict=True)):
            mask |= 1 << i
    return mask


def _ranks(lattice: list[tuple[int, int, int]], rays: list[IntVec]) -> list[int]:
    """The rank of each face's rays (its dimension beyond the lineality space)."""
    ranks: list[int] = []
    for _, rmask, parent in lattice:
        if parent < 0:
            ranks.append(0)
        elif rmask.bit_count() == lattice[parent][1].bit_count() + 1:
            ranks.append(ranks[parent] + 1)  # one ray more than a proper subface
        else:
            ranks.append(int_rank([rays[j] for j in range(len(rays)) if rmask >> j & 1]))
    return ranks


def double_description(rows: list[IntVec], dim: int) -> tuple[list[IntVec], list[IntVec]]:
    """Lines and extreme rays of ``{y : rows · y ≥ 0}`` as primitive integer vectors.

    cddlib's exact double description (``cdd.gmp``) on integer rows, read as in
    :func:`apo_sym.core.cone.polyhedral_cone` (apex skipped, the empty system is the
    whole space).
    """
    nonzero = [r for r in rows if any(r)]
    if not nonzero:
        return [tuple(int(i == j) for j in range(dim)) for i in range(dim)], []
    array = kernel_rows(nonzero, dim)
    compiled = None if array is None else _kernel.rays(array.tobytes(), len(nonzero), dim)
    if compiled is not None:
        lines, rays = (np.frombuffer(b or b"", dtype=np.int64).reshape(-1, dim) for b in compiled)
        return [tuple(g) for g in lines.tolist()], [tuple(g) for g in rays.tolist()]
    mat = cdd.gmp.matrix_from_array([[0, *r] for r in nonzero], rep_type=cdd.RepType.INEQUALITY)
    return _generators(mat)


def _generators(mat: object) -> tuple[list[IntVec], list[IntVec]]:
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


def faces(zmask: list[int], nrays: int, full: int) -> list[tuple[int, int, int]]:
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
