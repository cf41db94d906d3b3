"""Scene files for Assembly Plan from Observation: YAML or JSON, schema-checked.

A scene file describes one observed assembly (paper section 4): the polygons of
the parts and of the fixed environment on the two tables, where each part is
stored on the parts table, its predefined grasp points, the robot's heights,
and, in assembly order, the observed key-frame poses of each manipulated part
at the work table (the last key frame is the final pose).  The field-by-field
reference, generated from :data:`SCENE_SCHEMA`, is :doc:`/scenefile`.

Loading is safe (``yaml.safe_load`` with duplicate keys refused; ``json`` with
NaN refused) and every file is validated against :data:`SCENE_SCHEMA` (JSON
Schema 2020-12), then checked for what a schema cannot say (unique and known
names, simple polygons, heights).  :func:`scene_from_data` raises one
:class:`~apo_sym.errors.SceneFileError` whose message names the field, e.g.
``parts[1].polygon``; :func:`check_scene_data` collects *every* problem, one
line each, and adds the geometric checks of :func:`scene_problems` (parts
inside their tables, grasps inside parts, nothing overlapping at storage).

**Numbers are exact.**  A decimal ``0.1`` in the file becomes ``Fraction(1, 10)``,
never the binary float nearest to it.  Lengths in millimetres become inches
exactly (``25.4 mm = 1 inch``), so ``units: {length: mm}`` changes no contact.
Angles stay as written (degrees or radians, :class:`ObservedPose`); a rotation
by a multiple of 90 degrees is exact, and so is every rotation a placement
rule computes (``rest_on`` with ``side``) when its cosine and sine are rational.
Where a computed value cannot be rational, it is a ``float`` (never a
``Fraction`` that only looks exact), and the planner's fine localisation makes
the pose exact from its contacts.

**Bounded input.**  A number must be below ``1e12`` in magnitude with at most 400
decimal places (checked before it is converted, so ``1e999999999`` is refused
at once rather than expanded), and a file is at most 1 MiB, nested at most 100
levels, with at most 100,000 values (YAML aliases counted at every use).

**Writing scenes without solving anything.**  Besides vertex lists, a polygon
may be a primitive (``rectangle``, ``regular_polygon``, ``l_shape``) given by
its dimensions; tables may declare named ``frames`` that poses and fixtures
are given in; and a pose may be *snapped*: ``rest_on: shelf.top`` moves the
part along that edge's normal until it rests on the edge, ``side: bottom``
also turns it so that its own bottom edge lies flat on it (no angle to solve),
``touch: post.left`` slides it along the resting edge until it touches a
second edge, and ``turn: {until: catch.bottom, sense: ccw, about: v0}`` swings
it about a vertex until it first touches an edge.  Edge names are ``top``,
``bottom``, ``left``, ``right`` (the outermost horizontal or vertical edge
facing that way), ``e0``, ``e1``, ... (edge ``i`` runs from vertex ``i`` to
vertex ``i + 1``, counter-clockwise) and the extra names of a primitive
(``l_shape``: ``foot_top``, ``inner``).

Examples
--------
>>> spec = scene_from_data(EXAMPLE_MINIMAL_SCENE)
>>> [p.name for p in spec.parts], spec.observations[0].final
(['block'], ObservedPose(x=Fraction(2, 1), y=Fraction(1, 1), theta=Fraction(0, 1)))

A peg resting in a slot, in millimetres, placed by rules instead of numbers:

>>> spec = parse_scene_text(EXAMPLE_STARTER_SCENE, source="starter.yaml")
>>> peg = spec.observations[0].final
>>> peg.x, peg.y, peg.theta
(Fraction(4, 1), Fraction(2, 1), Fraction(0, 1))
"""

from __future__ import annotations

import json
import math
import re
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from decimal import Decimal
from fractions import Fraction
from pathlib import Path
from typing import Any

import jsonschema
import jsonschema.exceptions
import shapely
import yaml

from apo_sym.errors import InputFileError, InvalidGeometryError, SceneFileError
from apo_sym.geometry.poses import Pose
from apo_sym.geometry.scene import validated_polygon

__all__ = [
    "ANGLE_UNITS",
    "EDGE_AXIS_TOLERANCE",
    "EXAMPLE_MINIMAL_SCENE",
    "EXAMPLE_STARTER_SCENE",
    "LENGTH_UNITS",
    "MM_PER_INCH",
    "REGULAR_POLYGON_DENOMINATOR",
    "SCENE_DECIMALS_LIMIT",
    "SCENE_FORMAT",
    "SCENE_NUMBER_DIGITS",
    "SCENE_SCHEMA",
    "SCENE_SIZE_LIMIT",
    "SCENE_VALUES_LIMIT",
    "STORAGE_OVERLAP_TOLERANCE",
    "TURN_START_TOLERANCE",
    "Fixture",
    "Grasp",
    "Observation",
    "ObservationNoise",
    "ObservedPose",
    "PartSpec",
    "RobotSpec",
    "SceneSpec",
    "TableSpec",
    "check_scene_data",
    "edge_of",
    "load_scene_file",
    "parse_scene_text",
    "read_scene_data",
    "regular_polygon_points",
    "scene_from_data",
    "scene_problems",
]

#: The value of a scene file's ``format`` field.
SCENE_FORMAT = "apo-sym-scene"
#: Millimetres per inch, exactly (the international inch).
MM_PER_INCH = Fraction(254, 10)
#: Length units a scene may be written in, with their size in inches (exact).
LENGTH_UNITS: dict[str, Fraction] = {"inch": Fraction(1), "mm": 1 / MM_PER_INCH}
#: Angle units a scene may be written in.
ANGLE_UNITS = ("deg", "rad")
#: The vertices of a ``regular_polygon`` lie exactly on its circle at rational
#: points whose half-angle tangents have at most this denominator: each vertex is
#: within about ``radius / REGULAR_POLYGON_DENOMINATOR`` of the ideal one, and the
#: polygon keeps its mirror symmetry and, for an even number of sides, its
#: parallel opposite sides exactly (unit: dimensionless, a denominator).
REGULAR_POLYGON_DENOMINATOR = 10**9
#: Two bodies at storage (or a part and its table's outside) may share more area
#: than nothing only up to this depth (inch) times the part's perimeter: a band of
#: rounding, as the planner allows for a localised pose.
STORAGE_OVERLAP_TOLERANCE = 0.01
#: Largest scene file read (bytes, or characters of a text).
SCENE_SIZE_LIMIT = 2**20
#: Most values in a scene (YAML aliases counted at every use: no "billion laughs").
SCENE_VALUES_LIMIT = 100_000
#: Scene numbers are below ``10**SCENE_NUMBER_DIGITS`` in magnitude.
SCENE_NUMBER_DIGITS = 12
#: Most decimal places of a scene number (every float's shortest repr fits: the
#: smallest, ``5e-324``, has 324).
SCENE_DECIMALS_LIMIT = 400

#: An edge of a body placed at an inexact (float) rotation counts as horizontal or
#: vertical for the names ``top``, ``bottom``, ``left``, ``right`` when its slope is
#: below this (unit: dimensionless, a slope); exact bodies are compared exactly.
EDGE_AXIS_TOLERANCE = 1e-9

Number = Fraction | float
Point = tuple[Number, Number]


def _d(text: str, schema: dict[str, Any]) -> dict[str, Any]:
    """``schema`` with a description (the docs page is generated from them)."""
    return {"description": text, **schema}


