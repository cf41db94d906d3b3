"""Building a scene: schema-valid data to a :class:`~apo_sym.apo.scene_spec.SceneSpec`.

The entry points: :func:`load_scene_file` and :func:`parse_scene_text` read a
file or a text (:mod:`apo_sym.apo.scene_reading`), :func:`scene_from_data`
validates data against the schema (:mod:`apo_sym.apo.scene_schema`) and builds
the scene, raising one :class:`~apo_sym.errors.SceneFileError` for the first
problem; :func:`check_scene_data` lists *every* problem, one line each, adding
the geometric checks of :func:`~apo_sym.apo.scene_checks.scene_problems`.

The builder checks what a schema cannot say: unique and known names, simple
polygons (:mod:`apo_sym.apo.scene_shapes`), heights, frames, and the edges the
placement rules refer to (:mod:`apo_sym.apo.scene_rules`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

import shapely

from apo_sym._io import input_file
from apo_sym.apo.scene_checks import _shape, scene_problems
from apo_sym.apo.scene_reading import (
    _format_of,
    _num,
    _Reader,
    _scene_file_text,
    read_scene_data,
)
from apo_sym.apo.scene_rules import Body, _Context, _named_frame, _place
from apo_sym.apo.scene_schema import LENGTH_UNITS, _first_schema_problem, _schema_problems
from apo_sym.apo.scene_shapes import _centroid, _polygon, _shape_of
from apo_sym.apo.scene_spec import (
    Fixture,
    Grasp,
    Number,
    Observation,
    ObservationNoise,
    ObservedPose,
    PartSpec,
    Point,
    RobotSpec,
    SceneSpec,
    TableSpec,
    _placed,
)
from apo_sym.apo.units import scene_units
from apo_sym.errors import SceneFileError
from apo_sym.robot.program import STEP_DECIMALS

__all__ = ["check_scene_data", "load_scene_file", "parse_scene_text", "scene_from_data"]

_Bodies = dict[str, Body]


# --- the entry points ----------------------------------------------------------------------


def load_scene_file(path: str | Path) -> SceneSpec:
    """Read a scene file; ``.json`` files are JSON, everything else YAML.

    Raises
    ------
    SceneFileError
        The file is not valid (see :func:`parse_scene_text`).
    InvalidInputError
        *path* is not a file name (not a ``str`` or ``os.PathLike``, or empty).
    OSError
        The file cannot be read.
    """
    path = input_file(path, "scene file")
    return parse_scene_text(_scene_file_text(path), _format_of(path), source=str(path))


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


def scene_from_data(data: Any, source: str = "<data>") -> SceneSpec:
    """Validate already-parsed scene data (dicts, lists, numbers) and build a :class:`SceneSpec`.

    Raises
    ------
    SceneFileError
        A schema violation or an inconsistent scene (the first problem found);
        the message names the field.
    """
    if isinstance(data, dict) and "space" in data:  # the spatial family (apo_sym.apo3d)
        raise SceneFileError(
            f"{source}: a spatial scene (space: {data['space']}): the planner plans planar "
            "scenes only; `apo-sym validate` checks a spatial scene and "
            "apo_sym.apo3d.recognise_spatial reads its key frames"
        )
    problem = _first_schema_problem(data, source)
    if problem is not None:
        raise SceneFileError(problem)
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
    geometric checks of :func:`~apo_sym.apo.scene_checks.scene_problems`.

    Examples
    --------
    >>> import copy
    >>> from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE
    >>> data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    >>> data["parts"][0]["storage"] = {"x": 3, "y": 1, "theta": 0}     # sunk into the fence
    >>> data["parts"][0]["grasps"] = [{"x": 5, "y": 0}]                # off the part
    >>> spec, problems = check_scene_data(data, source="s")
    >>> print("\\n".join(problems))
    s: parts[0].grasps[0]: grasp point (5, 0) inch is not on the part
    s: parts[0].storage: block overlaps fence at the parts table (area 1 inch²)
    """
    schema = _schema_problems(data, source)
    if schema:
        return None, schema
    builder = _Builder(source)
    spec = builder.scene(data)
    if spec is None or builder.problems:
        return None, builder.problems
    return spec, scene_problems(spec)


# --- the builder ---------------------------------------------------------------------------


