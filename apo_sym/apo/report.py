"""The plan as self-describing JSON, and the JSON Schema it follows.

:func:`plan_report` turns a planning result -- the
:class:`~apo_sym.apo.taskmodel.TaskModel`, the robot
:class:`~apo_sym.robot.program.Program` and the
:class:`~apo_sym.apo.execution.ExecutionReport` of the check, whichever of them
exist -- into plain JSON data that a program can consume without reading this
code: a format name and :data:`PLAN_SCHEMA_VERSION`, the units stated once
(the scene file's length unit and degree, every pose in the robot frame; the
program's positions stay in the robot's inches), named fields instead of
positional lists, part poses and gripper poses labelled as such, per key frame
the recognised contacts, the localisation correction (observed against
localised pose) and the readings near it, per transition its motion, the robot program, the check's
verdict and worst penetration, and, when something failed, an ``error`` object
saying at which stage and where it stopped (what was done before is kept).

:data:`PLAN_SCHEMA` is the JSON Schema (2020-12) of that data; ``apo-sym plan
--schema`` prints it and the tests validate every example's output against it.

Examples
--------
>>> import jsonschema
>>> from apo_sym.apo.scenefile import scene_from_data, EXAMPLE_MINIMAL_SCENE
>>> from apo_sym.apo.plan import plan_scene
>>> model = plan_scene(scene_from_data(EXAMPLE_MINIMAL_SCENE))
>>> data = plan_report(model=model, checked=False)
>>> jsonschema.validate(data, PLAN_SCHEMA)
>>> data["units"], data["check"]["verdict"]
({'length': 'inch', 'angle': 'deg', 'frame': 'robot'}, 'skipped')
>>> frame = data["parts"][0]["key_frames"][-1]
>>> frame["state"], [c["touches"] for c in frame["contacts"]]
('A1', ['base', 'base'])
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from apo_sym.apo.decisions import NearDecision
from apo_sym.apo.execution import ExecutionReport
from apo_sym.apo.recognition import KeyFrame
from apo_sym.apo.scene_schema import LENGTH_UNITS
from apo_sym.apo.scenefile import Grasp, SceneSpec, TableSpec
from apo_sym.apo.tables import table_origin, table_to_robot
from apo_sym.apo.taskmodel import Basis, GlobalMove, PartTask, Stage, Step, TaskModel
from apo_sym.exact import rational_str
from apo_sym.geometry.poses import Pose, apply_pose, compose
from apo_sym.geometry.simulate import Rotation, Translation
from apo_sym.robot.program import Program, emit, program_to_json

__all__ = [
    "PLAN_FORMAT",
    "PLAN_SCHEMA",
    "PLAN_SCHEMA_VERSION",
    "REPORT_DIGITS",
    "error_object",
    "plan_report",
]

#: The ``format`` field of the plan's JSON.
PLAN_FORMAT = "apo-sym-plan"
#: Version of :data:`PLAN_SCHEMA`; raised on any incompatible change of the layout.
PLAN_SCHEMA_VERSION = 4
#: Floats in the JSON are rounded to this many decimals (1e-9 of its length unit, far
#: below the robot's 0.01 inch steppers); exact values are given as rational strings besides.
REPORT_DIGITS = 9

#: The stages of ``apo-sym plan``, in order; an error object names the one that failed.
STAGES = ("load", "recognition", "program", "plot", "check", "physics", "output")


def _r(v: float) -> float:
    out = round(float(v), REPORT_DIGITS)
    return 0.0 if out == 0 else out


def _xy(p: Sequence[float], k: float = 1.0) -> dict[str, float]:
    """A point (inch) in the report's length unit, ``k`` of them per inch; a unit vector
    with the default ``k``."""
    return {"x": _r(p[0] * k), "y": _r(p[1] * k)}


def _pose(p: Pose, k: float) -> dict[str, float]:
    return {"x": _r(p[0] * k), "y": _r(p[1] * k), "theta": _r(math.degrees(p[2]))}


def _gripper(part_pose: Pose, grasp: Grasp, k: float) -> dict[str, float]:
    """The tool pose holding ``grasp`` of a part at ``part_pose`` (robot frame)."""
    g = Pose(float(grasp.x), float(grasp.y), math.radians(float(grasp.angle)))
    return _pose(compose(part_pose, g), k)


def _per_inch(scene: SceneSpec | None) -> Fraction:
    """Length units of the report per inch: the scene file's unit (inch without a scene)."""
    return 1 / LENGTH_UNITS[scene.units[0]] if scene is not None else Fraction(1)


