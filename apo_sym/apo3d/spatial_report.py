"""The 3-D plan as text and as self-describing JSON, in the scene's units.

The JSON has the planar plan's layout (:mod:`apo_sym.apo.report`: ``format``, a schema
version, ``units``, ``scene``, ``status``, ``parts``, ``program``, ``check``,
``error``) and says ``"space": "3d"``; poses are positions and unit quaternions
``(w, x, y, z)`` in the robot frame, lengths in the scene file's length unit (the
program's positions stay in the robot's inches), exact values as rational strings
besides.  :data:`SPATIAL_PLAN_SCHEMA` is its JSON Schema (2020-12).

Examples
--------
>>> import jsonschema
>>> from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE, spatial_scene_from_data
>>> from apo_sym.apo3d.spatial_planning import plan_spatial_scene
>>> plan = plan_spatial_scene(spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE), check=False)
>>> data = spatial_plan_report(plan.model.scene, plan=plan, checked=False)
>>> jsonschema.validate(data, SPATIAL_PLAN_SCHEMA)
>>> data["space"], data["check"]["verdict"], data["parts"][0]["key_frames"][-1]["state"]
('3d', 'skipped', 'A2')
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from apo_sym.apo.report import PLAN_FORMAT, REPORT_DIGITS
from apo_sym.apo.scene_schema import LENGTH_UNITS
from apo_sym.apo3d.spatial_motions import SpatialMotion
from apo_sym.apo3d.spatial_planning import SpatialPlan
from apo_sym.apo3d.spatial_program import quaternion_of
from apo_sym.apo3d.spatial_recognition import SpatialKeyFrame
from apo_sym.apo3d.spatial_schema import SPACE_3D
from apo_sym.apo3d.spatial_spec import SpatialSceneSpec, SpatialTableSpec
from apo_sym.apo3d.spatial_taskmodel import (
    SpatialBasis,
    SpatialGlobalMove,
    SpatialStep,
    table_pose,
)
from apo_sym.exact import rational_str
from apo_sym.robot.sixaxis import emit6, program6_to_json
from apo_sym.solids import SpatialPose

__all__ = [
    "SPATIAL_PLAN_SCHEMA",
    "SPATIAL_PLAN_SCHEMA_VERSION",
    "spatial_plan_lines",
    "spatial_plan_report",
]

#: Version of :data:`SPATIAL_PLAN_SCHEMA`; raised on any incompatible change of the layout.
SPATIAL_PLAN_SCHEMA_VERSION = 2


def _r(v: float) -> float:
    return round(float(v), REPORT_DIGITS) + 0.0


class _Units:
    def __init__(self, scene: SpatialSceneSpec | None) -> None:
        self.name = "inch" if scene is None else scene.units[0]
        self.per_inch = 1 / Fraction(LENGTH_UNITS[self.name])

    def length(self, inches: Any) -> float:
        return _r(float(Fraction(inches) * self.per_inch))

    def text(self, inches: Any, digits: int = 2) -> str:
        return f"{float(Fraction(inches) * self.per_inch):.{digits}f}"

    def point(self, p) -> dict[str, float]:
        return {k: self.length(v) for k, v in zip("xyz", p, strict=True)}

    def pose(self, pose: SpatialPose) -> dict[str, Any]:
        w, x, y, z = quaternion_of(pose)
        return {**self.point(pose.translation),
                "quaternion": {"w": _r(w), "x": _r(x), "y": _r(y), "z": _r(z)},
                "exact": {"rotation": [[rational_str(v) for v in row] for row in pose.rotation],
                          "translation": [rational_str(v * self.per_inch)
                                          for v in pose.translation]}}  # fmt: skip


def _frame(u: _Units, f: SpatialKeyFrame, table: SpatialTableSpec, near) -> dict[str, Any]:
    return {
        "label": f.label,
        "table": table.name,
        "state": f.state_name,
        "contacts": [
            {
                "touches": n,
                "kind": d.kind,
                "point": u.point(table_pose(table, SpatialPose()).apply(d.contact.point)),
                "normal": [int(c) for c in d.contact.normal],
            }
            for n, d in f.contacts
        ],
        "observed": u.pose(table_pose(table, f.observed)),
        "pose": u.pose(table_pose(table, f.pose)),
        "correction": u.length(Fraction(f.correction)),
        "near": list(near),
    }


def _motion(u: _Units, m: SpatialMotion | SpatialGlobalMove) -> dict[str, Any]:
    if isinstance(m, SpatialGlobalMove):
        return {"kind": "global", "waypoints": [u.pose(p) for p in m.waypoints]}
    out: dict[str, Any] = {"kind": m.kind, "vector": u.point(m.vector)}
    if m.screw is not None:
        s = m.screw
        out |= {
            "axis_point": u.point(s.axis_point),
            "axis_direction": [_r(c) for c in m.axis_unit()],
            "angle": _r(m.angle_degrees),
            "pitch": u.length(Fraction(m.pitch)),
            "exact": {"axis_direction": [rational_str(c) for c in s.axis_direction],
                      "half_turn": rational_str(s.half_turn), "advance": rational_str(s.advance)},
        }  # fmt: skip
    return out


def _step(u: _Units, s: SpatialStep) -> dict[str, Any]:
    return {
        "stage": str(s.stage), "source": s.source, "target": s.target, "label": s.label,
        "macro": s.macro, "basis": str(s.basis), "in_graph": s.in_graph, "mode": s.mode,
        "kept": list(s.kept), "note": s.note, "motion": _motion(u, s.motion),
        "start": u.pose(s.start), "end": u.pose(s.end),
    }  # fmt: skip


def _parts(u: _Units, plan: SpatialPlan) -> list[dict[str, Any]]:
    scene = plan.model.scene
    out = []
    for t in plan.model.tasks:
        i = [p.name for p in scene.parts].index(t.part.name)
        near = {k.rsplit(".", 1)[-1] if not k.endswith("storage") else "storage": v
                for k, v in t.near.items()}  # fmt: skip
        out.append({
            "name": t.part.name,
            "grasp": u.point(t.grasp),
            "storage": _frame(u, t.storage, scene.parts_table, near.get("storage", ())),
            "key_frames": [_frame(u, f, scene.work_table, near.get(f.label, ())) for f in t.frames],
            "transitions": [_step(u, s) for s in t.steps],
            "field": f"parts[{i}]",
        })  # fmt: skip
    return out


def spatial_plan_report(
    scene: SpatialSceneSpec | None,
    *,
    plan: SpatialPlan | None = None,
    dialect: str = "apo6",
    checked: bool = True,
    error: dict[str, Any] | None = None,
    file: str | None = None,
) -> dict[str, Any]:
    """The 3-D plan as JSON data following :data:`SPATIAL_PLAN_SCHEMA` (what exists of it:
    ``plan`` None after a failure before the program; ``error`` an
    :func:`apo_sym.apo.report.error_object`)."""
    u = _Units(scene)
    execution = None if plan is None else plan.execution
    if error is not None and error["stage"] == "check":
        verdict = "failed"
    elif execution is not None:
        verdict = "passed"
    else:
        verdict = "skipped" if not checked else "not run"
    check: dict[str, Any] = {"verdict": verdict}
    if execution is not None:
        check |= {
            "motions_checked": execution.motions,
            "worst_penetration": u.length(Fraction(execution.worst_penetration)),
            "allowed_penetration": u.length(Fraction(execution.allowed_penetration)),
            "screws_proved_within_allowance": execution.proved_screws,
            "final_states": dict(execution.final_states),
        }
    return {
        "format": PLAN_FORMAT,
        "space": SPACE_3D,
        "schema_version": SPATIAL_PLAN_SCHEMA_VERSION,
        "units": {"length": u.name, "angle": "deg", "frame": "robot"},
        "scene": None if scene is None else {
            "file": file if file is not None else scene.source,
            "written_in": {"length": scene.units[0], "angle": scene.units[1]},
            "tables": {t.name: {"origin": u.point(t.origin)}
                       for t in (scene.parts_table, scene.work_table)},
            "safe_height": None if plan is None else u.length(plan.model.safe_height),
        },
        "status": "ok" if error is None else "error",
        "parts": [] if plan is None else _parts(u, plan),
        "program": None if plan is None else {
            "dialect": dialect, "length_unit": "inch", "text": emit6(plan.program, dialect),
            "commands": program6_to_json(plan.program),
        },
        "check": check,
        "error": error,
    }  # fmt: skip


# --- text ------------------------------------------------------------------------------------


def _motion_text(u: _Units, s: SpatialStep) -> str:
    m = s.motion
    if isinstance(m, SpatialGlobalMove):
        return f"{len(m.motions)} motions over the safe height"
    if m.kind == "screw":
        assert m.screw is not None
        ax = ", ".join(f"{c:.3f}" for c in m.axis_unit())
        pt = ", ".join(u.text(c) for c in m.screw.axis_point)
        return (f"screw {m.angle_degrees:.2f} deg about ({ax}) through ({pt}) {u.name}, "
                f"pitch {u.text(Fraction(m.pitch), 3)} {u.name}/rad")  # fmt: skip
    d = ", ".join(f"{c:.3f}" for c in m.axis_unit())
    return f"translation ({d}), {u.text(Fraction(m.distance))} {u.name}"


def _graph_flag(s: SpatialStep) -> list[str]:
    if s.basis is SpatialBasis.DERIVED_NOT_GRADUAL:
        return ["derived, not gradual: executed by the derivation, skipped by M4"]
    return [] if s.in_graph else ["not an edge of the spatial graph"]


def spatial_plan_lines(plan: SpatialPlan, file: str, dialect: str = "apo6") -> list[str]:
    """The task model and program as text lines (the check's line is the caller's)."""
    u = _Units(plan.model.scene)
    lines = [f"Task model of {file} (3-D, lengths in {u.name})"]
    for t in plan.model.tasks:
        states = " -> ".join(f.state_name for f in t.frames)
        grasp = ", ".join(u.text(c) for c in t.grasp)
        lines.append(f"{t.part.name}: stored in {t.storage.state_name}, observed {states}; "
                     f"grasp ({grasp}) {u.name}")  # fmt: skip
        for key, texts in t.near.items():
            lines += [f"  warning: {key}: {text}" for text in texts]
        for s in t.steps:
            flags = [s.mode, *_graph_flag(s)]
            flags += [s.note] if s.note else []
            lines.append(f"  {s.stage:<12}{s.source:>3} -> {s.target:<3} {s.label:<5} "
                         f"{s.macro:<30} {_motion_text(u, s)} [{'; '.join(flags)}]")  # fmt: skip
    lines += ["", f"Program ({dialect})", emit6(plan.program, dialect), ""]
    return lines


def _check_line(plan: SpatialPlan) -> str:
    """The execution check's line (None-safe: the caller tests ``plan.execution``)."""
    r = plan.execution
    assert r is not None
    u = _Units(plan.model.scene)
    finals = ", ".join(f"{k} {v}" for k, v in r.final_states.items())
    n = r.proved_screws
    proved = (f", {n} screw{'s' if n != 1 else ''} kept in contact proved within the allowance"
              if n else "")  # fmt: skip
    return (f"Execution check: {r.motions} part motions swept exactly{proved}; worst "
            f"penetration {u.text(Fraction(r.worst_penetration), 4)} {u.name} (allowed "
            f"{u.text(Fraction(r.allowed_penetration), 4)} {u.name}); final poses and states "
            f"match ({finals})")  # fmt: skip


