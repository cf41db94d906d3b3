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
``Fraction(1, 10)``, never the binary float nearest to it.  A number must be below
``1e12`` in magnitude with at most 30 decimal places (so ``1e999999999`` is refused
at once rather than expanded), and a file is at most 1 MiB, 100 levels deep and
100,000 values (YAML aliases counted at every use).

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
    observations:                # required: assembly order, one entry per part
      - part: part1
        frames:                  #   key-frame poses at the work table (table frame)
          - {x: .., y: .., theta: ..}

Examples
--------
>>> spec = scene_from_data(EXAMPLE_MINIMAL_SCENE)
>>> [p.name for p in spec.parts], spec.observations[0].final
(['block'], ObservedPose(x=Fraction(2, 1), y=Fraction(1, 1), theta=Fraction(0, 1)))
"""

from __future__ import annotations

import json
import math
import sys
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

from apo_sym.errors import SceneFileError

__all__ = [
    "EXAMPLE_MINIMAL_SCENE",
    "SCENE_DECIMALS_LIMIT",
    "SCENE_FORMAT",
    "SCENE_NUMBER_DIGITS",
    "SCENE_SCHEMA",
    "SCENE_SIZE_LIMIT",
    "SCENE_VALUES_LIMIT",
    "Fixture",
    "Grasp",
    "Observation",
    "ObservedPose",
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
#: Largest scene file read (bytes, or characters of a text).
SCENE_SIZE_LIMIT = 2**20
#: Most values in a scene (YAML aliases counted at every use: no "billion laughs").
SCENE_VALUES_LIMIT = 100_000
#: Scene numbers are below ``10**SCENE_NUMBER_DIGITS`` in magnitude.
SCENE_NUMBER_DIGITS = 12
#: Most decimal places of a scene number.
SCENE_DECIMALS_LIMIT = 30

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
class ObservedPose:
    """A planar pose: position ``(x, y)`` in inches and angle ``theta`` in degrees (CCW)."""

    x: Fraction
    y: Fraction
    theta: Fraction

    def as_floats(self) -> tuple[float, float, float]:
        """``(x, y, theta_radians)`` as floats."""
        return float(self.x), float(self.y), math.radians(self.theta)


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
    storage: ObservedPose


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
        if not isinstance(key, str | int | float | bool | None):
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
    check_structure(data, source, values_limit=SCENE_VALUES_LIMIT)
    return scene_from_data(data, source=source)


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
    text = read_text_limited(path, SCENE_SIZE_LIMIT, "scene file")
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
        message = error.message if len(error.message) <= 300 else error.message[:280] + " ..."
        raise SceneFileError(f"{source}: {_field(error.absolute_path)}: {message}")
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
            value = Decimal(repr(value))  # the decimal written in the file, not the binary float
        if isinstance(value, Decimal):
            if not value.is_finite():
                raise self.fail(field, f"{value} is not a finite number")
            # bound the size before converting: Fraction(Decimal("1e999999999")) would not end
            if not value.is_zero() and value.adjusted() > SCENE_NUMBER_DIGITS:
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

    def point(self, value: Sequence[Any], field: str) -> Point:
        return (self.number(value[0], f"{field}[0]"), self.number(value[1], f"{field}[1]"))

    def pose(self, value: Mapping[str, Any], field: str) -> ObservedPose:
        return ObservedPose(*(self.number(value[k], f"{field}.{k}") for k in ("x", "y", "theta")))

    def polygon(self, value: Sequence[Any], field: str) -> tuple[Point, ...]:
        pts = tuple(self.point(p, f"{field}[{i}]") for i, p in enumerate(value))
        if len(set(pts)) != len(pts):
            raise self.fail(field, "repeats a vertex (a polygon lists each vertex once)")
        shape = shapely.Polygon([(float(x), float(y)) for x, y in pts])
        if not shape.is_valid:
            reason = shapely.is_valid_reason(shape)
            raise self.fail(field, f"is not a simple polygon ({reason})")
        if shape.area == 0:
            raise self.fail(field, "has zero area")
        if not shape.exterior.is_ccw:
            pts = pts[::-1]  # stored counter-clockwise
        return pts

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
        )
        self.names_distinct(spec)
        return spec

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