def _contacts(frame: KeyFrame, table: TableSpec, part: str, k: float) -> list[dict[str, Any]]:
    ox, oy = table_origin(table)
    out = []
    for exact, d in zip(frame.contacts, frame.features, strict=True):
        px, py = (float(v) for v in exact.point)
        nx, ny = (float(v) for v in exact.normal)
        norm = math.hypot(nx, ny)
        other = d.edge_part if d.vertex_owner == "object" else d.vertex_part
        out.append(
            {
                "point": _xy((px + ox, py + oy), k),
                "normal": {"x": _r(nx / norm), "y": _r(ny / norm)},
                "touches": other,
                "kind": (
                    f"vertex {d.vertex_index} of {part} on edge {d.edge_index} of {other}"
                    if d.vertex_owner == "object"
                    else f"vertex {d.vertex_index} of {other} on edge {d.edge_index} of {part}"
                ),
            }
        )
    return out


def _correction(frame: KeyFrame, part_polygon: Sequence, k: float) -> dict[str, float]:
    """Observed -> localised: the pose change and the largest vertex displacement."""
    pts = [(float(x), float(y)) for x, y in part_polygon]
    a, b = apply_pose(frame.observed, pts), apply_pose(frame.localised, pts)
    moved = max(math.dist(p, q) for p, q in zip(a, b, strict=True))
    return {
        "dx": _r((frame.localised[0] - frame.observed[0]) * k),
        "dy": _r((frame.localised[1] - frame.observed[1]) * k),
        "dtheta": _r(
            math.degrees(math.remainder(frame.localised[2] - frame.observed[2], math.tau))
        ),
        "max_vertex_displacement": _r(moved * k),
    }


def _key_frame(
    frame: KeyFrame, table: TableSpec, task: PartTask, label: str, unit: Fraction
) -> dict[str, Any]:
    ox, oy = table.origin
    k = float(unit)
    return {
        "label": label,
        "table": table.name,
        "state": frame.state.value,
        "observed_part_pose": _pose(table_to_robot(frame.observed, table), k),
        "localised_part_pose": _pose(table_to_robot(frame.localised, table), k),
        "exact_part_pose": {
            "x": rational_str((frame.pose.x + Fraction(ox)) * unit),
            "y": rational_str((frame.pose.y + Fraction(oy)) * unit),
            "cos": rational_str(frame.pose.cos),
            "sin": rational_str(frame.pose.sin),
        },
        "gripper_pose": _gripper(table_to_robot(frame.localised, table), task.grasp, k),
        "correction": _correction(frame, task.part.polygon, k),
        "contacts": _contacts(frame, table, task.part.name, k),
        "near_readings": [
            {
                "state": None if r.state is None else r.state.value,
                "contacts": r.contacts,
                "cost": _r(r.cost),
                "touches": list(r.touches),
            }
            for r in frame.near
        ],
    }


