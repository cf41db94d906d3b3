"""Symbolic screw theory for spatial contacts: the 6-D contact row.

A contact at ``p ∈ R³`` with normal ``n`` (from the environment into the object) is
the zero-pitch **line screw** ``S = [n ; p × n]``; a spatial motion is the **twist**
``T = [ω ; v]`` (angular velocity, then the velocity of the body point at the
origin).  The contact is kept or broken, never violated, iff the reciprocal product
``S ∘ T ≥ 0`` (paper eq. 5).  Read as a linear form in ``x = (v, ω)`` this is the
**spatial contact row** ``(n, p × n) · x ≥ 0``, derived here with sympy; the planar
row of :mod:`apo_sym.core.screw` is its reduction to ``p_z = n_z = 0``,
``ω_x = ω_y = 0``, ``v_z = 0``.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import sympy as sp

from apo_sym.core.screw import line_screw, reciprocal_product

__all__ = [
    "SPATIAL_TWIST_SYMBOLS",
    "planar_reduction",
    "spatial_row_expr",
    "spatial_row_function",
    "spatial_twist",
]

PX, PY, PZ, NX, NY, NZ = sp.symbols("p_x p_y p_z n_x n_y n_z", real=True)
VX, VY, VZ, WX, WY, WZ = sp.symbols("v_x v_y v_z omega_x omega_y omega_z", real=True)

#: The twist coordinates ``x = (v_x, v_y, v_z, ω_x, ω_y, ω_z)`` in row order.
SPATIAL_TWIST_SYMBOLS = (VX, VY, VZ, WX, WY, WZ)


def spatial_twist() -> sp.Matrix:
    """The twist ``[ω ; v]`` of a general spatial motion, as a screw (angular part first)."""
    return sp.Matrix([WX, WY, WZ, VX, VY, VZ])


def spatial_row_expr() -> sp.Matrix:
    """The spatial contact row read off the reciprocal product ``S ∘ T``.

    It is the list of coefficients of ``(v_x, v_y, v_z, ω_x, ω_y, ω_z)`` in the
    reciprocal product of the contact's line screw and a spatial twist.

    >>> spatial_row_expr().T
    Matrix([[n_x, n_y, n_z, -n_y*p_z + n_z*p_y, n_x*p_z - n_z*p_x, -n_x*p_y + n_y*p_x]])
    """
    s = line_screw(sp.Matrix([PX, PY, PZ]), sp.Matrix([NX, NY, NZ]))
    product = reciprocal_product(s, spatial_twist())
    row = sp.Matrix([product.coeff(var) for var in SPATIAL_TWIST_SYMBOLS])
    # The product is linear and homogeneous in the twist: nothing may be left over.
    assert sp.expand(product - row.dot(sp.Matrix(SPATIAL_TWIST_SYMBOLS))) == 0
    return row


def planar_reduction() -> sp.Matrix:
    """The spatial row restricted to planar contacts and planar twists.

    Returns the coefficients of ``(v_x, v_y, ω_z)`` of ``row · x`` when
    ``p_z = n_z = 0`` and ``v_z = ω_x = ω_y = 0``: the planar contact row.

    >>> from apo_sym.core.screw import contact_row_expr
    >>> planar_reduction() == contact_row_expr()
    True
    """
    from apo_sym.core import screw as planar

    row = spatial_row_expr().subs({PZ: 0, NZ: 0})
    form = sp.expand(row.dot(sp.Matrix(SPATIAL_TWIST_SYMBOLS)).subs({VZ: 0, WX: 0, WY: 0}))
    reduced = sp.Matrix([form.coeff(v) for v in (VX, VY, WZ)])
    # Rename the spatial symbols to the planar module's symbols.
    return reduced.subs({PX: planar.PX, PY: planar.PY, NX: planar.NX, NY: planar.NY})


@cache
def spatial_row_function() -> Callable:
    """Compile :func:`spatial_row_expr` into ``f(px, py, pz, nx, ny, nz) -> row``.

    The generated code is plain Python arithmetic, exact on
    :class:`~fractions.Fraction`.

    >>> from fractions import Fraction
    >>> spatial_row_function()(1, 0, 0, 0, 0, Fraction(1, 2))
    [0, 0, Fraction(1, 2), Fraction(0, 1), Fraction(-1, 2), 0]
    """
    return sp.lambdify((PX, PY, PZ, NX, NY, NZ), list(spatial_row_expr()), modules=[{}, "math"])
