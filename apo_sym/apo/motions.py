"""Motions between key frames (paper section 4.3): each transition as numbers, simulated.

Each transition becomes a numeric motion in the table's frame: a translation
(direction, distance, start and end poses) or a rotation (centre, sense, angle,
start and end poses).  A rotation's angle comes from the observations, rounded
to what the program executes; its centre is the observed pole (the exact
contact point when the turn keeps a contact), and one that the final contacts
do not allow -- decided exactly -- is replaced by the centre of the feasible
rotation-centre area (:meth:`apo_sym.core.freedom.CentreRegion.centre`).
Translations to touch follow the mean contact normal, the paper's "opposite to
the normal of contact", with the observed distance; other translations follow
the observed displacement, kept to the contacts.  Every motion is swept in the
simulator before it is accepted.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from apo_sym.apo.recognition import KeyFrame
from apo_sym.apo.units import length_text
from apo_sym.core.freedom import Sense, rotation_centre_region
from apo_sym.core.states import State
from apo_sym.errors import InvalidGeometryError, PlanningError
from apo_sym.geometry.poses import (
    Pose,
    rotate_about,
    rotation_between,
)
from apo_sym.geometry.scene import Part, Scene
from apo_sym.geometry.simulate import Rotation, Translation, sweep_penetration_depth
from apo_sym.robot.program import ANGLE_RESOLUTION, STEPPER_RESOLUTION

__all__ = [
    "CONFIRM_DEPTH_TOLERANCE",
    "DEFAULT_APPROACH_DISTANCE",
    "DETACH_DISTANCE",
    "PENETRATION_DEPTH_TOLERANCE",
]

#: Penetration depth (inch) an executed motion may reach
#: (:func:`~apo_sym.geometry.simulate.penetration_depth`): the program's 0.01 inch
#: steps put a part up to about 0.0071 inch off its planned pose.
PENETRATION_DEPTH_TOLERANCE = 0.01
#: A planned motion is confirmed when its simulated sweep cuts at most this deep (inch):
#: the sweep's sampling precision, not an allowance.
CONFIRM_DEPTH_TOLERANCE = 1e-4
#: How far (inch) a part is translated off its storage contacts at the parts table.
DETACH_DISTANCE = Fraction(1, 2)
#: Translation distance (inch) used when no observation gives one.
DEFAULT_APPROACH_DISTANCE = Fraction(1, 2)

# Positions closer than half a stepper step are one position to the robot; angles are
# executed to ANGLE_RESOLUTION degrees (this many decimals).
_HALF_STEP = float(STEPPER_RESOLUTION) / 2
_ANGLE_DECIMALS = -ANGLE_RESOLUTION.as_tuple().exponent


@dataclass(frozen=True)
class _Planned:
    """A motion with its start and end poses, in a table's frame."""

    motion: Translation | Rotation
    start: Pose
    end: Pose
    centre_source: str | None = None


def _xy(point: Sequence) -> tuple[float, float]:
    """The position of a pose, or a point, as floats."""
    return (float(point[0]), float(point[1]))


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _normals(frame: KeyFrame) -> list[np.ndarray]:
    """The unit contact normals of a key frame."""
    return [_unit(np.array([float(c.normal[0]), float(c.normal[1])])) for c in frame.contacts]


def _shift(pose: Pose, d: Sequence[float], distance: float) -> Pose:
    return Pose(float(pose.x) + distance * d[0], float(pose.y) + distance * d[1], pose.theta)


def _detach_direction(frame: KeyFrame) -> np.ndarray | None:
    """The mean unit contact normal, if it strictly detaches every contact (else None)."""
    normals = _normals(frame)
    total = np.sum(normals, axis=0)
    if np.linalg.norm(total) <= 1e-12:
        return None
    d = _unit(total)
    return d if min(float(n @ d) for n in normals) > 0 else None


def _detach_or_refuse(frame: KeyFrame, where: str) -> np.ndarray:
    """:func:`_detach_direction`, refusing when there is none."""
    d = _detach_direction(frame)
    if d is None:
        raise PlanningError(
            f"{where}: no translation along the contact normals detaches the part from state "
            f"{frame.state.value}"
        )
    return d


def _detach(frame: KeyFrame, d: np.ndarray) -> _Planned:
    """Translate off ``frame``'s contacts along ``d`` by :data:`DETACH_DISTANCE`."""
    distance = float(DETACH_DISTANCE)
    start = frame.localised
    return _Planned(
        Translation((distance * d[0], distance * d[1])), start, _shift(start, d, distance)
    )


def _translation(frame_from: KeyFrame | None, frame_to: KeyFrame) -> _Planned | None:
    """Translate to touch into ``frame_to`` (the paper's "opposite to the contact normal"),
    by the observed distance, or None when no translation detaches every contact."""
    end = frame_to.localised
    d = _detach_direction(frame_to)
    if d is None:
        return None
    distance = float(DEFAULT_APPROACH_DISTANCE)
    if frame_from is not None:
        observed = float((np.array(_xy(frame_from.localised)) - np.array(_xy(end))) @ d)
        distance = observed if observed > 0 else distance
    start = _shift(end, d, distance)
    return _Planned(Translation((-distance * d[0], -distance * d[1])), start, end)


