"""Spatial contact rows: the reciprocal product, derived symbolically."""

from __future__ import annotations

import sympy as sp
from hypothesis import given

from apo_sym.spatial.screw import spatial_row_expr, spatial_row_function

from ..support.spatial_strategies import (
    cross,
    vec3,
)


def test_planar_row_is_the_reduction_of_the_spatial_row():
    from apo_sym.core.screw import contact_row_expr
    from apo_sym.spatial.screw import planar_reduction

    assert planar_reduction() == contact_row_expr()


def test_spatial_row_is_direction_and_moment():
    p = sp.Matrix(sp.symbols("p_x p_y p_z", real=True))
    n = sp.Matrix(sp.symbols("n_x n_y n_z", real=True))
    expected = sp.Matrix.vstack(n, p.cross(n))
    assert sp.simplify(spatial_row_expr() - expected) == sp.zeros(6, 1)


@given(vec3, vec3)
def test_compiled_row_is_exact(p, n):
    row = spatial_row_function()(*p, *n)
    assert tuple(row) == (*n, *cross(p, n))
