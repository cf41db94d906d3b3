"""Execution check: run a robot program in the simulator and compare with the observations.

:func:`run_program` executes a :class:`~apo_sym.robot.program.Program` command by
command (read back from its emitted RobotWorld text by :func:`check_plan`, so
the numbers checked are the rounded ones the robot gets).  The tool carries the
part it closed on; at the grasp height every motion of a held part is a finite
translation or rotation checked along its whole sweep by
:func:`apo_sym.geometry.simulate.sweep_penetration_area` against that table's fixtures
and the parts lying on it; at the safe height the carried part's footprint must
keep clear of the workspace obstacles.  Penetration up to
:data:`~apo_sym.apo.plan.PENETRATION_DEPTH_TOLERANCE` deep is tolerated (the
program's 0.01 inch rounding makes final contacts a little loose or tight).

:func:`check_plan` then recognises every part's executed final pose like an
observation and requires the observed contact state and a pose within
:data:`EXECUTION_POSE_TOLERANCE` of the localised observation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from shapely.geometry import LineString, Point, Polygon

from apo_sym.apo.plan import (
    HOME,
    PENETRATION_DEPTH_TOLERANCE,
    TaskModel,
    grasp_reach,
    recognise,
    table_fixtures,
    workspace_obstacles,
)
from apo_sym.apo.scenefile import TableSpec
from apo_sym.core.states import State
from apo_sym.errors import InvalidInputError, VerificationError
from apo_sym.geometry.poses import Pose, compose, invert, pole
from apo_sym.geometry.scene import Part, Scene
from apo_sym.geometry.simulate import Rotation, Translation, sweep_penetration_area
from apo_sym.robot.program import (
    ANGLE_RESOLUTION,
    STEPPER_RESOLUTION,
    Program,
    emit_robotworld,
    parse_robotworld,
)

__all__ = [
    "EXECUTION_POSE_TOLERANCE",
    "ExecutionReport",
    "check_plan",
    "run_program",
]

#: Largest vertex displacement (inch) between an executed final pose and the observed one.
EXECUTION_POSE_TOLERANCE = 0.02
_SAME = float(STEPPER_RESOLUTION) / 2
_SAME_ANGLE = float(ANGLE_RESOLUTION) / 2


@dataclass
class ExecutionReport:
    """What :func:`run_program` saw.

    Attributes
    ----------
    poses
        Each part's pose after the program (robot frame).
    worst_penetration
        The largest sweep penetration depth estimate (overlap area / part perimeter, inch).
    motions
        Number of in-plane motions of a held part that were checked.
    final_states
        Filled by :func:`check_plan`: the state recognised at each executed final pose.
    """

    poses: dict[str, Pose]
    worst_penetration: float = 0.0
    motions: int = 0
    final_states: dict[str, State] = field(default_factory=dict)


class _World:
    def __init__(self, model: TaskModel) -> None:
        spec = model.scene
        self.spec = spec
        self.safe, self.low = float(spec.robot.safe_height), float(spec.robot.grasp_height)
        self.tables = (spec.parts_table, spec.work_table)
        self.fixtures = {t.name: _shifted(table_fixtures(t), t) for t in self.tables}
        self.shapes = {t.part.name: Part(t.part.name, t.part.polygon) for t in model.tasks}
        self.poses: dict[str, Pose] = {
            t.part.name: _robot(t.storage.localised, spec.parts_table) for t in model.tasks
        }
        self.reach = {t.part.name: grasp_reach(t.part, t.grasp) for t in model.tasks}
        self.obstacles = workspace_obstacles(spec)
        self.tool = (*HOME, self.safe, 0.0)
        self.held: str | None = None
        self.grip = Pose(0.0, 0.0, 0.0)
        self.report = ExecutionReport(self.poses)

    def fail(self, n: int, text: str) -> VerificationError:
        return VerificationError(f"program command {n}: {text}")

    def table_at(self, x: float, y: float) -> TableSpec | None:
        for t in self.tables:
            outline = Polygon(
                [
                    (float(a) + float(t.origin[0]), float(b) + float(t.origin[1]))
                    for a, b in t.outline
                ]
            )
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
        area = sweep_penetration_area(Scene(part, tuple(self.environment(table))), motion)
        depth = area / part.shape.length
        self.report.worst_penetration = max(self.report.worst_penetration, depth)
        self.report.motions += 1
        if depth > PENETRATION_DEPTH_TOLERANCE:
            raise self.fail(
                n, f"{self.held} penetrates the {table.name} scene ({depth:.3g} inch deep)"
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

    def tool2d(self) -> Pose:
        x, y, _, a = self.tool
        return Pose(x, y, math.radians(a))


def _shifted(parts: list[Part], table: TableSpec) -> list[Part]:
    return [p.placed(Pose(float(table.origin[0]), float(table.origin[1]))) for p in parts]


def _robot(pose: Pose, table: TableSpec) -> Pose:
    return pose.shifted(float(table.origin[0]), float(table.origin[1]))


def _centroid(shape: Part, pose: Pose) -> tuple[float, float]:
    c = shape.placed(pose).shape.centroid
    return (c.x, c.y)


def _straight(w: _World, n: int, target: tuple[float, float, float, float]) -> None:
    x0, y0, z0, _ = w.tool
    x1, y1, z1, _ = target
    moved = math.hypot(x1 - x0, y1 - y0) > _SAME
    if abs(z0 - w.low) <= _SAME and abs(z1 - w.low) <= _SAME and moved and w.held:
        w.planar(n, Translation((x1 - x0, y1 - y0)))
    elif moved and abs(z0 - z1) > _SAME:
        raise w.fail(n, "a move changes height and position at once")
    elif moved:
        if abs(z0 - w.safe) > _SAME:
            raise w.fail(n, f"a free move below the safe height ({z0:.2f} inch)")
        w.free(n, LineString([(x0, y0), (x1, y1)]), w.radius())
    w.carry(target)
    if w.held and abs(z1 - w.low) <= _SAME and abs(z0 - z1) > _SAME:
        # lowered onto a table: the part must land clear of everything there
        table = w.table_at(x1, y1)
        if table is None:
            raise w.fail(n, f"{w.held} lowered off both tables")
        part = w.held_part()
        overlap = max(
            (part.shape.intersection(e.shape).area for e in w.environment(table)), default=0.0
        )
        if overlap / part.shape.length > PENETRATION_DEPTH_TOLERANCE:
            raise w.fail(n, f"{w.held} is lowered onto another object at the {table.name}")


def _rotate(w: _World, n: int, target: tuple[float, float, float, float]) -> None:
    x0, y0, z0, a0 = w.tool
    x1, y1, z1, a1 = target
    if abs(z1 - z0) > _SAME:
        raise w.fail(n, "ROTATES must keep the height")
    if abs(a1 - a0) <= _SAME_ANGLE:
        if math.hypot(x1 - x0, y1 - y0) > _SAME:
            raise w.fail(n, "ROTATES without a change of angle cannot move the tool")
        return
    centre, angle = pole(w.tool2d(), Pose(x1, y1, math.radians(a1)))
    if w.held and abs(z0 - w.low) <= _SAME:
        w.planar(n, Rotation.by_angle(centre, angle))
    else:
        r = math.dist(centre, (x0, y0)) + w.radius()
        w.free(n, Point(centre), r)
    w.carry(target)


def run_program(program: Program, model: TaskModel) -> ExecutionReport:
    """Execute ``program`` on the scene of ``model`` (its storage poses) in the simulator.

    Raises
    ------
    VerificationError
        A motion penetrates, hits an obstacle, grasps nothing, or is malformed.
    """
    w = _World(model)
    for n, c in enumerate(program.commands, start=1):
        if c.op == "OPEN":
            w.held = None
        elif c.op == "CLOSE":
            if abs(w.tool[2] - w.low) > _SAME:
                raise w.fail(n, "CLOSE above the grasp height grasps nothing")
            here = Point(w.tool[:2])
            names = [m for m, p in w.poses.items() if w.shapes[m].placed(p).shape.covers(here)]
            if not names:
                raise w.fail(n, f"CLOSE at {w.tool[:2]} finds no part under the gripper")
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


def check_plan(model: TaskModel, program: Program | None = None) -> ExecutionReport:
    """Run the emitted RobotWorld program and compare the result with the observations.

    Raises
    ------
    VerificationError
        The execution fails (see :func:`run_program`), or a part ends away from
        its observed final pose or in another contact state.
    """
    from apo_sym.apo.plan import build_program

    program = build_program(model) if program is None else program
    report = run_program(parse_robotworld(emit_robotworld(program)), model)
    table = model.scene.work_table
    env = table_fixtures(table)
    for task in model.tasks:
        name = task.part.name
        executed = report.poses[name]
        local = executed.shifted(-float(table.origin[0]), -float(table.origin[1]))
        shape = Part(name, task.part.polygon)
        ends = [shape.placed(p).world for p in (local, task.final.localised)]
        drift = max(math.dist(a, b) for a, b in zip(*ends, strict=True))
        if drift > EXECUTION_POSE_TOLERANCE:
            raise VerificationError(
                f"{name} ends {drift:.3g} inch from its observed final pose "
                f"(tolerance {EXECUTION_POSE_TOLERANCE})"
            )
        frame = recognise(shape, local, env, where=f"executed final pose of {name}")
        report.final_states[name] = frame.state
        if frame.state is not task.final.state:
            raise VerificationError(
                f"{name} ends in state {frame.state.value}, observed {task.final.state.value}"
            )
        env.append(frame.part)
    return report
