"""Execution check: run a robot program in the simulator and compare with the observations.

:func:`run_program` executes a :class:`~apo_sym.robot.program.Program` command by
command (read back from its emitted RobotWorld text by :func:`check_plan`, so
the numbers checked are the rounded ones the robot gets).  The tool carries the
part it closed on; at the grasp height every motion of a held part is a finite
translation or rotation checked along its whole sweep by
:func:`apo_sym.geometry.simulate.sweep_penetration_depth` against that table's fixtures
and the parts lying on it; at the safe height the carried part's footprint must
keep clear of the workspace obstacles.  Penetration is a **depth** (the deepest
point of the swept region inside a body, see
:func:`apo_sym.geometry.simulate.penetration_depth`), tolerated up to the scene's
``robot.max_penetration`` (by default
:data:`~apo_sym.apo.motions.PENETRATION_DEPTH_TOLERANCE`: the program's 0.01 inch
steps put a part up to about 0.0071 inch off its planned pose, so planned contacts
execute a little loose or tight); a corner driven deeper is a collision,
however small the overlap area.

:func:`check_plan` then recognises, like an observation with the program's own
precision as its noise (:func:`execution_noise` of the scene's ``robot.resolution``,
the robot's step), the part's pose after every
motion at a table -- so every slide is verified to keep the contacts of its
planned state -- and every part's executed final pose, which must be in the
observed contact state and within :data:`EXECUTION_POSE_TOLERANCE` of the
localised observation.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from decimal import Decimal
from fractions import Fraction
from typing import Any

from shapely.geometry import LineString, Point, Polygon

from apo_sym.apo.motions import _HALF_STEP, PENETRATION_DEPTH_TOLERANCE
from apo_sym.apo.program import HOME, build_program
from apo_sym.apo.recognition import recognise
from apo_sym.apo.scenefile import ObservationNoise, TableSpec
from apo_sym.apo.tables import robot_to_table, table_fixtures, table_origin, table_to_robot
from apo_sym.apo.taskmodel import GlobalMove, Stage, TaskModel
from apo_sym.apo.units import length_text, point_text, scene_units
from apo_sym.apo.workspace import grasp_reach, workspace_obstacles
from apo_sym.core.states import State
from apo_sym.errors import (
    InvalidGeometryError,
    InvalidInputError,
    PlanningError,
    VerificationError,
)
from apo_sym.geometry.poses import Pose, compose, invert, pole
from apo_sym.geometry.scene import Part, Scene
from apo_sym.geometry.simulate import (
    Rotation,
    Translation,
    penetration_depth,
    sweep_penetration_depth,
)
from apo_sym.linalg import cross2, dot
from apo_sym.robot.program import (
    ANGLE_RESOLUTION,
    STEPPER_RESOLUTION,
    Program,
    emit_robotworld,
    parse_robotworld,
)

__all__ = [
    "EXECUTION_NOISE",
    "EXECUTION_POSE_TOLERANCE",
    "EXECUTION_STEP_SHARE",
    "ExecutionReport",
    "check_plan",
    "execution_noise",
    "run_program",
]

#: Largest vertex displacement (inch) between an executed final pose and the observed one.
EXECUTION_POSE_TOLERANCE = 0.02
#: How far an executed pose is from the planned one, as a share of the robot's step
#: (unit: the step): half a step per coordinate, plus the grasp offset turned by the
#: angle rounding (0.01 degree).
EXECUTION_STEP_SHARE = Fraction(3, 5)


def execution_noise(step: Decimal) -> ObservationNoise:
    """The noise model executed poses are recognised with, for a robot whose program
    positions are multiples of ``step`` inch: :data:`EXECUTION_STEP_SHARE` of the step
    and the program's angle resolution.

    Examples
    --------
    >>> execution_noise(Decimal("0.01")).position
    Fraction(3, 500)
    """
    return ObservationNoise(EXECUTION_STEP_SHARE * Fraction(step), Fraction(ANGLE_RESOLUTION))


#: The noise model of executed poses for the default robot (0.01 inch steps).
EXECUTION_NOISE = execution_noise(STEPPER_RESOLUTION)
_SAME_ANGLE = float(ANGLE_RESOLUTION) / 2


@dataclass
class ExecutionReport:
    """What :func:`run_program` saw.

    Attributes
    ----------
    poses
        Each part's pose after the program (robot frame).
    worst_penetration
        The largest penetration depth (inch) of a checked sweep or landing.
    allowed_penetration
        The deepest penetration (inch) the check accepts (the scene's
        ``robot.max_penetration``).
    motions
        Number of in-plane motions of a held part that were checked.
    visits
        ``(command number, part, table name, pose)`` after every in-plane motion and
        landing of a held part at a table, in program order.
    final_states
        Filled by :func:`check_plan`: the state recognised at each executed final pose.
    step_states
        Filled by :func:`check_plan`: per part, the states recognised at its visits.
    """

    poses: dict[str, Pose]
    worst_penetration: float = 0.0
    allowed_penetration: float = PENETRATION_DEPTH_TOLERANCE
    motions: int = 0
    visits: list[tuple[int, str, str, Pose]] = field(default_factory=list)
    final_states: dict[str, State] = field(default_factory=dict)
    step_states: dict[str, list[State]] = field(default_factory=dict)


class _World:
    def __init__(self, model: TaskModel) -> None:
        spec = model.scene
        self.spec = spec
        self.safe, self.low = float(spec.robot.safe_height), float(spec.robot.grasp_height)
        self.allowed = float(spec.robot.max_penetration)
        self.tables = (spec.parts_table, spec.work_table)
        self.fixtures = {t.name: _shifted(table_fixtures(t), t) for t in self.tables}
        self.shapes = {t.part.name: Part(t.part.name, t.part.polygon) for t in model.tasks}
        self.poses: dict[str, Pose] = {
            t.part.name: table_to_robot(t.storage.localised, spec.parts_table) for t in model.tasks
        }
        self.reach = {t.part.name: grasp_reach(t.part, t.grasp) for t in model.tasks}
        self.obstacles = workspace_obstacles(spec)
        self.tool = (*HOME, self.safe, 0.0)
        self.held: str | None = None
        self.grip = Pose(0.0, 0.0, 0.0)
        self.report = ExecutionReport(self.poses, allowed_penetration=self.allowed)
        self.command: Any = None
        self.n = 0

    def fail(self, n: int, text: str) -> VerificationError:
        return VerificationError(f"program command {n}: {text} [{_text(self.command)}]")

    def table_at(self, x: float, y: float) -> TableSpec | None:
        for t in self.tables:
            ox, oy = table_origin(t)
            outline = Polygon([(float(a) + ox, float(b) + oy) for a, b in t.outline])
            if outline.covers(Point(x, y)):
                return t
        return None

    def environment(self, table: TableSpec) -> list[Part]:
        others = [
            self.shapes[n].placed(p)
            for n, p in self.poses.items()
            if n != self.held and self.table_at(*_centroid(self.shapes[n], p)) is table
        ]
        return self.fixtures[table.name] + others

    def held_part(self) -> Part:
        return self.shapes[self.held].placed(self.poses[self.held])

    def planar(self, n: int, motion: Translation | Rotation) -> None:
        """Check an in-plane motion of the held part at the grasp height."""
        part = self.held_part()
        table = self.table_at(*self.tool[:2])  # a held part was lowered onto a table
        if table is None:  # e.g. a part stored outside its table's outline
            raise self.fail(n, f"{self.held} is moved in the plane over no table")
        try:
            depth, hit = sweep_penetration_depth(
                Scene(part, tuple(self.environment(table))), motion
            )
        except InvalidGeometryError as exc:
            raise self.fail(n, f"the motion of {self.held} cannot be checked: {exc}") from None
        self.report.worst_penetration = max(self.report.worst_penetration, depth)
        self.report.motions += 1
        if depth > self.allowed:
            raise self.fail(
                n,
                f"{self.held} penetrates the {table.name} scene: it cuts {length_text(depth)} "
                f"into {hit} (the scene allows {length_text(self.allowed, 'g')}, "
                "robot.max_penetration)",
            )

    def free(self, n: int, path: LineString | Point, radius: float) -> None:
        """Check motion at the safe height against the workspace obstacles."""
        region = path.buffer(radius)
        if any(region.intersects(o) for o in self.obstacles):
            raise self.fail(n, "the tool or its load hits a workspace obstacle")

    def radius(self) -> float:
        return self.reach[self.held] if self.held else float(self.spec.robot.gripper_radius)

    def carry(self, target: tuple[float, float, float, float]) -> None:
        self.tool = target
        if self.held:
            self.poses[self.held] = compose(self.tool2d(), self.grip)

    def visit(self) -> None:
        """Record the held part's pose at the table under the tool."""
        table = self.table_at(*self.tool[:2])
        if self.held and table is not None:
            self.report.visits.append((self.n, self.held, table.name, self.poses[self.held]))

    def tool2d(self) -> Pose:
        x, y, _, a = self.tool
        return Pose(x, y, math.radians(a))


