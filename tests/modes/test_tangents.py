"""Sliding planes of any count: rational tangent directions close to π/K apart."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym.errors import InvalidInputError
from apo_sym.linalg import cross3, dot
from apo_sym.modes import (
    TANGENT_ANGLE_TOLERANCE,
    contact_modes,
    tangent_directions,
)
from apo_sym.modes.reference import lp_refinement_modes

from ..support.modes import cube_floor, exact_check, keys

normals = st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(-3, 3)).filter(any)


def angles(normal, directions):
    """The angles of the directions in the (u1, u2) frame of the normal, in [0, π)."""
    n = [float(v) for v in normal]
    u1 = [float(v) for v in directions[0]]
    u2 = [float(v) for v in cross3(n, u1)]
    out = []
    for d in directions:
        d = [float(v) for v in d]
        a = math.atan2(dot(d, u2) / math.sqrt(dot(u2, u2)), dot(d, u1) / math.sqrt(dot(u1, u1)))
        out.append(a % math.pi)
    return out


@given(normals, st.integers(1, 12))
def test_directions_are_tangent_and_within_the_tolerance_of_pi_over_k(normal, k):
    ds = tangent_directions(normal, k)
    assert len(ds) == k
    assert all(dot(d, normal) == 0 and any(d) for d in ds)  # exactly tangent
    for j, a in enumerate(angles(normal, ds)):
        assert abs(a - j * math.pi / k) <= TANGENT_ANGLE_TOLERANCE


@pytest.mark.parametrize("normal", [(0, 0, 1), (3, 0, 4), (1, 2, 2), (1, 1, 1), (0, 1, 1)])
def test_one_two_and_four_planes_are_the_exact_directions(normal):
    u1, u2 = tangent_directions(normal, 2)
    assert dot(u1, u2) == 0
    four = tangent_directions(normal, 4)
    assert four[0] == u1
    assert cross3(four[2], u2) == (0, 0, 0)  # the same line
    if math.isqrt(dot(normal, normal)) ** 2 == dot(normal, normal):  # rational |n|: 45° exact
        assert four[1] == tuple(a + b for a, b in zip(u1, u2, strict=True))
        assert four[3] == tuple(b - a for a, b in zip(u1, u2, strict=True))


def test_bad_plane_counts():
    for bad in (0, -1, 2.0, True, "3"):
        with pytest.raises(InvalidInputError, match="planes must be an int >= 1"):
            tangent_directions((0, 0, 1), bad)
        with pytest.raises(InvalidInputError, match="planes"):
            contact_modes(cube_floor(), planes=bad)


SCENES = {
    "one tilted contact": [((1, 0, 0), (1, 2, 2))],
    "edge on a table": [((0, 0, 0), (0, 0, 1)), ((1, 0, 0), (0, 0, 1))],
    "two faces": [((0, 0, 0), (0, 0, 1)), ((0, 1, 1), (0, 1, 0))],
}
#: (scene, K) checked in the suite; benchmarks/modes.py checks larger scenes.
K_CASES = [
    ("one tilted contact", 3),
    ("one tilted contact", 5),
    ("one tilted contact", 6),
    ("one tilted contact", 8),
    ("edge on a table", 3),
    ("edge on a table", 5),
    ("two faces", 3),
    ("two faces", 6),
]


@pytest.mark.parametrize(("scene", "k"), K_CASES)
def test_any_k_agrees_with_the_lp_refinement(scene, k):
    ms = contact_modes(SCENES[scene], planes=k)
    assert ms.k == k
    assert keys(ms) == set(lp_refinement_modes(ms.rows, ms.tangent_rows, k))
    exact_check(ms)


def test_more_planes_refine_the_modes():
    counts = [len(contact_modes(SCENES["edge on a table"], planes=k)) for k in range(1, 9)]
    assert counts == sorted(counts) and len(set(counts)) == len(counts)
    # every mode's rational directions are those of tangent_directions
    ms = contact_modes(SCENES["two faces"], planes=3)
    rows = [t[:3] for t in ms.tangent_rows]
    assert rows[:3] == tangent_directions((0, 0, 1), 3)
    assert all(isinstance(v, Fraction) for r in rows for v in r)


def test_plane_counts_are_bounded_and_normals_read_boundedly():
    import itertools

    from apo_sym.errors import InvalidContactError
    from apo_sym.modes import PLANES_LIMIT

    assert len(tangent_directions((0, 0, 1), PLANES_LIMIT)) == PLANES_LIMIT
    for bad in (PLANES_LIMIT + 1, 10**9):
        with pytest.raises(InvalidInputError, match="at most PLANES_LIMIT"):
            tangent_directions((0, 0, 1), bad)
        with pytest.raises(InvalidInputError, match="at most PLANES_LIMIT"):
            contact_modes(cube_floor(), planes=bad)  # was a run of minutes to hours
    with pytest.raises(InvalidContactError, match="more than 3"):
        tangent_directions(itertools.count(), 2)  # was endless
