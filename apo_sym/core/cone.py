"""Exact polyhedral convex cones on cddlib's double description (``cdd.gmp``).

A cone is given by inequality rows ``R x ≥ 0`` and optional equalities
``E x = 0`` (a linear subspace to intersect with), in any dimension.  The double
description gives its lines (a basis of the lineality space) and extreme rays;
from them follow, exactly and with no tolerance:

* ``lineality_dim`` — the dimension ``d`` of the smallest face (Tucker–Goldman);
* ``dim`` — the dimension of the cone;
* ``face_dims`` — ``(d, d+1, …, dim)``: a polyhedral cone has faces of every
  dimension between its lineality space and itself, and no others;
* ``implicit_equalities`` — rows that vanish on the whole cone (for contact rows:
  the contacts every feasible motion keeps closed).

Implicit equalities are read off the generators (``r · g = 0`` for every line and
ray) rather than from cddlib's redundancy routines, which are unreliable when
equalities are present (cddlib issue 45).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import cdd
import cdd.gmp

from apo_sym.errors import InvalidInputError
from apo_sym.exact import as_rational
from apo_sym.linalg import dot, primitive, rank

__all__ = ["Cone", "Vector", "polyhedral_cone"]

Vector = tuple[Fraction, ...]


@dataclass(frozen=True)
class Cone:
    """The cone ``{x : R x ≥ 0, E x = 0}`` with its exact generators and face structure.

    Attributes
    ----------
    ambient_dim
        Dimension ``n`` of the space.
    rows, equalities
        The inequality rows and equality rows, as exact vectors.
    lines
        Basis of the lineality space (primitive integer vectors, sorted).
    rays
        Extreme rays modulo the lineality space (primitive integer vectors, sorted).
    implicit_equalities
        Indices of ``rows`` that hold with equality on the whole cone.
    """

    ambient_dim: int
    rows: tuple[Vector, ...]
    equalities: tuple[Vector, ...]
    lines: tuple[Vector, ...]
    rays: tuple[Vector, ...]
    implicit_equalities: frozenset[int]

    @property
    def lineality_dim(self) -> int:
        """Dimension of the lineality space (the smallest face)."""
        return len(self.lines)

    @property
    def dim(self) -> int:
        """Dimension of the cone (of its linear hull)."""
        return rank(self.lines + self.rays)

    @property
    def face_dims(self) -> tuple[int, ...]:
        """Dimensions of the cone's faces, ``lineality_dim`` to ``dim`` inclusive."""
        return tuple(range(self.lineality_dim, self.dim + 1))

    @property
    def is_pointed(self) -> bool:
        """True when the cone contains no line."""
        return not self.lines

    @property
    def is_linear(self) -> bool:
        """True when the cone is a linear subspace."""
        return not self.rays

    def contains(self, x: Sequence[Any]) -> bool:
        """Exact membership test of an exact vector."""
        v = _vector(x, self.ambient_dim, "point")
        return all(dot(r, v) >= 0 for r in self.rows) and all(
            dot(e, v) == 0 for e in self.equalities
        )


def _vector(values: Any, n: int | None, what: str) -> Vector:
    if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
        raise InvalidInputError(f"{what} must be a sequence of numbers, got {values!r}")
    vec = tuple(as_rational(v, f"{what} entry") for v in values)
    if n is not None and len(vec) != n:
        raise InvalidInputError(f"{what} must have length {n}, got {len(vec)}")
    return vec


def _line_key(v: Vector) -> Vector:
    """Lines have no orientation: make the first non-zero entry positive."""
    p = primitive(v)
    first = next(x for x in p if x != 0)
    return p if first > 0 else tuple(-x for x in p)


def polyhedral_cone(
    rows: Iterable[Sequence[Any]],
    *,
    equalities: Iterable[Sequence[Any]] = (),
    ambient_dim: int | None = None,
) -> Cone:
    """Compute the cone ``{x : row · x ≥ 0 for every row, eq · x = 0 for every equality}``.

    Parameters
    ----------
    rows
        Inequality rows (exact numbers).  Zero rows are allowed (always satisfied).
    equalities
        Rows of a linear subspace to intersect with, e.g. ``[(0, 0, 1)]`` for ``ω = 0``.
    ambient_dim
        Required when there are no rows at all; otherwise checked against them.

    Examples
    --------
    A single contact's half-space in twist space:

    >>> c = polyhedral_cone([(0, 1, 0)])
    >>> c.lineality_dim, c.dim, c.face_dims
    (2, 3, (2, 3))

    The same cone cut by the translation plane ``ω = 0``:

    >>> t = polyhedral_cone([(0, 1, 0)], equalities=[(0, 0, 1)])
    >>> t.face_dims, t.rays
    ((1, 2), ((Fraction(0, 1), Fraction(1, 1), Fraction(0, 1)),))
    """
    row_list = [_vector(r, ambient_dim, "cone row") for r in rows]
    eq_list = [_vector(e, ambient_dim, "cone equality") for e in equalities]
    n = _ambient(row_list, eq_list, ambient_dim)
    lines, rays = _double_description(row_list, eq_list, n)
    implicit = frozenset(
        i for i, r in enumerate(row_list) if all(dot(r, g) == 0 for g in lines + rays)
    )
    return Cone(n, tuple(row_list), tuple(eq_list), lines, rays, implicit)


def _ambient(rows: list[Vector], eqs: list[Vector], ambient_dim: int | None) -> int:
    lengths = {len(v) for v in rows + eqs}
    if ambient_dim is not None:
        if not isinstance(ambient_dim, int) or isinstance(ambient_dim, bool) or ambient_dim < 1:
            raise InvalidInputError(f"ambient_dim must be a positive int, got {ambient_dim!r}")
        return ambient_dim
    if not lengths:
        raise InvalidInputError("a cone with no rows needs ambient_dim")
    if len(lengths) > 1:
        raise InvalidInputError(f"rows must have one length, got lengths {sorted(lengths)}")
    (n,) = lengths
    if n < 1:
        raise InvalidInputError("rows must have at least one entry")
    return n


def _double_description(
    rows: list[Vector], eqs: list[Vector], n: int
) -> tuple[tuple[Vector, ...], tuple[Vector, ...]]:
    nonzero_rows = [r for r in rows if any(r)]
    nonzero_eqs = [e for e in eqs if any(e)]
    if not nonzero_rows and not nonzero_eqs:
        # cddlib returns no generators for an empty system; the cone is the whole space.
        basis = tuple(tuple(Fraction(int(i == j)) for j in range(n)) for i in range(n))
        return basis, ()
    array: list[list[int | Fraction]] = [[0, *r] for r in nonzero_rows]
    array += [[0, *e] for e in nonzero_eqs]
    lin_set = set(range(len(nonzero_rows), len(array)))
    mat = cdd.gmp.matrix_from_array(array, lin_set=lin_set, rep_type=cdd.RepType.INEQUALITY)
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    lines, rays = set(), set()
    for index, (t, *v) in enumerate(gen.array):
        if t != 0 or not any(v):
            continue  # the apex of a cone: not a direction
        if index in gen.lin_set:
            lines.add(_line_key(tuple(v)))
        else:
            rays.add(primitive(tuple(v)))
    return tuple(sorted(lines)), tuple(sorted(rays))
