"""The physical model's parameters and the tolerances of its verdicts.

Parameters (:class:`PhysicsParameters`) say what is simulated: sizes, materials,
the solver's time step and stiffness, the controllers' speeds, forces and gains.
Lengths are in the scene's unit (inch), angles in degrees, forces in newtons, times
in seconds; the model itself is built in SI units (metres), so that MuJoCo's
default solver settings and gravity mean what they usually do.

Tolerances (the constants below) decide the verdicts.  They are those of the
kinematic check (:mod:`apo_sym.apo.execution`) where the question is the same.

Examples
--------
>>> p = PhysicsParameters()
>>> p.friction, p.guard_force, p.control_period     # friction: the scene's
(None, 2.0, 0.002)
>>> PhysicsParameters(friction=-1)
Traceback (most recent call last):
    ...
apo_sym.errors.InvalidInputError: physics parameter friction must be a finite number >= 0, got -1
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from apo_sym.apo.execution import EXECUTION_POSE_TOLERANCE
from apo_sym.apo.motions import PENETRATION_DEPTH_TOLERANCE
from apo_sym.apo.scene_schema import MM_PER_INCH
from apo_sym.errors import InvalidInputError

__all__ = [
    "CONTACT_PRESENCE_TOLERANCE",
    "INCH",
    "KNOCK_TOLERANCE",
    "MAX_CONTROL_PERIOD",
    "MAX_STEPS_PER_SECOND",
    "PENETRATION_TOLERANCE",
    "POSE_TOLERANCE",
    "RESIST_TOLERANCE",
    "REST_HEIGHT_TOLERANCE",
    "PhysicsParameters",
]

#: Most solver steps per simulated second (``1 / timestep``): a program of some ten
#: seconds simulated is then 10\ :sup:`6` steps; more would run for hours.
MAX_STEPS_PER_SECOND = 100_000
#: Longest control period, ``timestep * control_steps`` (seconds): the controllers
#: update at least 20 times a second (500 by default).
MAX_CONTROL_PERIOD = 0.05

#: One inch in metres: the scene's unit in the model's.
INCH = float(MM_PER_INCH) / 1000

#: Deepest penetration (inch) of two bodies in MuJoCo's contact list during a run.
#: Contacts are soft: a pressed contact sinks by about 1e-4 inch per newton, so this
#: is reached only near the force limit; the kinematic check allows as much.
PENETRATION_TOLERANCE = PENETRATION_DEPTH_TOLERANCE
#: Two bodies closer than this (inch) are in contact (MuJoCo's geom margin: the contact
#: is in its list from this distance on, its force acts only when they touch).
CONTACT_PRESENCE_TOLERANCE = 0.005
#: Largest vertex displacement (inch) of a part from its planned or observed pose at
#: the end of a step, as in the kinematic check; a run from a perturbed start adds
#: what the declared observation noise can move a vertex
#: (:func:`~apo_sym.physics.uncertainty.noise_allowance`).
POSE_TOLERANCE = EXECUTION_POSE_TOLERANCE
#: Largest vertex displacement (inch) of a part nobody holds while another is moved:
#: beyond it the part was knocked out of place.
KNOCK_TOLERANCE = 0.01
#: A part nobody holds rests on its table when its underside is at most this high
#: (inch); higher, it was dropped onto something.
REST_HEIGHT_TOLERANCE = 0.01
#: A contact resists a motion when the motion drives its point into it faster than
#: this fraction of the point's speed (unit: cosine of the angle to the contact plane).
RESIST_TOLERANCE = 0.05


@dataclass(frozen=True)
class PhysicsParameters:
    """What the physics run simulates (all fields have the documented defaults).

    Attributes
    ----------
    thickness
        Height (inch) of every part and fixture: the planar polygons are extruded to
        prisms this tall, standing on the table.  Workspace obstacles rise to the
        safe height plus this.
    clearance
        How much smaller (inch, on every side) a part is modelled than drawn.  A fit
        the plan takes as exact (a snug peg exactly as wide as its slot) then has
        twice this of play, as a real sliding fit has: edges that coincide exactly
        have no contact normal a collision detector can compute.
    density
        Density of the parts (kg/m³; aluminium).
    friction
        Coulomb friction coefficient of every part, fixture and obstacle, overriding
        the scene's; None (the default) takes the scene's
        (:mod:`~apo_sym.physics.friction`: a scene's ``friction``, a body's own, or
        :data:`~apo_sym.apo.scene_spec.DEFAULT_FRICTION`, 0.3).
    table_friction
        Coulomb friction coefficient between a resting part and its table, overriding
        the scene's; None (the default) takes the scene's (its ``friction``, or
        :data:`~apo_sym.apo.scene_spec.DEFAULT_TABLE_FRICTION`, 0.25).
    timestep
        The solver's time step (s).
    control_steps
        Solver steps per control period: every controller reads its sensors and
        commands the gripper once per period.
    contact_timeconst, weld_timeconst
        Time constants (s) of MuJoCo's soft contacts and of the grasp's weld (its
        ``solref``, critically damped): stiff, two solver steps.
    transfer_speed
        Tool speed (inch/s) of position-controlled moves at the safe height.
    lift_speed
        Tool speed (inch/s) of descents and lifts.
    move_speed
        Speed (inch/s) of position-controlled in-plane moves of a held part.
    slide_speed
        Speed (inch/s) of compliant moves and of insertions (guarded moves expecting
        no contact against them); a rotation turns so that the part's farthest
        vertex moves this fast.
    contact_speed
        Speed (inch/s) at which a guarded move, or a compliant one that ends on a
        contact, meets the contact it expects.
    slow_distance
        Such a move slows to ``contact_speed`` this far (inch) before its planned end.
    acceleration
        Acceleration (inch/s²) of the smooth speed profile of position moves.
    guard_force
        A guarded move stops when the reaction against the motion exceeds this (N):
        a force for a translation; for a rotation the torque about its centre divided
        by the lever arm of the expected contact.
    contact_force
        The force (N) a compliant move keeps on the contacts it maintains.
    force_band
        ``(low, high)`` (N): a compliant move fails when the maintained contact force
        leaves this band while it runs.
    force_limit
        A contact force on the held part above this (N) is a jam: the arm would stop
        or damage the part.
    grip_force
        The most (N) the fingers hold: a larger load on the grasp (the weld's force)
        makes the part slip out of them (dropped).
    overshoot
        How far (inch) a guarded move may run past its planned end looking for the
        contact it expects (for a rotation: the arc of the farthest vertex).
    admittance
        Compliant wrist: the tool's speed (inch/s) per newton of contact force in the
        directions a compliant or guarded move does not command.
    rotational_admittance
        Compliant wrist: the tool's turning rate (degrees/s) per newton-inch of torque
        about the tool point, in guarded translations.
    sensor_timeconst
        Time constant (s) of the wrist force sensor's low-pass filter: the controllers
        and the force band see the contact force so smoothed.
    wrist_travel, wrist_turn
        How far (inch) the compliant wrist may move the tool off its path, and how far
        (degrees) it may turn it.
    settle_time
        Time (s) simulated after a release before the next command.
    """

    thickness: float = 0.5
    clearance: float = 0.0005
    density: float = 2700.0
    friction: float | None = None
    table_friction: float | None = None
    timestep: float = 0.0005
    control_steps: int = 4
    contact_timeconst: float = 0.001
    weld_timeconst: float = 0.001
    transfer_speed: float = 40.0
    lift_speed: float = 20.0
    move_speed: float = 4.0
    slide_speed: float = 1.0
    contact_speed: float = 0.25
    slow_distance: float = 0.05
    acceleration: float = 400.0
    guard_force: float = 2.0
    contact_force: float = 1.0
    force_band: tuple[float, float] = (0.1, 8.0)
    force_limit: float = 25.0
    grip_force: float = 40.0
    overshoot: float = 0.1
    admittance: float = 0.005
    rotational_admittance: float = 1.0
    sensor_timeconst: float = 0.01
    wrist_travel: float = 0.05
    wrist_turn: float = 1.0
    settle_time: float = 0.05

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if value is None and f.name in ("friction", "table_friction"):
                continue  # the scene's
            values = value if isinstance(value, tuple) else (value,)
            for v in values:
                zero_ok = f.name in (
                    "friction",
                    "table_friction",
                    "admittance",
                    "clearance",
                    "rotational_admittance",
                    "settle_time",
                    "wrist_travel",
                    "wrist_turn",
                )
                if (
                    isinstance(v, bool)
                    or not isinstance(v, (int, float))
                    or not math.isfinite(v)
                    or v < 0
                    or (v == 0 and not zero_ok)
                ):
                    bound = ">= 0" if zero_ok else "> 0"
                    raise InvalidInputError(
                        f"physics parameter {f.name} must be a finite number {bound}, got {v!r}"
                    )
        if self.control_steps != int(self.control_steps):
            raise InvalidInputError(f"control_steps must be an integer, got {self.control_steps}")
        if self.timestep * MAX_STEPS_PER_SECOND < 1:  # a run's steps stay bounded
            raise InvalidInputError(
                f"timestep must be at least 1 / MAX_STEPS_PER_SECOND = "
                f"{1 / MAX_STEPS_PER_SECOND:g} s, got {self.timestep!r}"
            )
        stiffest = min(self.contact_timeconst, self.weld_timeconst)
        if 2 * self.timestep > stiffest:  # MuJoCo would silently raise the time constants (refsafe)
            raise InvalidInputError(
                f"timestep {self.timestep:g} s must be at most half of contact_timeconst and "
                f"weld_timeconst ({stiffest:g} s): MuJoCo raises a time constant below two "
                "steps (refsafe)"
            )
        if self.control_period > MAX_CONTROL_PERIOD:
            raise InvalidInputError(
                f"timestep * control_steps (the control period) must be at most "
                f"MAX_CONTROL_PERIOD = {MAX_CONTROL_PERIOD:g} s, got {self.control_period:g}"
            )
        low, high = self.force_band
        if not low < self.contact_force < high:
            raise InvalidInputError(
                f"contact_force {self.contact_force} N must lie inside force_band {self.force_band}"
            )

    @property
    def control_period(self) -> float:
        """Seconds between two controller updates."""
        return self.timestep * self.control_steps

    def as_dict(self) -> dict[str, float | list[float] | None]:
        """The parameters as plain JSON data (None: the scene's friction)."""
        return {
            k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(self).items()
        }