# --- the schema --------------------------------------------------------------------------------

_NUM, _TEXT, _BOOL = {"type": "number"}, {"type": "string"}, {"type": "boolean"}
_P3 = {"type": "object", "required": ["x", "y", "z"], "properties": {k: _NUM for k in "xyz"}}
_POSE = {"type": "object", "required": ["x", "y", "z", "quaternion", "exact"],
         "properties": {**_P3["properties"], "quaternion": {"type": "object",
                        "required": list("wxyz"), "properties": {k: _NUM for k in "wxyz"}},
                        "exact": {"type": "object"}}}  # fmt: skip
_FRAME = {
    "type": "object",
    "required": ["label", "table", "state", "contacts", "observed", "pose", "correction", "near"],
    "properties": {
        "label": _TEXT, "table": _TEXT, "state": {"type": "string", "pattern": "^[A-Z][0-9]*$"},
        "contacts": {"type": "array", "items": {"type": "object",
                     "required": ["touches", "kind", "point", "normal"]}},
        "observed": {"$ref": "#/$defs/pose"}, "pose": {"$ref": "#/$defs/pose"},
        "correction": _NUM,
        "near": {"type": "array", "items": _TEXT,
                 "description": "readings within NEAR_FACTOR noise reaches (--strict refuses)"},
    },
}  # fmt: skip
_STEP = {
    "type": "object",
    "required": ["stage", "source", "target", "label", "macro", "basis", "in_graph", "mode",
                 "kept", "note", "motion", "start", "end"],
    "properties": {
        "stage": {"enum": ["disassembly", "global", "assembly"]},
        "basis": {"enum": ["graph", "graph (reversed)", "observed", "derived, not gradual"],
                  "description": "derived, not gradual: an outcome the spatial graph's "
                                 "derivation executed but M4 skipped (accepted by --strict)"},
        "in_graph": {**_BOOL, "description": "false: the observed transition is not an edge"},
        "mode": {"enum": ["free", "guarded", "compliant"]},
        "motion": {"type": "object", "required": ["kind"],
                   "properties": {"kind": {"enum": ["translation", "screw", "none", "global"]}}},
        "start": {"$ref": "#/$defs/pose"}, "end": {"$ref": "#/$defs/pose"},
        "note": {"type": ["string", "null"]},
    },
}  # fmt: skip
#: The JSON Schema (2020-12) of :func:`spatial_plan_report`.
SPATIAL_PLAN_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "apo-sym 3-D plan",
    "type": "object",
    "required": ["format", "space", "schema_version", "units", "scene", "status", "parts",
                 "program", "check", "error"],
    "properties": {
        "format": {"const": PLAN_FORMAT},
        "space": {"const": SPACE_3D},
        "schema_version": {"const": SPATIAL_PLAN_SCHEMA_VERSION},
        "units": {"type": "object", "required": ["length", "angle", "frame"]},
        "scene": {"type": ["object", "null"]},
        "status": {"enum": ["ok", "error"]},
        "parts": {"type": "array", "items": {
            "type": "object", "required": ["name", "grasp", "storage", "key_frames", "transitions"],
            "properties": {"storage": _FRAME, "key_frames": {"type": "array", "items": _FRAME},
                           "transitions": {"type": "array", "items": _STEP}}}},
        "program": {"type": ["object", "null"]},
        "check": {"type": "object", "required": ["verdict"], "properties": {
            "verdict": {"enum": ["passed", "failed", "skipped", "not run"]},
            "worst_penetration": {**_NUM, "description": "deepest penetration (scene unit); "
                                  "for a screw proved within the allowance, the deepest of "
                                  "the exact poses its proof examined"},
            "screws_proved_within_allowance": {"type": "integer", "minimum": 0,
                "description": "screws kept in contact whose depth was proved to stay "
                               "within allowed_penetration at every pose (not free)"}}},
        "error": {"type": ["object", "null"]},
    },
    "$defs": {"pose": _POSE},
}  # fmt: skip