def _text(c: Any) -> str:
    """A command as the RobotWorld line it came from."""
    if c is None:
        return "no command"
    args = f",[{', '.join(str(a) for a in c.args)}]" if c.args else ""
    return f"{c.op}({c.arm}{args})"


def _shifted(parts: list[Part], table: TableSpec) -> list[Part]:
    """Exact parts in ``table``'s frame placed in the robot frame."""
    return [p.placed(Pose(*table_origin(table))) for p in parts]


def _centroid(shape: Part, pose: Pose) -> tuple[float, float]:
    c = shape.placed(pose).shape.centroid
    return (c.x, c.y)


def _straight(w: _World, n: int, target: tuple[float, float, float, float]) -> None:
    x0, y0, z0, _ = w.tool
    x1, y1, z1, _ = target
    moved = math.hypot(x1 - x0, y1 - y0) > _HALF_STEP
    planar = (
        abs(z0 - w.low) <= _HALF_STEP and abs(z1 - w.low) <= _HALF_STEP and moved and bool(w.held)
    )
    if planar:
        w.planar(n, Translation((x1 - x0, y1 - y0)))
    elif moved and abs(z0 - z1) > _HALF_STEP:
        raise w.fail(n, "a move changes height and position at once")
    elif moved:
        if abs(z0 - w.safe) > _HALF_STEP:
            raise w.fail(n, f"a free move below the safe height ({length_text(z0, '.4g')})")
        w.free(n, LineString([(x0, y0), (x1, y1)]), w.radius())
    w.carry(target)
    if w.held and abs(z1 - w.low) <= _HALF_STEP and abs(z0 - z1) > _HALF_STEP:
        # lowered onto a table: the part must land clear of everything there
        table = w.table_at(x1, y1)
        if table is None:
            raise w.fail(n, f"{w.held} lowered off both tables")
        part = w.held_part()
        depth, hit = max(
            ((penetration_depth(part.shape, e.shape), e.name) for e in w.environment(table)),
            default=(0.0, None),
        )
        w.report.worst_penetration = max(w.report.worst_penetration, depth)
        if depth > w.allowed:
            raise w.fail(
                n,
                f"{w.held} is lowered onto another object at the {table.name}: it lands "
                f"{length_text(depth)} deep in {hit} (the scene allows "
                f"{length_text(w.allowed, 'g')}, "
                "robot.max_penetration)",
            )
        w.visit()
    elif planar:
        w.visit()


