"""cs modes of one component: the faces of its cone ``A* = {y : N y ≥ 0}``.

One exact double description (cddlib) gives the lines and extreme rays of ``A*``;
the incidences of rows and rays are bit masks, and the face lattice is built by
closure (a face is the set of rays tight on a set of rows; joins intersect the
masks).  The witness of a face is the sum of its rays and lines.  With tangent
rows each face is then cut into its sliding/sticking cells (``_refinement``).
"""

from __future__ import annotations

import cdd
import cdd.gmp

from apo_sym.linalg import dot, int_rank, integer_row, primitive_int
from apo_sym.modes._components import Component, Part
from apo_sym.modes._refinement import refine
from apo_sym.modes._witnesses import interior_point

IntVec = tuple[int, ...]


def component_modes(p: Component, k: int) -> list[Part]:
    """Modes of one component: every face of its ``A*``, refined by *k* tangent rows per contact."""
    m = len(p.contacts)
    if p.dim == 0:
        return [("0" * m, tuple((0,) * k for _ in range(m)), (), 0)]
    lines, rays = double_description(p.normals, p.dim)
    zmask = [sum(1 << i for i, r in enumerate(p.normals) if dot(r, g) == 0) for g in rays]
    lattice = faces(zmask, len(rays), (1 << m) - 1)
    out: list[Part] = []
    for (emask, rmask, _), rank in zip(lattice, _ranks(lattice, rays), strict=True):
        face_rays = [rays[j] for j in range(len(rays)) if rmask >> j & 1]
        dim = len(lines) + rank
        cs = "".join("0" if emask >> i & 1 else "-" for i in range(m))
        if k == 0:
            out.append(
                (cs, tuple(() for _ in range(m)), interior_point(face_rays + lines, p.dim), dim)
            )
            continue
        masks = [zmask[j] for j in range(len(rays)) if rmask >> j & 1]
        kept = [i for i in range(m) if emask >> i & 1]
        for signs, y, cdim in refine(p, k, kept, lines, face_rays, masks, dim):
            tan = tuple(signs[i] if i in signs else () for i in range(m))
            out.append((cs, tan, y, cdim))
    return out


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
    mat = cdd.gmp.matrix_from_array([[0, *r] for r in nonzero], rep_type=cdd.RepType.INEQUALITY)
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