class _Builder(_Reader):
    """Turns schema-valid data into dataclasses, checking what the schema cannot.

    Every problem is recorded in :attr:`problems`; an item with a problem is
    skipped and building goes on, so that all problems are reported at once.
    """

    def scene(self, data: Mapping[str, Any]) -> SceneSpec | None:
        length, angle = self.units(data.get("units"))
        self.scale, self.angle_unit = LENGTH_UNITS[length], angle
        with scene_units(length):  # lengths in messages in the file's unit
            return self._scene(data, length, angle)

    def _scene(self, data: Mapping[str, Any], length: str, angle: str) -> SceneSpec | None:
        robot = self.attempt(self.robot, data["robot"])
        tables = {
            n: self.attempt(self.table, n, data["tables"][n]) for n in ("parts_table", "work_table")
        }
        obstacles = self.fixtures(
            data.get("workspace", {}).get("obstacles", []), "workspace.obstacles"
        )
        parts_table, work_table = tables["parts_table"], tables["work_table"]
        if parts_table is None or work_table is None:
            return None
        self.unique([p["name"] for p in data["parts"]], "parts")
        self.names_distinct(data["parts"], (parts_table, work_table))
        noise = self.attempt(self.noise, data.get("observation_noise", {}))
        friction = self.attempt(self.friction, data.get("friction"), "friction")
        parts = self.parts(data["parts"], parts_table, noise)
        observations = self.observations(data, parts, work_table, noise)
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
            friction=friction,
        )

    def units(self, value: Any) -> tuple[str, str]:
        if isinstance(value, str):
            value = {"length": value}
        value = value or {}
        return value.get("length", "inch"), value.get("angle", "deg")

    # tables -------------------------------------------------------------------------------

    def table(self, name: str, value: Mapping[str, Any]) -> TableSpec:
        field = f"tables.{name}"
        frames = self.table_frames(value.get("frames", {}), field)
        outline = value["outline"]
        if isinstance(outline, list):
            pts = _polygon(self, outline, f"{field}.outline")
        else:
            pts = _shape_of(self, outline, f"{field}.outline")[0]
        return TableSpec(
            name=name,
            origin=self.point(value["origin"], f"{field}.origin"),
            outline=pts,
            fixtures=self.fixtures(value.get("fixtures", []), f"{field}.fixtures", frames),
            frames=tuple(frames.items()),
        )

    def table_frames(self, value: Mapping[str, Any], field: str) -> dict[str, ObservedPose]:
        """A table's named frames; one whose rotation is inexact is a problem."""
        frames = {}
        for fname, fv in value.items():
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
        return frames

    def fixtures(
        self,
        items: Sequence[Mapping[str, Any]],
        field: str,
        frames: Mapping[str, ObservedPose] | None = None,
    ) -> tuple[Fixture, ...]:
        out = []
        for i, f in enumerate(items):
            fi = f"{field}[{i}]"
            built = self.attempt(_shape_of, self, f, fi)
            if built is None:
                continue
            pts, names = built
            axes: tuple[Number, Number] = (1, 0)
            if f.get("frame") is not None:
                placed = self.attempt(self.in_frame, pts, frames or {}, f["frame"], fi)
                if placed is None:
                    continue
                pts, axes = placed, (frames or {})[f["frame"]].cos_sin()
            friction = self.attempt(self.friction, f.get("friction"), f"{fi}.friction")
            out.append(Fixture(f["name"], pts, names, friction, axes))
        self.unique([f["name"] for f in items], field)
        return tuple(out)

    def in_frame(
        self, pts: tuple[Point, ...], frames: Mapping[str, ObservedPose], frame: str, field: str
    ) -> tuple[Point, ...]:
        pose = _named_frame(self, frames, frame, field)
        return tuple(pose.apply(p) for p in pts)

    def unique(self, names: list[str], field: str) -> None:
        for i, name in enumerate(names):
            if name in names[:i]:
                self.fail(f"{field}[{i}].name", f"duplicate name {name!r}")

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

    # parts ---------------------------------------------------------------------------------

    def parts(
        self,
        raw_parts: Sequence[Mapping[str, Any]],
        table: TableSpec,
        noise: ObservationNoise | None,
    ) -> list[PartSpec]:
        """The parts in order; a storage pose may refer to the parts stored before it
        (each as the planner localises it, beside the fixtures)."""
        bodies: _Bodies = {f.name: (f.polygon, f.edge_names, f.axes) for f in table.fixtures}
        parts: list[PartSpec] = []
        for i, p in enumerate(raw_parts):
            ctx = _Context(
                "parts table",
                dict(table.frames),
                dict(bodies),
                hint="a storage pose may refer to fixtures and parts listed before it",
                localised=frozenset(s.name for s in parts),
            )
            spec = self.attempt(self.part, p, f"parts[{i}]", ctx)
            if spec is not None:
                parts.append(spec)
                bodies[spec.name] = (
                    _localised(spec, spec.storage, _fixtures(table), noise),
                    spec.edge_names,
                    _axes(table, p["storage"]),
                )
        return parts

    def part(self, value: Mapping[str, Any], field: str, ctx: _Context) -> PartSpec:
        polygon, names = _shape_of(self, value, field)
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
        storage = _place(self, value["storage"], f"{field}.storage", ctx)
        friction = self.friction(value.get("friction"), f"{field}.friction")
        return PartSpec(value["name"], polygon, grasps, storage, names, friction)

    def jaw_angle(self, value: Any, field: str) -> Number:
        angle = self.number(value, field)
        return angle if self.angle_unit == "deg" else math.degrees(angle)

    # observations, robot, noise, friction --------------------------------------------------

    def observations(
        self,
        data: Mapping[str, Any],
        parts: Sequence[PartSpec],
        table: TableSpec,
        noise: ObservationNoise | None,
    ) -> list[Observation]:
        """The observations in assembly order; a key frame may refer to the parts
        assembled before it (each in its final pose as the planner localises it, so
        that a snap onto it does not add that part's observation error to its own)."""
        names = [p["name"] for p in data["parts"]]
        by_name = {p.name: p for p in parts}
        assembled: _Bodies = {f.name: (f.polygon, f.edge_names, f.axes) for f in table.fixtures}
        environment = _fixtures(table)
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
                dict(table.frames),
                dict(assembled),
                pspec.polygon,
                pspec.edge_names,
                hint="an observation may refer to fixtures and parts assembled before it",
                localised=frozenset(seen[:-1]),
            )
            frames = [
                self.attempt(_place, self, f, f"observations[{i}].frames[{j}]", ctx)
                for j, f in enumerate(obs["frames"])
            ]
            if any(f is None for f in frames):
                continue
            observations.append(Observation(obs["part"], tuple(frames)))
            final = _localised(pspec, frames[-1], environment, noise)
            assembled[pspec.name] = (final, pspec.edge_names, _axes(table, obs["frames"][-1]))
            environment = [*environment, _part(pspec.name, final)]
        return observations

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
            max_penetration=(
                self.length(value["max_penetration"], "robot.max_penetration")
                if "max_penetration" in value
                else Fraction(1, 100)
            ),
            resolution=(
                self.length(value["resolution"], "robot.resolution")
                if "resolution" in value
                else Fraction(1, 100)
            ),
        )
        unit = next(name for name, inches in LENGTH_UNITS.items() if inches == self.scale)
        if not Fraction(1, 10**STEP_DECIMALS) <= robot.resolution <= Fraction(1, 100):
            raise self.fail(
                "robot.resolution",
                f"{_num(self.number(value['resolution'], 'robot.resolution'))} {unit} is "
                f"outside 1e-{STEP_DECIMALS} to 0.01 inch "
                "(the program's places; the planner's motion thresholds are half of 0.01 "
                "inch, so a coarser robot is not supported)",
            )
        if robot.grasp_height >= robot.safe_height:
            raise self.fail(
                "robot.grasp_height",
                f"{_num(robot.grasp_height / self.scale)} {unit} must be below safe_height "
                f"{_num(robot.safe_height / self.scale)} {unit}",
            )
        return robot

    def friction(self, value: Any, field: str) -> Fraction | None:
        """A Coulomb friction coefficient (the schema makes it a number >= 0), None when
        not given."""
        return None if value is None else self.number(value, field)