def _approach(
    part: Part,
    environment: Sequence[Part],
    frame_from: KeyFrame | None,
    frame_to: KeyFrame,
    where: str,
) -> _Planned | None:
    """:func:`_translation` to touch, if there is one and the simulator confirms it."""
    planned = _translation(frame_from, frame_to)
    if planned is None:
        return None
    try:
        _confirm(part, planned, environment, where, "approach")
    except PlanningError:
        return None
    return planned


def _cone_projection(
    v: np.ndarray, keep_open: Sequence[np.ndarray], keep_closed: Sequence[np.ndarray]
) -> np.ndarray:
    """The vector nearest ``v`` with ``n · w ≥ 0`` for ``keep_open`` normals and
    ``n · w ≤ 0`` for ``keep_closed`` ones (a translation that cuts into no contact of
    the start, and ends in the contacts of the end)."""
    rows = [*keep_open, *(-n for n in keep_closed)]

    def feasible(w: np.ndarray) -> bool:
        return all(float(n @ w) >= -1e-12 for n in rows)

    if feasible(v):
        return v
    best = np.zeros(2)
    for n in rows:
        w = v - float(n @ v) * n
        if feasible(w) and np.linalg.norm(w - v) < np.linalg.norm(best - v):
            best = w
    return best


def _observed_translation(frame_from: KeyFrame, frame_to: KeyFrame) -> _Planned:
    """The observed displacement, at the angle of ``frame_to``, made consistent with the
    contacts: it cuts into none of ``frame_from``'s and ends in ``frame_to``'s (an
    entry into a snug slot is straight along its walls, whatever the noise)."""
    end = frame_to.localised
    if frame_to.state is State.S:
        # into free space: the angle is the one the contacts fixed, not the noise of S
        end = Pose(float(end.x), float(end.y), frame_from.localised.theta)
    observed = np.array(_xy(end)) - np.array(_xy(frame_from.localised))
    v = _cone_projection(observed, _normals(frame_from), _normals(frame_to))
    start = Pose(float(end.x) - float(v[0]), float(end.y) - float(v[1]), end.theta)
    return _Planned(Translation((float(v[0]), float(v[1]))), start, end)


def _reposition(start: Pose, to: Pose) -> _Planned:
    """Translate from ``start`` to the position of ``to``, keeping the angle of ``start``."""
    return _Planned(
        Translation((to.x - start.x, to.y - start.y)),
        start,
        Pose(float(to.x), float(to.y), start.theta),
    )


def _kept_contact_point(frame_from: KeyFrame, frame_to: KeyFrame, near: float):
    """An exact contact point present in both frames (a turn about a kept contact)."""
    for c in frame_to.contacts:
        for d in frame_from.contacts:
            if math.dist(_xy(c.point), _xy(d.point)) <= near:
                return c.point
    return None


def _rotation(frame_from: KeyFrame, frame_to: KeyFrame, where: str, near: float = 0.0) -> _Planned:
    """Rotate into ``frame_to``: angle from the observations (rounded to what the robot
    executes), centre observed if feasible.

    Feasibility is decided exactly: the final contacts are exact, and the centre tested
    is exact -- the kept contact point when the observed pole lies within ``near`` of
    one, else the observed pole as a rational.
    """
    end = frame_to.localised
    pole_xy, angle = rotation_between(frame_from.localised, end)
    angle = math.radians(round(math.degrees(angle), _ANGLE_DECIMALS))  # what is executed
    undo = Sense.CW if angle > 0 else Sense.CCW
    region = rotation_centre_region(frame_to.contacts, undo)
    if region.is_empty:
        raise PlanningError(
            f"{where}: the observations show a {'CCW' if angle > 0 else 'CW'} rotation into "
            f"state {frame_to.state.value}, but no such rotation is feasible there (the final "
            "contacts allow no rotation centre for it)"
        )
    kept = _kept_contact_point(frame_from, frame_to, near) if near > 0 else None
    if kept is not None and math.dist(_xy(kept), pole_xy) <= near:
        centre_exact = (Fraction(kept[0]), Fraction(kept[1]))
    else:
        centre_exact = (Fraction(pole_xy[0]), Fraction(pole_xy[1]))
    source = "observed"
    if not region.contains(centre_exact):
        centre_exact = tuple(Fraction(v) for v in region.centre())
        source = "feasible-area centre"
    centre = _xy(centre_exact)
    start = rotate_about(end, centre, -angle)
    return _Planned(Rotation.by_angle(centre, angle), start, end, source)


def _confirm(
    part: Part,
    planned: _Planned,
    environment: Sequence[Part],
    where: str,
    what: str,
    tolerance: float | None = None,
) -> None:
    """The simulator's verdict on a planned motion: its sweep must not cut into anything
    (deeper than ``tolerance``, by default :data:`CONFIRM_DEPTH_TOLERANCE`)."""
    tolerance = CONFIRM_DEPTH_TOLERANCE if tolerance is None else tolerance
    scene = Scene(part.placed(planned.start), tuple(environment))
    try:
        depth, hit = sweep_penetration_depth(scene, planned.motion)
    except InvalidGeometryError as exc:
        raise PlanningError(f"{where}: the {what} cannot be simulated: {exc}") from None
    if depth > tolerance:
        raise PlanningError(
            f"{where}: the {what} would cut {length_text(depth)} into {hit} in the simulator"
        )
