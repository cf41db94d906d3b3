"""The screw depth proof against brute force: never a proof where an exact sample of the
motion is deeper than the allowance, proofs for screws kept just inside it, and a dip
between the old sixteen sample poses refused."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from apo_sym.errors import InvalidInputError
from apo_sym.solids import (
    Screw,
    SpatialPose,
    box,
    convex_hull,
    penetration_depth,
    screw_depth_within,
    screw_motion_is_free,
)
from apo_sym.solids import screw_depth as screw_depth_module
from apo_sym.solids.sweep import _Motion

TABLE = box((-20, -20, -2), (20, 20, 0))
coord = st.integers(-3, 3)
point = st.tuples(coord, coord, coord)


def _hull(points, lift):
    pts = [(Fraction(x), Fraction(y), Fraction(z) + lift) for x, y, z in points]
    try:
        return convex_hull(pts)
    except Exception:  # degenerate (flat) point sets are not solids
        return None


def _dense_depths(moving, fixed, screw, n=24):
    """Exact depths at n + 1 exact poses of the motion (Cayley parameters, rounded ratio)."""
    motion = _Motion.of(screw)
    u_end = motion.screw.half_turn
    return [penetration_depth(moving.transformed(motion.pose_at(u_end * k / n)), fixed)
            for k in range(n + 1)]  # fmt: skip


def _lowered(p, top, depth):
    """*p* moved so that its lowest vertex is *depth* below the height *top*."""
    low = min(v[2] for v in p.vertices)
    return p.transformed(SpatialPose(translation=(0, 0, top - low - depth)))


@settings(max_examples=20)
@given(
    st.lists(point, min_size=4, max_size=6, unique=True),
    st.lists(point, min_size=4, max_size=6, unique=True),
    st.fractions(Fraction(0), Fraction(1, 25)),
    st.tuples(coord, coord, coord).filter(any),
    st.tuples(coord, coord, coord),
    st.fractions(Fraction(-1, 4), Fraction(1, 4)).filter(bool),
    st.fractions(Fraction(-1, 10), Fraction(1, 10)),
    st.sampled_from(["angle", "cayley"]),
)
def test_a_proof_is_never_given_where_a_sample_is_deeper(pa, pb, sink, d, c, u, adv, path):
    eps = Fraction(1, 50)
    p, q = _hull(pa, 0), _hull(pb, 0)
    if p is None or q is None:
        return
    p = _lowered(p, max(v[2] for v in q.vertices), sink)  # on Q's top, 0 to 2 ε into it
    screw = Screw(c, d, u, adv, path)
    proof = screw_depth_within(p, q, screw, eps)
    depths = _dense_depths(p, q, screw)
    if proof.proved:
        assert max(depths) <= eps
    assert proof.deepest <= eps or not proof.proved


@settings(max_examples=20)
@given(
    st.lists(point, min_size=4, max_size=6, unique=True),
    st.tuples(st.integers(-2, 2), st.integers(-2, 2)),
    st.fractions(Fraction(-2), Fraction(2)).filter(bool),
    st.sampled_from(["angle", "cayley"]),
)
def test_a_spin_kept_just_inside_the_allowance_is_proved(pa, centre, u, path):
    eps = Fraction(1, 50)
    p = _hull(pa, 0)
    if p is None:
        return
    sunk = _lowered(p, 0, eps * Fraction(19, 20))
    screw = Screw((*centre, 0), (0, 0, 1), u, 0, path)  # a spin on the table, 0.95 ε deep
    assert not screw_motion_is_free(sunk, TABLE, screw)
    proof = screw_depth_within(sunk, TABLE, screw, eps)
    assert proof.proved and proof.deepest == pytest.approx(float(eps) * 0.95)
    assert not screw_depth_within(sunk, TABLE, screw, eps * Fraction(9, 10)).proved


def _dipping_rod():
    """A rod swung by 160 degrees about a line 3.985 above the table, starting 85 degrees
    off the vertical: its end is 0.015 below the table only near 85/160 of the turn,
    half way between two of sixteen equal angle samples (0.004 at those)."""
    rod = box((-Fraction(1, 20), -Fraction(1, 20), -4), (Fraction(1, 20), Fraction(1, 20), 0))
    h = Fraction(3985, 1000)
    start = Screw.from_angle((0, 0, 0), (1, 0, 0), 0, math.radians(-85)).pose()
    placed = rod.transformed(SpatialPose(translation=(0, 0, h)).compose(start))
    return placed, Screw.from_angle((0, 0, h), (1, 0, 0), 0, math.radians(160))


def test_a_dip_between_the_old_sixteen_samples_is_refused():
    from apo_sym.apo3d.spatial_motions import screw_sample

    eps = Fraction(1, 100)
    rod, swing = _dipping_rod()
    at16 = [penetration_depth(rod.transformed(screw_sample(swing, k / 16)), TABLE)
            for k in range(17)]  # fmt: skip
    assert max(at16) <= eps  # sixteen samples would pass it
    middle = penetration_depth(rod.transformed(screw_sample(swing, 85 / 160)), TABLE)
    assert middle > eps  # but the end is 0.015 into the table between two of them
    proof = screw_depth_within(rod, TABLE, swing, eps)
    assert not proof.proved and proof.deepest > eps
    assert screw_depth_within(rod, TABLE, swing, Fraction(1, 50)).proved  # 2 ε: within


def test_without_axes_or_bisection_nothing_is_proved(monkeypatch):
    sunk = box((0, 0, Fraction(-1, 100)), (1, 1, 1))
    spin = Screw((Fraction(1, 2), Fraction(1, 2), 0), (0, 0, 1), Fraction(1, 2))
    monkeypatch.setattr(screw_depth_module, "DEPTH_PROOF_AXES", 0)
    monkeypatch.setattr(screw_depth_module, "MAX_DEPTH_PROOF_DEPTH", 1)
    proof = screw_depth_within(sunk, TABLE, spin, Fraction(1, 50))
    assert not proof.proved and proof.deepest <= 0.02 and proof.intervals > 1


def test_bad_input_is_one_clear_error():
    cube = box((0, 0, 0), (1, 1, 1))
    with pytest.raises(InvalidInputError, match="must be a Screw"):
        screw_depth_within(cube, TABLE, "turn", 0)
    with pytest.raises(InvalidInputError, match="non-negative"):
        screw_depth_within(cube, TABLE, Screw((0, 0, 0), (0, 0, 1), 1), -1)


def test_an_edge_pair_axis_proves_what_no_face_axis_does(monkeypatch):
    # a case found by a random search: two small hulls whose depth only a turning
    # edge-pair axis bounds on part of the screw
    p = convex_hull([(-1, 2, -1), (-1, -2, 3), (-3, 2, -2), (2, 2, -1), (0, -2, 2)])
    q = convex_hull([(-3, -3, 1), (1, 0, -3), (-2, 2, 1), (-1, 3, -1), (0, 2, 0)])
    p = p.transformed(SpatialPose(translation=(0, 0, Fraction(749, 250))))
    screw = Screw((-1, 3, -2), (-2, -2, 1), Fraction(-1, 8), 0, "cayley")
    eps = Fraction(1, 50)
    assert screw_depth_within(p, q, screw, eps).proved
    assert max(_dense_depths(p, q, screw, 64)) <= eps
    monkeypatch.setattr(screw_depth_module._Pair, "edge_axes_hold", lambda self, a, b: False)
    assert not screw_depth_within(p, q, screw, eps).proved
