"""ss modes: a cs face's sliding/sticking cells, cut by its kept contacts' tangent rows.

The generators of a face are refined by the tangent rows of its kept contacts one
at a time.  A cell is a relatively open cone kept as the extreme rays and lines of
its closure, each ray with the bit mask of the rows it makes tight.  A row
positive (negative) on some generator and negative (positive) on another splits
the cell into three; the new rays are the combinations of adjacent ray pairs
(double-description step, adjacency by the combinatorial test on the masks).  A
row non-zero on a line projects the lines along it, and the line becomes a ray
of the two open halves.
"""

from __future__ import annotations

from apo_sym.linalg import dot, primitive_int
from apo_sym.modes._components import Component
from apo_sym.modes._witnesses import interior_point

IntVec = tuple[int, ...]
#: A cell: (signs of the rows taken so far, lines, rays, ray masks, dim).
Cell = tuple[tuple[int, ...], list[IntVec], list[IntVec], list[int], int]


def refine(
    p: Component,
    k: int,
    kept: list[int],
    lines: list[IntVec],
    rays: list[IntVec],
    masks: list[int],
    dim: int,
) -> list[tuple[dict[int, tuple[int, ...]], IntVec, int]]:
    """Cells of a cs face cut by the kept contacts' tangent rows: (signs per kept contact,
    witness, dim)."""
    m = len(p.contacts)
    # cell: (signs per kept contact so far, lines, rays, masks, dim)
    cells: list[Cell] = [((), lines, rays, masks, dim)]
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
        out.append((per, interior_point(rays_ + lines_, p.dim), cdim))
    return out


def _split(cell: Cell, t: IntVec, b: int) -> list[Cell]:
    """The cell cut by tangent row *t* (mask bit *b*): its parts with ``t`` >, =, < 0."""
    lv = [dot(t, g) for g in cell[1]]
    return _split_lines(cell, t, b, lv) if any(lv) else _split_rays(cell, t, b)


def _split_lines(cell: Cell, t: IntVec, b: int, lv: list[int]) -> list[Cell]:
    """A cut by a row non-zero on a line: the lines projected along it onto ``t = 0``."""
    signs, lines, rays, masks, dim = cell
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


def _split_rays(cell: Cell, t: IntVec, b: int) -> list[Cell]:
    """A cut by a row zero on the lines: one cell if it has one sign on the rays, else three."""
    signs, lines, rays, masks, dim = cell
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
                continue  # not adjacent: their combination is no extreme ray
            vi, vj = vals[i], -vals[j]
            g = primitive_int(tuple(vi * y + vj * x for x, y in zip(rays[i], rays[j], strict=True)))
            new_rays.append(g)
            new_masks.append(common | b)
    z_rays = [rays[i] for i in zero] + new_rays
    z_masks = [masks[i] | b for i in zero] + new_masks
    return [
        (
            (*signs, 1),
            lines,
            [rays[i] for i in pos] + z_rays,
            [masks[i] for i in pos] + z_masks,
            dim,
        ),
        ((*signs, 0), lines, z_rays, z_masks, dim - 1),
        (
            (*signs, -1),
            lines,
            [rays[i] for i in neg] + z_rays,
            [masks[i] for i in neg] + z_masks,
            dim,
        ),
    ]
