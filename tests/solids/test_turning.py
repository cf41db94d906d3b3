"""Turning planes: edge-edge contacts left by turning, proved, and checked at dense poses."""

from __future__ import annotations

from fractions import Fraction

from hypothesis import given, settings
from hypothesis import strategies as st

from apo_sym.solids import sweep
from apo_sym.solids.penetration import penetrates
from apo_sym.solids.polyhedra import ConvexPolyhedron, convex_hull
from apo_sym.solids.sweep import Screw, screw_motion_is_free
from apo_sym.solids.turning import turning_plane_separates

#: A ridge along x (z ≤ −|y|) and, on it, a ridge crossing it (z ≥ |x cos φ + y sin φ|).
LOWER = convex_hull([(-4, 0, 0), (4, 0, 0), (-4, -1, -1), (-4, 1, -1), (4, -1, -1), (4, 1, -1)])


def _upper(e: tuple[int, int]) -> ConvexPolyhedron:
    """A ridge along (e, 0) touching LOWER's ridge at the origin (edge-edge)."""
    a, b = e
    side = (-b, a)
    pts = [(k * a, k * b, 0) for k in (-3, 3)]
    pts += [(k * a + s * side[0], k * b + s * side[1], 2) for k in (-3, 3) for s in (-1, 1)]
    return convex_hull(pts)


def _dense_penetrates(moving, fixed, screw: Screw, count: int = 40) -> bool:
    """Exact poses at count + 1 Cayley parameters of the screw's Cayley path."""
    for k in range(count + 1):
        part = Screw(screw.axis_point, screw.axis_direction, screw.half_turn * Fraction(k, count),
                     screw.advance * Fraction(k, count))  # fmt: skip
        if penetrates(moving.transformed(part.pose()), fixed):
            return True
    return False


def test_an_edge_contact_opened_by_turning_needs_the_turning_plane(monkeypatch):
    """The crossing ridge turned about the line x = 2, z = 0 along y: the contact opens at
    first order, but the ridge's far end (x > 2) swings below z = 0, the only plane
    separating the pieces at the start, and the lower ridge's far end rises through the
    body's own plane; the plane turning with the ridge certifies it."""
    upper = _upper((1, 1))
    screw = Screw((2, 0, 0), (0, 1, 0), Fraction(1, 12), Fraction(0), "cayley")
    assert not _dense_penetrates(upper, LOWER, screw)
    assert screw_motion_is_free(upper, LOWER, screw)
    monkeypatch.setattr(sweep, "turning_plane_separates", lambda *args: False)
    assert not screw_motion_is_free(upper, LOWER, screw)  # fixed planes alone do not close


def test_turning_into_the_ridge_is_refused():
    upper = _upper((1, 1))
    screw = Screw((2, 0, 0), (0, 1, 0), Fraction(-1, 12), Fraction(0), "cayley")
    assert _dense_penetrates(upper, LOWER, screw)
    assert not screw_motion_is_free(upper, LOWER, screw)
    q = Fraction(1, 12)
    assert not turning_plane_separates((2, 0, 0), (0, 1, 0), 0, upper, LOWER, (-q, 0),
                                       ((0,), (0,)))  # fmt: skip
    assert turning_plane_separates((2, 0, 0), (0, 1, 0), 0, upper, LOWER, (0, q),
                                   ((0,), (0,)))  # fmt: skip


def test_pitch_cancelling_the_turn_at_first_order():
    """A tip on a table, the screw's advance cancelling its rotation's normal velocity at
    the tip (g'(0) = 0): the Cayley path has the screw's second derivative, so the tip
    rolls off (proved) or digs in (refused) as the second order says."""
    table = convex_hull([(x, y, z) for x in (-5, 5) for y in (-5, 5) for z in (-1, 0)])
    tip = ConvexPolyhedron([(0, 0, 0), (1, 0, 2), (-1, 1, 2), (-1, -1, 2)])
    for cy, u, free in ((1, Fraction(1, 20), True), (1, Fraction(-1, 20), False),
                        (-1, Fraction(-1, 20), True), (-1, Fraction(1, 20), False)):  # fmt: skip
        screw = Screw((0, cy, 0), (1, 0, 1), u, 2 * cy * u, "cayley")
        assert screw_motion_is_free(tip, table, screw) is free
        assert _dense_penetrates(tip, table, screw) is not free


directions = st.tuples(st.integers(-3, 3), st.integers(-3, 3)).filter(lambda e: e[1] and any(e))


@settings(max_examples=8)  # each example is up to ~1 s of exact arithmetic
@given(directions, st.tuples(st.integers(-2, 2), st.integers(-2, 2), st.integers(-1, 2)),
       st.tuples(st.integers(-2, 2), st.integers(-2, 2), st.integers(-2, 2)).filter(any),
       st.integers(-4, 4).filter(bool), st.integers(-2, 2))  # fmt: skip
def test_a_proved_turn_penetrates_at_no_dense_pose(e, point, axis, k, pitch):
    upper = _upper(e)
    screw = Screw(point, axis, Fraction(k, 40), Fraction(pitch * k, 40), "cayley")
    if screw_motion_is_free(upper, LOWER, screw):
        assert not _dense_penetrates(upper, LOWER, screw)