def _rotate(w: _World, n: int, target: tuple[float, float, float, float]) -> None:
    x0, y0, z0, a0 = w.tool
    x1, y1, z1, a1 = target
    if abs(z1 - z0) > _HALF_STEP:
        raise w.fail(n, "ROTATES must keep the height")
    if abs(a1 - a0) <= _SAME_ANGLE:
        if math.hypot(x1 - x0, y1 - y0) > _HALF_STEP:
            raise w.fail(n, "ROTATES without a change of angle cannot move the tool")
        return
    centre, angle = pole(w.tool2d(), Pose(x1, y1, math.radians(a1)))
    low = bool(w.held) and abs(z0 - w.low) <= _HALF_STEP
    if low:
        if not abs(angle) < math.pi:
            raise w.fail(n, f"a held part turned by {math.degrees(angle):.2f} deg at once")
        w.planar(n, Rotation.by_angle(centre, angle))
    else:
        r = math.dist(centre, (x0, y0)) + w.radius()
        w.free(n, Point(centre), r)
    w.carry(target)
    if low:
        w.visit()


def run_program(program: Program, model: TaskModel) -> ExecutionReport:
    """Execute ``program`` on the scene of ``model`` (its storage poses) in the simulator.

    Raises
    ------
    VerificationError
        A motion penetrates, hits an obstacle, grasps nothing, or is malformed.
    """
    with scene_units(model.scene.units[0]):
        w = _World(model)
        for n, c in enumerate(program.commands, start=1):
            w.command, w.n = c, n
            if c.op == "OPEN":
                w.held = None
            elif c.op == "CLOSE":
                if abs(w.tool[2] - w.low) > _HALF_STEP:
                    raise w.fail(n, "CLOSE above the grasp height grasps nothing")
                here = Point(w.tool[:2])
                names = [m for m, p in w.poses.items() if w.shapes[m].placed(p).shape.covers(here)]
                if not names:
                    raise w.fail(
                        n, f"CLOSE at {point_text(w.tool[:2])} finds no part under the gripper"
                    )
                w.held = names[0]
                w.grip = compose(invert(w.tool2d()), w.poses[w.held])
            elif c.op == "MOVES":
                _straight(w, n, (*c.position, w.tool[3]))  # type: ignore[arg-type]
            elif c.op == "APPROACHS":
                if abs(c.angle - w.tool[3]) > _SAME_ANGLE:
                    raise w.fail(n, "APPROACHS must keep the tool angle")
                _straight(w, n, (*c.position, c.angle))  # type: ignore[arg-type]
            elif c.op == "ROTATES":
                _rotate(w, n, (*c.position, c.angle))  # type: ignore[arg-type]
            else:  # pragma: no cover - Command validates op
                raise InvalidInputError(f"unknown command {c.op}")
        if w.held is not None:
            raise VerificationError(f"the program ends still holding {w.held}")
        return w.report