def _motion(step: Step, grasp: Grasp, k: float) -> dict[str, Any]:
    m = step.motion
    out: dict[str, Any] = {
        "part_start": _pose(step.start, k),
        "part_end": _pose(step.end, k),
        "gripper_start": _gripper(step.start, grasp, k),
        "gripper_end": _gripper(step.end, grasp, k),
    }
    if isinstance(m, Translation):
        out = {
            "kind": "translation",
            "direction": _xy(m.direction),
            "distance": _r(m.distance * k),
        } | out
    elif isinstance(m, Rotation):
        out = {
            "kind": "rotation",
            "sense": m.sense.name,
            "centre": _xy([float(v) for v in m.centre], k),
            "angle": _r(math.degrees(m.angle)),
            "centre_source": step.centre_source,
            "executed_centre": None
            if step.executed_centre is None
            else _xy(step.executed_centre, k),
        } | out
    else:
        assert isinstance(m, GlobalMove)
        out = {"kind": "global", "gripper_waypoints": [_xy(p, k) for p in m.waypoints]} | out
    return out


def _near_motion(near: NearDecision, k: float) -> dict[str, Any]:
    """A motion decision a larger observation error could flip; a displacement in the
    report's length unit (``k`` per inch), an angle in degrees."""
    scale = k if near.quantity == "displacement" else 1.0
    return {
        "from_frame": near.frames[0],
        "to_frame": near.frames[1],
        "planned": near.planned,
        "alternative": near.alternative,
        "quantity": near.quantity,
        "observed": _r(near.observed * scale),
        "threshold": _r(near.threshold * scale),
        "limit": _r(near.limit * scale),
    }


def _task(task: PartTask, scene: SceneSpec) -> dict[str, Any]:
    unit = _per_inch(scene)
    k = float(unit)
    frames = [
        _key_frame(f, scene.work_table, task, f"observation {j}", unit)
        for j, f in enumerate(task.frames)
    ]
    return {
        "name": task.part.name,
        "grasp": {
            "x": _r(task.grasp.x * unit),
            "y": _r(task.grasp.y * unit),
            "angle": _r(task.grasp.angle),
            "frame": "part",
        },
        "storage": _key_frame(task.storage, scene.parts_table, task, "storage", unit),
        "key_frames": frames,
        "final_state": task.final.state.value,
        "near_motions": [_near_motion(n, k) for n in task.near_motions],
        "transitions": [
            {
                "stage": s.stage.value,
                "from": s.source.value,
                "to": s.target.value,
                "label": s.label,
                "macro": s.macro,
                "basis": s.basis.value,
                "motion": _motion(s, task.grasp, k),
            }
            for s in task.steps
        ],
    }


_WHERE = re.compile(r"^(?:(?P<source>[^:]+): )?(?P<field>[A-Za-z_]+(?:\[\d+\]|\.[A-Za-z_]+)*): ")


def error_object(stage: str, exc: BaseException) -> dict[str, Any]:
    """The JSON error object: the stage, the error's class, its message and, when the
    message names one, the field of the scene file (e.g. ``observations[1].frames[0]``)
    or the program command where it stopped.

    >>> from apo_sym.errors import SceneFileError
    >>> e = error_object("load", SceneFileError("s.yaml: parts[0].polygon: has zero area"))
    >>> e["stage"], e["type"], e["field"]
    ('load', 'SceneFileError', 'parts[0].polygon')
    """
    message = str(exc)
    out: dict[str, Any] = {"stage": stage, "type": type(exc).__name__, "message": message}
    command = re.match(r"^program command (\d+): ", message)
    if command:
        out["command"] = int(command.group(1))
        return out
    where = _WHERE.match(message)
    if where and where.group("field") not in ("global path",):
        field = where.group("field")
        if re.match(r"^(parts|observations|tables|robot|workspace|units)\b", field):
            out["field"] = field
    return out


