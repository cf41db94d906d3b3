"""Fine localisation: the smallest pose correction that makes observed contacts exact.

Observed poses are rough (paper section 4.1): a vertex detected "on" an edge
is a little off it.  Each detected contact is an equation -- the signed
distance from a vertex to the line of an edge is zero -- in the pose
``(x, y, theta)`` of the manipulated part.  :func:`localise` solves them by
least squares: every Gauss-Newton step is the minimum-norm solution of the
linearised equations, the norm being the root-sum-square displacement of the
part's vertices (so the result does not depend on where the part frame's origin
is).  Directions the contacts leave free (sliding along a resting edge) are not
moved at all.

The localised pose is then made exact by :func:`rational_pose` (an exact
:class:`~apo_sym.geometry.poses.Pose`): position and
the half-angle tangent ``tan(theta/2)`` are replaced by the nearest rationals
with denominators at most :data:`POSE_DENOMINATOR`, which gives an exact
rational rotation matrix, so that contact points and normals are exact and
:func:`apo_sym.classify` can decide the state exactly.

Examples
--------
A unit square observed slightly tilted, resting on the line ``y = 0``:

>>> floor = ((0, 0), (10, 0))
>>> c = [PointOnLine(True, (0, 0), floor), PointOnLine(True, (1, 0), floor)]
>>> pose = localise(Pose(2.0, 0.01, 0.003), c, [(0, 0), (1, 0), (1, 1), (0, 1)])
>>> round(pose.y, 12), round(pose.theta, 12)   # resting flat; x slides a little
(0.0, 0.0)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from apo_sym.apo.units import length_text
from apo_sym.errors import PlanningError
from apo_sym.geometry.poses import Pose
from apo_sym.linalg import cos_sin_from_half_tan

__all__ = [
    "LOCALISATION_FLOOR",
    "LOCALISATION_MAX_ITERATIONS",
    "LOCALISATION_STALL_STEPS",
    "LOCALISATION_TOLERANCE",
    "POSE_DENOMINATOR",
    "PointOnLine",
    "contact_residuals",
    "correction_cost",
    "localise",
    "rational_pose",
]

#: A localisation is accepted when every contact equation holds to this (inch): geometry
#: written to 6 decimals (a triangle's √3 as 1.732051) is off by up to about 1e-6.
LOCALISATION_TOLERANCE = 2e-6
#: Iteration stops early once every equation holds to this (inch), about rounding level.
LOCALISATION_FLOOR = 1e-14
#: ... or when this many steps in a row did not improve the worst equation.
LOCALISATION_STALL_STEPS = 5
#: Gauss-Newton steps allowed.  Tangential contacts (a rotation that opens every
#: contact only to second order, as in state E) converge linearly, halving the
#: angle per step until rounding noise (angles near 1e-8 rad), so this is ample.
LOCALISATION_MAX_ITERATIONS = 200
#: Localised coordinates and ``tan(theta/2)`` become the nearest rationals with at
#: most this denominator: an error below 1/(2 * POSE_DENOMINATOR) per number, and a
#: value within about 1e-9 of a simple rational (the scene's own numbers) snaps to it
#: (unit: dimensionless, a denominator).
POSE_DENOMINATOR = 10**6


@dataclass(frozen=True)
class PointOnLine:
    """One contact equation: a vertex lies on the line of an edge.

    ``part_vertex`` True: ``vertex`` is a part vertex (part frame) and ``edge``
    an environment edge (world frame).  False: ``vertex`` is an environment
    vertex (world) and ``edge`` a part edge (part frame).
    """

    part_vertex: bool
    vertex: tuple[float, float]
    edge: tuple[tuple[float, float], tuple[float, float]]


def _rot(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


_PERP = np.array([[0.0, -1.0], [1.0, 0.0]])  # z x (.)


def _residual_and_gradient(pose: np.ndarray, c: PointOnLine) -> tuple[float, np.ndarray]:
    """Signed distance vertex-to-line (world) and its gradient in (x, y, theta)."""
    r = _rot(pose[2])
    t = pose[:2]
    v = np.asarray(c.vertex, dtype=float)
    a, b = (np.asarray(p, dtype=float) for p in c.edge)
    d = b - a
    n = np.array([d[1], -d[0]]) / np.linalg.norm(d)
    if c.part_vertex:
        rv = r @ v
        dist = float(n @ (rv + t - a))
        return dist, np.array([n[0], n[1], n @ (_PERP @ rv)])
    rn, ra = r @ n, r @ a
    dist = float(rn @ (v - ra - t))
    # d/dtheta of (R n).(v - R a - t) = (z x R n).(v - t) - (z x R n).(R a) + (R n).(z x R a)
    dtheta = (_PERP @ rn) @ (v - t)
    return dist, np.array([-rn[0], -rn[1], dtheta])


def contact_residuals(pose: Pose, constraints: Sequence[PointOnLine]) -> np.ndarray:
    """The signed vertex-to-line distances of ``constraints`` at ``pose``."""
    p = np.array([float(pose.x), float(pose.y), float(pose.theta)])
    return np.array([_residual_and_gradient(p, c)[0] for c in constraints])


def _metric_factor(pose: np.ndarray, vertices: Sequence[Sequence[float]]) -> np.ndarray:
    """Upper-triangular ``L`` with ``L^T L`` = the vertex-displacement metric at ``pose``."""
    rv = np.asarray(vertices, dtype=float) @ _rot(pose[2]).T
    m = np.zeros((3, 3))
    for w in rv:
        j = np.column_stack([np.eye(2), _PERP @ w])
        m += j.T @ j
    return np.linalg.cholesky(m).T


def correction_cost(observed: Pose, localised: Pose, noise: tuple[float, float]) -> float:
    """How many noise bounds the correction spans: ``‖(dx/p, dy/p, dθ/a)‖`` for the
    noise bounds ``noise = (p, a)`` (inch, radians).

    >>> round(correction_cost(Pose(0.0, 0.0, 0.0), Pose(0.003, 0.004, 0.0), (0.005, 0.01)), 9)
    1.0
    """
    p, a = noise
    dx, dy = float(localised.x) - float(observed.x), float(localised.y) - float(observed.y)
    dt = math.remainder(float(localised.theta) - float(observed.theta), 2 * math.pi)
    return math.sqrt((dx / p) ** 2 + (dy / p) ** 2 + (dt / a) ** 2)


def localise(
    pose: Pose,
    constraints: Sequence[PointOnLine],
    vertices: Sequence[Sequence[float]],
    *,
    max_correction: float | None = None,
    noise: tuple[float, float] | None = None,
) -> Pose:
    """The (float) pose nearest ``pose`` at which every contact equation holds.

    Parameters
    ----------
    pose
        The observed pose.
    constraints
        The detected contacts as :class:`PointOnLine` equations.
    vertices
        The part's vertices (part frame), defining the correction's metric.
    max_correction
        If given, the largest vertex displacement (inch) accepted.
    noise
        If given, the bounds ``(position inch, angle radians)`` of the observation
        error: the correction is then the smallest in :func:`correction_cost` (the
        most likely one) instead of the smallest vertex displacement.

    Raises
    ------
    PlanningError
        The equations cannot all hold near the observed pose (no convergence,
        or a correction larger than ``max_correction``).
    """
    p0 = np.array([float(pose.x), float(pose.y), float(pose.theta)])
    if not constraints:
        return pose.as_float()
    p, best, best_error, stalled = p0.copy(), p0.copy(), math.inf, 0
    if noise is not None:
        factor = np.diag([1 / noise[0], 1 / noise[0], 1 / noise[1]])
    else:
        factor = _metric_factor(p0, vertices)
    inv = np.linalg.inv(factor)
    for _ in range(LOCALISATION_MAX_ITERATIONS):
        rows = [_residual_and_gradient(p, c) for c in constraints]
        g = np.array([r[0] for r in rows])
        error = float(np.max(np.abs(g)))
        if error < best_error:
            best, best_error, stalled = p.copy(), error, 0
        else:
            stalled += 1
        if error <= LOCALISATION_FLOOR or stalled >= LOCALISATION_STALL_STEPS:
            break
        jac = np.array([r[1] for r in rows])
        u, *_ = np.linalg.lstsq(jac @ inv, -g, rcond=None)
        p = p + inv @ u
    if best_error > LOCALISATION_TOLERANCE:
        raise PlanningError(
            f"the observed pose {tuple(round(float(v), 6) for v in p0)} cannot be corrected to "
            f"make its {len(constraints)} detected contacts exact (a contact is still "
            f"{length_text(best_error)} off): the contacts contradict each other"
        )
    p = best
    moved = np.asarray(vertices, dtype=float)
    before = moved @ _rot(p0[2]).T + p0[:2]
    after = moved @ _rot(p[2]).T + p[:2]
    shift = float(np.max(np.linalg.norm(after - before, axis=1)))
    if max_correction is not None and shift > max_correction:
        raise PlanningError(
            f"making the detected contacts exact would move the part by {length_text(shift)}, "
            f"more than the {length_text(max_correction)} a localisation may correct"
        )
    return Pose(float(p[0]), float(p[1]), float(p[2]) or 0.0)


def rational_pose(pose: Pose) -> Pose:
    """The exact pose nearest ``pose`` with denominators at most :data:`POSE_DENOMINATOR`.

    The rotation is rational through the half-angle tangent ``t``:
    ``cos = (1 - t²)/(1 + t²)``, ``sin = 2t/(1 + t²)``
    (:func:`apo_sym.linalg.cos_sin_from_half_tan`).

    Examples
    --------
    >>> rp = rational_pose(Pose(1.5000000000001, -0.25, 1e-12))
    >>> rp.x, rp.y, rp.cos, rp.sin
    (Fraction(3, 2), Fraction(-1, 4), Fraction(1, 1), Fraction(0, 1))
    """
    x, y, theta = (float(v) for v in pose)
    half = math.remainder(theta, 2 * math.pi) / 2
    if abs(abs(half) - math.pi / 2) < 1 / POSE_DENOMINATOR:
        cos, sin = Fraction(-1), Fraction(0)  # a half turn: tan(theta/2) is infinite
    else:
        t = Fraction(math.tan(half)).limit_denominator(POSE_DENOMINATOR)
        cos, sin = cos_sin_from_half_tan(t)

    def snap(v: float) -> Fraction:
        return Fraction(v).limit_denominator(POSE_DENOMINATOR)

    return Pose(snap(x), snap(y), 0, cos, sin)
