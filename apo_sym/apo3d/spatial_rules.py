"""Poses of a spatial scene file: rotations at the edge, and the placement rules.

A pose is ``x, y, z`` and a rotation: ``rpy`` (roll, pitch, yaw in the file's angle
unit: about the fixed x, then y, then z axis, so ``R = Rz(yaw) Ry(pitch) Rx(roll)``)
or a ``quaternion`` ``[w, x, y, z]``.  A quaternion of exact (decimal) numbers is an
exact rotation (:meth:`~apo_sym.solids.SpatialPose.from_quaternion` normalises it
exactly); roll–pitch–yaw angles that are multiples of 90 degrees are exact, and any
other becomes exact at the edge (:meth:`~apo_sym.solids.SpatialPose.from_float`, within
the distance stated at :data:`~apo_sym.solids.POSE_DENOMINATOR`).

The rules move the body, exactly, after it is posed:

* ``rest_on: body.face`` moves it along the face's outward normal ``n`` until the
  lowest of its vertices along ``n`` is on the face's plane (then it must touch the
  body: a body beside the face, not over it, is refused);
* ``touch: body.face`` then slides it in the resting plane, along the touched face's
  outward normal ``m`` less its component along ``n``, until it is on ``m``'s side of
  that face's plane and touching it;
* ``offset`` moves it last.

Face names: ``top``, ``bottom``, ``left``, ``right``, ``front``, ``back`` name the
outermost face whose outward normal is ``+z, −z, −x, +x, −y, +y`` (within
:data:`FACE_AXIS_TOLERANCE` for a body at an inexact rotation), ``f<i>`` face ``i``
of the body's pieces counted piece after piece.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from apo_sym.apo.scene_reading import _Reader
from apo_sym.apo3d.spatial_spec import SpatialObservedPose
from apo_sym.errors import ApoSymError
from apo_sym.linalg import dot
from apo_sym.solids import Solid, SpatialPose, detect_contacts

__all__ = ["FACE_AXIS_TOLERANCE", "FACE_NAMES", "face_plane"]

#: A face of a body at an inexact rotation is named ``top`` (...) when the cosine of its
#: normal's angle to the axis is within this of 1 (unit: dimensionless).
FACE_AXIS_TOLERANCE = 1e-9
#: The axis names of faces: outward normal directions.
FACE_NAMES = {
    "top": (0, 0, 1),
    "bottom": (0, 0, -1),
    "left": (-1, 0, 0),
    "right": (1, 0, 0),
    "front": (0, -1, 0),
    "back": (0, 1, 0),
}

Plane = tuple[tuple[int, int, int], Fraction]


def face_plane(solid: Solid, face: str) -> Plane | None:
    """The plane ``n · x = d`` (outward integer normal) of the named face, or None.

    >>> from apo_sym.solids import Solid, box
    >>> face_plane(Solid("b", (box((0, 0, 0), (2, 2, 1)),)), "top")
    ((0, 0, 1), Fraction(1, 1))
    """
    faces = [f for p in solid.pieces for f in p.faces]
    if face.startswith("f") and face[1:].isdigit():
        i = int(face[1:])
        return (faces[i].normal, faces[i].offset) if i < len(faces) else None
    axis = FACE_NAMES.get(face)
    if axis is None:
        return None
    best: tuple[float, Plane] | None = None
    for f in faces:
        length = math.sqrt(dot(f.normal, f.normal))
        if dot(f.normal, axis) / length < 1 - FACE_AXIS_TOLERANCE:
            continue
        level = float(f.offset) / length
        if best is None or level > best[0]:
            best = (level, (f.normal, f.offset))
    return None if best is None else best[1]


@dataclass
class _Context:
    """Where a pose is placed: the bodies it may refer to, the moving solid, the table."""

    where: str
    bodies: dict[str, Solid]
    solid: Solid
    hint: str


def _quarter(angle: Fraction, unit: str) -> int | None:
    """The number of quarter turns of an angle, if it is a whole number of them."""
    if unit == "rad":
        return 0 if angle == 0 else None
    q = angle / 90
    return int(q) % 4 if q.denominator == 1 else None


def _axis_matrix(axis: int, quarter: int) -> list[list[int]]:
    c, s = ((1, 0), (0, 1), (-1, 0), (0, -1))[quarter]
    m = [[int(i == j) for j in range(3)] for i in range(3)]
    i, j = [k for k in range(3) if k != axis]
    sign = -1 if axis == 1 else 1  # about y the sine sits on the other side
    m[i][i], m[j][j], m[i][j], m[j][i] = c, c, -s * sign, s * sign
    return m


def _rpy_matrix(angles: list[float]) -> list[list[float]]:
    mats = []
    for axis, a in enumerate(angles):
        c, s = math.cos(a), math.sin(a)
        m = [[float(i == j) for j in range(3)] for i in range(3)]
        i, j = [k for k in range(3) if k != axis]
        sign = -1 if axis == 1 else 1
        m[i][i], m[j][j], m[i][j], m[j][i] = c, c, -s * sign, s * sign
        mats.append(m)
    out = mats[0]
    for m in mats[1:]:  # R = Rz Ry Rx
        out = [[sum(m[i][k] * out[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    return out


def _rotation(
    reader: _Reader, value: Mapping[str, Any], field: str, t: tuple[Fraction, ...]
) -> tuple[SpatialPose, bool]:
    """The pose of ``x, y, z`` (already *t*) and the rotation, and whether it is exact."""
    if "quaternion" in value:
        q = [
            reader.number(v, f"{field}.quaternion[{i}]") for i, v in enumerate(value["quaternion"])
        ]
        if not any(q):
            raise reader.fail(f"{field}.quaternion", "the quaternion (0, 0, 0, 0) has no rotation")
        return SpatialPose.from_quaternion(q[0], q[1], q[2], q[3], translation=t), True
    angles = [
        reader.number(v, f"{field}.rpy[{i}]") for i, v in enumerate(value.get("rpy", [0] * 3))
    ]
    quarters = [_quarter(a, reader.angle_unit) for a in angles]
    if all(q is not None for q in quarters):
        rot = [[int(i == j) for j in range(3)] for i in range(3)]
        for axis, turns in enumerate(quarters):
            m = _axis_matrix(axis, turns or 0)
            rot = [[sum(m[i][k] * rot[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
        return SpatialPose(rot, t), True  # type: ignore[arg-type]
    rad = [float(a) if reader.angle_unit == "rad" else math.radians(a) for a in angles]
    return SpatialPose.from_float(_rpy_matrix(rad), t), False


def _lowest(solid: Solid, pose: SpatialPose, normal: tuple[int, int, int]) -> Fraction:
    return min(dot(normal, pose.apply(v)) for p in solid.pieces for v in p.vertices)


def _moved(pose: SpatialPose, shift: Any) -> SpatialPose:
    return SpatialPose(
        pose.rotation, tuple(a + b for a, b in zip(pose.translation, shift, strict=True))
    )


def _resolve(reader: _Reader, ref: str, ctx: _Context, field: str) -> tuple[str, Plane]:
    body, _, face = ref.partition(".")
    face = face or "top"
    if body not in ctx.bodies:
        known = ", ".join(ctx.bodies) or "none"
        raise reader.fail(
            field, f"unknown body {body!r} at the {ctx.where} (known: {known}; {ctx.hint})"
        )
    plane = face_plane(ctx.bodies[body], face)
    if plane is None:
        raise reader.fail(
            field, f"{body} has no face {face!r} (top, bottom, left, right, front, back or f<i>)"
        )
    return body, plane


def _touches(reader: _Reader, ctx: _Context, pose: SpatialPose, body: str, field: str) -> None:
    if not detect_contacts(ctx.solid.transformed(pose), ctx.bodies[body]):
        raise reader.fail(
            field,
            f"after snapping, the part does not touch {body} (it is beside "
            "the face, not against it)",
        )


def place(
    reader: _Reader, value: Mapping[str, Any], field: str, ctx: _Context
) -> SpatialObservedPose:
    """The exact pose a schema-valid pose entry says, rules applied (module text)."""
    t = tuple(reader.length(value.get(k, 0), f"{field}.{k}") for k in ("x", "y", "z"))
    try:
        pose, exact = _rotation(reader, value, field, t)
    except ApoSymError as exc:
        raise reader.fail(field, str(exc)) from None
    rules = []
    if "rest_on" in value:
        body, (n, d) = _resolve(reader, value["rest_on"], ctx, f"{field}.rest_on")
        k = (d - _lowest(ctx.solid, pose, n)) / dot(n, n)
        pose = _moved(pose, [k * c for c in n])
        _touches(reader, ctx, pose, body, f"{field}.rest_on")
        rules.append(f"rest_on {value['rest_on']}")
        if "touch" in value:
            pose = _slide(reader, value["touch"], ctx, pose, n, f"{field}.touch")
            rules.append(f"touch {value['touch']}")
    if "offset" in value:
        pose = _moved(
            pose, [reader.length(v, f"{field}.offset[{i}]") for i, v in enumerate(value["offset"])]
        )
    return SpatialObservedPose(pose, exact, ", ".join(rules) or None)


def _slide(
    reader: _Reader, ref: str, ctx: _Context, pose: SpatialPose, n: tuple[int, int, int], field: str
) -> SpatialPose:
    body, (m, e) = _resolve(reader, ref, ctx, field)
    along = Fraction(dot(m, n), dot(n, n))
    u = [m[i] - along * n[i] for i in range(3)]
    rate = dot(m, u)
    if rate == 0:
        raise reader.fail(
            field, "the touched face is parallel to the resting face: no slide reaches it"
        )
    k = (e - _lowest(ctx.solid, pose, m)) / rate
    pose = _moved(pose, [k * c for c in u])
    _touches(reader, ctx, pose, body, field)
    return pose
