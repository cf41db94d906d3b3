"""Running a robot program in MuJoCo, closed loop, and judging what happens.

:func:`run_physics` builds the model of the plan's scene
(:func:`~apo_sym.physics.model.build_model`), matches the program's commands to
the plan's steps (:func:`~apo_sym.physics.schedule.plan_schedule`) and executes
the program command by command -- read back from its RobotWorld text, so the
numbers simulated are the rounded ones the robot gets -- each with the controller
its step asks for (:mod:`apo_sym.physics.controllers`); with ``feedback=False``
every command is position-controlled, the open-loop program of the paper.

After every command the verdict (:class:`~apo_sym.physics.report.StepVerdict`)
checks, from MuJoCo's state and contact list: no penetration beyond
:data:`~apo_sym.physics.parameters.PENETRATION_TOLERANCE`, no jam (a contact force
above ``force_limit``), the held part not slipped out of the fingers (the grasp's
load within ``grip_force``), no other part knocked out
of place (:data:`~apo_sym.physics.parameters.KNOCK_TOLERANCE`), a released part
resting on a table; for a command that executes a step of the plan, the part within
:data:`~apo_sym.physics.parameters.POSE_TOLERANCE` of the step's planned end pose,
touching every body the plan's end pose touches, pressing on none it does not, and a
compliant move's contact force within its band.  The run stops at the first failing
command.  At the end every part must be within the tolerance of its observed final
pose, touch what that pose touches, and rest on the work table.

Examples
--------
>>> from apo_sym.apo.plan import plan_scene
>>> from apo_sym.apo.scenefile import scene_from_data, EXAMPLE_MINIMAL_SCENE
>>> plan = plan_scene(scene_from_data(EXAMPLE_MINIMAL_SCENE))
>>> report = run_physics(plan)
>>> report.ok, [s.controller for s in report.steps if s.step]
(True, ['position move', 'guarded move'])
>>> report.parts[0].present
('base',)
"""

from __future__ import annotations

import math
import numbers

import mujoco
import numpy as np

from apo_sym.apo.motions import _HALF_STEP
from apo_sym.apo.program import build_program
from apo_sym.apo.tables import table_to_robot
from apo_sym.apo.taskmodel import TaskModel
from apo_sym.apo.units import length_text, scene_units
from apo_sym.errors import InvalidInputError
from apo_sym.geometry.poses import Pose, pole
from apo_sym.physics.controllers import (
    ControlOutcome,
    Path,
    compliant_rotation,
    compliant_slide,
    guarded_move,
    line,
    position_move,
    turn,
)
from apo_sym.physics.model import build_model, fixture_names, storage_poses
from apo_sym.physics.parameters import (
    CONTACT_PRESENCE_TOLERANCE,
    KNOCK_TOLERANCE,
    PENETRATION_TOLERANCE,
    POSE_TOLERANCE,
    REST_HEIGHT_TOLERANCE,
    PhysicsParameters,
)
from apo_sym.physics.report import PartVerdict, PhysicsReport, StepVerdict
from apo_sym.physics.schedule import PlannedStep, plan_schedule
from apo_sym.physics.uncertainty import noise_allowance, perturbed_starts
from apo_sym.physics.world import World
from apo_sym.robot.program import (
    ANGLE_RESOLUTION,
    Command,
    Program,
    emit_robotworld,
    parse_robotworld,
)

__all__ = ["run_physics"]

_SAME_ANGLE = math.radians(float(ANGLE_RESOLUTION) / 2)
_GRASP_SETTLE = 5  # control periods simulated after the gripper closes


def _text(c: Command) -> str:
    args = f",[{', '.join(str(a) for a in c.args)}]" if c.args else ""
    return f"{c.op}({c.arm}{args})"


