"""Scenes and checks shared by the contact-mode tests."""

from __future__ import annotations

from fractions import Fraction

from hypothesis import strategies as st

from apo_sym.linalg import int_rank, integer_row
from apo_sym.modes import (
    mode_signs,
    spatial_rows,
)
from apo_sym.modes.reference import cell_witness

BOX = [((0, 0), (0, 1)), ((1, 0), (0, 1))]


def box_obj(lower, upper) -> str:
    """The OBJ text of the box ``[lower, upper]`` (the cube's outward triangles)."""
    from apo_sym.apo3d import CUBE_OBJ

    faces = [line for line in CUBE_OBJ.splitlines() if line.startswith("f")]
    corners = [(x, y, z) for x in (lower[0], upper[0]) for y in (lower[1], upper[1])
               for z in (lower[2], upper[2])]  # fmt: skip
    return "\n".join([f"v {x} {y} {z}" for x, y, z in corners] + faces) + "\n"


def keys(ms):
    return {m.key for m in ms}


def ge_rows(ms):
    sign = -1 if ms.feasible == "le" else 1
    return [tuple(sign * v for v in r) for r in ms.rows]


def exact_check(ms):
    """Every witness realises its mode, checked here with Fractions."""
    rows = ge_rows(ms)
    for m in ms:
        x = [Fraction(v) for v in m.witness]
        assert mode_signs(rows, ms.tangent_rows, ms.k, x) == m.key
        zero = [r for r, c in zip(rows, m.contacts, strict=True) if c == "0"]
        for i, t in enumerate(m.tangents):
            zero += [ms.tangent_rows[i * ms.k + j] for j, s in enumerate(t) if s == 0]
        d = len(m.witness)
        assert m.dim == d - int_rank([integer_row(z) for z in zero])


def cube_floor():
    return [((x, y, 0), (0, 0, 1)) for x in (0, 1) for y in (0, 1)]


def cube_wall_x():
    return [((0, y, z), (1, 0, 0)) for y in (0, 1) for z in (0, 1)]


def cube_wall_y():
    return [((x, 0, z), (0, 1, 0)) for x in (0, 1) for z in (0, 1)]


def stacked_rows(planes):
    rows, tangents = [], []
    for p, n in cube_floor():
        r, ts = spatial_rows(p, n, planes)
        rows.append([*r, *[0] * 6])
        tangents += [[*t, *[0] * 6] for t in ts]
    for (x, y, _), n in cube_floor():
        r, ts = spatial_rows((x, y, 1), n, planes)  # lower cube's top face, normal into upper
        rows.append([*(-v for v in r), *r])
        tangents += [[*(-v for v in t), *t] for t in ts]
    return rows, tangents


small_rows = st.integers(1, 4).flatmap(
    lambda d: st.tuples(
        st.just(d),
        st.lists(st.lists(st.integers(-2, 2), min_size=d, max_size=d), min_size=1, max_size=3),
        st.integers(0, 2),
    )
)


def all_separating_feasible(rows):
    return cell_witness([], [tuple(Fraction(v) for v in r) for r in rows], len(rows[0])) is not None


planar_contacts = st.lists(
    st.tuples(
        st.tuples(st.integers(-3, 3), st.integers(-3, 3)),
        st.sampled_from([(0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -2), (2, 1)]),
    ),
    min_size=1,
    max_size=4,
)


def _rotate3(q, v):
    """The rotation of the unit quaternion direction q = (a, b, c, d) (Cayley, exact)."""
    a, b, c, d = (Fraction(x) for x in q)
    s = a * a + b * b + c * c + d * d
    m = [
        [a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)],
        [2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)],
        [2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d],
    ]
    return tuple(sum(m[i][j] * v[j] for j in range(3)) / s for i in range(3))