_NUMBER = {"type": "number"}
_NAME = _d(
    "a name: letters, digits, ``_ . -``",
    {"type": "string", "pattern": "^[A-Za-z_][A-Za-z0-9_.-]*$"},
)
_POINT = _d(
    "``[x, y]`` (length unit)",
    {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
)
_EDGE_REF = _d(
    "an edge: ``body`` (its ``top`` edge) or ``body.edge``; body is a fixture or, for an "
    "observation, a part already assembled (for a storage pose, a part stored earlier in "
    "``parts``); edge is top, bottom, left, right, e<i> or a primitive's own edge name",
    {"type": "string", "pattern": "^[A-Za-z_][A-Za-z0-9_.-]*$"},
)
_POSE = _d(
    "a pose of a part: position of its frame and angle (CCW), optionally snapped by rules",
    {
        "type": "object",
        "properties": {
            "x": _d("x of the part frame's origin (length unit)", _NUMBER),
            "y": _d("y of the part frame's origin (length unit)", _NUMBER),
            "theta": _d("angle (angle unit, CCW); not with ``side``", _NUMBER),
            "frame": _d(
                "name of a table frame ``x, y, theta`` are given in", {"$ref": "#/$defs/name"}
            ),
            "rest_on": _d(
                "snap: move along the edge's outward normal until the part rests on it",
                {"$ref": "#/$defs/edge"},
            ),
            "side": _d(
                "with ``rest_on``: the part's own edge that lies flat on it; sets the angle",
                {"type": "string", "pattern": "^[A-Za-z_][A-Za-z0-9_]*$"},
            ),
            "touch": _d(
                "with ``rest_on``: then slide along the resting edge until touching this edge",
                {"$ref": "#/$defs/edge"},
            ),
            "offset": _d(
                "after snapping: move by ``[dx, dy]`` (e.g. lift a key frame off its contact)",
                {"$ref": "#/$defs/point"},
            ),
            "turn": _d(
                "last: rotate by ``angle``, or in the ``sense`` ``ccw``/``cw`` ``until`` the "
                "part first touches an edge (a latch swung shut: no angle to solve), about "
                "``about``: ``[x, y]`` (table frame), ``origin`` (the part frame's origin, the "
                "default) or ``v<i>`` (vertex i)",
                {
                    "type": "object",
                    "properties": {
                        "angle": _NUMBER,
                        "until": {"$ref": "#/$defs/edge"},
                        "sense": {"enum": ["ccw", "cw"]},
                        "about": {
                            "oneOf": [
                                {"$ref": "#/$defs/point"},
                                {"type": "string", "pattern": "^(origin|v[0-9]+)$"},
                            ]
                        },
                    },
                    "oneOf": [
                        {"required": ["angle"], "not": {"required": ["until"]}},
                        {"required": ["until", "sense"], "not": {"required": ["angle"]}},
                    ],
                    "additionalProperties": False,
                },
            ),
        },
        "dependentRequired": {"side": ["rest_on"], "touch": ["rest_on"]},
        "additionalProperties": False,
    },
)
_RECTANGLE = _d(
    "a ``width`` by ``height`` rectangle, centred on ``centre`` (default the origin) or with "
    "its lower-left corner at ``corner``",
    {
        "type": "object",
        "properties": {
            "width": {"type": "number", "exclusiveMinimum": 0},
            "height": {"type": "number", "exclusiveMinimum": 0},
            "centre": {"$ref": "#/$defs/point"},
            "corner": {"$ref": "#/$defs/point"},
        },
        "required": ["width", "height"],
        "not": {"required": ["centre", "corner"]},
        "additionalProperties": False,
    },
)
_REGULAR = _d(
    "a regular polygon of ``sides`` sides on a circle of ``radius`` about ``centre`` (default "
    "the origin), one edge at the bottom, horizontal",
    {
        "type": "object",
        "properties": {
            "sides": {"type": "integer", "minimum": 3, "maximum": 64},
            "radius": {"type": "number", "exclusiveMinimum": 0},
            "centre": {"$ref": "#/$defs/point"},
        },
        "required": ["sides", "radius"],
        "additionalProperties": False,
    },
)
_LSHAPE = _d(
    "an L: a foot ``width`` long and ``thickness`` thick, with an upright ``height`` tall "
    "(``upright_thickness`` thick, default ``thickness``) at its left end; the outer corner "
    "at ``corner`` (default the origin)",
    {
        "type": "object",
        "properties": {
            "width": {"type": "number", "exclusiveMinimum": 0},
            "height": {"type": "number", "exclusiveMinimum": 0},
            "thickness": {"type": "number", "exclusiveMinimum": 0},
            "upright_thickness": {"type": "number", "exclusiveMinimum": 0},
            "corner": {"$ref": "#/$defs/point"},
        },
        "required": ["width", "height", "thickness"],
        "additionalProperties": False,
    },
)
_SHAPES = ("polygon", "rectangle", "regular_polygon", "l_shape")
_SHAPE_PROPERTIES = {
    "polygon": _d(
        "vertex list ``[[x, y], ...]`` (either orientation)", {"$ref": "#/$defs/polygon"}
    ),
    "rectangle": {"$ref": "#/$defs/rectangle"},
    "regular_polygon": {"$ref": "#/$defs/regular_polygon"},
    "l_shape": {"$ref": "#/$defs/l_shape"},
}
_ONE_SHAPE = {"oneOf": [{"required": [s]} for s in _SHAPES]}
_FIXTURE = _d(
    "a named fixed body: exactly one of ``polygon``, ``rectangle``, ``regular_polygon``, "
    "``l_shape`` (table frame, or the named ``frame``)",
    {
        "type": "object",
        "properties": {
            "name": {"$ref": "#/$defs/name"},
            **_SHAPE_PROPERTIES,
            "frame": _d("a table frame the shape is given in", {"$ref": "#/$defs/name"}),
        },
        "required": ["name"],
        **_ONE_SHAPE,
        "additionalProperties": False,
    },
)
_FRAME = _d(
    "a named frame: ``x, y`` and ``theta`` (a multiple of 90 degrees, so that it is exact) "
    "in the table frame",
    {
        "type": "object",
        "properties": {"x": _NUMBER, "y": _NUMBER, "theta": _NUMBER},
        "additionalProperties": False,
    },
)
_TABLE = _d(
    "a table: its frame's origin in the robot frame, its top outline and fixtures",
    {
        "type": "object",
        "properties": {
            "origin": _d("the table frame's origin in the robot frame", {"$ref": "#/$defs/point"}),
            "outline": _d(
                "the table top (table frame): a vertex list or one shape",
                {
                    "oneOf": [
                        {"$ref": "#/$defs/polygon"},
                        {
                            "type": "object",
                            "properties": {k: v for k, v in _SHAPE_PROPERTIES.items()},
                            **_ONE_SHAPE,
                            "additionalProperties": False,
                        },
                    ]
                },
            ),
            "frames": _d(
                "named frames on this table",
                {
                    "type": "object",
                    "propertyNames": {"$ref": "#/$defs/name"},
                    "additionalProperties": {"$ref": "#/$defs/frame"},
                },
            ),
            "fixtures": _d(
                "the fixed environment on the table",
                {"type": "array", "items": {"$ref": "#/$defs/fixture"}},
            ),
        },
        "required": ["origin", "outline"],
        "additionalProperties": False,
    },
)
_UNITS = _d(
    "units of every length and angle in the file (default inch and deg); ``inch`` or "
    "``mm`` alone set the length",
    {
        "oneOf": [
            {"enum": sorted(LENGTH_UNITS)},
            {
                "type": "object",
                "properties": {
                    "length": {"enum": sorted(LENGTH_UNITS)},
                    "angle": {"enum": list(ANGLE_UNITS)},
                },
                "additionalProperties": False,
            },
        ]
    },
)

#: JSON Schema (2020-12) of a scene file; every field has a ``description``
#: (the reference page :doc:`/scenefile` is generated from it).
SCENE_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "apo-sym scene file",
    "type": "object",
    "$defs": {
        "name": _NAME,
        "point": _POINT,
        "polygon": _d(
            "``[[x, y], ...]``, at least 3 vertices",
            {"type": "array", "items": {"$ref": "#/$defs/point"}, "minItems": 3},
        ),
        "edge": _EDGE_REF,
        "pose": _POSE,
        "rectangle": _RECTANGLE,
        "regular_polygon": _REGULAR,
        "l_shape": _LSHAPE,
        "fixture": _FIXTURE,
        "frame": _FRAME,
        "table": _TABLE,
    },
    "properties": {
        "format": _d("the file format, this exact string", {"const": SCENE_FORMAT}),
        "version": _d("the format version", {"const": 1}),
        "units": _UNITS,
        "robot": _d(
            "the manipulator",
            {
                "type": "object",
                "properties": {
                    "arm": _d(
                        "manipulator number used in the program", {"type": "integer", "minimum": 1}
                    ),
                    "safe_height": _d(
                        "Z of free motion above everything (length unit)",
                        {"type": "number", "exclusiveMinimum": 0},
                    ),
                    "grasp_height": _d(
                        "Z of the gripper holding a part on a table",
                        {"type": "number", "exclusiveMinimum": 0},
                    ),
                    "gripper_radius": _d(
                        "the fingers' footprint around a grasp point (default 0.25 inch)",
                        {"type": "number", "minimum": 0},
                    ),
                },
                "required": ["arm", "safe_height", "grasp_height"],
                "additionalProperties": False,
            },
        ),
        "workspace": _d(
            "what lies between the tables",
            {
                "type": "object",
                "properties": {
                    "obstacles": _d(
                        "tall obstacles the global path goes around (robot frame)",
                        {"type": "array", "items": {"$ref": "#/$defs/fixture"}},
                    )
                },
                "additionalProperties": False,
            },
        ),
        "tables": _d(
            "both tables",
            {
                "type": "object",
                "properties": {
                    "parts_table": {"$ref": "#/$defs/table"},
                    "work_table": {"$ref": "#/$defs/table"},
                },
                "required": ["parts_table", "work_table"],
                "additionalProperties": False,
            },
        ),
        "parts": _d(
            "the manipulated parts, at least one",
            {
                "type": "array",
                "minItems": 1,
                "items": _d(
                    "a part: a name, exactly one shape (part frame), grasps and storage pose",
                    {
                        "type": "object",
                        "properties": {
                            "name": {"$ref": "#/$defs/name"},
                            **_SHAPE_PROPERTIES,
                            "grasps": _d(
                                "grasp points (part frame); default: one at the centroid",
                                {
                                    "type": "array",
                                    "minItems": 1,
                                    "items": {
                                        "type": "object",
                                        "properties": {
                                            "x": _NUMBER,
                                            "y": _NUMBER,
                                            "angle": _d("direction of the gripper jaws", _NUMBER),
                                        },
                                        "required": ["x", "y"],
                                        "additionalProperties": False,
                                    },
                                },
                            ),
                            "storage": _d(
                                "the pose on the parts table (table frame)",
                                {"$ref": "#/$defs/pose"},
                            ),
                        },
                        "required": ["name", "storage"],
                        **_ONE_SHAPE,
                        "additionalProperties": False,
                    },
                ),
            },
        ),
        "observation_noise": _d(
            "how far observed and stored poses may be off: bounds on each coordinate's "
            "error (file length unit) and on the angle's (file angle unit); default "
            "0.005 inch and 0.1 degree",
            {
                "type": "object",
                "properties": {
                    "position": {"type": "number", "exclusiveMinimum": 0},
                    "angle": {"type": "number", "exclusiveMinimum": 0},
                },
                "additionalProperties": False,
            },
        ),
        "observations": _d(
            "assembly order, one entry per manipulated part",
            {
                "type": "array",
                "minItems": 1,
                "items": {
                    "type": "object",
                    "properties": {
                        "part": _d("the part's name", {"$ref": "#/$defs/name"}),
                        "frames": _d(
                            "observed key-frame poses at the work table (table frame); the "
                            "last is the final pose",
                            {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/pose"}},
                        ),
                    },
                    "required": ["part", "frames"],
                    "additionalProperties": False,
                },
            },
        ),
    },
    "required": ["format", "version", "robot", "tables", "parts", "observations"],
    "additionalProperties": False,
}

_VALIDATOR = jsonschema.Draft202012Validator(SCENE_SCHEMA)


# --- the scene -----------------------------------------------------------------------------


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

    ``edge_names`` are a primitive's own edge names, ``(name, edge index)``.
    """

    name: str
    polygon: tuple[Point, ...]
    edge_names: tuple[tuple[str, int], ...] = ()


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
    """A part: polygon (part frame, counter-clockwise), grasp points and storage pose."""

    name: str
    polygon: tuple[Point, ...]
    grasps: tuple[Grasp, ...]
    storage: ObservedPose
    edge_names: tuple[tuple[str, int], ...] = ()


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
    """The manipulator: arm number, Z heights of free motion and of holding a part, and the
    radius of the fingers' footprint around a grasp point (inches)."""

    arm: int
    safe_height: Fraction
    grasp_height: Fraction
    gripper_radius: Fraction = Fraction(1, 4)


@dataclass(frozen=True)
class SceneSpec:
    """A validated scene file; lengths in inches whatever the file's ``units``.

    ``units`` is ``(length, angle)`` as the file was written.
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


#: A small valid scene (one block placed against a fence), used in examples and tests.
EXAMPLE_MINIMAL_SCENE: dict[str, Any] = {
    "format": SCENE_FORMAT,
    "version": 1,
    "robot": {"arm": 1, "safe_height": 3, "grasp_height": 1},
    "tables": {
        "parts_table": {
            "origin": [0, 0],
            "outline": [[0, 0], [10, 0], [10, 10], [0, 10]],
            "fixtures": [{"name": "fence", "polygon": [[0, 0], [10, 0], [10, 1], [0, 1]]}],
        },
        "work_table": {
            "origin": [20, 0],
            "outline": [[0, 0], [10, 0], [10, 10], [0, 10]],
            "fixtures": [{"name": "base", "polygon": [[0, 0], [10, 0], [10, 0.5], [0, 0.5]]}],
        },
    },
    "parts": [
        {
            "name": "block",
            "polygon": [[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]],
            "grasps": [{"x": 0, "y": 0}],
            "storage": {"x": 3, "y": 1.5, "theta": 0},
        }
    ],
    "observations": [{"part": "block", "frames": [{"x": 2, "y": 1, "theta": 0}]}],
}

#: A starter scene (``apo-sym plan --example``): a peg put into a slot, in millimetres,
#: every pose placed by a rule instead of a number.
EXAMPLE_STARTER_SCENE = """\
# A starter scene: a peg is taken from a shelf and put into a slot.
# Plan it with `apo-sym plan scene.yaml`, check it with `apo-sym validate scene.yaml`.
format: apo-sym-scene
version: 1
units: {length: mm, angle: deg}   # every length below is in mm, angles in degrees

robot: {arm: 1, safe_height: 101.6, grasp_height: 25.4}

tables:
  parts_table:
    origin: [0, 0]                # table frame origin in the robot frame
    outline: {rectangle: {width: 254, height: 203.2, corner: [0, 0]}}
    fixtures:
      - {name: shelf, rectangle: {width: 254, height: 25.4, corner: [0, 0]}}
  work_table:
    origin: [381, 0]
    outline: {rectangle: {width: 254, height: 203.2, corner: [0, 0]}}
    fixtures:
      # a slot 25.4 mm wide and 12.7 mm deep between two blocks, for a 19.05 mm peg
      - {name: left_block, rectangle: {width: 88.9, height: 38.1, corner: [0, 0]}}
      - {name: right_block, rectangle: {width: 139.7, height: 38.1, corner: [114.3, 0]}}
      - {name: slot_floor, rectangle: {width: 25.4, height: 25.4, corner: [88.9, 0]}}

parts:
  - name: peg
    rectangle: {width: 19.05, height: 50.8}  # centred on the part frame's origin
    storage: {x: 50.8, rest_on: shelf, side: bottom}
    # grasps: [{x: 0, y: 0}]    # the default: one grasp at the centroid

observations:
  - part: peg
    frames:
      # above the slot, then down into it, resting on its floor: only x is given
      - {x: 101.6, rest_on: slot_floor, side: bottom, offset: [0, 25.4]}
      - {x: 101.6, rest_on: slot_floor, side: bottom}
"""


# --- loading -----------------------------------------------------------------------------


class _StrictSafeLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that refuses duplicate mapping keys and deep nesting."""

    _depth = 0

    def compose_node(self, parent, index):  # type: ignore[no-untyped-def]
        from apo_sym._io import INPUT_DEPTH_LIMIT

        if self._depth >= INPUT_DEPTH_LIMIT:
            mark = self.peek_event().start_mark
            raise yaml.composer.ComposerError(
                None, None, f"nested deeper than {INPUT_DEPTH_LIMIT} levels", mark
            )
        self._depth += 1
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _construct_mapping(loader: _StrictSafeLoader, node: yaml.MappingNode, deep: bool = False):
    seen: set[Any] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if not isinstance(key, str | int | float | Decimal | bool | None):
            raise yaml.constructor.ConstructorError(
                None,
                None,
                f"a mapping key must be a scalar, got a {type(key).__name__}",
                key_node.start_mark,
            )
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_StrictSafeLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping
)