# --- the bodies later poses snap to --------------------------------------------------------


def _axes(table: TableSpec, pose: Mapping[str, Any]) -> tuple[Number, Number]:
    """The ``(cos, sin)`` of the frame a pose is written in: its named frame's, or the
    table's; a placed part's ``top`` faces that frame's up."""
    frame = pose.get("frame")
    return dict(table.frames)[frame].cos_sin() if frame is not None else (1, 0)


def _part(name: str, polygon: Sequence[Point]) -> Any:
    from apo_sym.geometry.scene import Part

    return Part(name, list(polygon))


def _fixtures(table: TableSpec) -> list[Any]:
    return [_part(f.name, f.polygon) for f in table.fixtures]


def _localised(
    spec: PartSpec, pose: ObservedPose, environment: Sequence[Any], noise: ObservationNoise | None
) -> tuple[Point, ...]:
    """The polygon of ``spec`` at ``pose`` as the planner localises it among
    ``environment`` (:func:`~apo_sym.apo.recognition.recognise`), or as written when it
    cannot be localised (the planner then refuses that pose and says why)."""
    from apo_sym.apo.recognition import recognise  # recognition reads scene specs
    from apo_sym.errors import ApoSymError

    try:
        frame = recognise(
            _part(spec.name, spec.polygon), pose.as_pose(), environment, noise=noise, near=False
        )
    except ApoSymError:
        return _placed(spec, pose)
    return tuple(frame.part.world)
