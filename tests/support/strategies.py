"""Hypothesis strategies: contact configurations realising each of the 18 states.

Each ``rows_<state>`` builder constructs feasible-twist rows ``(nx, ny, c)`` from
the geometry of the state (concurrent normals for a rotation about one centre,
parallel guides for a translation line, generators of a pointed cone, …), never
by asking the classifier.  :func:`configurations` turns rows into contacts and
randomises them by rigid motions, normal scaling, permutation, duplicated and
redundant contacts.  Invalid-input strategies live here too.
"""

from __future__ import annotations

import math
from fractions import Fraction

from hypothesis import assume
from hypothesis import strategies as st

from apo_sym import State

from .geometry import (
    add,
    contact_from_row,
    cross,
    cross2,
    det3,
    dot,
    move_contact,
    neg,
    rational_rotation,
    scale,
    vec,
)

rationals = st.fractions(min_value=-6, max_value=6, max_denominator=12)
positive = st.fractions(min_value=Fraction(1, 8), max_value=6, max_denominator=12)
vec2 = st.tuples(rationals, rationals)
vec3 = st.tuples(rationals, rationals, rationals)


def nonzero2(draw):
    v = draw(vec2)
    assume(any(v))
    return v


def nonzero_normal_row(draw):
    r = draw(vec3)
    assume(r[0] != 0 or r[1] != 0)
    return r


def positively_spanning_plane(draw):
    """Three 2-vectors whose non-negative combinations fill the plane."""
    n1, n2 = nonzero2(draw), nonzero2(draw)
    assume(cross2(n1, n2) != 0)
    a, b = draw(positive), draw(positive)
    return [n1, n2, neg(add(scale(a, n1), scale(b, n2)))]


def in_plane_perp(draw, r):
    """A random vector of the plane ``r^⊥`` (exact projection)."""
    w = draw(vec3)
    return add(w, scale(-dot(w, r) / dot(r, r), r))


# --- rank 0 and 1 -----------------------------------------------------------------


def rows_S(draw):
    return []


def rows_A(draw):
    return [nonzero_normal_row(draw)]


def rows_C(draw):
    r = nonzero_normal_row(draw)
    return [r, scale(-draw(positive), r)]


# --- rank 2 ---------------------------------------------------------------------------


def _parallel_pair(draw, same_direction: bool):
    r = nonzero_normal_row(draw)
    lam = draw(positive) * (1 if same_direction else -1)
    c2 = draw(rationals)
    assume(c2 != lam * r[2])  # else the rows are dependent
    return [r, (lam * r[0], lam * r[1], c2)]


def rows_A1(draw):
    return _parallel_pair(draw, same_direction=True)


def rows_C3(draw):
    return _parallel_pair(draw, same_direction=False)


def rows_B(draw):
    r, s = nonzero_normal_row(draw), nonzero_normal_row(draw)
    assume(cross2(r, s) != 0)
    return [r, s]


def _concurrent(draw):
    """Three contacts whose normal lines meet at one point q: rotation about q only."""
    q = draw(vec2)
    rows = [(n[0], n[1], q[0] * n[1] - q[1] * n[0]) for n in positively_spanning_plane(draw)]
    return rows, (q[1], -q[0], Fraction(1))  # rows, the lineality direction ℓ


def _parallel_guides(draw):
    """Three contacts with normals ⊥ u, positively spanning ℓ^⊥ for ℓ = (u, 0)."""
    u = nonzero2(draw)
    perp = (-u[1], u[0])
    k1, k2 = draw(positive), -draw(positive)
    c1, c2 = draw(rationals), draw(rationals)
    assume(k1 * c2 - k2 * c1 != 0)
    a, b = draw(positive), draw(positive)
    k3, c3 = -(a * k1 + b * k2), -(a * c1 + b * c2)
    assume(k3 != 0)
    rows = [(k * perp[0], k * perp[1], c) for k, c in ((k1, c1), (k2, c2), (k3, c3))]
    return rows, (u[0], u[1], Fraction(0))


def rows_E(draw):
    return _concurrent(draw)[0]


def rows_C1(draw):
    return _parallel_guides(draw)[0]


def rows_D(draw):
    r, s = nonzero_normal_row(draw), nonzero_normal_row(draw)
    assume(cross2(r, s) != 0)
    return [r, scale(-draw(positive), r), s]


def rows_C2(draw):
    r = nonzero_normal_row(draw)
    lam, cs = draw(rationals), draw(rationals)
    assume(lam != 0 and cs != lam * r[2])
    return [r, scale(-draw(positive), r), (lam * r[0], lam * r[1], cs)]


# --- rank 3 ---------------------------------------------------------------------------


