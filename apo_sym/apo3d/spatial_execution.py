"""The execution check in 3-D: run a six-axis program on the exact solids.

:func:`check_spatial_plan` executes the program's commands (:mod:`apo_sym.robot.sixaxis`)
as the robot will, with the rounded numbers it holds, in the robot frame:

* every tool pose is exact (the rounded decimals; the rotation is the exact rotation of
  the rounded quaternion); ``CLOSE`` grasps the part whose grasp point is within
  :data:`GRASP_TOLERANCE` of the tool centre, holding it where it is; the held part's
  pose is the tool pose composed with that grip, exactly;
* every motion of a held part is the exact translation or screw between its executed
  poses (a ``MOVEL`` that changes the orientation is refused) and is swept against the
  tables, fixtures, stored and placed parts: a translation's swept hulls get their
  exact penetration depth; a screw's depth is proved to stay within the allowance
  at every pose (:func:`~apo_sym.solids.screw_depth_within`, which measures exact
  poses first, so a deep one is refused at once) or the screw is proved free by
  certified intervals (:func:`~apo_sym.solids.screw_motion_is_free`); the report
  counts the screws that keep a contact (not free).
  A depth above the scene's ``robot.max_penetration`` (default
  :data:`SPATIAL_PENETRATION_ALLOWANCE`) is refused, and so is a screw whose depth
  could not be proved within it (never passed on samples);
* after every assembly motion the held part's executed pose is read as an observation
  is (:func:`~apo_sym.apo3d.recognise_spatial_frame`: candidate contacts, fine
  localisation, contacts re-detected exactly at the exact pose and classified
  exactly), with the noise reach set to the executed pose's exact deviation from
  the planned one (the farthest vertex the rounding moved, plus
  :data:`EXECUTION_DEVIATION_FLOOR`): its contacts must include the planned end
  pose's exact contacts, and its state must be the step's target; the
  released part's pose must be the recognised final pose within
  :data:`SPATIAL_POSE_TOLERANCE`.

Every refusal is a :class:`~apo_sym.errors.VerificationError` naming the command, the
part and the cause.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction

from apo_sym.apo.motions import PENETRATION_DEPTH_TOLERANCE
from apo_sym.apo.scene_schema import LENGTH_UNITS
from apo_sym.apo.scene_spec import ObservationNoise
from apo_sym.apo.taskmodel import Stage
from apo_sym.apo3d.spatial_motions import (
    SpatialMotion,
    bodies_within,
    motion_between,
    screw_reach,
)
from apo_sym.apo3d.spatial_program import build_spatial_program
from apo_sym.apo3d.spatial_recognition import recognise_spatial_frame
from apo_sym.apo3d.spatial_taskmodel import SpatialStep, SpatialTaskModel, table_pose
from apo_sym.errors import PlanningError, VerificationError
from apo_sym.robot.program import Program
from apo_sym.robot.sixaxis import SixAxisCommand
from apo_sym.solids import (
    Solid,
    SpatialPose,
    detect_contacts,
    penetration_depth,
    screw_depth_within,
    screw_motion_is_free,
)
from apo_sym.solids import swept_by_translation as _swept

__all__ = [
    "EXECUTION_DEVIATION_FLOOR",
    "GRASP_TOLERANCE",
    "SPATIAL_PENETRATION_ALLOWANCE",
    "SPATIAL_POSE_TOLERANCE",
    "SpatialExecutionReport",
    "check_spatial_plan",
]

#: Deepest penetration (inch) an executed motion may reach unless the scene's
#: ``robot.max_penetration`` says otherwise: the planar robot's default allowance (the
#: program's 0.01 inch steps put a part up to 0.0087 inch off its plan).
SPATIAL_PENETRATION_ALLOWANCE = PENETRATION_DEPTH_TOLERANCE
#: Smallest deviation (inch) of an executed pose from its plan taken as the noise of
#: its reading: exact arithmetic's rounding of the localisation, not an allowance.
EXECUTION_DEVIATION_FLOOR = 1e-6
#: A released part must be within this distance (inch, farthest vertex) of its recognised
#: final pose: twice the program's step.
SPATIAL_POSE_TOLERANCE = 0.02
#: How far (inch) the tool centre may be from a part's grasp point for CLOSE to take it.
GRASP_TOLERANCE = 0.02


@dataclass
class SpatialExecutionReport:
    """What the check saw: parts' executed poses (robot frame), the worst penetration
    (inch; for a screw proved within the allowance, the deepest of the exact poses its
    proof examined) against the allowance, the number of held motions checked, how
    many screws kept a contact and were proved within the allowance (not free), and
    each part's executed final state."""

    poses: dict[str, SpatialPose]
    worst_penetration: float = 0.0
    allowed_penetration: float = SPATIAL_PENETRATION_ALLOWANCE
    motions: int = 0
    proved_screws: int = 0
    final_states: dict[str, str] = field(default_factory=dict)


