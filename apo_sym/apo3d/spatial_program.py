"""The 3-D task model as a six-axis robot program (:mod:`apo_sym.robot.sixaxis`).

The tool holds a part at its grasp (:attr:`~apo_sym.apo3d.SpatialPartTask.grasp`, a
point of the part's frame, the tool's axes along the part's, moved by less than half a
step so that the pick position is on the robot's grid), so a part pose ``P`` gives the
tool pose ``P ∘ G`` with ``G`` the translation to the grasp.  Per part the
program has the planar planner's three sections: pick and disassembly at the parts
table (open, above the grasp at the safe height, down guarded, close, detach), the
global move (up, turn, across, down: ``MOVEL`` for a translation, ``SCREW`` for a
turn), and assembly (each step's motion in the mode the step gives, then open and
retreat up).  Positions are rounded to the robot's step and quaternions to
:data:`~apo_sym.robot.sixaxis.QUATERNION_RESOLUTION` when the commands are made.
"""

from __future__ import annotations

import math
from decimal import Decimal
from fractions import Fraction

from apo_sym.apo3d.spatial_motions import SpatialMotion
from apo_sym.apo3d.spatial_taskmodel import (
    SpatialGlobalMove,
    SpatialPartTask,
    SpatialTaskModel,
)
from apo_sym.robot.program import Program, Section
from apo_sym.robot.sixaxis import SixAxisCommand, close6, movel, open6, screw
from apo_sym.solids import SpatialPose

__all__ = ["build_spatial_program", "quaternion_of", "tool_pose"]


def quaternion_of(pose: SpatialPose) -> tuple[float, float, float, float]:
    """The unit quaternion ``(w, x, y, z)``, ``w ≥ 0``, of a pose's rotation (floats).

    >>> [round(c, 6) for c in quaternion_of(SpatialPose.from_quaternion(1, 0, 0, 1))]
    [0.707107, 0.0, 0.0, 0.707107]
    """
    m = [[float(v) for v in row] for row in pose.rotation]
    tr = m[0][0] + m[1][1] + m[2][2]
    options = [tr, m[0][0], m[1][1], m[2][2]]
    k = max(range(4), key=lambda i: options[i])
    if k == 0:
        w = math.sqrt(max(0.0, 1 + tr)) / 2
        q = [w, (m[2][1] - m[1][2]) / (4 * w), (m[0][2] - m[2][0]) / (4 * w),
             (m[1][0] - m[0][1]) / (4 * w)]  # fmt: skip
    else:
        i = k - 1
        j, h = (i + 1) % 3, (i + 2) % 3
        s = math.sqrt(max(0.0, 1 + m[i][i] - m[j][j] - m[h][h])) * 2
        q = [0.0, 0.0, 0.0, 0.0]
        q[0] = (m[h][j] - m[j][h]) / s
        q[1 + i], q[1 + j], q[1 + h] = s / 4, (m[j][i] + m[i][j]) / s, (m[h][i] + m[i][h]) / s
    if q[0] < 0:
        q = [-c for c in q]
    return (q[0], q[1], q[2], q[3])


def tool_pose(part_pose: SpatialPose, grasp) -> SpatialPose:
    """The tool's pose holding a part at *part_pose* by its *grasp* point (exact)."""
    return part_pose.compose(SpatialPose(translation=grasp))


class _Writer:
    def __init__(self, arm: int, step: Decimal) -> None:
        self.arm, self.step, self.grasp = arm, step, (0, 0, 0)
        self.last: SixAxisCommand | None = None  # the tool's last pose command

    def command(self, op: str, part_pose: SpatialPose, mode: str = "free",
                lift: Fraction | None = None) -> SixAxisCommand:  # fmt: skip
        t = tool_pose(part_pose, self.grasp)
        x, y, z = (float(v) for v in t.translation)
        if lift is not None:
            z = float(lift)
        c = movel(self.arm, (x, y, z), quaternion_of(t), mode, step=self.step)
        if op == "SCREW" or (self.last is not None and self.last.args[3:] != c.args[3:]):
            c = screw(self.arm, (x, y, z), quaternion_of(t), mode, step=self.step)
        self.last = c
        return c

    def motion(self, m: SpatialMotion, mode: str = "free") -> SixAxisCommand:
        return self.command("SCREW" if m.kind == "screw" else "MOVEL", m.end, mode)


def _part_sections(model: SpatialTaskModel, task: SpatialPartTask, w: _Writer) -> list[Section]:
    name = task.part.name
    steps = task.steps
    glob = next(s for s in steps if isinstance(s.motion, SpatialGlobalMove))
    start = steps[0].start
    high = glob.motion.waypoints[1]  # the part lifted to the safe height
    lift = tool_pose(high, w.grasp).translation[2]
    cmds = [open6(w.arm), w.command("MOVEL", start, lift=lift),
            w.command("MOVEL", start, "guarded"), close6(w.arm)]  # fmt: skip
    sections = []
    for s in steps:
        if isinstance(s.motion, SpatialGlobalMove):
            sections.append(Section("Disassembly at the parts table", name, tuple(cmds)))
            moves = tuple(w.motion(m) for m in s.motion.motions)
            sections.append(Section("Global motion to the work table", name, moves))
            cmds = []
        else:
            cmds.append(w.motion(s.motion, s.mode))
    end = steps[-1].end
    cmds += [open6(w.arm), w.command("MOVEL", end, lift=lift)]
    sections.append(Section("Assembly at the work table", name, tuple(cmds)))
    return sections


def _on_the_grid(task: SpatialPartTask, step: Decimal):
    """The grasp moved (by at most half a step per coordinate) so that the tool's pick
    position is a multiple of the robot's *step*: the rounding then puts the part off its
    plan at the work table only, not twice (pick and place)."""
    start = task.steps[0].start
    k = Fraction(step)
    tool = start.apply(task.grasp)
    grid = tuple(round(c / k) * k for c in tool)
    return start.inverse().apply(grid)


def build_spatial_program(
    model: SpatialTaskModel, step: Decimal | None = None, arm: int = 1
) -> Program:
    """The six-axis program of a 3-D task model: per part, disassembly, global move and
    assembly (module text); *step* is the robot's position resolution (inch), None for
    the scene's (``robot.resolution``, by default
    :data:`~apo_sym.robot.program.STEPPER_RESOLUTION`).

    Examples
    --------
    >>> from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE, spatial_scene_from_data
    >>> from apo_sym.apo3d.spatial_plan import plan_spatial_task_model
    >>> program = build_spatial_program(plan_spatial_task_model(
    ...     spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE)))
    >>> [(s.title.split()[0], len(s.commands)) for s in program.sections]
    [('Disassembly', 5), ('Global', 3), ('Assembly', 3)]
    """
    step = model.scene.robot.step if step is None else step
    sections: list[Section] = []
    writer = _Writer(arm, step)
    for task in model.tasks:
        writer.grasp = _on_the_grid(task, step)
        sections += _part_sections(model, task, writer)
    return Program(arm, tuple(sections))