def rows_F(draw):
    r1, r2, r3 = (nonzero_normal_row(draw) for _ in range(3))
    assume(det3(r1, r2, r3) != 0)
    a, b, c = draw(positive), draw(positive), draw(positive)
    r4 = neg(add(scale(a, r1), scale(b, r2), scale(c, r3)))
    assume(r4[0] != 0 or r4[1] != 0)
    return [r1, r2, r3, r4]


def _with_ray(draw, base):
    rows, ell = base
    s = nonzero_normal_row(draw)
    assume(dot(s, ell) != 0)
    return [*rows, s]


def rows_E1(draw):
    return _with_ray(draw, _concurrent(draw))


def rows_D1(draw):
    return _with_ray(draw, _parallel_guides(draw))


def _sector(draw, omega_signs):
    """Rows of the 2-D sector cone(g1, g2) in the plane r^⊥, with ω-signs as given."""
    r = nonzero_normal_row(draw)
    g1, g2 = in_plane_perp(draw, r), in_plane_perp(draw, r)
    if omega_signs == (0, -1):
        g1 = cross(r, (0, 0, 1))  # the translation direction in r^⊥
    signs = tuple((g[2] > 0) - (g[2] < 0) for g in (g1, g2))
    assume(signs == omega_signs or signs == tuple(-x for x in omega_signs))
    assume(any(cross(g1, g2)))
    rows = [r, scale(-draw(positive), r)]
    for edge, other in ((g1, g2), (g2, g1)):
        s = add(cross(r, edge), scale(draw(rationals), r))
        s = s if dot(s, other) > 0 else neg(s)
        assume(s[0] != 0 or s[1] != 0)
        rows.append(s)
    return rows


def rows_E2(draw):
    return _sector(draw, (1, 1))


def rows_D2(draw):
    return _sector(draw, draw(st.sampled_from([(1, -1), (0, -1)])))


def _simplicial(draw, omegas):
    """Generators g1, g2, g3 of a pointed solid cone, with the given ω-components."""
    g = [(*draw(vec2), omega) for omega in omegas]
    assume(det3(*g) != 0)
    return g


def _facets(g):
    """Facet rows of cone(g1, g2, g3): r_i ⊥ g_j, g_k and r_i · g_i > 0."""
    rows = []
    for i in range(3):
        r = cross(g[(i + 1) % 3], g[(i + 2) % 3])
        rows.append(r if dot(r, g[i]) > 0 else neg(r))
    return rows


def rows_E3(draw):  # every generator above T: T meets the cone only at the apex
    return _facets(_simplicial(draw, [draw(positive) for _ in range(3)]))


def rows_D3(draw):  # one generator in T, the others above: T touches along a ray
    return _facets(_simplicial(draw, [Fraction(0), draw(positive), draw(positive)]))


def rows_B1(draw):  # generators on both sides of T: T cuts a wedge
    return _facets(_simplicial(draw, [-draw(positive), draw(positive), draw(rationals)]))


BUILDERS = {state: globals()[f"rows_{state.value}"] for state in State}


# --- turning rows into randomised contact configurations -------------------------------


@st.composite
def state_rows(draw, state: State):
    """Rows realising *state*, before any randomisation."""
    return [vec(*r) for r in BUILDERS[state](draw)]


@st.composite
def configurations(draw, state: State, *, extras: bool = True):
    """Contacts ``((px, py), (nx, ny))`` realising *state*, randomised."""
    rows = draw(state_rows(state))
    if extras and rows:
        for _ in range(draw(st.integers(0, 2))):  # redundant: positive combinations
            picks = draw(st.lists(st.sampled_from(rows), min_size=1, max_size=3))
            r = add(*(scale(draw(positive), p) for p in picks))
            if r[0] != 0 or r[1] != 0:
                rows.append(r)
        for _ in range(draw(st.integers(0, 1))):  # duplicated contact
            rows.append(draw(st.sampled_from(rows)))
    contacts = []
    for r in rows:
        point, normal = contact_from_row(r, draw(rationals))
        k = draw(positive)  # scaling the normal scales the row: same cone
        contacts.append((point, (k * normal[0], k * normal[1])))
    contacts = draw(st.permutations(contacts))
    motion = draw(rigid_motions())
    return [move_contact(c, *motion) for c in contacts]


@st.composite
def rigid_motions(draw, mirror: bool = False):
    """``(cos_sin, shift, mirror)`` of an exact rigid motion of the plane."""
    return (
        rational_rotation(draw(rationals)),
        draw(vec2),
        draw(st.booleans()) if mirror else False,
    )


any_state = st.sampled_from(list(State))
any_configuration = any_state.flatmap(configurations)


# --- invalid input ---------------------------------------------------------------------

bad_numbers = st.sampled_from([math.nan, math.inf, -math.inf, "1", None, [1], True, complex(1, 1)])
