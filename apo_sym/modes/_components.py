"""Products of decoupled bodies: the rows split into the components of their matroid.

The rows (normals and tangents) are split into the connected components of their
linear matroid, merged so that a contact's rows stay together.  Components whose
spans meet only in 0 are independent: the modes are the product of the
components' modes.  Each component is solved in coordinates ``y = B x`` of its own
row basis ``B`` (full rank, smaller); a mode's twist is lifted back by a right
inverse of the stacked bases.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from apo_sym.linalg import (
    component_basis,
    integer_row,
    null_space,
    right_inverse,
)

IntVec = tuple[int, ...]


@dataclass
class Component:
    """A component: rows in its own coordinates (integers), contacts it owns."""

    contacts: list[int]  # global contact indices, in order
    normals: list[IntVec]  # one per contact
    tangents: list[list[IntVec]]  # k per contact
    dim: int


@dataclass(frozen=True)
class Decomposition:
    """The components of a row set and the way back from their coordinates to twists."""

    components: list[Component]
    #: ``x = lift · y / den`` solves (stacked bases) ``x = y``; ``den > 0`` is dropped.
    lift: list[IntVec]
    #: Directions no row sees, added to every witness (no sign changes) so that a mode
    #: of positive dimension has a non-zero witness; ``None`` when there are none.
    shift: IntVec | None
    #: Dimension of the directions no row sees.
    free: int


def decompose(rows: list[IntVec], tangents: list[IntVec], n: int, k: int, d: int) -> Decomposition:
    """Components of the row matroid (merged per contact), each in its own coordinates."""
    all_rows = list(rows) + list(tangents)
    owner = list(range(n)) + [i // k for i in range(len(tangents))] if k else list(range(n))
    basis, expr = component_basis(all_rows)
    components = []
    lift_rows: list[IntVec] = []
    for contacts in _contact_groups(expr, owner, n):
        mine = set(contacts)
        gbasis = [b for b in basis if owner[b] in mine]
        index = {b: j for j, b in enumerate(gbasis)}

        def coords(i: int, index: dict[int, int] = index) -> IntVec:
            vec: list = [0] * len(index)
            for j, c in expr[i].items():
                vec[index[j]] = c
            if all(getattr(c, "denominator", 1) == 1 for c in vec):
                return tuple(int(c) for c in vec)  # the common case, without Fractions
            return integer_row(tuple(Fraction(c) for c in vec))

        normals = [coords(c) for c in contacts]
        tans = [[coords(n + c * k + j) for j in range(k)] for c in contacts]
        components.append(Component(contacts, normals, tans, len(gbasis)))
        lift_rows.extend(all_rows[b] for b in gbasis)
    assert len(lift_rows) == len(set(basis))
    rank = len(lift_rows)
    if not lift_rows:
        lift, den = [() for _ in range(d)], 1
    else:
        inv, den = right_inverse(lift_rows)
        lift = [tuple(r) for r in inv]
    kernel = null_space(all_rows, d) if rank < d else []
    shift = tuple(den * sum(col) for col in zip(*kernel, strict=True)) if kernel else None
    return Decomposition(components, lift, shift, d - rank)


def _contact_groups(
    expr: dict[int, dict[int, Fraction]], owner: list[int], n: int
) -> list[list[int]]:
    """The contacts joined by the rows' fundamental circuits (union-find), each group in order."""
    parent = list(range(n))

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for i, e in expr.items():
        for j in e:
            ra, rb = find(owner[i]), find(owner[j])
            if ra != rb:
                parent[ra] = rb
    groups: dict[int, list[int]] = {}
    for c in range(n):
        groups.setdefault(find(c), []).append(c)
    return list(groups.values())
