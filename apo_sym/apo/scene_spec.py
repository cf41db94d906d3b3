"""The scene-file spec: the validated, exact description of one observed assembly.

:class:`SceneSpec` is what reading a scene file gives (lengths in inches whatever
the file's units): the robot, the two tables with their fixtures and named
frames, the workspace obstacles, the parts with their grasps and storage poses,
and, in assembly order, the observed key frames of each part.  Poses are
:class:`ObservedPose`: exact rationals where the file or a placement rule made
them so, floats (never a ``Fraction`` that only looks exact) elsewhere.

Examples
--------
>>> pose = ObservedPose(Fraction(1), Fraction(2), Fraction(90))
>>> pose.rotation, pose.apply((Fraction(1), Fraction(0)))
((Fraction(0, 1), Fraction(1, 1)), (Fraction(1, 1), Fraction(3, 1)))
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from decimal import Decimal
from fractions import Fraction

from apo_sym.errors import SceneFileError
from apo_sym.geometry.poses import Pose
from apo_sym.robot.program import program_step

__all__ = [
    "DEFAULT_FRICTION",
    "DEFAULT_TABLE_FRICTION",
    "Fixture",
    "Grasp",
    "Observation",
    "ObservationNoise",
    "ObservedPose",
    "PartSpec",
    "RobotSpec",
    "SceneSpec",
    "TableSpec",
]

#: Coulomb friction coefficient (dimensionless) of a body -- part, fixture or workspace
#: obstacle -- when neither it nor the scene gives one.
DEFAULT_FRICTION = Fraction(3, 10)
#: Coulomb friction coefficient (dimensionless) of the tables' tops when the scene gives
#: no ``friction``.
DEFAULT_TABLE_FRICTION = Fraction(1, 4)

Number = Fraction | float
Point = tuple[Number, Number]
#: A primitive's own edge names: ``(name, edge index)``.
EdgeNames = tuple[tuple[str, int], ...]


def _exact_turn(theta: Number, unit: str) -> tuple[Fraction, Fraction] | None:
    """The exact ``(cos, sin)`` of an angle that is a multiple of a quarter turn, else None."""
    if not isinstance(theta, Fraction):
        return None
    if unit == "rad":
        return (Fraction(1), Fraction(0)) if theta == 0 else None
    quarters = theta / 90
    if quarters.denominator != 1:
        return None
    return [
        (Fraction(1), Fraction(0)),
        (Fraction(0), Fraction(1)),
        (Fraction(-1), Fraction(0)),
        (Fraction(0), Fraction(-1)),
    ][int(quarters) % 4]


@dataclass(frozen=True)
class ObservedPose:
    """A planar pose: position ``(x, y)`` in inches and angle ``theta`` (CCW).

    ``theta`` is in ``unit`` -- ``"deg"`` (the default) or ``"rad"``, as the file
    was written, so that no conversion rounds it.  ``rotation`` is the exact
    ``(cos, sin)`` when the rotation is known exactly (a multiple of 90 degrees,
    or a rational rotation a placement rule computed).  A ``float`` coordinate
    marks a value computed from an inexact rotation.  ``rule`` says how a
    snapped pose was obtained (e.g. ``"rest_on shelf.top"``), empty otherwise.
    """

    x: Number
    y: Number
    theta: Number
    unit: str = "deg"
    rotation: tuple[Fraction, Fraction] | None = None
    rule: str = ""

    def __post_init__(self) -> None:
        if self.rotation is None:
            object.__setattr__(self, "rotation", _exact_turn(self.theta, self.unit))

    def __repr__(self) -> str:
        extra = "" if self.unit == "deg" else f", unit={self.unit!r}"
        return f"ObservedPose(x={self.x!r}, y={self.y!r}, theta={self.theta!r}{extra})"

    @property
    def radians(self) -> float:
        """The angle in radians (float)."""
        if self.rotation is not None and not isinstance(self.theta, Fraction):
            return math.atan2(float(self.rotation[1]), float(self.rotation[0]))
        return math.radians(self.theta) if self.unit == "deg" else float(self.theta)

    @property
    def degrees(self) -> float:
        """The angle in degrees (float)."""
        return float(self.theta) if self.unit == "deg" else math.degrees(self.theta)

    @property
    def is_exact(self) -> bool:
        """True when position and rotation are exact rationals."""
        return (
            isinstance(self.x, Fraction)
            and isinstance(self.y, Fraction)
            and self.rotation is not None
        )

    def cos_sin(self) -> tuple[Number, Number]:
        """``(cos, sin)``: exact when :attr:`rotation` is known, else floats."""
        if self.rotation is not None:
            return self.rotation
        return math.cos(self.radians), math.sin(self.radians)

    def apply(self, point: Sequence[Number]) -> Point:
        """A part-frame point in the table frame (exact when the pose is)."""
        c, s = self.cos_sin()
        return (c * point[0] - s * point[1] + self.x, s * point[0] + c * point[1] + self.y)

    def as_pose(self) -> Pose:
        """The pose as a :class:`~apo_sym.geometry.poses.Pose` (the planner's one pose
        type): exact when position and rotation are exact, else float in radians."""
        if self.is_exact:
            c, s = self.rotation  # type: ignore[misc]
            return Pose(self.x, self.y, 0, c, s, given_degrees=_exact_degrees(self))
        return Pose(float(self.x), float(self.y), self.radians or 0.0)

    def as_floats(self) -> tuple[float, float, float]:
        """``(x, y, theta_radians)`` as floats."""
        return float(self.x), float(self.y), self.radians


def _exact_degrees(pose: ObservedPose) -> Fraction | None:
    return pose.theta if pose.unit == "deg" and isinstance(pose.theta, Fraction) else None


@dataclass(frozen=True)
class ObservationNoise:
    """How far an observed pose may be off: ``position`` (inch, per coordinate) and
    ``angle`` (degrees) bound the error of every observed and stored pose."""

    position: Fraction = Fraction(1, 200)
    angle: Fraction = Fraction(1, 10)


@dataclass(frozen=True)
class Grasp:
    """A predefined grasp point in the part frame; ``angle`` is the jaw direction (degrees).

    A file in radians gives a float ``angle`` (it only reaches the robot program,
    which rounds angles to 0.01 degree).
    """

    x: Fraction
    y: Fraction
    angle: Number = Fraction(0)


@dataclass(frozen=True)
class Fixture:
    """A named fixed polygon (table fixture or workspace obstacle), counter-clockwise.

    ``edge_names`` are a primitive's own edge names, ``(name, edge index)``;
    ``friction`` is its own Coulomb coefficient, None for the scene's; ``axes`` is the
    ``(cos, sin)`` of the frame it is placed in (its ``top`` faces that frame's up).
    """

    name: str
    polygon: tuple[Point, ...]
    edge_names: tuple[tuple[str, int], ...] = ()
    friction: Fraction | None = None
    axes: tuple[Number, Number] = (1, 0)


@dataclass(frozen=True)
class TableSpec:
    """A table: frame origin in the robot frame, top outline, fixtures and named frames."""

    name: str
    origin: Point
    outline: tuple[Point, ...]
    fixtures: tuple[Fixture, ...]
    frames: tuple[tuple[str, ObservedPose], ...] = ()


@dataclass(frozen=True)
class PartSpec:
    """A part: polygon (part frame, counter-clockwise), grasp points and storage pose;
    ``friction`` is its own Coulomb coefficient, None for the scene's."""

    name: str
    polygon: tuple[Point, ...]
    grasps: tuple[Grasp, ...]
    storage: ObservedPose
    edge_names: tuple[tuple[str, int], ...] = ()
    friction: Fraction | None = None


@dataclass(frozen=True)
class Observation:
    """The observed key frames of one manipulated part at the work table, in order."""

    part: str
    frames: tuple[ObservedPose, ...]

    @property
    def final(self) -> ObservedPose:
        """The last key frame: the observed final pose."""
        return self.frames[-1]


@dataclass(frozen=True)
class RobotSpec:
    """The manipulator: arm number, Z heights of free motion and of holding a part, the
    radius of the fingers' footprint around a grasp point, the deepest penetration
    the execution check accepts (inches; by default the planner's own tolerance,
    0.01 inch, the robot's step), and the robot's resolution: the step its program
    positions are rounded to (inches; by default the paper's RobotWorld, 0.01 inch)."""

    arm: int
    safe_height: Fraction
    grasp_height: Fraction
    gripper_radius: Fraction = Fraction(1, 4)
    max_penetration: Fraction = Fraction(1, 100)
    resolution: Fraction = Fraction(1, 100)

    @property
    def step(self) -> Decimal:
        """The program's position step (inch): :attr:`resolution` as an exact decimal."""
        return program_step(self.resolution)


@dataclass(frozen=True)
class SceneSpec:
    """A validated scene file; lengths in inches whatever the file's ``units``.

    ``units`` is ``(length, angle)`` as the file was written.  ``friction`` is the
    file's Coulomb coefficient of every body that gives none of its own, None when the
    file gives none (:attr:`body_friction` and :attr:`table_friction` then have the
    defaults).

    Examples
    --------
    >>> from apo_sym.apo.scenefile import scene_from_data, EXAMPLE_MINIMAL_SCENE
    >>> spec = scene_from_data(EXAMPLE_MINIMAL_SCENE)
    >>> spec.friction, spec.body_friction, spec.table_friction
    (None, Fraction(3, 10), Fraction(1, 4))
    >>> spec = scene_from_data({**EXAMPLE_MINIMAL_SCENE, "friction": 0.5})
    >>> spec.friction, spec.body_friction, spec.table_friction
    (Fraction(1, 2), Fraction(1, 2), Fraction(1, 2))
    """

    robot: RobotSpec
    parts_table: TableSpec
    work_table: TableSpec
    obstacles: tuple[Fixture, ...]
    parts: tuple[PartSpec, ...]
    observations: tuple[Observation, ...]
    source: str = "<data>"
    units: tuple[str, str] = ("inch", "deg")
    observation_noise: ObservationNoise = ObservationNoise()
    friction: Fraction | None = None

    @property
    def body_friction(self) -> Fraction:
        """The Coulomb coefficient of a part, fixture or obstacle without its own."""
        return DEFAULT_FRICTION if self.friction is None else self.friction

    @property
    def table_friction(self) -> Fraction:
        """The Coulomb coefficient of the tables' tops."""
        return DEFAULT_TABLE_FRICTION if self.friction is None else self.friction

    def part(self, name: str) -> PartSpec:
        """The part called ``name``.

        Raises
        ------
        SceneFileError
            No part has that name.
        """
        for p in self.parts:
            if p.name == name:
                return p
        known = ", ".join(p.name for p in self.parts)
        raise SceneFileError(f"{self.source}: unknown part {name!r} (known parts: {known})")


def _placed(part: PartSpec, pose: ObservedPose) -> tuple[Point, ...]:
    """The part's polygon at ``pose`` (table frame)."""
    return tuple(pose.apply(v) for v in part.polygon)