def _construct_decimal(loader: _StrictSafeLoader, node: yaml.ScalarNode) -> Decimal | float:
    """A YAML float as the exact decimal written (``0.1`` is 1/10, and a long decimal keeps
    every digit); infinities and NaN stay floats, refused later as not finite."""
    text = str(loader.construct_scalar(node)).replace("_", "")
    if text.lower().lstrip("+-") in (".inf", ".nan") or ":" in text:
        return loader.construct_yaml_float(node)
    return Decimal(text)


_StrictSafeLoader.add_constructor("tag:yaml.org,2002:float", _construct_decimal)
_DECIMAL_REPR = re.compile(r"Decimal\('([^']*)'\)")


def _refuse_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number a scene may contain")


def read_scene_data(text: str, fmt: str = "yaml", source: str = "<text>") -> Any:
    """Parse the text of a scene file into plain data (no validation).

    Raises
    ------
    SceneFileError
        Malformed YAML/JSON or an unknown ``fmt``.

    Examples
    --------
    >>> read_scene_data("robot: {safe_height: 0.1}")
    {'robot': {'safe_height': Decimal('0.1')}}
    """
    from apo_sym._io import check_structure

    if len(text) > SCENE_SIZE_LIMIT:
        raise SceneFileError(f"{source}: larger than {SCENE_SIZE_LIMIT} characters; refused")
    if fmt == "json":
        try:
            data = json.loads(text, parse_float=Decimal, parse_constant=_refuse_constant)
        except RecursionError:
            raise SceneFileError(f"{source}: malformed JSON: nested too deeply") from None
        except (json.JSONDecodeError, ValueError) as exc:
            raise SceneFileError(f"{source}: malformed JSON: {_value_problem(exc)}") from None
    elif fmt == "yaml":
        try:
            data = yaml.load(text, Loader=_StrictSafeLoader)
        except yaml.YAMLError as exc:
            raise SceneFileError(f"{source}: malformed YAML: {_yaml_problem(exc)}") from None
        except RecursionError:
            raise SceneFileError(f"{source}: malformed YAML: nested too deeply") from None
        except ValueError as exc:  # an integer of more digits than Python reads
            raise SceneFileError(f"{source}: malformed YAML: {_value_problem(exc)}") from None
    else:
        raise SceneFileError(f"{source}: unknown scene format {fmt!r} (expected 'yaml' or 'json')")
    try:
        check_structure(data, source, values_limit=SCENE_VALUES_LIMIT)
    except InputFileError as exc:  # a scene file's problem is a SceneFileError
        raise SceneFileError(str(exc)) from None
    return data


