"""Fine localisation in space: the smallest pose correction that makes contacts exact.

An observed pose is rough; each hypothesised contact is a set of equations in the
pose of the moving part (a :class:`ContactEquation` per contact plane):

* against a fixed **face** (plane ``m · x = d``): every touching vertex of the part
  lies on that plane (a face–face contact is then flush);
* against the part's own **face**: every touching vertex of the fixed body lies on
  the moved face's plane;
* **edge–edge**: the two edge lines meet (their signed distance is 0);
* anything else (vertex against vertex or edge): the part's touching vertices lie on
  the fixed body's support plane of the detected normal.

:func:`localise_spatial` solves them by Gauss–Newton in six parameters — a
translation and a rotation about the part's vertex centroid, the rotation scaled by
the part's radius so that both are displacements of vertices — each step the
minimum-norm least-squares solution of the linearised equations (directions the
contacts leave free are not moved).  The result is made exact by
:func:`rational_spatial_pose`: the translation and the unit quaternion's components
become the nearest rationals with denominators at most :data:`SPATIAL_POSE_DENOMINATOR`
(so a pose within about ``1e-12`` of the scene's own simple numbers snaps to them),
and :meth:`~apo_sym.solids.SpatialPose.from_quaternion` makes the rotation exact.

Examples
--------
A unit cube seen 0.003 high and tilted a little over the plane ``z = 0``:

>>> from fractions import Fraction as F
>>> from apo_sym.solids import box, SpatialPose
>>> cube = box((F(-1, 2), F(-1, 2), 0), (F(1, 2), F(1, 2), 1))
>>> bottom = [v for v in cube.vertices if v[2] == 0]
>>> eq = ContactEquation("fixed-face", (0, 0, 1), 0, tuple(bottom))
>>> seen = SpatialPose.from_axis_angle_float((1, 0, 0), 0.001, translation=(2, 1, 0.003))
>>> pose = rational_spatial_pose(localise_spatial(seen, [eq], cube))
>>> pose.translation[2], pose.rotation == SpatialPose.identity().rotation
(Fraction(0, 1), True)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from apo_sym.errors import ApoSymError, PlanningError
from apo_sym.solids import ConvexPolyhedron, SpatialPose

__all__ = [
    "SPATIAL_LOCALISATION_FLOOR",
    "SPATIAL_LOCALISATION_ITERATIONS",
    "SPATIAL_POSE_DENOMINATOR",
    "ContactEquation",
    "FloatPose",
    "localise_spatial",
    "rational_spatial_pose",
]

#: Iteration stops once every equation holds to this (inch), about rounding level.
SPATIAL_LOCALISATION_FLOOR = 1e-13
#: Gauss–Newton steps allowed (tangential contacts converge linearly; this is ample).
SPATIAL_LOCALISATION_ITERATIONS = 100
#: Localised translations and quaternion components become the nearest rationals with at
#: most this denominator (unit: dimensionless, a denominator): an error below
#: ``1 / (2 · SPATIAL_POSE_DENOMINATOR)`` each, and a value within about 1e-12 of a
#: simple rational (the scene's own numbers) snaps to it.
SPATIAL_POSE_DENOMINATOR = 10**6


@dataclass(frozen=True)
class ContactEquation:
    """The equations of one contact plane (module text).

    ``kind`` is ``"fixed-face"`` (``normal · x = offset`` is the fixed face's plane,
    world frame; ``vertices`` are the part's, body frame), ``"moving-face"``
    (``normal · x = offset`` is the part's face plane, body frame; ``vertices`` are
    the fixed body's, world frame) or ``"edge-edge"`` (``vertices`` is
    ``(a0, a1, b0, b1)``: the part's edge, body frame, then the fixed edge, world).
    """

    kind: str
    normal: tuple[float, float, float]
    offset: float
    vertices: tuple


#: A pose in floats: a 3×3 rotation matrix and a translation.
FloatPose = tuple[np.ndarray, np.ndarray]


def _floats(pose: SpatialPose) -> FloatPose:
    return (
        np.array([[float(v) for v in row] for row in pose.rotation]),
        np.array([float(v) for v in pose.translation]),
    )


def _residuals(pose: FloatPose, eqs: Sequence[ContactEquation]) -> np.ndarray:
    r, t = pose
    out: list[float] = []
    for e in eqs:
        n = np.asarray(e.normal, dtype=float)
        n = n / np.linalg.norm(n)
        scale = float(np.linalg.norm(e.normal))
        if e.kind == "fixed-face":
            out += [
                float(n @ (r @ np.asarray(v, float) + t)) - e.offset / scale for v in e.vertices
            ]
        elif e.kind == "moving-face":
            out += [
                float(n @ (r.T @ (np.asarray(w, float) - t))) - e.offset / scale for w in e.vertices
            ]
        else:
            a0, a1, b0, b1 = (np.asarray(v, float) for v in e.vertices)
            a0, a1 = r @ a0 + t, r @ a1 + t
            c = np.cross(a1 - a0, b1 - b0)
            norm = np.linalg.norm(c)
            out.append(float((a0 - b0) @ c / norm) if norm else 0.0)
    return np.array(out)


def _rotation(w: np.ndarray) -> np.ndarray:
    angle = float(np.linalg.norm(w))
    if angle == 0:
        return np.eye(3)
    k = w / angle
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx


def _moved(pose: FloatPose, step: np.ndarray, centre: np.ndarray, radius: float) -> FloatPose:
    """``x ↦ Q (x − c) + c + v`` after *pose*, with ``step = (v, radius · ω)``."""
    q = _rotation(step[3:] / radius)
    r, t = pose
    return q @ r, q @ (t - centre) + centre + step[:3]


def localise_spatial(
    observed: SpatialPose, equations: Sequence[ContactEquation], piece: ConvexPolyhedron
) -> FloatPose:
    """The float pose nearest *observed* that satisfies *equations* (module text).

    *piece* gives the part's scale (its vertex centroid and radius, body frame); for a
    part of several pieces pass the hull of all their vertices.

    Raises
    ------
    PlanningError
        The equations cannot all be met (the residual stalls above the floor).
    """
    pose = _floats(observed)
    pts = np.array([[float(c) for c in v] for v in piece.vertices])
    centre_body = pts.mean(axis=0)
    radius = max(float(np.max(np.linalg.norm(pts - centre_body, axis=1))), 1e-12)
    best = math.inf
    for _ in range(SPATIAL_LOCALISATION_ITERATIONS):
        res = _residuals(pose, equations)
        worst = float(np.max(np.abs(res))) if len(res) else 0.0
        if worst <= SPATIAL_LOCALISATION_FLOOR:
            return pose
        best = min(best, worst)
        centre = pose[0] @ centre_body + pose[1]
        jac = np.empty((len(res), 6))
        h = 1e-7 * max(radius, 1.0)
        for k in range(6):
            d = np.zeros(6)
            d[k] = h
            jac[:, k] = (_residuals(_moved(pose, d, centre, radius), equations) - res) / h
        step = np.linalg.lstsq(jac, -res, rcond=1e-10)[0]
        pose = _moved(pose, step, centre, radius)
    res = _residuals(pose, equations)
    if float(np.max(np.abs(res))) > 1e3 * SPATIAL_LOCALISATION_FLOOR * max(radius, 1.0):
        raise PlanningError("the contacts cannot all be made exact by one pose")
    return pose


def _quaternion(r: np.ndarray) -> tuple[float, float, float, float]:
    from apo_sym.solids.poses import _quaternion_of

    w, x, y, z = _quaternion_of(r.tolist())
    k = max(range(4), key=lambda i: abs((w, x, y, z)[i]))
    sign = 1.0 if (w, x, y, z)[k] > 0 else -1.0
    return (sign * w, sign * x, sign * y, sign * z)


def _snapped_matrix(r: np.ndarray) -> SpatialPose | None:
    """The rotation whose entries are the nearest simple rationals, if it is one."""
    m = [[Fraction(float(v)).limit_denominator(SPATIAL_POSE_DENOMINATOR) for v in row] for row in r]
    try:
        return SpatialPose(m)  # type: ignore[arg-type]
    except ApoSymError:  # not exactly orthogonal: not a simple rotation
        return None


def rational_spatial_pose(pose: FloatPose) -> SpatialPose:
    """An exact pose within about ``1 / SPATIAL_POSE_DENOMINATOR`` of a float one.

    The rotation is the matrix of nearest simple rationals where that is exactly a
    rotation (quarter turns, Pythagorean ones), else that of the quaternion scaled so its
    largest component is 1 and rounded (a rotation depends only on the quaternion's
    ratios, so a quarter turn ``(√½, 0, 0, √½)`` becomes ``(1, 0, 0, 1)`` exactly).
    """
    r, t = pose
    shift = [Fraction(float(c)).limit_denominator(SPATIAL_POSE_DENOMINATOR) for c in t]
    rotation = _snapped_matrix(r)
    if rotation is not None:
        return SpatialPose(rotation.rotation, (shift[0], shift[1], shift[2]))
    q = _quaternion(r)
    big = max(q, key=abs)
    ratios = [Fraction(c / big).limit_denominator(SPATIAL_POSE_DENOMINATOR) for c in q]
    w, x, y, z = ratios
    return SpatialPose.from_quaternion(w, x, y, z, translation=shift)