def _pose_of(c: SixAxisCommand) -> SpatialPose:
    w, x, y, z = c.quaternion  # type: ignore[misc]
    return SpatialPose.from_quaternion(w, x, y, z, translation=c.position)


def _far(part: Solid, a: SpatialPose, b: SpatialPose) -> float:
    return max(math.dist([float(c) for c in a.apply(v)], [float(c) for c in b.apply(v)])
               for p in part.pieces for v in p.vertices)  # fmt: skip


class _Run:
    def __init__(self, model: SpatialTaskModel) -> None:
        self.model, spec = model, model.scene
        self.solids = {p.name: p.solid for p in spec.parts}
        self.grasps = {t.part.name: t.grasp for t in model.tasks}
        self.report = SpatialExecutionReport(
            {t.part.name: table_pose(spec.parts_table, t.storage.pose) for t in model.tasks},
            allowed_penetration=float(spec.robot.max_penetration),
        )
        self.fixed: dict[str, Solid] = {}
        for table in (spec.parts_table, spec.work_table):
            shift = SpatialPose(translation=table.origin)
            self.fixed |= {
                f"{table.name}.{n}": b.transformed(shift) for n, b in table.bodies().items()
            }
        self.held: tuple[str, SpatialPose] | None = None  # part, grip (part -> tool)
        self.tool: SpatialPose | None = None

    def length(self, inches: float) -> str:
        """A length (inch) in the scene's unit, named, for a message."""
        unit = self.model.scene.units[0]
        return f"{inches / float(LENGTH_UNITS[unit]):.4g} {unit}"

    def bodies(self, held: str) -> dict[str, Solid]:
        parts = {
            n: self.solids[n].transformed(p) for n, p in self.report.poses.items() if n != held
        }
        return {**self.fixed, **parts}

    def grasp(self, n: int) -> None:
        if self.tool is None:
            raise VerificationError(f"program command {n}: CLOSE before any motion")
        t = [float(v) for v in self.tool.translation]
        for name, pose in self.report.poses.items():
            g = pose.apply(self.grasps.get(name, (0, 0, 0)))
            if math.dist(t, [float(v) for v in g]) <= GRASP_TOLERANCE:
                self.held = (name, pose.inverse().compose(self.tool))
                return
        raise VerificationError(f"program command {n}: CLOSE with no part's grasp at the tool")

    def move(self, n: int, c: SixAxisCommand) -> SpatialMotion | None:
        target = _pose_of(c)
        if c.op == "MOVEL" and self.tool is not None and target.rotation != self.tool.rotation:
            raise VerificationError(f"program command {n}: MOVEL changes the tool orientation")
        self.tool = target
        if self.held is None:
            return None
        name, grip = self.held
        start = self.report.poses[name]
        end = target.compose(grip.inverse())
        motion = motion_between(start, end, f"program command {n}")
        self.sweep(n, name, motion)
        self.report.poses[name] = end
        self.report.motions += 1
        return motion

    def sweep(self, n: int, name: str, m: SpatialMotion) -> None:
        part, bodies = self.solids[name], self.bodies(name)
        placed = part.transformed(m.start)
        if m.kind == "screw":
            assert m.screw is not None
            self.screw(n, name, placed, m, bodies_within(screw_reach(placed, m.screw), bodies))
            return
        swept = _swept(placed, m.vector)
        for body, solid in bodies.items():
            self.within(n, name, body, penetration_depth(swept, solid), "translation")

    def within(self, n: int, name: str, body: str, depth: float, what: str) -> None:
        self.report.worst_penetration = max(self.report.worst_penetration, depth)
        allowed = self.report.allowed_penetration
        if depth > allowed:
            raise VerificationError(
                f"program command {n}: {name} penetrates {body} by {self.length(depth)} "
                f"during its {what}, more than the allowed {self.length(allowed)} "
                "(robot.max_penetration)"
            )

    def screw(self, n: int, name: str, placed: Solid, m: SpatialMotion, bodies) -> None:
        """A screw: its depth proved within the allowance against every body (refused
        at once where an exact pose is deeper), or proved free; counted when it keeps
        a contact (not free)."""
        assert m.screw is not None
        allowed, kept = self.report.allowed_penetration, False
        for body, solid in bodies.items():
            proof = screw_depth_within(placed, solid, m.screw, Fraction(allowed))
            self.within(n, name, body, proof.deepest, f"screw, {proof.share:.0%} along it")
            free = screw_motion_is_free(placed, solid, m.screw)
            if not proof.proved and not free:
                raise VerificationError(
                    f"program command {n}: the screw of {name} along {body} could not be "
                    f"proved to stay within the allowed {self.length(allowed)} of penetration "
                    f"(robot.max_penetration; deepest at the exact poses examined "
                    f"{self.length(proof.deepest)}, {proof.intervals} sub-intervals)"
                )
            kept = kept or not free
        self.report.proved_screws += int(kept)