def parse_scene_text(text: str, fmt: str = "yaml", source: str = "<text>") -> SceneSpec:
    """Parse and validate the text of a scene file.

    Parameters
    ----------
    text
        The file's contents.
    fmt
        ``"yaml"`` or ``"json"``.
    source
        A name for the text, used in error messages.

    Raises
    ------
    SceneFileError
        Malformed YAML/JSON, a schema violation or an inconsistent scene.

    Examples
    --------
    >>> parse_scene_text("format: apo-sym-scene", source="s.yaml")
    Traceback (most recent call last):
    ...
    apo_sym.errors.SceneFileError: s.yaml: (top level): 'version' is a required property
    """
    return scene_from_data(read_scene_data(text, fmt, source), source=source)


def _format_of(path: Path) -> str:
    return "json" if path.suffix.lower() == ".json" else "yaml"


def _value_problem(exc: ValueError) -> str:
    if "integer string conversion" in str(exc):
        return f"an integer of more than {sys.get_int_max_str_digits()} digits (the limit)"
    return " ".join(str(exc).split())


def load_scene_file(path: str | Path) -> SceneSpec:
    """Read a scene file; ``.json`` files are JSON, everything else YAML.

    Raises
    ------
    SceneFileError
        The file is not valid (see :func:`parse_scene_text`).
    OSError
        The file cannot be read.
    """
    from apo_sym._io import read_text_limited

    path = Path(path)
    try:
        text = read_text_limited(path, SCENE_SIZE_LIMIT, "scene file")
    except InputFileError as exc:  # a scene file's problem is a SceneFileError
        raise SceneFileError(str(exc)) from None
    return parse_scene_text(text, _format_of(path), source=str(path))


def _field(path: Sequence[Any]) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def _message(error: jsonschema.exceptions.ValidationError) -> str:
    """The schema's message with decimals shown as written (``1.5``, not ``Decimal('1.5')``)."""
    message = _DECIMAL_REPR.sub(r"\1", error.message)
    return message if len(message) <= 300 else message[:280] + " ..."


def _schema_problems(data: Any, source: str) -> list[str]:
    """One line per schema violation, the most specific error of each field first."""
    out = []
    for error in sorted(_VALIDATOR.iter_errors(data), key=lambda e: list(map(str, e.path))):
        best = jsonschema.exceptions.best_match([error])
        out.append(f"{source}: {_field(best.absolute_path)}: {_message(best)}")
    return out


def scene_from_data(data: Any, source: str = "<data>") -> SceneSpec:
    """Validate already-parsed scene data (dicts, lists, numbers) and build a :class:`SceneSpec`.

    Raises
    ------
    SceneFileError
        A schema violation or an inconsistent scene (the first problem found);
        the message names the field.
    """
    error = jsonschema.exceptions.best_match(_VALIDATOR.iter_errors(data))
    if error is not None:
        raise SceneFileError(f"{source}: {_field(error.absolute_path)}: {_message(error)}")
    builder = _Builder(source)
    spec = builder.scene(data)
    if builder.problems:
        raise SceneFileError(builder.problems[0])
    assert spec is not None
    return spec


def check_scene_data(data: Any, source: str = "<data>") -> tuple[SceneSpec | None, list[str]]:
    """Every problem of a scene, one line each, and the scene if it could be built.

    Schema violations come first (all of them; the scene is not built then), then
    inconsistencies (:func:`scene_from_data`'s checks, every one), then the
    geometric checks of :func:`scene_problems`.

    Examples
    --------
    >>> import copy
    >>> data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    >>> data["parts"][0]["storage"] = {"x": 3, "y": 1, "theta": 0}     # sunk into the fence
    >>> data["parts"][0]["grasps"] = [{"x": 5, "y": 0}]                # off the part
    >>> spec, problems = check_scene_data(data, source="s")
    >>> print("\\n".join(problems))
    s: parts[0].grasps[0]: grasp point (5, 0) is not on the part
    s: parts[0].storage: block overlaps fence at the parts table (area 1)
    """
    schema = _schema_problems(data, source)
    if schema:
        return None, schema
    builder = _Builder(source)
    spec = builder.scene(data)
    if spec is None or builder.problems:
        return None, builder.problems
    return spec, scene_problems(spec)


# --- geometric checks --------------------------------------------------------------------


def _shape(points: Sequence[Point]) -> shapely.Polygon:
    return shapely.Polygon([(float(x), float(y)) for x, y in points])


def _placed(part: PartSpec, pose: ObservedPose) -> tuple[Point, ...]:
    return tuple(pose.apply(v) for v in part.polygon)


def _area_str(area: float) -> str:
    return f"{area:.4g}"