def _moves(step: Any) -> bool:
    m = step.motion
    if isinstance(m, GlobalMove):
        return False
    return isinstance(m, Rotation) or m.distance > _HALF_STEP


def _collapse(states: list[State]) -> list[State]:
    return [s for i, s in enumerate(states) if i == 0 or s is not states[i - 1]]


def _expected(task: Any) -> dict[str, list[State]]:
    """The planned states after every executed motion, per table (consecutive repeats
    collapsed: a slide within a state is verified by every visit keeping it)."""
    parts = [s.target for s in task.steps if s.stage is Stage.DISASSEMBLY and _moves(s)]
    assembly = [s for s in task.steps if s.stage is Stage.ASSEMBLY]
    landing = assembly[0].source if assembly else task.final.state
    work = []
    for s in assembly:
        if _moves(s):
            work.append(s.target)
        elif not work:
            landing = s.target  # lowered along Z straight into the state
    return {"parts_table": _collapse(parts), "work_table": _collapse([landing, *work])}


def _recognised(
    shape: Part, pose: Pose, table: TableSpec, env: list[Part], where: str, noise=EXECUTION_NOISE
) -> State:
    return _recognised_frame(shape, pose, table, env, where, noise).state


# an ambiguous executed pose is the robot's precision, not an observation's
_ROBOT_NOT_OBSERVATION = (
    ("; observe it more precisely", ""),
    ("the observation of", "the executed pose of"),
    ("within the observation noise", "at that precision"),
)


def _recognised_frame(
    shape: Part,
    pose: Pose,
    table: TableSpec,
    env: list[Part],
    where: str,
    noise: ObservationNoise = EXECUTION_NOISE,
):
    local = robot_to_table(pose, table)
    try:
        return recognise(shape, local, env, where=where, noise=noise, near=False)
    except PlanningError as exc:
        reason = str(exc).removeprefix(f"{where}: ")
        if "ambiguous" in reason:  # the cause is the robot's precision, not an observation
            for said, meant in _ROBOT_NOT_OBSERVATION:
                reason = reason.replace(said, meant)
            raise VerificationError(
                f"{where}: the robot's steps ({length_text(_step_of(noise), 'g')}, "
                f"robot.resolution; {ANGLE_RESOLUTION} deg) place a part only to within "
                f"{length_text(noise.position, '.3g')} and {float(noise.angle):g} deg, so its "
                f"contacts cannot be verified: {reason}; a clearance this small needs a "
                "robot with finer steps (a smaller robot.resolution)"
            ) from None
        raise VerificationError(
            f"{where}: the executed pose is not a contact state: {exc}"
        ) from None


def _contact_lines(frame: Any) -> list[tuple[float, float, float]]:
    """Each contact's line of contact: unit normal and offset ``n · p`` (floats)."""
    lines = []
    for d in frame.features:
        (px, py), (nx, ny) = (map(float, d.contact.point), map(float, d.contact.normal))
        length = math.hypot(nx, ny)
        lines.append((nx / length, ny / length, (nx * px + ny * py) / length))
    return lines


def _step_of(noise: ObservationNoise) -> str:
    """The robot's step (inch) that ``noise`` was made for, as the program writes it."""
    return format(float(noise.position / EXECUTION_STEP_SHARE), "g")