def _contacts(part: Solid, pose: SpatialPose, bodies, tol: Fraction) -> list:
    placed = part.transformed(pose)
    return [(n, d) for n, b in bodies.items() for d in detect_contacts(placed, b, tol)]


def _keys(contacts) -> set:
    return {(n, d.moving_touching, d.fixed_touching) for n, d in contacts}


def _confirm(run: _Run, n: int, step: SpatialStep, task) -> None:
    """The executed pose after an assembly step reads as the planned contacts and state."""
    name, part = task.part.name, task.part.solid
    placed = {t.part.name for t in run.model.tasks[: run.model.tasks.index(task)]}
    work = f"{run.model.scene.work_table.name}."
    bodies = {n: b for n, b in run.bodies(name).items() if n.startswith(work) or n in placed}
    executed = run.report.poses[name]
    off = _far(part, executed, step.end)
    # the deviation as a per-coordinate noise whose reach (√3 · position) is the deviation
    noise = ObservationNoise(Fraction(off / math.sqrt(3) + EXECUTION_DEVIATION_FLOOR), Fraction(0))
    try:
        frame = recognise_spatial_frame(part, executed, bodies, noise, f"after command {n}")
    except PlanningError as exc:
        raise VerificationError(f"program command {n}: the executed pose: {exc}") from None
    planned = _contacts(part, step.end, bodies, Fraction(0))
    if frame.state_name != step.target or not _keys(planned) <= _keys(frame.contacts):
        raise VerificationError(
            f"program command {n}: {name} reaches {frame.state_name} ({len(frame.contacts)} "
            f"contacts, the program {run.length(off)} off its plan), not the planned "
            f"{step.target} ({len(planned)} contacts)"
        )
    if step is task.steps[-1]:
        final = table_pose(run.model.scene.work_table, task.final.pose)
        far = _far(part, executed, final)
        if far > SPATIAL_POSE_TOLERANCE:
            raise VerificationError(
                f"program command {n}: {name} ends {run.length(far)} from its observed final "
                f"pose (allowed {run.length(SPATIAL_POSE_TOLERANCE)})"
            )
        run.report.final_states[name] = frame.state_name


def check_spatial_plan(
    model: SpatialTaskModel, program: Program | None = None
) -> SpatialExecutionReport:
    """Run *program* (by default :func:`~apo_sym.apo3d.build_spatial_program` of *model*)
    on the exact solids and check it (module text).

    Raises
    ------
    VerificationError
        A motion penetrates beyond the allowance, a state or final pose is not reached,
        or the program is not one the model's parts can follow.
    """
    program = build_spatial_program(model) if program is None else program
    run = _Run(model)
    tasks = {t.part.name: t for t in model.tasks}
    n = 0
    for section in program.sections:
        task = tasks.get(section.part)
        if task is None:
            raise VerificationError(
                f"program section {section.title!r}: unknown part {section.part!r}"
            )
        assembly = [s for s in task.steps if s.stage is Stage.ASSEMBLY]
        k = 0
        for c in section.commands:
            n += 1
            if c.op == "CLOSE":
                run.grasp(n)
            elif c.op == "OPEN":
                run.held = None
            elif run.move(n, c) is not None and section.title.startswith("Assembly"):
                if k >= len(assembly):
                    raise VerificationError(
                        f"program command {n}: more assembly motions than steps"
                    )
                _confirm(run, n, assembly[k], task)
                k += 1
    missing = [t.part.name for t in model.tasks if t.part.name not in run.report.final_states]
    if missing:
        raise VerificationError(f"the program does not assemble {', '.join(missing)}")
    return run.report