def scene_problems(spec: SceneSpec) -> list[str]:
    """Geometric problems of a built scene, one line each (empty when there are none).

    Checked: fixtures lie on their tables; each part lies on the parts table at
    storage and on the work table in every key frame; each grasp point is on its
    part; nothing overlaps at storage (parts, fixtures) and no final pose overlaps
    the fixtures or the parts assembled before it.  Touching is not overlapping:
    a shared area up to :data:`STORAGE_OVERLAP_TOLERANCE` deep is allowed.

    Examples
    --------
    >>> scene_problems(scene_from_data(EXAMPLE_MINIMAL_SCENE))
    []
    """
    src = spec.source
    out: list[str] = []

    def band(points: Sequence[Point]) -> float:
        return STORAGE_OVERLAP_TOLERANCE * _shape(points).length

    def outside(points: Sequence[Point], table: TableSpec) -> float:
        return _shape(points).difference(_shape(table.outline)).area

    for table in (spec.parts_table, spec.work_table):
        for i, f in enumerate(table.fixtures):
            if outside(f.polygon, table) > band(f.polygon):
                out.append(
                    f"{src}: tables.{table.name}.fixtures[{i}]: {f.name} is not on the table"
                )
    stored: list[tuple[str, tuple[Point, ...]]] = []
    for i, p in enumerate(spec.parts):
        shape = _shape(p.polygon)
        for j, g in enumerate(p.grasps):
            if not shape.covers(shapely.Point(float(g.x), float(g.y))):
                out.append(
                    f"{src}: parts[{i}].grasps[{j}]: grasp point ({_num(g.x)}, {_num(g.y)}) "
                    "is not on the part"
                )
        world = _placed(p, p.storage)
        if outside(world, spec.parts_table) > band(world):
            out.append(f"{src}: parts[{i}].storage: {p.name} is not on the parts table")
        for name, other in [(f.name, f.polygon) for f in spec.parts_table.fixtures] + stored:
            area = _shape(world).intersection(_shape(other)).area
            if area > band(world):
                out.append(
                    f"{src}: parts[{i}].storage: {p.name} overlaps {name} at the parts table "
                    f"(area {_area_str(area)})"
                )
        stored.append((p.name, world))
    assembled = [(f.name, f.polygon) for f in spec.work_table.fixtures]
    for i, obs in enumerate(spec.observations):
        part = spec.part(obs.part)
        for j, pose in enumerate(obs.frames):
            world = _placed(part, pose)
            if outside(world, spec.work_table) > band(world):
                out.append(
                    f"{src}: observations[{i}].frames[{j}]: {part.name} is not on the work table"
                )
        world = _placed(part, obs.final)
        for name, other in assembled:
            area = _shape(world).intersection(_shape(other)).area
            if area > band(world):
                out.append(
                    f"{src}: observations[{i}].frames[{len(obs.frames) - 1}]: {part.name} "
                    f"overlaps {name} in its final pose (area {_area_str(area)})"
                )
        assembled.append((part.name, world))
    return out


def _num(v: Number) -> str:
    if isinstance(v, Fraction):
        return str(v.numerator) if v.denominator == 1 else f"{float(v):g}"
    return f"{v:g}"


# --- shapes and edges ----------------------------------------------------------------------


def _rectangle(x0: Fraction, y0: Fraction, w: Fraction, h: Fraction) -> tuple[Point, ...]:
    return ((x0, y0), (x0 + w, y0), (x0 + w, y0 + h), (x0, y0 + h))


def _unit_circle_point(angle: float) -> tuple[Fraction, Fraction]:
    """A rational point exactly on the unit circle near ``angle`` (half-angle tangent)."""
    half = math.remainder(angle, 2 * math.pi) / 2
    if abs(abs(half) - math.pi / 2) < 1e-15:
        return Fraction(-1), Fraction(0)
    t = Fraction(math.tan(half)).limit_denominator(REGULAR_POLYGON_DENOMINATOR)
    return (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)


def regular_polygon_points(sides: int, radius: Fraction) -> tuple[Point, ...]:
    """Rational vertices of a regular polygon, counter-clockwise, bottom edge horizontal.

    Every vertex lies exactly on the circle of ``radius``; the polygon is exactly
    symmetric about the y axis and, for an even number of sides, about the origin.

    Examples
    --------
    >>> square = regular_polygon_points(4, Fraction(1))   # (±1/√2, ±1/√2), nearly
    >>> [(round(float(x), 9), round(float(y), 9)) for x, y in square[:2]]
    [(-0.707106781, -0.707106781), (0.707106781, -0.707106781)]
    >>> all(x * x + y * y == 1 for x, y in square), square[0][1] == square[1][1]
    (True, True)
    >>> hexagon = regular_polygon_points(6, Fraction(2))
    >>> all(x * x + y * y == 4 for x, y in hexagon), round(float(hexagon[1][1]), 9)   # -√3
    (True, -1.732050808)
    """
    pts: dict[int, Point] = {}
    for k in range(sides):
        if k in pts:
            continue
        c, s = _unit_circle_point(-math.pi / 2 - math.pi / sides + 2 * math.pi * k / sides)
        p = (radius * c, radius * s)
        orbit = {k: p, (1 - k) % sides: (-p[0], p[1])}
        if sides % 2 == 0:
            half = sides // 2
            orbit[(k + half) % sides] = (-p[0], -p[1])
            orbit[(1 - k - half) % sides] = (p[0], -p[1])
        for i, q in orbit.items():
            pts.setdefault(i, q)
    return tuple(pts[k] for k in range(sides))


def _level(u: Number, w: Number, exact: bool) -> bool:
    """Is the component ``u`` zero (exactly, or relative to ``w`` within the tolerance)?"""
    return u == 0 if exact else abs(u) <= EDGE_AXIS_TOLERANCE * abs(w)


def _axis_edges(points: Sequence[Point]) -> dict[str, list[tuple[Number, int]]]:
    """Candidate edges for top/bottom/left/right: ``(height along the normal, index)``."""
    out: dict[str, list[tuple[Number, int]]] = {"top": [], "bottom": [], "left": [], "right": []}
    n = len(points)
    for i in range(n):
        (ax, ay), (bx, by) = points[i], points[(i + 1) % n]
        dx, dy = bx - ax, by - ay
        exact = all(isinstance(v, Fraction) for v in (dx, dy))

        if _level(dy, dx, exact):
            out["bottom" if dx > 0 else "top"].append((-ay if dx > 0 else ay, i))
        elif _level(dx, dy, exact):
            out["right" if dy > 0 else "left"].append((ax if dy > 0 else -ax, i))
    return out


def edge_of(points: Sequence[Point], name: str, edge_names: Sequence[tuple[str, int]] = ()) -> int:
    """The index of the edge called ``name`` of a counter-clockwise polygon.

    ``e<i>`` is edge ``i`` (vertex ``i`` to ``i + 1``); ``top``/``bottom`` are the
    highest/lowest horizontal edge facing up/down, ``left``/``right`` the outermost
    vertical edge facing that way; ``edge_names`` adds a primitive's names.

    Raises
    ------
    SceneFileError
        No edge has that name, or two edges are equally outermost.

    Examples
    --------
    >>> square = [(0, 0), (2, 0), (2, 2), (0, 2)]
    >>> [edge_of([(Fraction(x), Fraction(y)) for x, y in square], n)
    ...  for n in ("bottom", "right", "top", "left", "e2")]
    [0, 1, 2, 3, 2]
    """
    named = dict(edge_names)
    if name in named:
        return named[name]
    n = len(points)
    if name.startswith("e") and name[1:].isdigit():
        i = int(name[1:])
        if i < n:
            return i
        raise SceneFileError(f"edge {name!r} does not exist (the polygon has edges e0..e{n - 1})")
    if name not in ("top", "bottom", "left", "right"):
        known = ", ".join([*named, "top", "bottom", "left", "right", f"e0..e{n - 1}"])
        raise SceneFileError(f"unknown edge {name!r} (edges: {known})")
    candidates = sorted(_axis_edges(points)[name], key=lambda c: c[0], reverse=True)
    if not candidates:
        raise SceneFileError(f"the polygon has no {name} edge; name the edge e0..e{n - 1}")
    if len(candidates) > 1 and candidates[0][0] == candidates[1][0]:
        both = " and ".join(f"e{c[1]}" for c in candidates[:2])
        raise SceneFileError(f"{name} is ambiguous ({both} are level); name the edge by index")
    return candidates[0][1]


def _exact_sqrt(q: Number) -> Fraction | None:
    if not isinstance(q, Fraction) or q < 0:
        return None
    n, d = math.isqrt(q.numerator), math.isqrt(q.denominator)
    return Fraction(n, d) if n * n == q.numerator and d * d == q.denominator else None


def _dot(a: Sequence[Number], b: Sequence[Number]) -> Number:
    return a[0] * b[0] + a[1] * b[1]


# --- building ----------------------------------------------------------------------------


class _Problem(Exception):
    """A recorded problem: stop building the current item, go on with the next."""


@dataclass
class _Context:
    """What a pose may refer to: the table's frames, bodies by name, the part's own shape."""

    where: str  # "parts table" or "work table"
    frames: dict[str, ObservedPose]
    bodies: dict[str, tuple[tuple[Point, ...], tuple[tuple[str, int], ...]]]
    polygon: tuple[Point, ...] = ()
    edge_names: tuple[tuple[str, int], ...] = ()
    hint: str = ""


