"""Scene files for Assembly Plan from Observation: YAML or JSON, schema-checked.

A scene file describes one observed assembly (paper section 4): the polygons of
the parts and of the fixed environment on the two tables, where each part is
stored on the parts table, its predefined grasp points, the robot's heights,
and, in assembly order, the observed key-frame poses of each manipulated part
at the work table (the last key frame is the final pose).

Loading is safe (``yaml.safe_load`` with duplicate keys refused; ``json`` with
NaN refused) and every file is validated against :data:`SCENE_SCHEMA` (JSON
Schema 2020-12), then checked for what a schema cannot say (unique and known
names, simple polygons, heights).  Any problem raises one
:class:`~apo_sym.errors.SceneFileError` whose message names the field, e.g.
``parts[1].polygon``, and says what was wrong.

Numbers are read exactly: a decimal ``0.1`` in the file becomes
``Fraction(1, 10)``, never the binary float nearest to it.

Layout (units are inches, angles degrees, counter-clockwise positive)::

    format: apo-sym-scene        # required, this exact string
    version: 1                   # required
    units: inch                  # optional, only "inch"
    robot:                       # required
      arm: 1                     #   manipulator number used in the program
      safe_height: 3.0           #   Z of free motion above everything
      grasp_height: 1.0          #   Z of the gripper when it holds a part on a table
      gripper_radius: 0.25       #   optional: the fingers' footprint around a grasp point
    workspace:                   # optional
      obstacles:                 #   tall obstacles between the tables (robot frame)
        - {name: column, polygon: [[x, y], ...]}
    tables:                      # required: both tables
      parts_table:
        origin: [x, y]           #   table frame origin in the robot frame
        outline: [[x, y], ...]   #   table top, table frame
        fixtures:                #   fixed environment on the table, table frame
          - {name: fence, polygon: [[x, y], ...]}
      work_table: {origin: ..., outline: ..., fixtures: [...]}
    parts:                       # required, at least one
      - name: part1
        polygon: [[x, y], ...]   #   part frame
        grasps: [{x: .., y: .., angle: ..}]   # part frame; angle of the gripper jaws
        storage: {x: .., y: .., theta: ..}    # pose on the parts table (table frame)
    observation_noise:           # optional: how far observed poses may be off (bounds)
      position: 0.005            #   inch, per coordinate (default 0.005)
      angle: 0.1                 #   degrees (default 0.1)
    observations:                # required: assembly order, one entry per part
      - part: part1
        frames:                  #   key-frame poses at the work table (table frame)
          - {x: .., y: .., theta: ..}

Examples
--------
>>> spec = scene_from_data(EXAMPLE_MINIMAL_SCENE)
>>> [p.name for p in spec.parts], spec.observations[0].final
(['block'], Pose(x=Fraction(2, 1), y=Fraction(1, 1), theta=0.0))
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from decimal import Decimal
from fractions import Fraction
from pathlib import Path
from typing import Any

import jsonschema
import jsonschema.exceptions
import shapely
import yaml

from apo_sym.errors import InvalidGeometryError, SceneFileError
from apo_sym.geometry.poses import Pose
from apo_sym.geometry.scene import validated_polygon

__all__ = [
    "EXAMPLE_MINIMAL_SCENE",
    "SCENE_FORMAT",
    "SCENE_SCHEMA",
    "Fixture",
    "Grasp",
    "Observation",
    "ObservationNoise",
    "PartSpec",
    "RobotSpec",
    "SceneSpec",
    "TableSpec",
    "load_scene_file",
    "parse_scene_text",
    "scene_from_data",
]

#: The value of a scene file's ``format`` field.
SCENE_FORMAT = "apo-sym-scene"

_NAME = {"type": "string", "pattern": "^[A-Za-z_][A-Za-z0-9_.-]*$"}
_POINT = {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}
_POLYGON = {"type": "array", "items": {"$ref": "#/$defs/point"}, "minItems": 3}
_POSE = {
    "type": "object",
    "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "theta": {"type": "number"}},
    "required": ["x", "y", "theta"],
    "additionalProperties": False,
}
_FIXTURE = {
    "type": "object",
    "properties": {"name": {"$ref": "#/$defs/name"}, "polygon": {"$ref": "#/$defs/polygon"}},
    "required": ["name", "polygon"],
    "additionalProperties": False,
}
_TABLE = {
    "type": "object",
    "properties": {
        "origin": {"$ref": "#/$defs/point"},
        "outline": {"$ref": "#/$defs/polygon"},
        "fixtures": {"type": "array", "items": {"$ref": "#/$defs/fixture"}},
    },
    "required": ["origin", "outline"],
    "additionalProperties": False,
}

#: JSON Schema (2020-12) of a scene file; see the module docstring for the layout.
SCENE_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "apo-sym scene file",
    "type": "object",
    "$defs": {
        "name": _NAME,
        "point": _POINT,
        "polygon": _POLYGON,
        "pose": _POSE,
        "fixture": _FIXTURE,
        "table": _TABLE,
    },
    "properties": {
        "format": {"const": SCENE_FORMAT},
        "version": {"const": 1},
        "units": {"const": "inch"},
        "robot": {
            "type": "object",
            "properties": {
                "arm": {"type": "integer", "minimum": 1},
                "safe_height": {"type": "number", "exclusiveMinimum": 0},
                "grasp_height": {"type": "number", "exclusiveMinimum": 0},
                "gripper_radius": {"type": "number", "minimum": 0},
            },
            "required": ["arm", "safe_height", "grasp_height"],
            "additionalProperties": False,
        },
        "workspace": {
            "type": "object",
            "properties": {"obstacles": {"type": "array", "items": {"$ref": "#/$defs/fixture"}}},
            "additionalProperties": False,
        },
        "tables": {
            "type": "object",
            "properties": {
                "parts_table": {"$ref": "#/$defs/table"},
                "work_table": {"$ref": "#/$defs/table"},
            },
            "required": ["parts_table", "work_table"],
            "additionalProperties": False,
        },
        "parts": {
            "type": "array",
            "minItems": 1,
            "items": {
                "type": "object",
                "properties": {
                    "name": {"$ref": "#/$defs/name"},
                    "polygon": {"$ref": "#/$defs/polygon"},
                    "grasps": {
                        "type": "array",
                        "minItems": 1,
                        "items": {
                            "type": "object",
                            "properties": {
                                "x": {"type": "number"},
                                "y": {"type": "number"},
                                "angle": {"type": "number"},
                            },
                            "required": ["x", "y"],
                            "additionalProperties": False,
                        },
                    },
                    "storage": {"$ref": "#/$defs/pose"},
                },
                "required": ["name", "polygon", "grasps", "storage"],
                "additionalProperties": False,
            },
        },
        "observation_noise": {
            "type": "object",
            "properties": {
                "position": {"type": "number", "exclusiveMinimum": 0},
                "angle": {"type": "number", "exclusiveMinimum": 0},
            },
            "additionalProperties": False,
        },
        "observations": {
            "type": "array",
            "minItems": 1,
            "items": {
                "type": "object",
                "properties": {
                    "part": {"$ref": "#/$defs/name"},
                    "frames": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/pose"}},
                },
                "required": ["part", "frames"],
                "additionalProperties": False,
            },
        },
    },
    "required": ["format", "version", "robot", "tables", "parts", "observations"],
    "additionalProperties": False,
}

_VALIDATOR = jsonschema.Draft202012Validator(SCENE_SCHEMA)

Point = tuple[Fraction, Fraction]


@dataclass(frozen=True)
class ObservationNoise:
    """How far an observed pose may be off: ``position`` (inch, per coordinate) and
    ``angle`` (degrees) bound the error of every observed and stored pose."""

    position: Fraction = Fraction(1, 200)
    angle: Fraction = Fraction(1, 10)


@dataclass(frozen=True)
class Grasp:
    """A predefined grasp point in the part frame; ``angle`` is the jaw direction (degrees)."""

    x: Fraction
    y: Fraction
    angle: Fraction = Fraction(0)


@dataclass(frozen=True)
class Fixture:
    """A named fixed polygon (table fixture or workspace obstacle)."""

    name: str
    polygon: tuple[Point, ...]


@dataclass(frozen=True)
class TableSpec:
    """A table: frame origin in the robot frame, top outline and fixtures (table frame)."""

    name: str
    origin: Point
    outline: tuple[Point, ...]
    fixtures: tuple[Fixture, ...]


@dataclass(frozen=True)
class PartSpec:
    """A part: polygon (part frame, counter-clockwise), grasp points and storage pose."""

    name: str
    polygon: tuple[Point, ...]
    grasps: tuple[Grasp, ...]
    storage: Pose


@dataclass(frozen=True)
class Observation:
    """The observed key frames of one manipulated part at the work table, in order."""

    part: str
    frames: tuple[Pose, ...]

    @property
    def final(self) -> Pose:
        """The last key frame: the observed final pose."""
        return self.frames[-1]


@dataclass(frozen=True)
class RobotSpec:
    """The manipulator: arm number, Z heights of free motion and of holding a part, and the
    radius of the fingers' footprint around a grasp point."""

    arm: int
    safe_height: Fraction
    grasp_height: Fraction
    gripper_radius: Fraction = Fraction(1, 4)