class _Run:
    """One execution: the world, the plan's schedule, and the tolerances that apply."""

    def __init__(self, plan: TaskModel, world: World, schedule, feedback: bool, perturbed: bool):
        self.plan, self.world, self.schedule, self.feedback = plan, world, schedule, feedback
        self.low = float(plan.scene.robot.grasp_height)
        self.previous = world.tool.copy()  # the program's last target (its own semantics)
        self.tolerance = {
            t.part.name: POSE_TOLERANCE + (noise_allowance(plan, t.part.name) if perturbed else 0)
            for t in plan.tasks
        }

    # --- commands ------------------------------------------------------------------------

    def command(self, n: int, c: Command) -> StepVerdict:
        """Execute command ``n`` and judge it."""
        w = self.world
        watch = w.start_watch(n)
        planned = self.schedule.get(n)
        failures: list[str] = []
        held = w.held
        if c.op == "OPEN":
            outcome = ControlOutcome("gripper", "open", 0.0)
            w.open()
            w.settle(w.params.settle_time)
            if held is not None:
                failures += self._resting(held)
                w.rested(held)
        elif c.op == "CLOSE":
            outcome = ControlOutcome("gripper", "closed", 0.0)
            part = w.part_under_tool(self.low)
            if part is None:
                failures.append("CLOSE finds no part under the gripper at the grasp height")
            else:
                w.close(part)
                w.advance(_GRASP_SETTLE)
                held = part
        else:
            outcome = self._move(c, planned)
        w.check_places()
        w.record()
        failures += self._watched(outcome)
        pose_error, expected, present = None, (), ()
        if planned is not None and not failures:
            pose_error, expected, present, more = self._planned(planned)
            failures += more
        return StepVerdict(
            number=n,
            command=_text(c),
            part=held,
            step=None if planned is None else planned.name,
            stage=None if planned is None else str(planned.step.stage),
            controller=outcome.controller,
            stop=outcome.stop,
            ok=not failures,
            failures=tuple(failures),
            duration=watch.duration,
            penetration=watch.penetration,
            penetrated=watch.penetrated,
            force=watch.force,
            grip=watch.grip,
            pose_error=pose_error,
            expected=expected,
            present=present,
            band=outcome.band,
        )

    def _target(self, c: Command) -> np.ndarray:
        x, y, z = c.position  # type: ignore[misc]
        angle = self.previous[3] if c.angle is None else math.radians(c.angle)
        return np.array([x, y, z, angle])

    def _path(self, c: Command, target: np.ndarray) -> Path:
        """The tool's path: from where it is to the target; a ROTATES about the pole of the
        program's last target and this one (the program's own semantics)."""
        w = self.world
        turned = abs(math.remainder(target[3] - self.previous[3], 2 * math.pi)) > _SAME_ANGLE
        if c.op == "ROTATES" and turned:
            a, b = (
                Pose(float(p[0]), float(p[1]), float(p[3]) or 0.0) for p in (self.previous, target)
            )
            centre, _ = pole(a, b)
            return turn(w.tool, centre, float(target[3] - w.tool[3]))
        return line(w.tool, target)

    def _move(self, c: Command, planned: PlannedStep | None) -> ControlOutcome:
        w, p = self.world, self.world.params
        target = self._target(c)
        path = self._path(c, target)
        self.previous = target
        if w.held is None:  # the empty tool has no geometry: its moves push nothing
            w.command(path.end)
            w.advance()
            return ControlOutcome("position move", "end", path.length)
        if not self.feedback or planned is None:
            lifting = abs(path.end[2] - path.start[2]) > _HALF_STEP
            low = abs(path.start[2] - self.low) <= _HALF_STEP
            speed = p.lift_speed if lifting else p.move_speed if low else p.transfer_speed
            return position_move(w, path, speed)
        normals = np.array([k.normal for k in planned.maintained]).reshape(-1, 2)
        guard = bool(planned.resisting)
        meet = planned.contact_at
        if planned.controller == "guarded move":
            return guarded_move(w, path, lever=planned.lever, guard=guard, contact_at=meet)
        if planned.controller == "compliant slide":
            return compliant_slide(w, path, normals, guard=guard, contact_at=meet)
        if planned.controller == "compliant rotation":
            return compliant_rotation(
                w, path, normals, lever=planned.lever, guard=guard, contact_at=meet
            )
        return position_move(w, path, p.move_speed)

    # --- verdicts ------------------------------------------------------------------------

    def _watched(self, outcome: ControlOutcome) -> list[str]:
        """What the watch saw go wrong during the command."""
        w, p, out = self.world, self.world.params, []
        watch = w.watch
        if watch.unstable:
            return [f"the simulation diverged ({w.diverged}): no verdict is possible"]
        if watch.force > p.force_limit:
            out.append(
                f"jammed against {watch.pushed_by}: contact force {watch.force:.1f} N "
                f"(limit {p.force_limit:g} N)"
            )
        if watch.penetration > PENETRATION_TOLERANCE:
            a, b = watch.penetrated  # type: ignore[misc]
            out.append(
                f"{a} and {b} penetrate {length_text(watch.penetration, '.4g')} deep "
                f"(tolerance {length_text(PENETRATION_TOLERANCE, 'g')})"
            )
        if outcome.stop == "stuck":
            out.append(
                "the part is stuck: it rests on an edge it could not slide off within "
                f"the wrist's travel ({length_text(p.wrist_travel, 'g')}), or it stopped moving"
            )
        if outcome.stop == "no contact":
            out.append(
                f"the guarded move felt no contact up to {length_text(p.overshoot, 'g')} past its "
                "planned end"
            )
        if outcome.band is not None:
            low, high = p.force_band
            if outcome.band[0] < low or outcome.band[1] > high:
                out.append(
                    f"the maintained contact force left its band [{low:g}, {high:g}] N "
                    f"({outcome.band[0]:.2f} to {outcome.band[1]:.2f} N)"
                )
        if watch.grip > p.grip_force:
            out.append(
                f"the part slipped out of the fingers: the grasp carried "
                f"{watch.grip:.1f} N (they hold {p.grip_force:g} N; dropped)"
            )
        if watch.knocked > KNOCK_TOLERANCE:
            out.append(
                f"{watch.knocked_part} was knocked {length_text(watch.knocked, '.4g')} out of "
                f"place (tolerance {length_text(KNOCK_TOLERANCE, 'g')})"
            )
        return out

    def _touching(self, part: str) -> dict[str, float]:
        """The bodies in MuJoCo's contact list with ``part``, and their forces (N)."""
        out = {}
        for c in self.world.contacts():
            if part in c.bodies and c.distance <= CONTACT_PRESENCE_TOLERANCE:
                out[c.bodies[0] if c.bodies[1] == part else c.bodies[1]] = c.force
        return out

    def _planned(self, planned: PlannedStep):
        """The checks of a command that executes a step of the plan."""
        w, failures = self.world, []
        end = planned.step.end
        error = w.displacement(planned.part, np.array([float(end.x), float(end.y), end.theta]))
        tolerance = self.tolerance[planned.part]
        if error > tolerance:
            failures.append(
                f"ends {length_text(error, '.4g')} from the step's planned pose (tolerance "
                f"{length_text(tolerance, '.4g')})"
            )
        expected = tuple(sorted({c.other for c in planned.expected}))
        touching = self._touching(planned.part)
        missing = [b for b in expected if b not in touching]
        if missing:
            failures.append(f"the plan's contact with {', '.join(missing)} is missing")
        low = w.params.force_band[0]
        pressed = [b for b, f in touching.items() if b not in expected and f > low]
        if pressed:
            failures.append(
                f"presses on {', '.join(sorted(pressed))}, which the plan's pose does not touch"
            )
        return error, expected, tuple(sorted(touching)), failures

    def _resting(self, part: str) -> list[str]:
        w = self.world
        out = []
        if w.table_under(part) is None:
            out.append(f"{part} was released off both tables (dropped)")
        elif w.height(part) > REST_HEIGHT_TOLERANCE:
            out.append(
                f"{part} was released {length_text(w.height(part), '.3g')} above its table, on "
                "something (dropped)"
            )
        return out

    def finals(self) -> tuple[PartVerdict, ...]:
        """Every part against its observed final pose and contacts."""
        w, scene = self.world, self.plan.scene
        names = fixture_names(scene)
        out = []
        for task in self.plan.tasks:
            name = task.part.name
            final = table_to_robot(task.final.localised, scene.work_table)
            error = w.displacement(name, np.array([float(final.x), float(final.y), final.theta]))
            expected = sorted({names.get((scene.work_table.name, o), o) for o in _others(task)})
            touching = self._touching(name)
            failures = []
            if error > self.tolerance[name]:
                failures.append(
                    f"ends {length_text(error, '.4g')} from its observed final pose "
                    f"(tolerance {length_text(self.tolerance[name], '.4g')})"
                )
            missing = [b for b in expected if b not in touching]
            if missing:
                failures.append(f"its observed contact with {', '.join(missing)} is missing")
            resting = w.table_under(name) == scene.work_table.name
            resting = resting and w.height(name) <= REST_HEIGHT_TOLERANCE
            if not resting:
                failures.append("it does not rest on the work table")
            out.append(
                PartVerdict(
                    name,
                    not failures,
                    tuple(failures),
                    error,
                    self.tolerance[name],
                    tuple(expected),
                    tuple(sorted(touching)),
                    resting,
                )
            )
        return tuple(out)


