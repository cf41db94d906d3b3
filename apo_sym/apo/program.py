"""Program building: the task model as a robot :class:`~apo_sym.robot.program.Program`.

Per part, :func:`build_program` writes three sections: the pick and disassembly
at the parts table, the global motion at the safe height along
:func:`~apo_sym.apo.workspace.global_path`, and the assembly at the work table.
The tool holds the part at its grasp, so every command is the part's planned
pose composed with the grasp, rounded as the program rounds (0.01 inch, 0.01
degree).  A rotation therefore turns about the pole of its rounded start and end
tool poses, which the simulator confirms before the task model records it
(``executed_centre`` of :class:`~apo_sym.apo.taskmodel.Step`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from decimal import Decimal

from shapely.geometry import Polygon

from apo_sym.apo.motions import PENETRATION_DEPTH_TOLERANCE, _confirm, _Planned
from apo_sym.apo.scenefile import Grasp, RobotSpec, SceneSpec, TableSpec
from apo_sym.apo.tables import robot_to_table, table_origin, table_to_robot
from apo_sym.apo.taskmodel import GlobalMove, PartTask, Stage, Step, TaskModel
from apo_sym.apo.workspace import global_path, workspace_obstacles
from apo_sym.errors import InvalidInputError, PlanningError
from apo_sym.geometry.poses import Pose, compose, invert, pole
from apo_sym.geometry.scene import Part
from apo_sym.geometry.simulate import Rotation
from apo_sym.robot.program import (
    STEPPER_RESOLUTION,
    Command,
    Program,
    Section,
    approachs,
    close,
    moves,
    open_,
    rotates,
)

__all__ = [
    "HOME",
    "build_program",
]

#: Where the tool starts and ends (robot frame, at the safe height, angle 0).
HOME = (0.0, 0.0)

_Tool = tuple[float, float, float]


def _tool(pose: Pose, grasp: Grasp) -> _Tool:
    """Tool point and angle (degrees) holding ``grasp`` of a part at ``pose``."""
    tool = compose(pose, Pose(float(grasp.x), float(grasp.y), math.radians(grasp.angle)))
    return float(tool.x), float(tool.y), tool.degrees


def _program_tool(pose: Pose, grasp: Grasp, step: Decimal) -> Pose:
    """The tool pose the program will command for a part at ``pose``: rounded as the
    program rounds (to the robot's ``step`` inch, 0.01 degree)."""
    x, y, a = _tool(pose, grasp)
    c = rotates(1, x, y, 0, a, step=step)
    return Pose(float(c.args[0]), float(c.args[1]), math.radians(float(c.args[3])))


def _as_executed(
    step: Step,
    grasp: Grasp,
    shape: Part,
    environment: Sequence[Part],
    table: TableSpec,
    where: str,
    resolution: Decimal = STEPPER_RESOLUTION,
) -> Step:
    """A rotation as the program will execute it: the robot turns about the pole of its
    rounded start and end tool poses, which the simulator must confirm.  The task model
    records that executed centre (``executed_centre``); ``resolution`` is the robot's
    step (inch)."""
    if not isinstance(step.motion, Rotation):
        return step
    t0, t1 = (_program_tool(p, grasp, resolution) for p in (step.start, step.end))
    try:
        centre, angle = pole(t0, t1)
    except InvalidInputError:
        raise PlanningError(
            f"{where}: the rotation {step.source.value} -> {step.target.value} rounds to no "
            "turn at the program's 0.01 degree resolution"
        ) from None
    ox, oy = table_origin(table)
    executed = Rotation.by_angle((centre[0] - ox, centre[1] - oy), angle)
    # the part's start pose as the rounded tool holds it, in the table's frame
    held = Pose(float(grasp.x), float(grasp.y), math.radians(grasp.angle))
    start = robot_to_table(compose(t0, invert(held)), table)
    _confirm(
        shape, _Planned(executed, start, start), environment, where,
        f"rotation {step.source.value} -> {step.target.value} as the program executes it "
        f"(about ({centre[0]:.4f}, {centre[1]:.4f}))", PENETRATION_DEPTH_TOLERANCE,
    )  # fmt: skip
    return dataclasses.replace(step, executed_centre=centre)


def _pick(robot: RobotSpec, here: Sequence[float], pick: _Tool, obstacles: list[Polygon]):
    """Open, go around the obstacles from ``here`` to above ``pick``, turn, lower, close."""
    arm, safe, low, k = robot.arm, float(robot.safe_height), float(robot.grasp_height), robot.step
    path = global_path(here, pick[:2], obstacles, float(robot.gripper_radius))
    return [
        open_(arm),
        *(moves(arm, x, y, safe, step=k) for x, y in path),
        rotates(arm, pick[0], pick[1], safe, pick[2], step=k),
        approachs(arm, *pick[:2], low, pick[2], step=k),
        close(arm),
    ]


def _global_commands(robot: RobotSpec, step: Step, start: _Tool) -> tuple[Command, ...]:
    """The global move's waypoints at the safe height, turning to ``start`` at the end."""
    arm, safe, k = robot.arm, float(robot.safe_height), robot.step
    cmds = [moves(arm, x, y, safe, step=k) for x, y in step.motion.waypoints]
    return (*cmds, rotates(arm, start[0], start[1], safe, start[2], step=k))


def _step_command(robot: RobotSpec, step: Step, tool: _Tool) -> Command:
    """An in-plane step at the grasp height: a rotation turns, an assembly translation
    approaches (a guarded move), a disassembly translation moves."""
    arm, low, k = robot.arm, float(robot.grasp_height), robot.step
    if isinstance(step.motion, Rotation):
        return rotates(arm, tool[0], tool[1], low, tool[2], step=k)
    if step.stage is Stage.ASSEMBLY:
        return approachs(arm, tool[0], tool[1], low, tool[2], step=k)
    return moves(arm, tool[0], tool[1], low, step=k)


def _part_sections(
    spec: SceneSpec, task: PartTask, here: Sequence[float], obstacles: list[Polygon]
) -> tuple[list[Section], tuple[float, float]]:
    """The sections of one part, the tool starting at ``here``; and where the tool ends."""
    robot, g, name = spec.robot, task.grasp, task.part.name
    arm, safe, low = robot.arm, float(robot.safe_height), float(robot.grasp_height)
    tool = _tool(table_to_robot(task.storage.localised, spec.parts_table), g)
    cmds = _pick(robot, here, tool, obstacles)
    sections = []
    for step in task.steps:
        if step.stage is Stage.ASSEMBLY and isinstance(step.motion, GlobalMove):
            cmds.append(approachs(arm, tool[0], tool[1], safe, tool[2], step=robot.step))  # lift
            tool = _tool(step.end, g)
            cmds += _global_commands(robot, step, tool)
            cmds.append(approachs(arm, tool[0], tool[1], low, tool[2], step=robot.step))
            continue
        if step.stage is not Stage.GLOBAL:
            tool = _tool(step.end, g)
            cmds.append(_step_command(robot, step, tool))
            continue
        cmds.append(approachs(arm, tool[0], tool[1], safe, tool[2], step=robot.step))
        sections.append(Section("Disassembly at the parts table", name, tuple(cmds)))
        tool = _tool(step.end, g)
        sections.append(
            Section("Global motion to the work table", name, _global_commands(robot, step, tool))
        )
        cmds = [approachs(arm, tool[0], tool[1], low, tool[2], step=robot.step)]
    cmds += [open_(arm), approachs(arm, tool[0], tool[1], safe, tool[2], step=robot.step)]
    sections.append(Section("Assembly at the work table", name, tuple(cmds)))
    return sections, tool[:2]


def build_program(model: TaskModel) -> Program:
    """The robot program of a task model: per part, disassembly, global move and assembly.

    The arm starts at :data:`HOME` with the gripper open; free moves at the safe
    height go around workspace obstacles (:func:`~apo_sym.apo.workspace.global_path`).
    """
    spec = model.scene
    obstacles = workspace_obstacles(spec)
    here: Sequence[float] = HOME
    sections: list[Section] = []
    for task in model.tasks:
        part_sections, here = _part_sections(spec, task, here, obstacles)
        sections += part_sections
    return Program(spec.robot.arm, tuple(sections))
