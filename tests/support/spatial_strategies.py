"""Hypothesis strategies for spatial contacts, built from geometry (never from the classifier).

* :func:`typed_normals` builds normals whose cone in R³ has a chosen type;
  contacts through one point with those normals are in the state
  :func:`~apo_sym.spatial.translation_type_to_spatial` names.
* :func:`embedded_planar` lifts a planar configuration of a chosen planar state to
  ``z = 0``; it is in the state :func:`~apo_sym.spatial.planar_to_spatial` names.
* :func:`table_supports` puts ``k`` contacts with one normal at points of a plane.
* :func:`rigid_motions3` draws exact rotations (from rational quaternions) and shifts.
"""

from __future__ import annotations

from fractions import Fraction

from hypothesis import assume
from hypothesis import strategies as st

from .strategies import configurations, positive, rationals

vec3 = st.tuples(rationals, rationals, rationals)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(x * y for x, y in zip(a, b, strict=True))


def lin(*terms):
    return tuple(sum(c * v[k] for c, v in terms) for k in range(3))


def det3(u, v, w):
    return dot(u, cross(v, w))


@st.composite
def independent_triple(draw):
    u, v, w = draw(vec3), draw(vec3), draw(vec3)
    assume(det3(u, v, w) != 0)
    return u, v, w


#: Cone types of R³ by (lineality dim, dim) of the dual cone N* = A* ∩ T.
TYPES = ((3, 3), (2, 3), (2, 2), (1, 3), (1, 2), (1, 1), (0, 3), (0, 2), (0, 1), (0, 0))


@st.composite
def typed_normals(draw, t):
    """Normals n_i such that {v : n_i · v ≥ 0} has type *t* = (lineality dim, dim)."""
    u, v, w = draw(independent_triple())
    a, b, c = draw(positive), draw(positive), draw(positive)
    neg = lambda x: lin((-1, x))  # noqa: E731
    table = {
        (3, 3): [],
        (2, 3): [u],
        (2, 2): [u, lin((-a, u))],
        (1, 3): [u, v],
        (1, 2): [u, v, lin((-a, v))],
        (1, 1): [u, v, lin((-a, u), (-b, v))],
        (0, 3): [u, v, w],
        (0, 2): [u, v, w, neg(w)],
        (0, 1): [u, v, w, lin((-a, v), (-b, w))],
        (0, 0): [u, v, w, lin((-a, u), (-b, v), (-c, w))],
    }
    return table[t]


@st.composite
def concurrent_contacts(draw, t):
    """Contacts through one random point whose normals have translation type *t*."""
    q = draw(vec3)
    normals = draw(typed_normals(t))
    contacts = []
    for n in normals:
        s = draw(rationals)  # slide along the line: the same line, the same row
        contacts.append((lin((1, q), (s, n)), n))
    return contacts


@st.composite
def embedded_planar(draw, state):
    """A planar configuration of *state* embedded at z = 0."""
    planar = draw(configurations(state))
    return [((p[0], p[1], Fraction(0)), (n[0], n[1], Fraction(0))) for p, n in planar]


@st.composite
def table_supports(draw, k):
    """k ≤ 3 contacts with one normal u, at points whose projections along u are in
    general position (distinct for k = 2, a triangle for k = 3)."""
    e1, e2, u = draw(independent_triple())
    pts = [draw(st.tuples(rationals, rationals)) for _ in range(k)]
    if k == 2:
        assume(pts[0] != pts[1])
    if k == 3:
        (x0, y0), (x1, y1), (x2, y2) = pts
        assume((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0) != 0)
    # Projections along u onto a plane: any points p_i + t_i u with the (x, y) in
    # the basis e1, e2 of a complement of u.
    return [(lin((x, e1), (y, e2), (draw(rationals), u)), u) for x, y in pts]


@st.composite
def rigid_motions3(draw):
    """An exact rotation matrix (from a rational quaternion) and a shift."""
    a, b, c, d = (draw(rationals) for _ in range(4))
    s = a * a + b * b + c * c + d * d
    assume(s != 0)
    rot = (
        (a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)),
        (2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)),
        (2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d),
    )
    rot = tuple(tuple(Fraction(x) / s for x in row) for row in rot)
    return rot, draw(vec3)


def move(contacts, motion, scales=None):
    """Apply x ↦ R x + t to points and R to normals; optionally scale each normal."""
    rot, shift = motion
    out = []
    for i, (p, n) in enumerate(contacts):
        k = 1 if scales is None else scales[i]
        rp = tuple(dot(rot[r], p) + shift[r] for r in range(3))
        rn = tuple(k * dot(rot[r], n) for r in range(3))
        out.append((rp, rn))
    return out
