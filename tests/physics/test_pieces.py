"""Convex pieces: every part becomes convex prisms whose union is the part."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st
from shapely.geometry import Polygon

from apo_sym.errors import InvalidGeometryError
from apo_sym.physics.pieces import CONVEXITY_TOLERANCE, convex_pieces, prism_vertices

L_SHAPE = [(-1.5, -0.375), (1.5, -0.375), (1.5, 0.375), (-0.5, 0.375), (-0.5, 2.125), (-1.5, 2.125)]
COMB = [(0, 0), (5, 0), (5, 2), (4, 2), (4, 1), (3, 1), (3, 2), (2, 2), (2, 1), (1, 1), (1, 2),
        (0, 2)]  # fmt: skip


def covers_exactly(polygon, pieces) -> bool:
    shape = Polygon(polygon)
    union = Polygon(pieces[0])
    for p in pieces[1:]:
        union = union.union(Polygon(p))
    return union.symmetric_difference(shape).area <= 1e-9 * shape.area


def is_convex(piece) -> bool:
    p = Polygon(piece)
    return p.convex_hull.area - p.area <= CONVEXITY_TOLERANCE * p.area


@pytest.mark.parametrize(("polygon", "most"), [(L_SHAPE, 2), (COMB, 6)])
def test_non_convex_parts_are_few_convex_pieces_that_tile_them(polygon, most):
    pieces = convex_pieces(polygon)
    assert 2 <= len(pieces) <= most
    assert all(is_convex(p) for p in pieces)
    assert covers_exactly(polygon, pieces)
    assert sum(Polygon(p).area for p in pieces) == pytest.approx(Polygon(polygon).area)
    assert all(Polygon(p).exterior.is_ccw for p in pieces)


def test_a_convex_part_is_one_piece_counter_clockwise():
    clockwise = [(0, 0), (0, 1), (2, 1), (2, 0)]
    (piece,) = convex_pieces(clockwise)
    assert Polygon(piece).exterior.is_ccw and set(piece) == {(0, 0), (0, 1), (2, 1), (2, 0)}


@given(st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=3, max_size=9))
def test_any_simple_polygon_is_tiled(points):
    shape = Polygon(points)
    if not shape.is_valid or shape.area < 0.5 or len(set(points)) != len(points):
        return
    pieces = convex_pieces(points)
    assert all(is_convex(p) for p in pieces)
    assert covers_exactly(points, pieces)


def test_self_intersecting_polygons_are_refused():
    with pytest.raises(InvalidGeometryError, match="not simple"):
        convex_pieces([(0, 0), (1, 1), (1, 0), (0, 1)])


def test_prisms_stand_between_their_heights():
    v = prism_vertices([(0, 0), (1, 0), (0, 1)], 0.0, 2.0)
    assert len(v) == 18 and {v[i] for i in range(2, 18, 3)} == {0.0, 2.0}
