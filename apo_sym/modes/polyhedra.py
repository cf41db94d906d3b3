"""Contacts from geometry: the contact set of two touching convex polyhedra, exactly.

Each polyhedron is the convex hull of points (exact numbers).  Two polyhedra touch
when they meet without overlapping: their intersection ``I`` is a point, a segment
or a polygon, and a plane separates them.  The contacts are the vertices of ``I``,
each with the plane's normal, pointing from the environment into the body (the
convention of :func:`~apo_sym.modes.contact_modes`); the normal is the one
direction ``u`` with ``u · (p − x) ≤ 0 ≤ u · (q − x)`` for every vertex ``p`` of the
environment, ``q`` of the body and ``x`` in ``I``.  Where that direction is not
unique (a vertex on a vertex or on an edge, two parallel edges along each other),
the contact has no normal and is refused.  Everything is exact (``cdd.gmp``).
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import cdd
import cdd.gmp

from apo_sym.errors import InvalidInputError
from apo_sym.exact import as_rational
from apo_sym.linalg import int_rank, integer_row, primitive

__all__ = ["polyhedron_contacts"]

Point = tuple[Fraction, Fraction, Fraction]


def polyhedron_contacts(environment: Any, body: Any) -> list[tuple[Point, Point]]:
    """The point contacts ``(point, normal)`` of a *body* touching an *environment*.

    Parameters
    ----------
    environment, body
        Points (3-D, exact numbers) whose convex hulls are the two polyhedra.

    Raises
    ------
    InvalidInputError
        For bad points, polyhedra that do not touch or that overlap, or a contact
        without a unique normal (vertex on vertex, vertex on edge, edge along edge).

    Examples
    --------
    A unit cube resting on a table slab: its four bottom vertices, normal up.

    >>> cube = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    >>> table = [(x, y, z) for x in (-2, 2) for y in (-2, 2) for z in (-1, 0)]
    >>> [(tuple(map(int, p)), tuple(map(int, n))) for p, n in polyhedron_contacts(table, cube)]
    ... # doctest: +NORMALIZE_WHITESPACE
    [((0, 0, 0), (0, 0, 1)), ((0, 1, 0), (0, 0, 1)), ((1, 0, 0), (0, 0, 1)),
     ((1, 1, 0), (0, 0, 1))]

    The modes follow from :func:`~apo_sym.modes.contact_modes`:

    >>> from apo_sym.modes import contact_modes
    >>> len(contact_modes(polyhedron_contacts(table, cube)))
    10
    """
    env = _points(environment, "environment")
    obj = _points(body, "body")
    region = _vertices(_halfspaces(env) + _halfspaces(obj))
    if not region:
        raise InvalidInputError("the polyhedra do not touch (their hulls do not meet)")
    if _affine_dim(region) == 3:
        raise InvalidInputError("the polyhedra overlap (their intersection has volume)")
    centre = tuple(sum(c) / len(region) for c in zip(*region, strict=True))
    normal = _separating_normal(env, obj, centre)
    return [(p, normal) for p in sorted(region)]


def _points(data: Any, name: str) -> list[Point]:
    if isinstance(data, (str, bytes)) or not isinstance(data, Sequence):
        raise InvalidInputError(f"{name} must be a sequence of 3-D points")
    out = []
    for i, p in enumerate(data):
        if isinstance(p, (str, bytes)) or not isinstance(p, Sequence) or len(p) != 3:
            raise InvalidInputError(f"{name} point {i} must have 3 coordinates, got {p!r}")
        out.append(tuple(as_rational(v, f"{name} point {i}") for v in p))
    if len(out) < 4 or _affine_dim(out) < 3:
        raise InvalidInputError(f"{name} must span a solid (4 or more points not in a plane)")
    return out


def _affine_dim(points: list[Point]) -> int:
    base = points[0]
    return int_rank(
        [integer_row(tuple(a - b for a, b in zip(p, base, strict=True))) for p in points[1:]]
    )


def _halfspaces(points: list[Point]) -> list[list[Fraction]]:
    """The inequalities ``b + a · x ≥ 0`` of the hull of *points* (cddlib, exact)."""
    mat = cdd.gmp.matrix_from_array([[1, *p] for p in points], rep_type=cdd.RepType.GENERATOR)
    ineq = cdd.gmp.copy_inequalities(cdd.gmp.polyhedron_from_matrix(mat))
    rows = [list(map(Fraction, r)) for r in ineq.array]
    # a solid hull has no equalities; keep both signs of any, as inequalities
    return rows + [[-v for v in rows[i]] for i in ineq.lin_set]


def _vertices(rows: list[list[Fraction]]) -> list[Point]:
    """The vertices of ``{x : b + a · x ≥ 0}`` (a bounded intersection)."""
    mat = cdd.gmp.matrix_from_array(rows, rep_type=cdd.RepType.INEQUALITY)
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    return sorted(tuple(Fraction(v) for v in g[1:]) for g in gen.array if g[0] != 0)


def _separating_normal(env: list[Point], obj: list[Point], x: Point) -> Point:
    """The unique direction from *env* into *obj* of a plane through *x* separating them."""
    rows = [[0, *(x[a] - p[a] for a in range(3))] for p in env]  # u · (x − p) ≥ 0
    rows += [[0, *(q[a] - x[a] for a in range(3))] for q in obj]  # u · (q − x) ≥ 0
    mat = cdd.gmp.matrix_from_array(rows, rep_type=cdd.RepType.INEQUALITY)
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    rays = [g[1:] for i, g in enumerate(gen.array) if g[0] == 0 and any(g[1:])]
    lines = [i for i, g in enumerate(gen.array) if i in gen.lin_set and any(g[1:])]
    if lines or len(rays) != 1:
        raise InvalidInputError(
            "the contact has no unique normal (a vertex on a vertex or an edge, or two "
            "edges along each other): give the contact points and normals instead"
        )
    return tuple(primitive(rays[0]))