def _same_line(
    a: tuple[float, float, float],
    b: tuple[float, float, float],
    noise: ObservationNoise = EXECUTION_NOISE,
) -> bool:
    angle = math.radians(float(noise.angle))
    turned = abs(cross2(a, b)) <= math.sin(angle) and dot(a[:2], b[:2]) > 0
    return turned and abs(a[2] - b[2]) <= float(noise.position)


def _check_kept_contacts(
    name: str, table: str, frames: list, noise: ObservationNoise = EXECUTION_NOISE
) -> None:
    """A motion that stays in one contact state keeps the contacts it slides along.

    Each contact's line (normal and offset) must still carry a contact afterwards,
    and no new line may appear: a vertex handing its contact over to the next along
    the same line is a slide, a contact moved to another line is a broken contact,
    even where the state's name is the same.  Lines match within
    ``noise`` (its angle and position bounds; the robot's, :func:`execution_noise`).
    """
    for (_, before), (n, after) in itertools.pairwise(frames):
        if before.state is not after.state:
            continue
        was, now = _contact_lines(before), _contact_lines(after)
        lost = [a for a in was if not any(_same_line(a, b, noise) for b in now)]
        made = [b for b in now if not any(_same_line(a, b, noise) for a in was)]
        if lost or made:
            raise VerificationError(
                f"{name} at the {table}: program command {n} keeps the state "
                f"{after.state.value} but not its contacts ({len(lost)} contact lines lost, "
                f"{len(made)} made): a slide must keep the contacts it slides along"
            )


def check_plan(model: TaskModel, program: Program | None = None) -> ExecutionReport:
    """Run the emitted RobotWorld program and compare the result with the observations.

    Every pose a held part reaches at a table is recognised (noise model
    :func:`execution_noise` of the scene's ``robot.resolution``) and the sequence of
    states must be the planned one, so a slide that leaves its contacts, or a push that
    does not reach them, is caught.

    Raises
    ------
    VerificationError
        The execution fails (see :func:`run_program`), a motion ends in another
        state than planned, or a part ends away from its observed final pose or in
        another contact state.
    """
    with scene_units(model.scene.units[0]):
        program = build_program(model) if program is None else program
        report = run_program(parse_robotworld(emit_robotworld(program)), model)
        spec = model.scene
        noise = execution_noise(spec.robot.step)
        tables = {t.name: t for t in (spec.parts_table, spec.work_table)}
        placed: list[Part] = []
        for k, task in enumerate(model.tasks):
            name = task.part.name
            shape = Part(name, task.part.polygon)
            envs = {
                "parts_table": table_fixtures(spec.parts_table)
                + [t.storage.part for t in model.tasks[k + 1 :]],
                "work_table": table_fixtures(spec.work_table) + placed,
            }
            table = spec.work_table
            executed = report.poses[name]
            local = robot_to_table(executed, table)
            ends = [shape.placed(p).world for p in (local, task.final.localised)]
            drift = max(math.dist(a, b) for a, b in zip(*ends, strict=True))
            if drift > EXECUTION_POSE_TOLERANCE:
                raise VerificationError(
                    f"{name} ends {length_text(drift)} from its observed final pose "
                    f"(tolerance {length_text(EXECUTION_POSE_TOLERANCE, 'g')})"
                )
            expected = _expected(task)
            for tname in ("parts_table", "work_table"):
                frames = [
                    (n, _recognised_frame(shape, pose, tables[tname], envs[tname], f"{name} after "
                                          f"program command {n}", noise))
                    for n, part, t, pose in report.visits
                    if part == name and t == tname
                ]  # fmt: skip
                states = _collapse([f.state for _, f in frames])
                report.step_states.setdefault(name, []).extend(f.state for _, f in frames)
                if states != expected[tname]:
                    got = " -> ".join(s.value for s in states) or "nothing"
                    want = " -> ".join(s.value for s in expected[tname]) or "nothing"
                    raise VerificationError(
                        f"{name} at the {tname} passes through {got}; the plan says {want}"
                    )
                _check_kept_contacts(name, tname, frames, noise)
            state = _recognised(
                shape, executed, table, envs["work_table"], f"executed final pose of {name}", noise
            )
            report.final_states[name] = state
            if state is not task.final.state:
                raise VerificationError(
                    f"{name} ends in state {state.value}, observed {task.final.state.value}"
                )
            placed.append(task.final.part)
        return report
