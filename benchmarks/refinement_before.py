"""The ss-mode refinement before (the baseline of ``benchmarks/cliffs.py``), verbatim.

This is ``apo_sym/modes/_refinement.py`` as it was before each row's cut cells were
found for all cells at once: every cell is visited for every row.  Its text follows.

ss modes: a cs face's sliding/sticking cells, cut by its kept contacts' tangent rows.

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
"""

from __future__ import annotations

from operator import mul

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

    def evaluate(self, t: IntVec, bit: int) -> None:
        """Values of row *t* on every ray; rays with value 0 become tight on *bit*."""
        self.values = [_dot(t, g) for g in self.vectors]
        masks = self.masks
        for i, v in enumerate(self.values):
            if not v:
                masks[i] |= bit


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
    """
    pool = Pool(rays, masks)
    cells: list[Cell] = [((), list(range(len(rays))), lines, dim)]
    for r, t in enumerate(rows):
        b = 1 << (first_bit + r)
        pool.evaluate(t, b)
        made: dict[tuple[int, int], int] = {}  # the new ray of an adjacent pair, per row
        lined: dict[int, _LineCut | None] = {}  # the cut of a list of lines (cells share them)
        nxt: list[Cell] = []
        for cell in cells:
            key = id(cell[2])
            if key not in lined:
                lined[key] = _line_cut(cell[2], t, b, pool) if cell[2] else None
            cut = lined[key]
            if cut is not None:
                nxt.extend(cut.split(cell, pool))
            else:
                nxt.extend(_split_rays(cell, b, pool, made))
        cells = nxt
    return cells, pool


def _split_rays(cell: Cell, b: int, pool: Pool, made: dict[tuple[int, int], int]) -> list[Cell]:
    """A cut by a row zero on the lines: one cell if it has one sign on the rays, else three."""
    signs, ids, lines, dim = cell
    values = pool.values
    pos = [i for i in ids if values[i] > 0]
    neg = [i for i in ids if values[i] < 0]
    if not pos or not neg:
        return [((*signs, 1 if pos else (-1 if neg else 0)), ids, lines, dim)]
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
    return [
        ((*signs, 1), pos + zero, lines, dim),
        ((*signs, 0), zero, lines, dim - 1),
        ((*signs, -1), neg + zero, lines, dim),
    ]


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

    def split(self, cell: Cell, pool: Pool) -> list[Cell]:
        signs, ids, _, dim = cell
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
            ((*signs, 1), [*proj, self.up], self.lines, dim),
            ((*signs, 0), proj, self.lines, dim - 1),
            ((*signs, -1), [*proj, self.down], self.lines, dim),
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
