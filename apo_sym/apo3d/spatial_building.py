"""Building a spatial scene: ``space: 3d`` scene data to a :class:`SpatialSceneSpec`.

The entry points mirror the planar ones (:mod:`apo_sym.apo.scene_building`):
:func:`load_spatial_scene_file` reads a file (bounded, YAML or JSON, exact numbers,
:func:`apo_sym.apo.scene_reading.read_scene_data`), :func:`spatial_scene_from_data`
raises one :class:`~apo_sym.errors.SceneFileError` for the first problem, and
:func:`check_spatial_scene_data` lists every problem, one line each, naming the field.
Lengths become inches exactly (``units``), shapes exact solids
(:mod:`apo_sym.apo3d.spatial_shapes`), poses exact (:mod:`apo_sym.apo3d.spatial_rules`).

Examples
--------
>>> spec = spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE)
>>> [p.name for p in spec.parts], spec.observations[0].final.position
(['block'], (2.0, 1.0, 1.0))
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

from apo_sym._io import input_file
from apo_sym.apo.scene_reading import (
    _format_of,
    _Reader,
    _scene_file_text,
    read_scene_data,
)
from apo_sym.apo.scene_schema import LENGTH_UNITS, SCENE_FORMAT
from apo_sym.apo3d.spatial_rules import _Context, place
from apo_sym.apo3d.spatial_schema import SPACE_3D, _schema_problems
from apo_sym.apo3d.spatial_shapes import shape_pieces
from apo_sym.apo3d.spatial_spec import (
    SpatialObservation,
    SpatialPartSpec,
    SpatialRobotSpec,
    SpatialSceneSpec,
    SpatialTableSpec,
)
from apo_sym.errors import SceneFileError
from apo_sym.robot.program import STEP_DECIMALS
from apo_sym.solids import Solid

__all__ = [
    "EXAMPLE_SPATIAL_SCENE",
    "check_spatial_scene_data",
    "load_spatial_scene_file",
    "parse_spatial_scene_text",
    "spatial_scene_from_data",
]

#: A small valid spatial scene: a unit block put down on a base plate (tests and examples).
EXAMPLE_SPATIAL_SCENE: dict[str, Any] = {
    "format": SCENE_FORMAT,
    "version": 1,
    "space": SPACE_3D,
    "tables": {
        "parts_table": {
            "origin": [0, 0, 0],
            "solid": {"box": {"size": [10, 10, 1], "corner": [0, 0, -1]}},
        },
        "work_table": {
            "origin": [20, 0, 0],
            "solid": {"box": {"size": [10, 10, 1], "corner": [0, 0, -1]}},
            "fixtures": [{"name": "plate", "box": {"size": [6, 6, 0.5], "corner": [0, 0, 0]}}],
        },
    },
    "parts": [
        {
            "name": "block",
            "box": {"size": [1, 1, 1]},
            "storage": {"x": 3, "y": 3, "rest_on": "table"},
        }
    ],
    "observations": [
        {
            "part": "block",
            "frames": [{"x": 2, "y": 1, "z": 2}, {"x": 2, "y": 1, "rest_on": "plate.top"}],
        }
    ],
}


def load_spatial_scene_file(path: str | Path) -> SpatialSceneSpec:
    """Read a spatial scene file (``.json`` is JSON, anything else YAML); mesh paths are
    relative to its folder.

    Raises
    ------
    SceneFileError
        The file is not a valid spatial scene (the first problem).
    InvalidInputError
        *path* is not a file name (not a ``str`` or ``os.PathLike``, or empty).
    OSError
        The file cannot be read.
    """
    path = input_file(path, "scene file")
    return parse_spatial_scene_text(
        _scene_file_text(path), _format_of(path), str(path), path.parent
    )


def parse_spatial_scene_text(
    text: str, fmt: str = "yaml", source: str = "<text>", base: Path | None = None
) -> SpatialSceneSpec:
    """Parse and validate the text of a spatial scene file (see :func:`spatial_scene_from_data`)."""
    return spatial_scene_from_data(read_scene_data(text, fmt, source), source, base)


def spatial_scene_from_data(
    data: Any, source: str = "<data>", base: Path | None = None
) -> SpatialSceneSpec:
    """Validate parsed spatial scene data and build it, or raise its first problem.

    Raises
    ------
    SceneFileError
        A schema violation or an inconsistent scene; the message names the field.

    Examples
    --------
    >>> spatial_scene_from_data({"format": "apo-sym-scene", "version": 1}, "s")
    Traceback (most recent call last):
    ...
    apo_sym.errors.SceneFileError: s: (top level): 'space' is a required property
    """
    spec, problems = check_spatial_scene_data(data, source, base)
    if problems:
        raise SceneFileError(problems[0])
    assert spec is not None
    return spec


def check_spatial_scene_data(
    data: Any, source: str = "<data>", base: Path | None = None
) -> tuple[SpatialSceneSpec | None, list[str]]:
    """Every problem of spatial scene data, one line each, and the scene if it was built.

    Schema violations come first (all of them; the scene is not built then), then every
    inconsistency (unknown or duplicate names, degenerate shapes, bad meshes, rules that
    do not reach their face).

    >>> import copy
    >>> data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    >>> data["observations"][0]["frames"][1]["rest_on"] = "shelf"
    >>> print(check_spatial_scene_data(data, "s")[1][0])  # doctest: +ELLIPSIS
    s: observations[0].frames[1].rest_on: unknown body 'shelf' at the work table ...
    """
    schema = _schema_problems(data, source)
    if schema:
        return None, schema
    builder = _Builder(source, base or Path())
    spec = builder.scene(data)
    return (spec, []) if not builder.problems else (None, builder.problems)


class _Builder(_Reader):
    """Schema-valid data to dataclasses; every problem recorded, building goes on."""

    def __init__(self, source: str, base: Path) -> None:
        super().__init__(source)
        self.base = base

    def scene(self, data: Mapping[str, Any]) -> SpatialSceneSpec | None:
        units = data.get("units") or {}
        units = {"length": units} if isinstance(units, str) else units
        length, angle = units.get("length", "inch"), units.get("angle", "deg")
        self.scale, self.angle_unit = LENGTH_UNITS[length], angle
        tables = {
            n: self.attempt(self.table, n, data["tables"][n]) for n in ("parts_table", "work_table")
        }
        noise = self.attempt(self.noise, data.get("observation_noise", {}))
        robot = self.attempt(self.robot, data.get("robot", {}), length)
        self.names(data, tables.values())
        parts_table, work_table = tables["parts_table"], tables["work_table"]
        if parts_table is None or work_table is None:
            return None
        parts = self.parts(data["parts"], parts_table)
        observations = self.observations(data["observations"], parts, work_table, data["parts"])
        if self.problems or noise is None or robot is None:
            return None
        return SpatialSceneSpec(
            parts_table,
            work_table,
            tuple(parts),
            tuple(observations),
            self.source,
            (length, angle),
            noise,
            robot,
        )

    def robot(self, value: Mapping[str, Any], unit: str) -> SpatialRobotSpec:
        """The ``robot`` section; a field left out keeps the default."""
        given = {k: self.length(value[k], f"robot.{k}") for k in value}
        robot = SpatialRobotSpec(**given)
        if not Fraction(1, 10**STEP_DECIMALS) <= robot.resolution <= Fraction(1, 100):
            raise self.fail(
                "robot.resolution",
                f"{value['resolution']} {unit} is outside 1e-{STEP_DECIMALS} to 0.01 inch (the "
                "program's places; the check's pose and grasp tolerances are twice 0.01 inch, "
                "so a coarser robot is not supported)",
            )
        return robot

    def solid(self, name: str, value: Mapping[str, Any], field: str) -> Solid:
        return Solid(name, shape_pieces(self, value, field, self.base))

    def table(self, name: str, value: Mapping[str, Any]) -> SpatialTableSpec:
        field = f"tables.{name}"
        x, y, z = (self.length(v, f"{field}.origin[{i}]") for i, v in enumerate(value["origin"]))
        solid = self.solid("table", value["solid"], f"{field}.solid")
        fixtures = []
        for i, f in enumerate(value.get("fixtures", [])):
            fixture = self.attempt(self.fixture, f, f"{field}.fixtures[{i}]")
            if fixture is not None:
                fixtures.append(fixture)
        return SpatialTableSpec(name, (x, y, z), solid, tuple(fixtures))

    def fixture(self, value: Mapping[str, Any], field: str) -> Solid:
        solid = self.solid(value["name"], value, field)
        if "pose" not in value:
            return solid
        pose = {
            "z": 0,
            **value["pose"],
            "x": value["pose"].get("x", 0),
            "y": value["pose"].get("y", 0),
        }
        ctx = _Context("table", {}, solid, "")
        return solid.transformed(place(self, pose, f"{field}.pose", ctx).pose)

    def names(self, data: Mapping[str, Any], tables: Any) -> None:
        """Parts, fixtures and ``table`` share one name space per table (rules name bodies)."""
        parts = {"table": "the tables themselves"}
        for i, p in enumerate(data["parts"]):
            self.claim(parts, p["name"], f"parts[{i}].name")
        for key in ("parts_table", "work_table"):
            owners = dict(parts)
            for i, f in enumerate(data["tables"][key].get("fixtures", [])):
                self.claim(owners, f["name"], f"tables.{key}.fixtures[{i}].name")

    def claim(self, owners: dict[str, str], name: str, field: str) -> None:
        if name in owners:
            self.fail(field, f"name {name!r} is already used by {owners[name]}")
        owners.setdefault(name, field)

    def parts(
        self, raw: Sequence[Mapping[str, Any]], table: SpatialTableSpec
    ) -> list[SpatialPartSpec]:
        """The parts in order; a storage pose may refer to the parts stored before it."""
        bodies = table.bodies()
        out: list[SpatialPartSpec] = []
        for i, p in enumerate(raw):
            spec = self.attempt(self.part, p, f"parts[{i}]", bodies)
            if spec is not None:
                out.append(spec)
                bodies[spec.name] = spec.placed(spec.storage)
        return out

    def part(
        self, value: Mapping[str, Any], field: str, bodies: dict[str, Solid]
    ) -> SpatialPartSpec:
        solid = self.solid(value["name"], value, field)
        ctx = _Context(
            "parts table",
            dict(bodies),
            solid,
            "a storage pose may refer to the table, fixtures and parts listed before it",
        )
        return SpatialPartSpec(
            value["name"], solid, place(self, value["storage"], f"{field}.storage", ctx)
        )

    def observations(
        self,
        raw: Sequence[Mapping[str, Any]],
        parts: Sequence[SpatialPartSpec],
        table: SpatialTableSpec,
        data_parts: Sequence[Mapping[str, Any]],
    ) -> list[SpatialObservation]:
        """In assembly order; a key frame may refer to the parts assembled before it."""
        by_name = {p.name: p for p in parts}
        bodies = table.bodies()
        out: list[SpatialObservation] = []
        seen: list[str] = []
        for i, obs in enumerate(raw):
            field = f"observations[{i}].part"
            if obs["part"] in seen:
                self.fail(field, f"part {obs['part']!r} is observed twice")
                continue
            seen.append(obs["part"])
            part = by_name.get(obs["part"])
            if part is None:
                if obs["part"] not in [p["name"] for p in data_parts]:
                    self.fail(
                        field,
                        f"unknown part {obs['part']!r} (known: {', '.join(by_name) or 'none'})",
                    )
                continue
            ctx = _Context(
                "work table",
                dict(bodies),
                part.solid,
                "an observation may refer to the table, fixtures and parts assembled before it",
            )
            frames = [
                self.attempt(place, self, f, f"observations[{i}].frames[{j}]", ctx)
                for j, f in enumerate(obs["frames"])
            ]
            if any(f is None for f in frames):
                continue
            placed = tuple(f for f in frames if f is not None)
            out.append(SpatialObservation(part.name, placed))
            bodies[part.name] = part.placed(placed[-1])
        return out