@dataclass(frozen=True)
class SceneSpec:
    """A validated scene file."""

    robot: RobotSpec
    parts_table: TableSpec
    work_table: TableSpec
    obstacles: tuple[Fixture, ...]
    parts: tuple[PartSpec, ...]
    observations: tuple[Observation, ...]
    source: str = "<data>"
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


# --- loading -----------------------------------------------------------------------------


class _StrictSafeLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that refuses duplicate mapping keys."""


def _construct_mapping(loader: _StrictSafeLoader, node: yaml.MappingNode, deep: bool = False):
    seen: set[Any] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_StrictSafeLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping
)


def _refuse_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number a scene may contain")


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
    if fmt == "json":
        try:
            data = json.loads(text, parse_float=Decimal, parse_constant=_refuse_constant)
        except (json.JSONDecodeError, ValueError) as exc:
            raise SceneFileError(f"{source}: malformed JSON: {exc}") from None
    elif fmt == "yaml":
        try:
            data = yaml.load(text, Loader=_StrictSafeLoader)
        except yaml.YAMLError as exc:
            raise SceneFileError(f"{source}: malformed YAML: {_yaml_problem(exc)}") from None
    else:
        raise SceneFileError(f"{source}: unknown scene format {fmt!r} (expected 'yaml' or 'json')")
    return scene_from_data(data, source=source)


def load_scene_file(path: str | Path) -> SceneSpec:
    """Read a scene file; ``.json`` files are JSON, everything else YAML.

    Raises
    ------
    SceneFileError
        The file is not valid (see :func:`parse_scene_text`).
    OSError
        The file cannot be read.
    """
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    fmt = "json" if path.suffix.lower() == ".json" else "yaml"
    return parse_scene_text(text, fmt, source=str(path))


def _field(path: Sequence[Any]) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def scene_from_data(data: Any, source: str = "<data>") -> SceneSpec:
    """Validate already-parsed scene data (dicts, lists, numbers) and build a :class:`SceneSpec`.

    Raises
    ------
    SceneFileError
        A schema violation or an inconsistent scene; the message names the field.
    """
    error = jsonschema.exceptions.best_match(_VALIDATOR.iter_errors(data))
    if error is not None:
        raise SceneFileError(f"{source}: {_field(error.absolute_path)}: {error.message}")
    return _Builder(source).scene(data)


class _Builder:
    """Turns schema-valid data into dataclasses, checking what the schema cannot."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, field: str, problem: str) -> SceneFileError:
        return SceneFileError(f"{self.source}: {field}: {problem}")

    def number(self, value: Any, field: str) -> Fraction:
        if isinstance(value, float) and not math.isfinite(value):
            raise self.fail(field, f"{value} is not a finite number")
        if isinstance(value, float):
            return Fraction(repr(value))  # the decimal written in the file, not the binary float
        if isinstance(value, Decimal) and not value.is_finite():
            raise self.fail(field, f"{value} is not a finite number")
        return Fraction(value)

    def point(self, value: Sequence[Any], field: str) -> Point:
        return (self.number(value[0], f"{field}[0]"), self.number(value[1], f"{field}[1]"))

    def pose(self, value: Mapping[str, Any], field: str) -> Pose:
        """A scene file's pose (angle in degrees) as a :class:`~apo_sym.geometry.poses.Pose`."""
        x, y, degrees = (self.number(value[k], f"{field}.{k}") for k in ("x", "y", "theta"))
        return Pose.from_degrees(x, y, degrees)

    def polygon(self, value: Sequence[Any], field: str) -> tuple[Point, ...]:
        pts = tuple(self.point(p, f"{field}[{i}]") for i, p in enumerate(value))
        try:
            return validated_polygon(field, pts)  # stored counter-clockwise
        except InvalidGeometryError as exc:
            problem = str(exc).removeprefix(f"part {field!r}").lstrip(" :")
            raise self.fail(field, problem) from None

    def fixtures(self, items: Sequence[Mapping[str, Any]], field: str) -> tuple[Fixture, ...]:
        out = tuple(
            Fixture(f["name"], self.polygon(f["polygon"], f"{field}[{i}].polygon"))
            for i, f in enumerate(items)
        )
        self.unique([f.name for f in out], field)
        return out

    def unique(self, names: list[str], field: str) -> None:
        for i, name in enumerate(names):
            if name in names[:i]:
                raise self.fail(f"{field}[{i}].name", f"duplicate name {name!r}")

    def table(self, name: str, value: Mapping[str, Any]) -> TableSpec:
        field = f"tables.{name}"
        return TableSpec(
            name=name,
            origin=self.point(value["origin"], f"{field}.origin"),
            outline=self.polygon(value["outline"], f"{field}.outline"),
            fixtures=self.fixtures(value.get("fixtures", []), f"{field}.fixtures"),
        )

    def part(self, value: Mapping[str, Any], field: str) -> PartSpec:
        grasps = tuple(
            Grasp(
                self.number(g["x"], f"{field}.grasps[{i}].x"),
                self.number(g["y"], f"{field}.grasps[{i}].y"),
                self.number(g.get("angle", 0), f"{field}.grasps[{i}].angle"),
            )
            for i, g in enumerate(value["grasps"])
        )
        return PartSpec(
            name=value["name"],
            polygon=self.polygon(value["polygon"], f"{field}.polygon"),
            grasps=grasps,
            storage=self.pose(value["storage"], f"{field}.storage"),
        )

    def noise(self, value: Mapping[str, Any]) -> ObservationNoise:
        default = ObservationNoise()
        return ObservationNoise(
            self.number(value.get("position", default.position), "observation_noise.position"),
            self.number(value.get("angle", default.angle), "observation_noise.angle"),
        )

    def robot(self, value: Mapping[str, Any]) -> RobotSpec:
        robot = RobotSpec(
            arm=value["arm"],
            safe_height=self.number(value["safe_height"], "robot.safe_height"),
            grasp_height=self.number(value["grasp_height"], "robot.grasp_height"),
            gripper_radius=self.number(value.get("gripper_radius", 0.25), "robot.gripper_radius"),
        )
        if robot.grasp_height >= robot.safe_height:
            raise self.fail(
                "robot.grasp_height",
                f"{float(robot.grasp_height)} must be below safe_height {float(robot.safe_height)}",
            )
        return robot

    def scene(self, data: Mapping[str, Any]) -> SceneSpec:
        parts = tuple(self.part(p, f"parts[{i}]") for i, p in enumerate(data["parts"]))
        self.unique([p.name for p in parts], "parts")
        names = [p.name for p in parts]
        observations = []
        for i, obs in enumerate(data["observations"]):
            field = f"observations[{i}].part"
            if obs["part"] not in names:
                raise self.fail(field, f"unknown part {obs['part']!r} (known: {', '.join(names)})")
            if obs["part"] in [o.part for o in observations]:
                raise self.fail(field, f"part {obs['part']!r} is observed twice")
            frames = tuple(
                self.pose(f, f"observations[{i}].frames[{j}]") for j, f in enumerate(obs["frames"])
            )
            observations.append(Observation(obs["part"], frames))
        spec = SceneSpec(
            robot=self.robot(data["robot"]),
            parts_table=self.table("parts_table", data["tables"]["parts_table"]),
            work_table=self.table("work_table", data["tables"]["work_table"]),
            obstacles=self.fixtures(
                data.get("workspace", {}).get("obstacles", []), "workspace.obstacles"
            ),
            parts=parts,
            observations=tuple(observations),
            source=self.source,
            observation_noise=self.noise(data.get("observation_noise", {})),
        )
        self.names_distinct(spec)
        self.placements(spec)
        return spec

    def placements(self, spec: SceneSpec) -> None:
        """Grasp points lie on their part; fixtures lie on their table's top."""
        for i, p in enumerate(spec.parts):
            shape = shapely.Polygon([(float(x), float(y)) for x, y in p.polygon])
            for j, g in enumerate(p.grasps):
                if not shape.covers(shapely.Point(float(g.x), float(g.y))):
                    raise self.fail(
                        f"parts[{i}].grasps[{j}]",
                        f"({float(g.x)}, {float(g.y)}) is outside the part {p.name!r}",
                    )
        for table in (spec.parts_table, spec.work_table):
            top = shapely.Polygon([(float(x), float(y)) for x, y in table.outline])
            for i, f in enumerate(table.fixtures):
                shape = shapely.Polygon([(float(x), float(y)) for x, y in f.polygon])
                if not top.buffer(1e-9).covers(shape):
                    raise self.fail(
                        f"tables.{table.name}.fixtures[{i}]",
                        f"{f.name!r} extends past the table's outline",
                    )

    def names_distinct(self, spec: SceneSpec) -> None:
        """Parts and fixtures share one name space (contacts name the bodies they touch)."""
        owners: dict[str, str] = {}
        for i, p in enumerate(spec.parts):
            owners[p.name] = f"parts[{i}].name"
        for table in (spec.parts_table, spec.work_table):
            for i, f in enumerate(table.fixtures):
                field = f"tables.{table.name}.fixtures[{i}].name"
                if f.name in owners:
                    raise self.fail(field, f"name {f.name!r} is already used by {owners[f.name]}")
                owners[f.name] = field


def _yaml_problem(exc: yaml.YAMLError) -> str:
    """One readable line: where the parser stopped and why (no echoed source excerpt)."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc)
    where = f"line {mark.line + 1} column {mark.column + 1}: " if mark is not None else ""
    return where + " ".join(problem.split())
