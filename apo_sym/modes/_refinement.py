"""ss modes: a cs face's sliding/sticking cells, cut by its kept contacts' tangent rows.

The generators of a face are refined by the tangent rows of its kept contacts one
at a time.  A cell is a relatively open cone kept as the extreme rays and lines
of its closure.  A row positive (negative) on some generator and negative
(positive) on another splits the cell into three; the new rays are the
combinations of adjacent ray pairs (double-description step, adjacency by the
combinatorial test on the masks of rows each ray makes tight).  A row non-zero on
a line projects the lines along it, and the line becomes a ray of the two open
halves.

The rays of all cells of a face live in one pool: a ray's mask (the rows it makes
tight) is a property of the ray, its value on a row is computed once for every cell
that holds it, and the ray combining an adjacent pair is made once per row however
many cells share the pair.  A cell is its sign vector, the pool indices of its rays,
its lines and its dimension.

A row cuts few of a face's cells (a hyperplane meets few cells of an arrangement:
``O(n)`` of ``O(n²)`` in a 3-D face), so the cells a row cuts are found for all cells
at once, from the signs of the row on the pool's rays (NumPy); only those are split
one by one, and the signs of every cell are kept in one array.  40 coplanar contacts
with 4 sliding planes (160 rows, 12,000 modes) thus take seconds, not tens of
seconds (``benchmarks/cliffs.py``).
"""

from __future__ import annotations

import itertools
from operator import mul

import numpy as np

from apo_sym.linalg import primitive_int

IntVec = tuple[int, ...]
#: A cell: (signs of the rows taken so far, pool indices of its rays, lines, dim).
Cell = tuple[tuple[int, ...], list[int], list[IntVec], int]


def _dot(a: IntVec, b: IntVec) -> int:
    return sum(map(mul, a, b))


class Pool:
    """The rays of one face's refinement: vectors and masks, with values row by row."""

    __slots__ = ("masks", "values", "vectors")

    def __init__(self, rays: list[IntVec], masks: list[int]) -> None:
        self.vectors = list(rays)
        self.masks = list(masks)
        self.values: list[int] = []

    def add(self, vector: IntVec, mask: int, value: int) -> int:
        self.vectors.append(vector)
        self.masks.append(mask)
        self.values.append(value)
        return len(self.vectors) - 1

    def evaluate(self, t: IntVec, bit: int) -> np.ndarray:
        """Values of row *t* on every ray; rays with value 0 become tight on *bit*.

        Returns the values' signs (int8, one per ray).
        """
        self.values = [_dot(t, g) for g in self.vectors]
        masks = self.masks
        for i, v in enumerate(self.values):
            if not v:
                masks[i] |= bit
        return np.fromiter(((v > 0) - (v < 0) for v in self.values), np.int8, len(self.values))


#: A cell while the rows are taken: (pool indices of its rays, lines, dim).
_Open = tuple[list[int], list[IntVec], int]


def refine(
    rows: list[IntVec],
    lines: list[IntVec],
    rays: list[IntVec],
    masks: list[int],
    dim: int,
    first_bit: int,
) -> tuple[list[Cell], Pool]:
    """The cells of a face (its *lines* and *rays* with their *masks*) cut by *rows*.

    Row ``r`` is bit ``first_bit + r`` of the masks.  Returns the cells, in the
    order of the signs ``+, 0, −`` of each row in turn, and the pool their ray
    indices refer to.

    A row cuts few of the cells (a hyperplane meets few cells of an arrangement), so
    which cells it cuts is found for all of them at once, from the signs of its values
    on the pool's rays; only those cells are split one by one, and the signs of all
    the cells are kept in one array.
    """
    pool = Pool(rays, masks)
    cells = _Cells([list(range(len(rays)))], [lines], [dim])
    for r, t in enumerate(rows):
        cells.take(t, 1 << (first_bit + r), pool)
    return cells.result(), pool


