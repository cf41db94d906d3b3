"""Motion decisions under observation noise: does the part turn, has it moved at all?

Between two key frames the planner decides the kind of motion from the observed
poses: a *turn* when the change of angle exceeds what two bounded observation
errors explain (twice the declared angle bound, the paper's "prefer
translation"), and *no motion* when neither the position nor the angle changed
by more than that (twice the declared bounds, and never less than what the
robot executes).  A change the declared noise explains is noise: no turn, and no
slide made of it.

A real error above the declared noise can still cross a threshold.  The
principle is the near readings' one (:data:`~apo_sym.apo.recognition.NEAR_STATE_FACTOR`):
a decision whose observed change an observation error up to that many times the
declared noise would explain -- above the threshold, within that factor of it --
is planned as observed and reported as a :class:`NearDecision` (a warning in the
text, ``near_motions`` in the JSON); ``apo-sym plan --strict`` refuses it.

Examples
--------
>>> from apo_sym.geometry.poses import Pose
>>> import math
>>> turn_decision(Pose(0, 0, 0), Pose(1, 0, math.radians(0.1)), None)
(False, None)
>>> turns, near = turn_decision(Pose(0, 0, 0), Pose(1, 0, math.radians(0.3)), None)
>>> turns, near.planned, near.alternative
(True, 'rotation', 'translation')
>>> turn_decision(Pose(0, 0, 0), Pose(1, 0, math.radians(5)), None)
(True, None)
>>> move_decision(Pose(0, 0, 0), Pose(0.004, 0.003, 0), None)
(False, None)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from apo_sym.apo.motions import _ANGLE_DECIMALS, _HALF_STEP
from apo_sym.apo.recognition import NEAR_STATE_FACTOR, noise_bounds
from apo_sym.apo.scene_schema import LENGTH_UNITS
from apo_sym.apo.scenefile import ObservationNoise
from apo_sym.geometry.poses import ROTATION_ANGLE_TOLERANCE, Pose, normalise_angle

__all__ = ["NearDecision", "move_decision", "turn_decision"]


@dataclass(frozen=True)
class NearDecision:
    """A motion decision between two key frames that a larger observation error could flip.

    Attributes
    ----------
    planned, alternative
        The motion planned (``"rotation"``, or ``"motion"``) and the one an observation
        error up to :data:`~apo_sym.apo.recognition.NEAR_STATE_FACTOR` times the declared
        noise would give instead (``"translation"``, or ``"no motion"``).
    quantity
        What was compared: ``"angle"`` (degrees) or ``"displacement"`` (inch).
    observed
        The observed change of that quantity.
    threshold
        The change the declared noise explains (the decision's threshold).
    frames
        The indices of the two key frames in the observation (set by the planner).
    """

    planned: str
    alternative: str
    quantity: str
    observed: float
    threshold: float
    frames: tuple[int, int] = (0, 0)

    @property
    def limit(self) -> float:
        """The change an observation error up to the factor times the declared noise
        explains: a decision below it is flagged."""
        return NEAR_STATE_FACTOR * self.threshold

    def describe(self, unit: str = "inch") -> str:
        """One line, lengths in the scene's ``unit``.

        >>> near = NearDecision("motion", "no motion", "displacement", 0.0254, 0.01)
        >>> print(near.describe("mm"))  # doctest: +NORMALIZE_WHITESPACE
        planned as a motion (displacement 0.645 mm), but an observation error up to 3 times
        the declared observation_noise explains a displacement up to 0.762 mm (no motion)
        """
        if self.quantity == "angle":
            values = [f"{v:.3g} deg" for v in (self.observed, self.limit)]
            name = "change of angle"
        else:
            per = float(LENGTH_UNITS[unit])
            values, name = (
                [f"{v / per:.3g} {unit}" for v in (self.observed, self.limit)],
                "displacement",
            )
        return (
            f"planned as a {self.planned} ({name} {values[0]}), but an observation error up to "
            f"{NEAR_STATE_FACTOR} times the declared observation_noise explains a {name} up "
            f"to {values[1]} ({self.alternative})"
        )


def _angle_threshold(noise: ObservationNoise | None) -> float:
    """The change of angle (radians) two bounded observation errors explain."""
    return max(2 * noise_bounds(noise)[1], ROTATION_ANGLE_TOLERANCE)


def turn_decision(
    a: Pose, b: Pose, noise: ObservationNoise | None
) -> tuple[bool, NearDecision | None]:
    """Is the change of angle from ``a`` to ``b`` a rotation rather than noise, and is that
    decision near (a turn only a larger error than the declared one explains)?"""
    threshold = _angle_threshold(noise)
    change = abs(normalise_angle(b.theta - a.theta))
    turns = change > threshold
    if not turns or change > NEAR_STATE_FACTOR * threshold:
        return turns, None
    near = NearDecision(
        "rotation", "translation", "angle", math.degrees(change), math.degrees(threshold)
    )
    return True, near


def _position_threshold(noise: ObservationNoise | None) -> float:
    """The displacement (inch) two bounded observation errors explain, and never less than
    what the robot executes."""
    return max(2 * noise_bounds(noise)[0], _HALF_STEP)


def move_decision(
    a: Pose, b: Pose, noise: ObservationNoise | None
) -> tuple[bool, NearDecision | None]:
    """Has the part moved from ``a`` to ``b`` by more than the observation noise (and more than
    the robot executes), and is that decision near?"""
    position = _position_threshold(noise)
    angle = max(_angle_threshold(noise), math.radians(10**-_ANGLE_DECIMALS))
    distance = math.dist((float(a.x), float(a.y)), (float(b.x), float(b.y)))
    change = abs(normalise_angle(b.theta - a.theta))
    moved = distance > position or change > angle
    if not moved or distance > NEAR_STATE_FACTOR * position or change > NEAR_STATE_FACTOR * angle:
        return moved, None
    if distance > position:
        return True, NearDecision("motion", "no motion", "displacement", distance, position)
    near = NearDecision("motion", "no motion", "angle", math.degrees(change), math.degrees(angle))
    return True, near
