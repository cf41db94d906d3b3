"""The dataclasses of a validated spatial scene file (lengths in inches, poses exact).

Examples
--------
>>> from apo_sym.solids import SpatialPose
>>> p = SpatialObservedPose(SpatialPose(translation=(1, 2, 3)))
>>> p.position, p.rpy_degrees()
((1.0, 2.0, 3.0), (0.0, 0.0, 0.0))
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from decimal import Decimal
from fractions import Fraction

from apo_sym.apo.scene_spec import ObservationNoise
from apo_sym.errors import SceneFileError
from apo_sym.robot.program import program_step
from apo_sym.solids import Solid, SpatialPose

__all__ = [
    "SpatialObservation",
    "SpatialObservedPose",
    "SpatialPartSpec",
    "SpatialRobotSpec",
    "SpatialSceneSpec",
    "SpatialTableSpec",
]


@dataclass(frozen=True)
class SpatialObservedPose:
    """An exact pose from a file: ``pose`` maps the body frame to the table frame.

    ``exact`` is False where the file's rotation had to be rounded (roll–pitch–yaw
    angles other than multiples of 90 degrees, see :mod:`apo_sym.solids.poses`);
    ``rule`` names the placement rules that moved it (``rest_on table.top``...).
    """

    pose: SpatialPose
    exact: bool = True
    rule: str | None = None

    @property
    def position(self) -> tuple[float, float, float]:
        """The body frame's origin in the table frame, as floats (inch)."""
        x, y, z = (float(v) for v in self.pose.translation)
        return (x, y, z)

    def rpy_degrees(self) -> tuple[float, float, float]:
        """Roll, pitch, yaw (degrees; extrinsic x, then y, then z) of the rotation."""
        r = [[float(v) for v in row] for row in self.pose.rotation]
        pitch = math.asin(max(-1.0, min(1.0, -r[2][0])))
        if abs(r[2][0]) < 1 - 1e-12:
            roll, yaw = math.atan2(r[2][1], r[2][2]), math.atan2(r[1][0], r[0][0])
        else:  # gimbal lock: the yaw is taken as 0
            roll, yaw = math.atan2(-r[1][2], r[1][1]), 0.0
        return tuple(math.degrees(a) + 0.0 for a in (roll, pitch, yaw))  # type: ignore[return-value]


@dataclass(frozen=True)
class SpatialTableSpec:
    """A table: its frame's origin in the robot frame, its own solid (named ``table``)
    and its fixtures (solids in the table frame)."""

    name: str
    origin: tuple[Fraction, Fraction, Fraction]
    solid: Solid
    fixtures: tuple[Solid, ...]

    def bodies(self) -> dict[str, Solid]:
        """The fixed bodies by name: ``table`` and the fixtures."""
        return {"table": self.solid, **{f.name: f for f in self.fixtures}}


@dataclass(frozen=True)
class SpatialPartSpec:
    """A part: its solid in its own frame and its storage pose on the parts table."""

    name: str
    solid: Solid
    storage: SpatialObservedPose

    def placed(self, pose: SpatialObservedPose) -> Solid:
        """The part's solid at *pose* (table frame)."""
        return self.solid.transformed(pose.pose)


@dataclass(frozen=True)
class SpatialObservation:
    """The observed key frames of one part at the work table, in order."""

    part: str
    frames: tuple[SpatialObservedPose, ...]

    @property
    def final(self) -> SpatialObservedPose:
        """The last key frame: the observed final pose."""
        return self.frames[-1]


@dataclass(frozen=True)
class SpatialRobotSpec:
    """The robot of a spatial scene (the file's ``robot`` section; inches).

    ``resolution`` is the step program positions are rounded to (default 0.01 inch,
    the planar robot's); ``max_penetration`` the deepest penetration the execution check
    accepts (default 0.01 inch); ``safe_height`` the height (robot frame) the part's
    frame is carried at in a global move, None for the planner's own (the highest body
    plus the part's reach plus :data:`~apo_sym.apo3d.SAFE_CLEARANCE`);
    ``detach_distance`` how far a part is taken off its storage contacts before it is
    lifted, None for :data:`~apo_sym.apo3d.DETACH_DISTANCE`.

    >>> SpatialRobotSpec().step
    Decimal('0.01')
    """

    resolution: Fraction = Fraction(1, 100)
    max_penetration: Fraction = Fraction(1, 100)
    safe_height: Fraction | None = None
    detach_distance: Fraction | None = None

    @property
    def step(self) -> Decimal:
        """The program's position step (inch): :attr:`resolution` as an exact decimal."""
        return program_step(self.resolution)


@dataclass(frozen=True)
class SpatialSceneSpec:
    """A validated spatial scene file; lengths in inches whatever the file's ``units``
    (``units`` is ``(length, angle)`` as written)."""

    parts_table: SpatialTableSpec
    work_table: SpatialTableSpec
    parts: tuple[SpatialPartSpec, ...]
    observations: tuple[SpatialObservation, ...]
    source: str = "<data>"
    units: tuple[str, str] = ("inch", "deg")
    observation_noise: ObservationNoise = field(default_factory=ObservationNoise)
    robot: SpatialRobotSpec = field(default_factory=SpatialRobotSpec)

    def part(self, name: str) -> SpatialPartSpec:
        """The part called *name* (:class:`~apo_sym.errors.SceneFileError` if none)."""
        for p in self.parts:
            if p.name == name:
                return p
        known = ", ".join(p.name for p in self.parts)
        raise SceneFileError(f"{self.source}: unknown part {name!r} (known parts: {known})")