class _Builder:
    """Turns schema-valid data into dataclasses, checking what the schema cannot.

    Every problem is recorded in :attr:`problems`; an item with a problem is
    skipped and building goes on, so that all problems are reported at once.
    """

    def __init__(self, source: str) -> None:
        self.source = source
        self.problems: list[str] = []
        self.scale = Fraction(1)
        self.angle_unit = "deg"

    def fail(self, field: str, problem: str) -> _Problem:
        message = f"{self.source}: {field}: {problem}"
        self.problems.append(message)
        return _Problem(message)

    def attempt(self, fn: Callable[..., Any], *args: Any) -> Any:
        try:
            return fn(*args)
        except _Problem:
            return None

    # numbers ------------------------------------------------------------------------------

    def number(self, value: Any, field: str) -> Fraction:
        if isinstance(value, float) and not math.isfinite(value):
            raise self.fail(field, f"{value} is not a finite number")
        if isinstance(value, float):
            value = Decimal(repr(value))  # the decimal written in the file, not the binary float
        if isinstance(value, Decimal):
            if not value.is_finite():
                raise self.fail(field, f"{value} is not a finite number")
            # bound the size before converting: Fraction(Decimal("1e999999999")) would not end
            if not value.is_zero() and value.adjusted() >= SCENE_NUMBER_DIGITS:
                raise self.fail(
                    field, f"{value:.6E} is out of range (|x| < 1e{SCENE_NUMBER_DIGITS})"
                )
            exponent = value.as_tuple().exponent
            assert isinstance(exponent, int)
            if not value.is_zero() and -exponent > SCENE_DECIMALS_LIMIT:
                raise self.fail(
                    field, f"{value:.6E} has more than {SCENE_DECIMALS_LIMIT} decimal places"
                )
        elif abs(value) >= 10**SCENE_NUMBER_DIGITS:
            raise self.fail(field, f"an integer out of range (|x| < 1e{SCENE_NUMBER_DIGITS})")
        return Fraction(value)

    def length(self, value: Any, field: str) -> Fraction:
        return self.number(value, field) * self.scale

    def point(self, value: Sequence[Any], field: str) -> Point:
        return (self.length(value[0], f"{field}[0]"), self.length(value[1], f"{field}[1]"))

    # shapes -------------------------------------------------------------------------------

    def polygon(self, value: Sequence[Any], field: str) -> tuple[Point, ...]:
        pts = tuple(self.point(p, f"{field}[{i}]") for i, p in enumerate(value))
        return self.simple(pts, field)

    def simple(self, pts: tuple[Point, ...], field: str) -> tuple[Point, ...]:
        """The polygon checked by the package's one polygon check
        (:func:`apo_sym.geometry.scene.validated_polygon`), stored counter-clockwise."""
        try:
            ccw = validated_polygon(field, pts)
        except InvalidGeometryError as exc:
            problem = str(exc).removeprefix(f"part {field!r}").lstrip(" :")
            if problem.startswith("repeats vertex"):
                problem = f"repeats a vertex (a polygon lists each vertex once): {problem}"
            elif problem.startswith("is self-intersecting"):
                detail = problem.removeprefix("is self-intersecting").lstrip(" :")
                problem = f"is not a simple polygon (Self-intersection: {detail})"
            raise self.fail(field, problem) from None
        if ccw == pts:
            return pts
        return pts[::-1]  # stored counter-clockwise, as written reversed

    def shape(
        self, value: Mapping[str, Any], field: str
    ) -> tuple[tuple[Point, ...], tuple[tuple[str, int], ...]]:
        """The polygon of an item with one shape key, and its extra edge names."""
        if "polygon" in value:
            return self.polygon(value["polygon"], f"{field}.polygon"), ()
        if "rectangle" in value:
            r, f = value["rectangle"], f"{field}.rectangle"
            w, h = self.length(r["width"], f"{f}.width"), self.length(r["height"], f"{f}.height")
            if "corner" in r:
                x0, y0 = self.point(r["corner"], f"{f}.corner")
            else:
                cx, cy = self.point(r.get("centre", [0, 0]), f"{f}.centre")
                x0, y0 = cx - w / 2, cy - h / 2
            return _rectangle(x0, y0, w, h), ()
        if "regular_polygon" in value:
            r, f = value["regular_polygon"], f"{field}.regular_polygon"
            cx, cy = self.point(r.get("centre", [0, 0]), f"{f}.centre")
            pts = regular_polygon_points(r["sides"], self.length(r["radius"], f"{f}.radius"))
            return tuple((x + cx, y + cy) for x, y in pts), ()
        r, f = value["l_shape"], f"{field}.l_shape"
        w, h = self.length(r["width"], f"{f}.width"), self.length(r["height"], f"{f}.height")
        t = self.length(r["thickness"], f"{f}.thickness")
        tu = self.length(r.get("upright_thickness", r["thickness"]), f"{f}.upright_thickness")
        if tu >= w or t >= h:
            raise self.fail(f, "the thicknesses must be less than the width and the height")
        x0, y0 = self.point(r.get("corner", [0, 0]), f"{f}.corner")
        pts = ((0, 0), (w, 0), (w, t), (tu, t), (tu, h), (0, h))
        names = (("foot_top", 2), ("inner", 3))
        return tuple((x0 + x, y0 + y) for x, y in pts), names

    def in_frame(
        self,
        pts: tuple[Point, ...],
        frames: Mapping[str, ObservedPose],
        frame: str | None,
        field: str,
    ) -> tuple[Point, ...]:
        if frame is None:
            return pts
        pose = self.frame(frames, frame, field)
        return tuple(pose.apply(p) for p in pts)

    def frame(self, frames: Mapping[str, ObservedPose], name: str, field: str) -> ObservedPose:
        if name not in frames:
            known = ", ".join(frames) or "none"
            raise self.fail(f"{field}.frame", f"unknown frame {name!r} (frames here: {known})")
        return frames[name]

    def fixtures(
        self,
        items: Sequence[Mapping[str, Any]],
        field: str,
        frames: Mapping[str, ObservedPose] | None = None,
    ) -> tuple[Fixture, ...]:
        out = []
        for i, f in enumerate(items):
            fi = f"{field}[{i}]"
            built = self.attempt(self.shape, f, fi)
            if built is None:
                continue
            pts, names = built
            if f.get("frame") is not None:
                placed = self.attempt(self.in_frame, pts, frames or {}, f["frame"], fi)
                if placed is None:
                    continue
                pts = placed
            out.append(Fixture(f["name"], pts, names))
        self.unique([f["name"] for f in items], field)
        return tuple(out)

    def unique(self, names: list[str], field: str) -> None:
        for i, name in enumerate(names):
            if name in names[:i]:
                self.fail(f"{field}[{i}].name", f"duplicate name {name!r}")

    def table(self, name: str, value: Mapping[str, Any]) -> TableSpec:
        field = f"tables.{name}"
        frames = {}
        for fname, fv in value.get("frames", {}).items():
            ff = f"{field}.frames.{fname}"
            x, y = self.length(fv.get("x", 0), f"{ff}.x"), self.length(fv.get("y", 0), f"{ff}.y")
            theta = self.number(fv.get("theta", 0), f"{ff}.theta")
            pose = ObservedPose(x, y, theta, self.angle_unit)
            if pose.rotation is None:
                self.fail(
                    f"{ff}.theta",
                    "a frame's angle must be a multiple of 90 degrees (0 in radians), so that "
                    "it is exact",
                )
                continue
            frames[fname] = pose
        outline = value["outline"]
        if isinstance(outline, list):
            pts = self.polygon(outline, f"{field}.outline")
        else:
            pts = self.shape(outline, f"{field}.outline")[0]
        return TableSpec(
            name=name,
            origin=self.point(value["origin"], f"{field}.origin"),
            outline=pts,
            fixtures=self.fixtures(value.get("fixtures", []), f"{field}.fixtures", frames),
            frames=tuple(frames.items()),
        )

    # poses --------------------------------------------------------------------------------

    def edge(self, ref: str, ctx: _Context, field: str) -> tuple[Point, Point]:
        """The endpoints of a referenced edge ``body`` or ``body.edge`` (table frame)."""
        body, _, name = ref.rpartition(".") if ref not in ctx.bodies else (ref, "", "top")
        if not body:
            body, name = name, "top"
        if body not in ctx.bodies:
            known = ", ".join(ctx.bodies) or "none"
            hint = f"; {ctx.hint}" if ctx.hint else ""
            raise self.fail(
                field, f"unknown body {body!r} at the {ctx.where} (bodies: {known}{hint})"
            )
        pts, names = ctx.bodies[body]
        try:
            i = edge_of(pts, name, names)
        except SceneFileError as exc:
            raise self.fail(field, f"{body}: {exc}") from None
        return pts[i], pts[(i + 1) % len(pts)]

    def pose(self, value: Mapping[str, Any], field: str, ctx: _Context) -> ObservedPose:
        unit = self.angle_unit
        x = self.length(value.get("x", 0), f"{field}.x")
        y = self.length(value.get("y", 0), f"{field}.y")
        theta: Number = self.number(value.get("theta", 0), f"{field}.theta")
        rules = []
        if value.get("frame") is not None:
            frame = self.frame(ctx.frames, value["frame"], field)
            x, y = frame.apply((x, y))
            theta = frame.theta + theta
            rules.append(f"in frame {value['frame']}")
        rotation = _exact_turn(theta, unit)
        cs: tuple[Number, Number] = rotation or ObservedPose(0, 0, theta, unit).cos_sin()
        if "rest_on" in value:
            a, b = self.edge(value["rest_on"], ctx, f"{field}.rest_on")
            v = (b[0] - a[0], b[1] - a[1])
            normal = (v[1], -v[0])
            if "side" in value:
                if "theta" in value:
                    raise self.fail(f"{field}.theta", "give either theta or side (side sets it)")
                try:
                    i = edge_of(ctx.polygon, value["side"], ctx.edge_names)
                except SceneFileError as exc:
                    raise self.fail(f"{field}.side", str(exc)) from None
                p, q = ctx.polygon[i], ctx.polygon[(i + 1) % len(ctx.polygon)]
                u = (q[0] - p[0], q[1] - p[1])
                k2 = _dot(u, u) * _dot(v, v)
                k = _exact_sqrt(k2)
                cross = u[0] * v[1] - u[1] * v[0]
                if k is not None:
                    cs = (-_dot(u, v) / k, -cross / k)
                    rotation = cs  # type: ignore[assignment]
                else:
                    kf = math.sqrt(float(k2))
                    cs = (-float(_dot(u, v)) / kf, -float(cross) / kf)
                    rotation = None
                theta = _angle_of(cs, unit)
            c, s = cs
            world = [(c * px - s * py + x, s * px + c * py + y) for px, py in ctx.polygon]
            lam = (_dot(normal, a) - min(_dot(normal, w) for w in world)) / _dot(normal, normal)
            x, y = x + lam * normal[0], y + lam * normal[1]
            rules.append(
                f"rest_on {value['rest_on']}"
                + (f" side {value['side']}" if "side" in value else "")
            )
            if "touch" in value:
                a2, b2 = self.edge(value["touch"], ctx, f"{field}.touch")
                n2 = (b2[1] - a2[1], a2[0] - b2[0])
                along = _dot(n2, v)
                if along == 0 or (not isinstance(along, Fraction) and abs(along) < 1e-12):
                    raise self.fail(
                        f"{field}.touch",
                        f"{value['touch']} is parallel to {value['rest_on']}: sliding along "
                        "the resting edge never reaches it",
                    )
                world = [(c * px - s * py + x, s * px + c * py + y) for px, py in ctx.polygon]
                mu = (_dot(n2, a2) - min(_dot(n2, w) for w in world)) / along
                x, y = x + mu * v[0], y + mu * v[1]
                rules.append(f"touch {value['touch']}")
        if "offset" in value:
            dx, dy = self.point(value["offset"], f"{field}.offset")
            x, y = x + dx, y + dy
            rules.append(f"offset ({_num(dx)}, {_num(dy)})")
        if "turn" in value:
            t = value["turn"]
            about = t.get("about", "origin")
            c, s = cs
            if isinstance(about, list):
                cx, cy = self.point(about, f"{field}.turn.about")
            elif about == "origin":
                cx, cy = x, y
            else:
                i = int(about[1:])
                if i >= len(ctx.polygon):
                    raise self.fail(
                        f"{field}.turn.about",
                        f"vertex {about} does not exist (v0..v{len(ctx.polygon) - 1})",
                    )
                px, py = ctx.polygon[i]
                cx, cy = c * px - s * py + x, s * px + c * py + y
            if "until" in t:
                a3, b3 = self.edge(t["until"], ctx, f"{field}.turn.until")
                world = [(c * px - s * py + x, s * px + c * py + y) for px, py in ctx.polygon]
                rad = _first_touch(world, (cx, cy), (a3, b3), t["sense"] == "ccw")
                if rad is None:
                    raise self.fail(
                        f"{field}.turn.until",
                        f"turning {t['sense']} about {about} never touches {t['until']}",
                    )
                angle: Number = math.degrees(rad) if unit == "deg" else rad
            else:
                angle = self.number(t["angle"], f"{field}.turn.angle")
            turn = _exact_turn(angle, unit)
            tc, ts = turn or ObservedPose(0, 0, angle, unit).cos_sin()
            x, y = cx + tc * (x - cx) - ts * (y - cy), cy + ts * (x - cx) + tc * (y - cy)
            cs = (tc * c - ts * s, ts * c + tc * s)
            rotation = cs if (turn is not None and rotation is not None) else None  # type: ignore[assignment]
            theta = theta + angle
            how = f"{t['sense']} until {t['until']}" if "until" in t else f"{_num(angle)} {unit}"
            rules.append(f"turn {how} about {about}")
        if rotation is None and not isinstance(theta, Fraction):
            x, y = float(x), float(y)
        return ObservedPose(x, y, theta, unit, rotation, "; ".join(rules))

    # parts, robot, scene ------------------------------------------------------------------

    def part(self, value: Mapping[str, Any], field: str, ctx: _Context) -> PartSpec:
        polygon, names = self.shape(value, field)
        if "grasps" in value:
            grasps = tuple(
                Grasp(
                    self.length(g["x"], f"{field}.grasps[{i}].x"),
                    self.length(g["y"], f"{field}.grasps[{i}].y"),
                    self.jaw_angle(g.get("angle", 0), f"{field}.grasps[{i}].angle"),
                )
                for i, g in enumerate(value["grasps"])
            )
        else:
            cx, cy = _centroid(polygon)
            if not _shape(polygon).covers(shapely.Point(float(cx), float(cy))):
                raise self.fail(
                    f"{field}.grasps", "the centroid is off the part: give the grasp points"
                )
            grasps = (Grasp(cx, cy),)
        ctx.polygon, ctx.edge_names = polygon, names
        storage = self.pose(value["storage"], f"{field}.storage", ctx)
        return PartSpec(value["name"], polygon, grasps, storage, names)

    def jaw_angle(self, value: Any, field: str) -> Number:
        angle = self.number(value, field)
        return angle if self.angle_unit == "deg" else math.degrees(angle)

    def noise(self, value: Mapping[str, Any]) -> ObservationNoise:
        default = ObservationNoise()
        position = default.position
        if "position" in value:
            position = self.length(value["position"], "observation_noise.position")
        angle = default.angle
        if "angle" in value:
            angle = self.number(value["angle"], "observation_noise.angle")
            if self.angle_unit == "rad":
                angle = Fraction(math.degrees(angle))
        return ObservationNoise(position, angle)

    def robot(self, value: Mapping[str, Any]) -> RobotSpec:
        robot = RobotSpec(
            arm=value["arm"],
            safe_height=self.length(value["safe_height"], "robot.safe_height"),
            grasp_height=self.length(value["grasp_height"], "robot.grasp_height"),
            gripper_radius=(
                self.length(value["gripper_radius"], "robot.gripper_radius")
                if "gripper_radius" in value
                else Fraction(1, 4)
            ),
        )
        if robot.grasp_height >= robot.safe_height:
            raise self.fail(
                "robot.grasp_height",
                f"{float(robot.grasp_height)} must be below safe_height {float(robot.safe_height)}",
            )
        return robot

    def units(self, value: Any) -> tuple[str, str]:
        if isinstance(value, str):
            value = {"length": value}
        value = value or {}
        return value.get("length", "inch"), value.get("angle", "deg")

    def scene(self, data: Mapping[str, Any]) -> SceneSpec | None:
        length, angle = self.units(data.get("units"))
        self.scale, self.angle_unit = LENGTH_UNITS[length], angle
        robot = self.attempt(self.robot, data["robot"])
        tables = {
            n: self.attempt(self.table, n, data["tables"][n]) for n in ("parts_table", "work_table")
        }
        obstacles = self.fixtures(
            data.get("workspace", {}).get("obstacles", []), "workspace.obstacles"
        )
        if tables["parts_table"] is None or tables["work_table"] is None:
            return None
        parts_table, work_table = tables["parts_table"], tables["work_table"]
        raw_parts = data["parts"]
        self.unique([p["name"] for p in raw_parts], "parts")
        self.names_distinct(raw_parts, (parts_table, work_table))
        names = [p["name"] for p in raw_parts]
        bodies = {f.name: (f.polygon, f.edge_names) for f in parts_table.fixtures}
        parts: list[PartSpec] = []
        for i, p in enumerate(raw_parts):
            ctx = _Context(
                "parts table",
                dict(parts_table.frames),
                dict(bodies),
                hint="a storage pose may refer to fixtures and parts listed before it",
            )
            spec = self.attempt(self.part, p, f"parts[{i}]", ctx)
            if spec is not None:
                parts.append(spec)
                bodies[spec.name] = (_placed(spec, spec.storage), spec.edge_names)
        by_name = {p.name: p for p in parts}
        assembled = {f.name: (f.polygon, f.edge_names) for f in work_table.fixtures}
        observations: list[Observation] = []
        seen: list[str] = []
        for i, obs in enumerate(data["observations"]):
            field = f"observations[{i}].part"
            if obs["part"] not in names:
                self.fail(field, f"unknown part {obs['part']!r} (known: {', '.join(names)})")
                continue
            if obs["part"] in seen:
                self.fail(field, f"part {obs['part']!r} is observed twice")
                continue
            seen.append(obs["part"])
            pspec = by_name.get(obs["part"])
            if pspec is None:
                continue  # its own problem is reported already
            ctx = _Context(
                "work table",
                dict(work_table.frames),
                dict(assembled),
                pspec.polygon,
                pspec.edge_names,
                hint="an observation may refer to fixtures and parts assembled before it",
            )
            frames = [
                self.attempt(self.pose, f, f"observations[{i}].frames[{j}]", ctx)
                for j, f in enumerate(obs["frames"])
            ]
            if any(f is None for f in frames):
                continue
            observations.append(Observation(obs["part"], tuple(frames)))
            assembled[pspec.name] = (_placed(pspec, frames[-1]), pspec.edge_names)
        noise = self.attempt(self.noise, data.get("observation_noise", {}))
        if robot is None or noise is None or self.problems:
            return None
        return SceneSpec(
            robot=robot,
            parts_table=parts_table,
            work_table=work_table,
            obstacles=obstacles,
            parts=tuple(parts),
            observations=tuple(observations),
            source=self.source,
            units=(length, angle),
            observation_noise=noise,
        )

    def names_distinct(
        self, raw_parts: Sequence[Mapping[str, Any]], tables: Sequence[TableSpec]
    ) -> None:
        """Parts and fixtures share one name space (contacts name the bodies they touch)."""
        owners: dict[str, str] = {}
        for i, p in enumerate(raw_parts):
            owners.setdefault(p["name"], f"parts[{i}].name")
        for table in tables:
            for i, f in enumerate(table.fixtures):
                field = f"tables.{table.name}.fixtures[{i}].name"
                if f.name in owners:
                    self.fail(field, f"name {f.name!r} is already used by {owners[f.name]}")
                owners.setdefault(f.name, field)