class _Cells:
    """The cells of a refinement: rays (pool indices), lines, dims and signs so far."""

    __slots__ = ("dims", "ids", "key", "lines", "signs")

    def __init__(self, ids: list[list[int]], lines: list[list[IntVec]], dims: list[int]) -> None:
        self.ids = ids
        self.lines = lines  # the distinct lists of lines; cells share them
        self.key = np.zeros(len(ids), dtype=np.int64)  # each cell's list of lines
        self.dims = dims
        self.signs = np.zeros((len(ids), 0), dtype=np.int8)  # cells × rows taken

    def take(self, t: IntVec, b: int, pool: Pool) -> None:
        """Cut every cell by row *t* (bit *b*): each cut cell is replaced by its three
        parts (``+, 0, −``), and every cell gets the row's sign on it."""
        low, high = self._extremes(pool.evaluate(t, b))
        cuts = {k: _line_cut(self.lines[k], t, b, pool) for k in set(self.key.tolist())}
        cuts = {k: c for k, c in cuts.items() if c is not None}
        split = (low < 0) & (high > 0)
        if cuts:
            split |= np.isin(self.key, list(cuts))
        counts = np.where(split, 3, 1)
        parent = np.repeat(np.arange(len(self.ids)), counts)
        column = np.where(high > 0, 1, np.where(low < 0, -1, 0)).astype(np.int8)[parent]
        at = (np.cumsum(counts) - counts)[split]
        column[at], column[at + 1], column[at + 2] = 1, 0, -1
        old = self.ids
        self.ids = [old[k] for k in parent.tolist()]
        self.dims = [self.dims[k] for k in parent.tolist()]
        self.key = self.key[parent]
        self.signs = np.concatenate([self.signs[parent], column[:, None]], axis=1)
        made: dict[tuple[int, int], int] = {}  # the new ray of an adjacent pair, per row
        for k, a in zip(np.flatnonzero(split).tolist(), at.tolist(), strict=True):
            cut = cuts.get(int(self.key[a]))
            cell = (old[k], self.lines[self.key[a]], self.dims[a])
            parts = cut.split(cell, pool) if cut else _split_rays(cell, b, pool, made)
            if cut:
                self.key[a : a + 3] = self._lines_key(cut.lines)
            self.ids[a : a + 3] = [ids for ids, _, _ in parts]
            self.dims[a : a + 3] = [d for _, _, d in parts]

    def _lines_key(self, lines: list[IntVec]) -> int:
        for k, known in enumerate(self.lines):
            if known is lines:
                return k
        self.lines.append(lines)
        return len(self.lines) - 1

    def _extremes(self, ray_signs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Smallest and largest sign of a row on each cell's rays (0 without rays)."""
        counts = np.fromiter(map(len, self.ids), np.int64, len(self.ids))
        low = np.zeros(len(self.ids), dtype=np.int8)
        high = np.zeros(len(self.ids), dtype=np.int8)
        full = counts > 0
        if full.any():
            flat = np.fromiter(itertools.chain.from_iterable(self.ids), np.int64, int(counts.sum()))
            values = ray_signs[flat]
            starts = (np.cumsum(counts) - counts)[full]
            low[full] = np.minimum.reduceat(values, starts)
            high[full] = np.maximum.reduceat(values, starts)
        return low, high

    def result(self) -> list[Cell]:
        lines = [self.lines[k] for k in self.key.tolist()]
        return [
            (tuple(sg), ids, ls, d)
            for sg, ids, ls, d in zip(self.signs.tolist(), self.ids, lines, self.dims, strict=True)
        ]


def _split_rays(cell: _Open, b: int, pool: Pool, made: dict[tuple[int, int], int]) -> list[_Open]:
    """A cell cut by a row zero on its lines, positive on some ray and negative on
    another: its three parts."""
    ids, lines, dim = cell
    values = pool.values
    pos = [i for i in ids if values[i] > 0]
    neg = [i for i in ids if values[i] < 0]
    zero = [i for i in ids if not values[i]]
    masks = pool.masks
    cell_masks = [masks[h] for h in ids]
    for i in pos:
        mi, vi = masks[i], values[i]
        for j in neg:
            common = mi & masks[j]
            # adjacent iff no other ray of the cell is tight on every row both are
            if sum(1 for m in cell_masks if m & common == common) > 2:
                continue
            h = made.get((i, j))
            if h is None:  # the pair's ray, shared by every cell where it is adjacent
                vj = -values[j]
                gi, gj = pool.vectors[i], pool.vectors[j]
                g = primitive_int(tuple(vi * y + vj * x for x, y in zip(gi, gj, strict=True)))
                h = made[(i, j)] = pool.add(g, common | b, 0)
            zero.append(h)
    return [(pos + zero, lines, dim), (zero, lines, dim - 1), (neg + zero, lines, dim)]


class _LineCut:
    """A row non-zero on a list of lines: the lines projected along one of them onto
    ``t = 0``, and the line turned into the two rays of the open halves.

    Every cell holding the same lines is cut the same way; a ray's projection is made
    once for all of them.
    """

    __slots__ = ("a0", "b", "down", "l0", "lines", "projected", "up")

    def __init__(self, l0: IntVec, a0: int, lines: list[IntVec], b: int, pool: Pool) -> None:
        self.l0, self.a0, self.lines, self.b = l0, a0, lines, b
        # The line becomes a ray tight on every earlier row (all rows vanish on lines),
        # not on t; its masks of later rows are set by their evaluation.
        self.up = pool.add(l0, b - 1, a0)
        self.down = pool.add(tuple(-x for x in l0), b - 1, -a0)
        self.projected: dict[int, int] = {}

    def split(self, cell: _Open, pool: Pool) -> list[_Open]:
        ids, _, dim = cell
        proj = []
        for i in ids:
            v = pool.values[i]
            if not v:
                proj.append(i)
                continue
            h = self.projected.get(i)
            if h is None:
                g = _project(pool.vectors[i], v, self.l0, self.a0)
                h = self.projected[i] = pool.add(g, pool.masks[i] | self.b, 0)
            proj.append(h)
        return [
            ([*proj, self.up], self.lines, dim),
            (proj, self.lines, dim - 1),
            ([*proj, self.down], self.lines, dim),
        ]


def _project(g: IntVec, v: int, l0: IntVec, a0: int) -> IntVec:
    """*g* moved along *l0* onto ``t = 0`` (``a0 = t · l0 > 0``, ``v = t · g``), primitive.

    A positive multiple of ``g`` plus a multiple of a line: every earlier sign is kept.
    """
    return primitive_int(tuple(a0 * x - v * y for x, y in zip(g, l0, strict=True)))


def _line_cut(lines: list[IntVec], t: IntVec, b: int, pool: Pool) -> _LineCut | None:
    """The cut of *lines* by row *t*, or ``None`` when *t* vanishes on all of them."""
    lv = [_dot(t, g) for g in lines]
    piv = next((i for i, v in enumerate(lv) if v), None)
    if piv is None:
        return None
    l0, a0 = lines[piv], lv[piv]
    if a0 < 0:
        l0, a0 = tuple(-x for x in l0), -a0
    rest = [
        _project(g, v, l0, a0) for i, (g, v) in enumerate(zip(lines, lv, strict=True)) if i != piv
    ]
    return _LineCut(l0, a0, rest, b, pool)