def _others(task) -> set[str]:
    """The bodies the part's observed final pose touches (scene names)."""
    return {
        d.vertex_part if d.vertex_owner == "environment" else d.edge_part
        for d in task.final.features
    }


def _check_arguments(plan, program, seed, perturb, feedback, params) -> None:
    """One InvalidInputError for an argument of the wrong type (not an AttributeError later)."""
    checks = [
        ("plan", plan, TaskModel, "a TaskModel (apo_sym.apo.plan.plan_scene of a scene)"),
        ("params", params, (PhysicsParameters, type(None)), "a PhysicsParameters or None"),
        ("program", program, (Program, type(None)), "a robot Program or None"),
    ]
    for name, value, kind, wanted in checks:
        if not isinstance(value, kind):
            raise InvalidInputError(f"{name} must be {wanted}, got {type(value).__name__}")
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise InvalidInputError(f"seed must be a non-negative int, got {seed!r}")
    for name, flag in (("perturb", perturb), ("feedback", feedback)):
        if not isinstance(flag, bool | np.bool_):
            raise InvalidInputError(f"{name} must be True or False, got {flag!r}")


def run_physics(
    plan: TaskModel,
    program: Program | None = None,
    *,
    seed: int = 0,
    perturb: bool = False,
    feedback: bool = True,
    params: PhysicsParameters | None = None,
) -> PhysicsReport:
    """Execute ``program`` (default: the plan's, :func:`~apo_sym.apo.program.build_program`)
    in MuJoCo and judge every command and the result.

    Parameters
    ----------
    plan
        The task model; its scene is simulated.
    program
        The robot program to run; it is emitted as RobotWorld text and read back, so
        what runs is what the robot would get.
    seed, perturb
        With ``perturb``, the parts start at their storage poses moved within the
        scene's declared observation noise
        (:func:`~apo_sym.physics.uncertainty.perturbed_starts` with
        ``numpy.random.default_rng(seed)``); the pose tolerances then grow by what that
        noise can move a vertex.
    feedback
        Run the guarded and compliant controllers where the plan's steps ask for
        them (True), or every command position-controlled (False: open loop).
    params
        The model's and the controllers' parameters (default
        :class:`~apo_sym.physics.parameters.PhysicsParameters`).

    Returns
    -------
    PhysicsReport
        The verdicts; ``report.ok`` is the overall one, ``report.failure`` says where
        and why the run failed.  The same inputs give the same report.
    """
    _check_arguments(plan, program, seed, perturb, feedback, params)
    params = PhysicsParameters() if params is None else params
    program = parse_robotworld(emit_robotworld(build_program(plan) if program is None else program))
    if perturb:
        starts, offsets = perturbed_starts(plan, np.random.default_rng(seed))
    else:
        starts, offsets = storage_poses(plan), {}
    built = build_model(plan, starts, params)
    world = World(built, params, float(plan.scene.robot.safe_height))
    run = _Run(plan, world, plan_schedule(plan, program), feedback, perturb)
    with scene_units(plan.scene.units[0]):  # the failures speak the scene's unit
        failure, steps, parts = _execute(run, world, program)
    return PhysicsReport(
        ok=failure is None,
        failure=failure,
        steps=tuple(steps),
        parts=parts,
        commands=len(program.commands),
        feedback=feedback,
        seed=seed if perturb else None,
        perturbation=offsets,
        parameters=params.as_dict()
        | {"friction": dict(built.friction), "table_friction": dict(built.table_coefficients)},
        trajectory=world.trajectory,
        mujoco=mujoco.__version__,
    )


def _execute(
    run: _Run, world: World, program: Program
) -> tuple[str | None, list[StepVerdict], tuple[PartVerdict, ...]]:
    """Run the program's commands until one fails; then the parts' final verdicts."""
    steps: list[StepVerdict] = []
    failure = None
    for n, c in enumerate(program.commands, start=1):
        verdict = run.command(n, c)
        steps.append(verdict)
        if not verdict.ok:
            who = f"{verdict.part}: " if verdict.part else ""
            step = f" ({verdict.step})" if verdict.step else ""
            failure = f"program command {n} [{verdict.command}]{step}: {who}" + "; ".join(
                verdict.failures
            )
            break
    parts: tuple[PartVerdict, ...] = ()
    if failure is None:
        if world.held is not None:
            failure = f"the program ends still holding {world.held}"
        else:
            parts = run.finals()
            bad = next((p for p in parts if not p.ok), None)
            if bad is not None:
                failure = f"after the program: {bad.part}: " + "; ".join(bad.failures)
    return failure, steps, parts