#: A rotation ``turn: {until: ...}`` must turn by more than this (radians) before the
#: first touch: a vertex already on the edge's line does not stop it.
TURN_START_TOLERANCE = 1e-9


def _solve_turn(r: Point, n: Point, offset: float, ccw: bool) -> list[float]:
    """Angles φ (in the sense, in (0, 2π)) with ``n · R(φ) r + offset = 0``."""
    a = float(n[0] * r[0] + n[1] * r[1])
    b = float(n[1] * r[0] - n[0] * r[1])
    size = math.hypot(a, b)
    if size == 0 or abs(offset) > size:
        return []
    base, spread = math.atan2(b, a), math.acos(max(-1.0, min(1.0, -offset / size)))
    out = []
    for phi in (base + spread, base - spread):
        phi = phi % (2 * math.pi) if ccw else -((-phi) % (2 * math.pi))
        if abs(phi) > TURN_START_TOLERANCE:
            out.append(phi)
    return out


def _on_segment(p: Sequence[float], a: Point, b: Point) -> bool:
    d = (float(b[0] - a[0]), float(b[1] - a[1]))
    t = ((p[0] - float(a[0])) * d[0] + (p[1] - float(a[1])) * d[1]) / (d[0] ** 2 + d[1] ** 2)
    return -EDGE_AXIS_TOLERANCE <= t <= 1 + EDGE_AXIS_TOLERANCE


