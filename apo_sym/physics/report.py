"""What a physics run found: a verdict per program command, per part, and overall.

:class:`PhysicsReport` is what :func:`~apo_sym.physics.run.run_physics` returns;
:meth:`PhysicsReport.as_dict` is its JSON form (:data:`PHYSICS_SCHEMA`), the
``physics`` member of ``apo-sym plan --physics --json``
(:data:`PLAN_PHYSICS_SCHEMA`), and :meth:`PhysicsReport.lines` its text.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from typing import Any

from apo_sym.apo.report import PLAN_SCHEMA
from apo_sym.apo.units import length_text, scene_units
from apo_sym.physics.world import Trajectory

# Lengths of the text: four decimals of an inch, or as many significant digits in mm.
_FINE = ".4g"

__all__ = [
    "PHYSICS_SCHEMA",
    "PLAN_PHYSICS_SCHEMA",
    "PartVerdict",
    "PhysicsReport",
    "StepVerdict",
]

_DIGITS = 6  # decimals of the numbers in the JSON (a micro-inch, a micro-newton)


def _r(value: float) -> float:
    out = round(float(value), _DIGITS)
    return 0.0 if out == 0 else out


@dataclass(frozen=True)
class StepVerdict:
    """The verdict on one program command.

    Attributes
    ----------
    number, command
        The command's number (from 1) and its RobotWorld line.
    part
        The part held while it ran (None: the gripper was empty).
    step
        The task-model step it executes (``"S -> A1 T4 translate to touch"``), if any.
    stage
        That step's stage (disassembly, assembly), if any.
    controller, stop
        The controller that ran it and how it ended
        (:class:`~apo_sym.physics.controllers.ControlOutcome`).
    ok, failures
        Whether it passed, and each reason it did not.
    duration
        Simulated time (s).
    penetration, penetrated
        The deepest penetration (inch) and between which bodies.
    force
        The largest contact force on the held part (N).
    grip
        The largest load on the grasp (N).
    pose_error
        The part's distance (inch, largest vertex) from the step's planned end pose.
    expected, present
        The bodies the step's end pose touches in the plan, and the bodies in
        MuJoCo's contact list with the part at the end.
    band
        A compliant move's smallest and largest maintained force (N).
    """

    number: int
    command: str
    part: str | None
    step: str | None
    stage: str | None
    controller: str
    stop: str
    ok: bool
    failures: tuple[str, ...]
    duration: float
    penetration: float
    penetrated: tuple[str, str] | None
    force: float
    grip: float
    pose_error: float | None = None
    expected: tuple[str, ...] = ()
    present: tuple[str, ...] = ()
    band: tuple[float, float] | None = None

    def as_dict(self) -> dict[str, Any]:
        """The verdict as JSON data."""
        return {
            "number": self.number,
            "command": self.command,
            "part": self.part,
            "step": self.step,
            "stage": self.stage,
            "controller": self.controller,
            "stop": self.stop,
            "ok": self.ok,
            "failures": list(self.failures),
            "duration": _r(self.duration),
            "penetration": _r(self.penetration),
            "penetrated": None if self.penetrated is None else list(self.penetrated),
            "force": _r(self.force),
            "grip_load": _r(self.grip),
            "pose_error": None if self.pose_error is None else _r(self.pose_error),
            "expected_contacts": list(self.expected),
            "present_contacts": list(self.present),
            "force_band": None if self.band is None else [_r(v) for v in self.band],
        }

    def line(self) -> str:
        """One line of text, lengths in the current unit
        (:func:`~apo_sym.apo.units.scene_units`)."""
        what = f"{self.part or '-':<10} {self.controller:<18} {self.stop:<10}"
        numbers = f"force {self.force:6.2f} N  depth {length_text(self.penetration, _FINE)}"
        if self.pose_error is not None:
            numbers += f"  pose {length_text(self.pose_error, _FINE)}"
        verdict = "ok" if self.ok else "FAILED: " + "; ".join(self.failures)
        step = f"  [{self.step}]" if self.step else ""
        return f"{self.number:4d} {self.command:<32} {what} {numbers}  {verdict}{step}"


@dataclass(frozen=True)
class PartVerdict:
    """Where a part ended, against its observed final pose and contacts.

    Attributes
    ----------
    part, ok, failures
        The part, whether it passed and why not.
    pose_error, tolerance
        Its distance (inch, largest vertex) from the observed final pose, and the
        tolerance that applies (:data:`~apo_sym.physics.parameters.POSE_TOLERANCE`,
        plus the noise allowance of a perturbed run).
    expected, present
        The bodies its observed final pose touches, and those it touches at the end.
    resting
        Whether it rests on the work table.
    """

    part: str
    ok: bool
    failures: tuple[str, ...]
    pose_error: float
    tolerance: float
    expected: tuple[str, ...]
    present: tuple[str, ...]
    resting: bool

    def as_dict(self) -> dict[str, Any]:
        """The verdict as JSON data."""
        return {
            "part": self.part,
            "ok": self.ok,
            "failures": list(self.failures),
            "pose_error": _r(self.pose_error),
            "tolerance": _r(self.tolerance),
            "expected_contacts": list(self.expected),
            "present_contacts": list(self.present),
            "resting": self.resting,
        }


@dataclass
class PhysicsReport:
    """The result of a physics run.

    Attributes
    ----------
    ok
        Every command and every part passed.
    failure
        The first failure as one line (``"program command 12 [...]: ..."``), or None.
    steps
        A :class:`StepVerdict` per command run (the run stops at the first failure).
    parts
        A :class:`PartVerdict` per part (empty when the program did not finish).
    commands
        How many commands the program has.
    feedback
        Whether the guarded and compliant controllers ran (False: the open-loop
        program, every command position-controlled).
    seed, perturbation
        The seed of the perturbed start, and each part's start offset
        ``(dx, dy, dtheta)`` (inch, inch, degrees); empty for the nominal start.
    parameters
        The :class:`~apo_sym.physics.parameters.PhysicsParameters` as data, with the
        Coulomb coefficients used: ``friction`` per part, fixture and obstacle,
        ``table_friction`` per part (:mod:`~apo_sym.physics.friction`).
    trajectory
        The sampled states (:class:`~apo_sym.physics.world.Trajectory`).
    mujoco
        The MuJoCo version.
    """

    ok: bool
    failure: str | None
    steps: tuple[StepVerdict, ...]
    parts: tuple[PartVerdict, ...]
    commands: int
    feedback: bool
    seed: int | None
    perturbation: dict[str, tuple]
    parameters: dict[str, Any]
    trajectory: Trajectory = field(repr=False)
    mujoco: str = ""

    @property
    def where(self) -> int | None:
        """The number of the first failing command, if a command failed."""
        return next((s.number for s in self.steps if not s.ok), None)

    @property
    def simulated_time(self) -> float:
        """The simulated time of the run (s)."""
        return sum(s.duration for s in self.steps)

    def as_dict(self, *, trajectory: bool = False) -> dict[str, Any]:
        """The report as JSON data (:data:`PHYSICS_SCHEMA`), the trajectory's samples
        included only on request."""
        out: dict[str, Any] = {
            "engine": f"MuJoCo {self.mujoco}",
            "verdict": "passed" if self.ok else "failed",
            "failure": self.failure,
            "failed_command": self.where,
            "feedback": self.feedback,
            "seed": self.seed,
            "perturbation": {k: [_r(v) for v in d] for k, d in self.perturbation.items()},
            "commands": self.commands,
            "simulated_time": _r(self.simulated_time),
            "steps": [s.as_dict() for s in self.steps],
            "parts": [p.as_dict() for p in self.parts],
            "parameters": self.parameters,
        }
        if trajectory:
            arrays = self.trajectory.arrays()
            out["trajectory"] = {k: [_rounded(v) for v in a.tolist()] for k, a in arrays.items()}
        return out

    def summary(self) -> str:
        """One line: the verdict, with the failure or the numbers (lengths in the current
        unit, :func:`~apo_sym.apo.units.scene_units`)."""
        mode = "closed loop" if self.feedback else "open loop"
        if not self.ok:
            return f"Physics (MuJoCo {self.mujoco}, {mode}): FAILED: {self.failure}"
        force = max((s.force for s in self.steps), default=0.0)
        depth = max((s.penetration for s in self.steps), default=0.0)
        return (
            f"Physics (MuJoCo {self.mujoco}, {mode}): {self.commands} commands, "
            f"{self.simulated_time:.2f} s simulated; every part at its observed pose and "
            f"contacts (largest force {force:.2f} N, deepest contact {length_text(depth, _FINE)})"
        )

    def lines(self, unit: str = "inch") -> list[str]:
        """The report as text: a line per command, per part, and the summary; lengths in
        ``unit`` (the scene file's length unit), named."""
        with scene_units(unit):
            out = [s.line() for s in self.steps]
            for p in self.parts:
                verdict = "ok" if p.ok else "FAILED: " + "; ".join(p.failures)
                error, tolerance = (length_text(v, _FINE) for v in (p.pose_error, p.tolerance))
                out.append(
                    f"     {p.part}: {error} from its observed pose (tolerance {tolerance}), "
                    f"touching {', '.join(p.present) or 'nothing'}: {verdict}"
                )
            out.append(self.summary())
        return out


def _rounded(value: Any) -> Any:
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    return _r(value) if isinstance(value, float) else value


_NUM = {"type": "number"}
_NULLABLE_NUM = {"type": ["number", "null"]}
_NAMES = {"type": "array", "items": {"type": "string"}}
_STEP = {
    "type": "object",
    "properties": {
        "number": {"type": "integer", "minimum": 1},
        "command": {"type": "string"},
        "part": {"type": ["string", "null"]},
        "step": {"type": ["string", "null"]},
        "stage": {"type": ["string", "null"]},
        "controller": {
            "enum": [
                "position move",
                "guarded move",
                "compliant slide",
                "compliant rotation",
                "gripper",
            ]
        },
        "stop": {"type": "string"},
        "ok": {"type": "boolean"},
        "failures": _NAMES,
        "duration": _NUM,
        "penetration": _NUM,
        "penetrated": {"type": ["array", "null"], "items": {"type": "string"}},
        "force": _NUM,
        "grip_load": _NUM,
        "pose_error": _NULLABLE_NUM,
        "expected_contacts": _NAMES,
        "present_contacts": _NAMES,
        "force_band": {"type": ["array", "null"], "items": _NUM},
    },
    "additionalProperties": False,
}
_PART = {
    "type": "object",
    "properties": {
        "part": {"type": "string"},
        "ok": {"type": "boolean"},
        "failures": _NAMES,
        "pose_error": _NUM,
        "tolerance": _NUM,
        "expected_contacts": _NAMES,
        "present_contacts": _NAMES,
        "resting": {"type": "boolean"},
    },
    "additionalProperties": False,
}
#: JSON Schema (2020-12) of :meth:`PhysicsReport.as_dict`.
PHYSICS_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "apo-sym physics run",
    "type": "object",
    "properties": {
        "engine": {"type": "string"},
        "verdict": {"enum": ["passed", "failed"]},
        "failure": {"type": ["string", "null"]},
        "failed_command": {"type": ["integer", "null"]},
        "feedback": {"type": "boolean"},
        "seed": {"type": ["integer", "null"]},
        "perturbation": {"type": "object", "additionalProperties": {"type": "array"}},
        "commands": {"type": "integer"},
        "simulated_time": _NUM,
        "steps": {"type": "array", "items": _STEP},
        "parts": {"type": "array", "items": _PART},
        "parameters": {"type": "object"},
        "trajectory": {"type": "object"},
    },
    "required": [
        "engine",
        "verdict",
        "failure",
        "failed_command",
        "feedback",
        "seed",
        "perturbation",
        "commands",
        "simulated_time",
        "steps",
        "parts",
        "parameters",
    ],
    "additionalProperties": False,
}


def _plan_with_physics() -> dict[str, Any]:
    schema = copy.deepcopy(PLAN_SCHEMA)
    body = {k: v for k, v in PHYSICS_SCHEMA.items() if k != "$schema"}
    schema["properties"]["physics"] = {"anyOf": [body, {"type": "null"}]}
    schema["title"] = "apo-sym plan --physics"
    return schema


#: JSON Schema of ``apo-sym plan --physics --json``: the plan's
#: (:data:`apo_sym.apo.report.PLAN_SCHEMA`) with the run as its ``physics`` member.
PLAN_PHYSICS_SCHEMA: dict[str, Any] = _plan_with_physics()
