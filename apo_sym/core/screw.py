"""Symbolic screw theory for planar contacts (paper section 3.1, eqs. 3–8).

Everything the classifier uses about kinematics is *derived* here with sympy and
then compiled, so the numeric rows cannot drift from the theory:

* a vertex-on-line contact at ``p`` with normal ``n`` is the zero-pitch **line
  screw** ``S = [n ; p × n]`` (direction, then moment about the origin);
* a planar motion is the **twist** ``T = [ω ẑ ; v]`` (angular velocity, then the
  velocity of the body point at the origin);
* the contact is kept or broken, never violated, iff the **reciprocal product**
  ``S ∘ T = s1 t4 + s2 t5 + s3 t6 + s4 t1 + s5 t2 + s6 t3 ≥ 0`` (eq. 5); ``= 0``
  is sliding (eq. 3) and ``> 0`` detaching (eq. 4);
* in the plane this is one linear inequality in ``x = (vx, vy, ω)``: the
  **contact row** ``(nx, ny, px·ny − py·nx) · x ≥ 0`` (our form of eq. 6).

Sign convention (settled by finite motions, see ``tests/test_screw.py``): the
paper writes the moment as ``s6 = py·nx − px·ny`` and maps a CCW rotation about
``r`` to ``(−ry, rx, +1)`` (eq. 7).  Either sign flip alone would be a harmless
change of coordinates, but combined with eq. 1 for translations they make the
paper's test the *negation* of the physical one: a CCW rotation the paper calls
feasible drives the contact vertex into the environment.  apo_sym uses the
Plücker moment ``p × n`` and the physical twist of a CCW rotation about ``r``,
``(ry, −rx, +1)``.  The paper's CCW and CW rotation-centre regions are therefore
this project's CW and CCW regions; the 18 states are unaffected.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import sympy as sp

__all__ = [
    "contact_row_expr",
    "contact_row_function",
    "line_screw",
    "paper_contact_row_expr",
    "paper_rotation_twist_expr",
    "planar_twist",
    "point_velocity",
    "reciprocal_product",
    "rotation_centre_expr",
    "rotation_twist_expr",
]

PX, PY, NX, NY = sp.symbols("p_x p_y n_x n_y", real=True)
VX, VY, W = sp.symbols("v_x v_y omega", real=True)
RX, RY = sp.symbols("r_x r_y", real=True)


def line_screw(point: sp.Matrix, direction: sp.Matrix) -> sp.Matrix:
    """Zero-pitch screw ``[s0 ; P × s0]`` of the line through *point* along *direction*.

    Both arguments are 3-vectors (sympy Matrices).  This is the screw of a contact
    line: its direction is the contact normal.
    """
    s0 = sp.Matrix(direction)
    return sp.Matrix.vstack(s0, sp.Matrix(point).cross(s0))


def planar_twist(vx: sp.Expr = VX, vy: sp.Expr = VY, omega: sp.Expr = W) -> sp.Matrix:
    """Twist ``[0, 0, ω, vx, vy, 0]`` of a planar motion (paper: ``T = [0,0,t3,t4,t5,0]``)."""
    return sp.Matrix([0, 0, omega, vx, vy, 0])


def reciprocal_product(s: sp.Matrix, t: sp.Matrix) -> sp.Expr:
    """Reciprocal product of two screws, ``s1 t4 + s2 t5 + s3 t6 + s4 t1 + s5 t2 + s6 t3``."""
    return sp.expand(s[:3, 0].dot(t[3:, 0]) + s[3:, 0].dot(t[:3, 0]))


def contact_row_expr() -> sp.Matrix:
    """The contact row ``(a, b, c)`` derived from ``S ∘ T``, as sympy expressions.

    It is read off as the coefficients of ``vx, vy, ω`` in the reciprocal product
    of the contact's line screw and a planar twist.

    >>> contact_row_expr().T
    Matrix([[n_x, n_y, -n_x*p_y + n_y*p_x]])
    """
    s = line_screw(sp.Matrix([PX, PY, 0]), sp.Matrix([NX, NY, 0]))
    product = reciprocal_product(s, planar_twist())
    row = sp.Matrix([product.coeff(var) for var in (VX, VY, W)])
    # The product is linear and homogeneous in the twist: nothing may be left over.
    assert sp.expand(product - row.dot(sp.Matrix([VX, VY, W]))) == 0
    return row


def point_velocity(
    q: sp.Matrix, vx: sp.Expr = VX, vy: sp.Expr = VY, omega: sp.Expr = W
) -> sp.Matrix:
    """Velocity ``v + ω ẑ × q`` of the body point at *q* (a 2-vector) under ``(vx, vy, ω)``."""
    return sp.Matrix([vx - omega * q[1], vy + omega * q[0]])


def rotation_twist_expr(ccw: bool = True) -> sp.Matrix:
    """Twist of a unit-rate rotation about ``r = (r_x, r_y)``, derived from ``v(r) = 0``.

    >>> rotation_twist_expr(True).T, rotation_twist_expr(False).T
    (Matrix([[r_y, -r_x, 1]]), Matrix([[-r_y, r_x, -1]]))
    """
    omega = 1 if ccw else -1
    solution = sp.solve(point_velocity(sp.Matrix([RX, RY]), VX, VY, omega), [VX, VY], dict=True)
    (sol,) = solution
    return sp.Matrix([sol[VX], sol[VY], omega])


def rotation_centre_expr() -> sp.Matrix:
    """Centre ``(r_x, r_y)`` of the twist ``(v_x, v_y, ω)`` with ``ω ≠ 0``: where ``v(r) = 0``.

    >>> rotation_centre_expr().T
    Matrix([[-v_y/omega, v_x/omega]])
    """
    (sol,) = sp.solve(point_velocity(sp.Matrix([RX, RY])), [RX, RY], dict=True)
    return sp.Matrix([sol[RX], sol[RY]])


def paper_contact_row_expr() -> sp.Matrix:
    """The paper's eq. 6 row ``(nx, ny, py·nx − px·ny)``, kept for the conventions check."""
    return sp.Matrix([NX, NY, PY * NX - PX * NY])


def paper_rotation_twist_expr(ccw: bool = True) -> sp.Matrix:
    """The paper's eqs. 7–8: CCW about ``r`` is ``(−ry, rx, +1)``, CW is ``(ry, −rx, −1)``."""
    return sp.Matrix([-RY, RX, 1]) if ccw else sp.Matrix([RY, -RX, -1])


@cache
def contact_row_function(module: str = "exact") -> Callable:
    """Compile :func:`contact_row_expr` into ``f(px, py, nx, ny) -> (a, b, c)``.

    ``module="exact"`` generates plain Python arithmetic (exact on ``Fraction``);
    ``module="numpy"`` generates numpy code that broadcasts over arrays.
    """
    row = list(contact_row_expr())
    if module == "exact":
        return sp.lambdify((PX, PY, NX, NY), row, modules=[{}, "math"])
    if module == "numpy":
        return sp.lambdify((PX, PY, NX, NY), row, modules="numpy")
    raise ValueError(f"module must be 'exact' or 'numpy', got {module!r}")