def plan_report(
    scene: SceneSpec | None = None,
    *,
    model: TaskModel | None = None,
    program: Program | None = None,
    execution: ExecutionReport | None = None,
    dialect: str = "robotworld",
    checked: bool = True,
    error: dict[str, Any] | None = None,
    file: str | None = None,
) -> dict[str, Any]:
    """The plan as JSON data following :data:`PLAN_SCHEMA`.

    Parameters
    ----------
    scene
        The scene (taken from ``model`` when omitted).
    model, program, execution
        What planning produced, as far as it got; a missing piece is ``null``.
    dialect
        The dialect of the program text (:func:`apo_sym.robot.program.emit`).
    checked
        False when the check was skipped on request (verdict ``"skipped"``); when
        True and there is no ``execution``, the verdict is ``"not run"`` (an
        earlier stage failed).
    error
        An :func:`error_object` when a stage failed.
    file
        The scene file's name.

    Examples
    --------
    A scene that failed to load: no scene, no parts, the error and where it stopped.

    >>> from apo_sym.errors import SceneFileError
    >>> error = error_object("load", SceneFileError("s.yaml: robot.arm: 0 is less than 1"))
    >>> data = plan_report(error=error, file="s.yaml")
    >>> data["status"], data["scene"], data["error"]["field"], data["check"]["verdict"]
    ('error', None, 'robot.arm', 'not run')
    """
    scene = scene if scene is not None else (model.scene if model is not None else None)
    if error is not None and error["stage"] == "check":
        verdict = "failed"
    elif execution is not None:
        verdict = "passed"
    elif not checked:
        verdict = "skipped"
    else:
        verdict = "not run"
    k = float(_per_inch(scene))
    check: dict[str, Any] = {"verdict": verdict}
    if execution is not None:
        check |= {
            "motions_checked": execution.motions,
            "worst_penetration": _r(execution.worst_penetration * k),
            "allowed_penetration": _r(execution.allowed_penetration * k),
            "final_states": {k: v.value for k, v in execution.final_states.items()},
        }
    return {
        "format": PLAN_FORMAT,
        "schema_version": PLAN_SCHEMA_VERSION,
        "units": {
            "length": "inch" if scene is None else scene.units[0],
            "angle": "deg",
            "frame": "robot",
        },
        "scene": None
        if scene is None
        else {
            "file": file if file is not None else scene.source,
            "written_in": {"length": scene.units[0], "angle": scene.units[1]},
            "tables": {
                t.name: {"origin": _xy([float(v) for v in t.origin], k)}
                for t in (scene.parts_table, scene.work_table)
            },
        },
        "status": "ok" if error is None else "error",
        "parts": [] if model is None else [_task(t, model.scene) for t in model.tasks],
        "program": None
        if program is None
        else {
            "dialect": dialect,
            "length_unit": "inch",
            "text": emit(program, dialect),
            "commands": program_to_json(program),
        },
        "check": check,
        "error": error,
    }


# --- the schema ------------------------------------------------------------------------


def _object(
    properties: dict[str, Any],
    required: Sequence[str] | None = None,
    description: str | None = None,
) -> dict[str, Any]:
    """A closed object: ``properties``, the ``required`` ones (default: all), no others."""
    head = {} if description is None else {"description": description}
    return head | {
        "type": "object",
        "properties": properties,
        "required": list(properties if required is None else required),
        "additionalProperties": False,
    }


def _nullable(schema: dict[str, Any]) -> dict[str, Any]:
    """``schema``, or null (a stage that was not reached)."""
    return {"oneOf": [{"type": "null"}, schema]}


def _array(items: dict[str, Any], description: str | None = None) -> dict[str, Any]:
    head = {} if description is None else {"description": description}
    return head | {"type": "array", "items": items}


