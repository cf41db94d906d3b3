"""Exact faces of polyhedral cones ``{x : R x ≥ 0}`` (cddlib, GMP), for the spatial motion model.

Every face of such a cone is cut out by the rows it keeps tight (its *equality set*).
The double description gives the extreme rays and a basis of the lineality space;
a face's equality set is the intersection of the tight sets of the rays it contains,
so the faces are the intersections of ray tight sets (and the lineality space, where
every row is tight).  The sum of the rays of a face lies in its relative interior.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import cdd
import cdd.gmp

from apo_sym.linalg import dot, rank

__all__ = ["ConeFace", "cone_faces", "cone_generators"]

Vector = tuple[Fraction, ...]


def cone_generators(
    rows: Sequence[Sequence[Fraction]], dim: int
) -> tuple[list[Vector], list[Vector]]:
    """Extreme rays and a lineality basis of ``{x ∈ R^dim : r · x ≥ 0 for every row r}``.

    >>> rays, lines = cone_generators([(1, 0), (0, 1)], 2)
    >>> sorted(rays), lines
    ([(Fraction(0, 1), Fraction(1, 1)), (Fraction(1, 1), Fraction(0, 1))], [])
    """
    if not rows:
        unit = [tuple(Fraction(int(i == j)) for j in range(dim)) for i in range(dim)]
        return [], unit
    mat = cdd.gmp.matrix_from_array(
        [[0, *(Fraction(x) for x in r)] for r in rows], rep_type=cdd.RepType.INEQUALITY
    )
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    rays, lines = [], []
    for i, (t, *v) in enumerate(gen.array):
        vec = tuple(Fraction(x) for x in v)
        if t != 0 or not any(vec):
            continue  # the apex (a vertex at the origin) is no direction
        (lines if i in gen.lin_set else rays).append(vec)
    return rays, lines


@dataclass(frozen=True)
class ConeFace:
    """One face of a cone: the rows it keeps tight and a point of its relative interior.

    ``point`` is the sum of the face's extreme rays; for the lineality space (the
    smallest face, every row tight) it is the zero vector, and ``lines`` are the
    directions inside it.
    """

    tight: frozenset[int]
    point: Vector
    dimension: int


def cone_faces(rows: Sequence[Sequence[Fraction]], dim: int) -> list[ConeFace]:
    """Every face of ``{x : R x ≥ 0}``, smallest equality set last (the cone itself).

    >>> faces = cone_faces([(1, 0), (0, 1)], 2)   # the quadrant: origin, two rays, itself
    >>> [(sorted(f.tight), f.dimension) for f in faces]
    [([0, 1], 0), ([0], 1), ([1], 1), ([], 2)]
    """
    rays, lines = cone_generators(rows, dim)
    everything = frozenset(range(len(rows)))

    def tight_of(g: Vector) -> frozenset[int]:
        return frozenset(i for i, r in enumerate(rows) if dot(r, g) == 0)

    ray_tight = [tight_of(g) for g in rays]
    sets = {everything, *ray_tight}
    frontier = set(sets)
    while frontier:
        new = {a & b for a in frontier for b in sets} - sets
        sets |= new
        frontier = new
    faces = []
    for eq in sets:
        members = [g for g, t in zip(rays, ray_tight, strict=True) if eq <= t]
        if eq != everything and not members:
            continue
        point = tuple(sum((g[k] for g in members), Fraction(0)) for k in range(dim))
        faces.append(ConeFace(eq, point, rank([*members, *lines]) if (members or lines) else 0))
    faces.sort(key=lambda f: (-len(f.tight), sorted(f.tight)))
    return faces