def _first_touch(
    world: Sequence[Point], centre: Point, edge: tuple[Point, Point], ccw: bool
) -> float | None:
    """The smallest turn (radians, signed by the sense) of the polygon ``world`` about
    ``centre`` at which a vertex of it meets the edge, or an end of the edge meets one
    of its sides; None if it never does."""
    (ax, ay), (bx, by) = edge
    cx, cy = float(centre[0]), float(centre[1])
    n = (float(by - ay), float(ax - bx))
    best: float | None = None

    def consider(phi: float) -> None:
        nonlocal best
        if best is None or abs(phi) < abs(best):
            best = phi

    for px, py in world:
        r = (float(px) - cx, float(py) - cy)
        for phi in _solve_turn(r, n, n[0] * (cx - float(ax)) + n[1] * (cy - float(ay)), ccw):
            hit = (
                cx + math.cos(phi) * r[0] - math.sin(phi) * r[1],
                cy + math.sin(phi) * r[0] + math.cos(phi) * r[1],
            )
            if _on_segment(hit, (ax, ay), (bx, by)):
                consider(phi)
    m = len(world)
    for q in edge:  # an end of the edge meets a side of the turning polygon
        r = (float(q[0]) - cx, float(q[1]) - cy)
        for i in range(m):
            p0, p1 = world[i], world[(i + 1) % m]
            side = (float(p1[1] - p0[1]), float(p0[0] - p1[0]))
            offset = side[0] * (cx - float(p0[0])) + side[1] * (cy - float(p0[1]))
            for psi in _solve_turn(r, side, offset, not ccw):
                hit = (
                    cx + math.cos(psi) * r[0] - math.sin(psi) * r[1],
                    cy + math.sin(psi) * r[0] + math.cos(psi) * r[1],
                )
                if _on_segment(hit, p0, p1):
                    consider(-psi)
    return best


def _angle_of(cs: tuple[Number, Number], unit: str) -> Number:
    """The angle of an exact or float rotation: an exact Fraction for a quarter turn."""
    for q, turn in enumerate([(1, 0), (0, 1), (-1, 0), (0, -1)]):
        if cs[0] == turn[0] and cs[1] == turn[1]:
            return (
                Fraction(90 * (q if q < 3 else -1))
                if unit == "deg"
                else (Fraction(0) if q == 0 else math.pi / 2 * (q if q < 3 else -1))
            )
    rad = math.atan2(float(cs[1]), float(cs[0]))
    return math.degrees(rad) if unit == "deg" else rad


def _centroid(points: Sequence[Point]) -> tuple[Fraction, Fraction]:
    """The exact area centroid of a polygon with rational vertices."""
    a = cx = cy = Fraction(0)
    n = len(points)
    for i in range(n):
        (x0, y0), (x1, y1) = points[i], points[(i + 1) % n]
        cross = Fraction(x0) * Fraction(y1) - Fraction(x1) * Fraction(y0)
        a += cross
        cx += (Fraction(x0) + Fraction(x1)) * cross
        cy += (Fraction(y0) + Fraction(y1)) * cross
    return cx / (3 * a), cy / (3 * a)


def _yaml_problem(exc: yaml.YAMLError) -> str:
    """One readable line: where the parser stopped and why (no echoed source excerpt)."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc)
    where = f"line {mark.line + 1} column {mark.column + 1}: " if mark is not None else ""
    return where + " ".join(problem.split())