_NUM = {"type": "number"}
_TEXT = {"type": "string"}
_XY_REF = {"$ref": "#/$defs/xy"}
_POSE_REF = {"$ref": "#/$defs/pose"}
_XY = _object({"x": _NUM, "y": _NUM})
_POSE = _object(
    {"x": _NUM, "y": _NUM, "theta": _NUM},
    description="a pose in the robot frame: x, y (the units' length) and theta (degrees, CCW)",
)
_RATIONAL = {"type": "string", "pattern": r"^-?\d+(/\d+)?$"}
_STATE = {"type": "string", "pattern": "^[A-Z][0-9]*$"}
_CONTACT = _object(
    {
        "point": _XY_REF,
        "normal": {
            "description": "unit normal, from the environment into the part",
            "$ref": "#/$defs/xy",
        },
        "touches": _TEXT,
        "kind": _TEXT,
    }
)
_KEY_FRAME = _object(
    {
        "label": _TEXT,
        "table": {"enum": ["parts_table", "work_table"]},
        "state": _STATE,
        "observed_part_pose": _POSE_REF,
        "localised_part_pose": _POSE_REF,
        "exact_part_pose": _object(
            {"x": _RATIONAL, "y": _RATIONAL, "cos": _RATIONAL, "sin": _RATIONAL},
            description="the exact localised pose: rational x, y and rotation cos, sin",
        ),
        "gripper_pose": _POSE_REF,
        "correction": _object(
            {
                "dx": _NUM,
                "dy": _NUM,
                "dtheta": _NUM,
                "max_vertex_displacement": {"type": "number", "minimum": 0},
            },
            description="localised minus observed pose, and the largest vertex displacement",
        ),
        "contacts": _array(_CONTACT),
        "near_readings": _array(
            _object(
                {
                    "state": {"oneOf": [_STATE, {"type": "null"}]},
                    "contacts": {"type": "integer", "minimum": 0},
                    "cost": {"type": "number", "minimum": 0},
                    "touches": _array(_TEXT),
                }
            ),
            "other readings with at least as many contacts that an observation off by "
            "up to NEAR_STATE_FACTOR times the declared noise would give (cost in noise "
            "bounds; state null: too many nearby contacts to try every reading); empty "
            "when the reading stands clear",
        ),
    }
)
_ENDS = {
    "part_start": _POSE_REF,
    "part_end": _POSE_REF,
    "gripper_start": _POSE_REF,
    "gripper_end": _POSE_REF,
}
_ROTATION = {
    "kind": {"const": "rotation"},
    "sense": {"enum": ["CCW", "CW"]},
    "centre": _XY_REF,
    "angle": _NUM,
    "centre_source": {"enum": ["observed", "feasible-area centre"]},
    "executed_centre": {
        "description": "the centre the rounded program turns about",
        "oneOf": [_XY_REF, {"type": "null"}],
    },
    **_ENDS,
}
_MOTION = {
    "oneOf": [
        _object(
            {
                "kind": {"const": "translation"},
                "direction": _XY_REF,
                "distance": {"type": "number", "minimum": 0},
                **_ENDS,
            }
        ),
        _object(_ROTATION, [k for k in _ROTATION if k != "executed_centre"]),
        _object(
            {"kind": {"const": "global"}, "gripper_waypoints": _array(_XY_REF), **_ENDS},
        ),
    ]
}
_TRANSITION = {
    "stage": {"enum": [stage.value for stage in Stage]},
    "from": _STATE,
    "to": _STATE,
    "label": _TEXT,
    "macro": _TEXT,
    "basis": {
        "description": "graph edge, reversed graph edge, or "
        "observed and confirmed by the simulator",
        "enum": [basis.value for basis in Basis],
    },
    "motion": {"$ref": "#/$defs/motion"},
}
_PART = _object(
    {
        "name": _TEXT,
        "grasp": _object(
            {"x": _NUM, "y": _NUM, "angle": _NUM, "frame": {"const": "part"}},
            description="the grasp used, in the part frame",
        ),
        "storage": {"$ref": "#/$defs/key_frame"},
        "key_frames": _array({"$ref": "#/$defs/key_frame"}),
        "final_state": _STATE,
        "near_motions": _array(
            _object(
                {
                    "from_frame": {"type": "integer", "minimum": 0},
                    "to_frame": {"type": "integer", "minimum": 0},
                    "planned": {"enum": ["rotation", "motion"]},
                    "alternative": {"enum": ["translation", "no motion"]},
                    "quantity": {"enum": ["angle", "displacement"]},
                    "observed": {"type": "number", "minimum": 0},
                    "threshold": {"type": "number", "minimum": 0},
                    "limit": {"type": "number", "minimum": 0},
                }
            ),
            "motion decisions between two key frames (indices into key_frames) that an "
            "observation off by up to NEAR_STATE_FACTOR times the declared noise would "
            "flip: the observed change (degrees, or the units' length) exceeds the threshold "
            "the declared noise explains but not the limit (NEAR_STATE_FACTOR times it); "
            "empty when every decision stands clear",
        ),
        "transitions": _array(_object(_TRANSITION, [k for k in _TRANSITION if k != "basis"])),
    }
)
_SCENE = _object(
    {
        "file": _TEXT,
        "written_in": _object(
            {"length": {"enum": ["inch", "mm"]}, "angle": {"enum": ["deg", "rad"]}}
        ),
        "tables": {"type": "object", "additionalProperties": _object({"origin": _XY_REF})},
    }
)
_COMMAND = _object({"op": _TEXT, "args": _array(_NUM)})
_SECTION = _object({"title": _TEXT, "part": _TEXT, "commands": _array(_COMMAND)})
_PROGRAM = _object(
    {
        "dialect": _TEXT,
        "length_unit": {
            "description": "the program's positions are in the robot's inches, whatever "
            "the units above",
            "const": "inch",
        },
        "text": _TEXT,
        "commands": _object({"arm": {"type": "integer"}, "sections": _array(_SECTION)}),
    }
)
_CHECK = _object(
    {
        "verdict": {"enum": ["passed", "failed", "skipped", "not run"]},
        "motions_checked": {"type": "integer", "minimum": 0},
        "worst_penetration": {
            "description": "largest sweep penetration depth (the units' length)",
            "type": "number",
            "minimum": 0,
        },
        "allowed_penetration": {
            "description": "the deepest penetration the check accepts (the units' length; "
            "the scene's robot.max_penetration)",
            "type": "number",
            "minimum": 0,
        },
        "final_states": {"type": "object", "additionalProperties": _STATE},
    },
    ["verdict"],
    description="the execution check in the simulator",
)
_ERROR = _object(
    {
        "stage": {"enum": list(STAGES)},
        "type": _TEXT,
        "message": _TEXT,
        "field": _TEXT,
        "command": {"type": "integer", "minimum": 1},
    },
    ["stage", "type", "message"],
)
_UNITS = _object(
    {
        "length": {"enum": sorted(LENGTH_UNITS)},
        "angle": {"const": "deg"},
        "frame": {"const": "robot"},
    },
    description="the units of every number below (the scene file's length unit; the "
    "program's positions excepted), and the frame of every pose",
)

#: JSON Schema (2020-12) of :func:`plan_report`'s data (``apo-sym plan --json``).
PLAN_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "apo-sym plan",
    "type": "object",
    "$defs": {"xy": _XY, "pose": _POSE, "key_frame": _KEY_FRAME, "motion": _MOTION},
    "properties": {
        "format": {"const": PLAN_FORMAT},
        "schema_version": {"const": PLAN_SCHEMA_VERSION},
        "units": _UNITS,
        "scene": _nullable(_SCENE),
        "status": {"enum": ["ok", "error"]},
        "parts": _array(_PART, "the task model, one entry per part in assembly order"),
        "program": _nullable(_PROGRAM),
        "check": _CHECK,
        "error": _nullable(_ERROR),
    },
    "required": [
        "format",
        "schema_version",
        "units",
        "scene",
        "status",
        "parts",
        "program",
        "check",
        "error",
    ],
    "additionalProperties": False,
}
