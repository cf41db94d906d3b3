"""Which controller runs which command: the plan's steps matched to the program.

Each in-plane command of a held part that ends where a step of the task model
ends is that step (:class:`PlannedStep`).  The step's contacts at its start and
end (recognised like the kinematic check's, in the table's frame) say what the
command must do:

* contacts at the end that were not there at the start are *established*; an
  established contact *resists* the motion when continuing the motion would drive
  into it (its contact row is negative on the motion's twist, the project's
  contact inequality), which a guarded move feels as a reaction;
* contacts on the same line at both ends that the motion does not drive into are
  *maintained* (kept closed while the command runs: a slide along them, or a turn
  about one); a corner that lands on the line a turn pivots on is established.

:func:`controller_for` turns that into a controller, by the rule the macros'
force-control notes state (:mod:`apo_sym.transitions.macros`): a step that
maintains contacts is a compliant move (a slide for a translation, a turn about
the contact for a rotation) keeping a light force on them; one that only
establishes contacts is a guarded move; one that does neither (detaching, moving
in free space) is a position move.  A compliant move that also establishes a
resisting contact ends on it like a guarded move.  :func:`macro_controllers`
applies the same rule to every macro of the transition graph.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import networkx as nx
import numpy as np
from shapely.ops import unary_union

from apo_sym.apo.execution import EXECUTION_NOISE
from apo_sym.apo.program import HOME
from apo_sym.apo.recognition import KeyFrame, recognise
from apo_sym.apo.tables import robot_to_table, table_fixtures
from apo_sym.apo.taskmodel import GlobalMove, Stage, Step, TaskModel
from apo_sym.geometry.poses import Pose, compose, invert
from apo_sym.geometry.scene import Part
from apo_sym.geometry.simulate import Rotation, Translation
from apo_sym.physics.model import fixture_names
from apo_sym.physics.parameters import (
    CONTACT_PRESENCE_TOLERANCE,
    POSE_TOLERANCE,
    RESIST_TOLERANCE,
)
from apo_sym.robot.program import Program

__all__ = [
    "SAME_LINE_ANGLE_TOLERANCE",
    "SAME_LINE_TOLERANCE",
    "PlannedContact",
    "PlannedStep",
    "controller_for",
    "macro_controllers",
    "plan_schedule",
]

#: Two contacts of one body lie on the same contact line when their normals differ by
#: at most this (radians, one degree) ...
SAME_LINE_ANGLE_TOLERANCE = math.radians(1.0)
#: ... and their lines' offsets by at most this (inch): a slide hands its contact over
#: from vertex to vertex along such a line.
SAME_LINE_TOLERANCE = 0.01
_CONTACT_SAMPLES = 100  # samples of a motion searched for its first contact


@dataclass(frozen=True)
class PlannedContact:
    """A contact of a planned pose: the other body, the point and the unit normal
    (robot frame, from the other body into the part)."""

    other: str
    point: tuple[float, float]
    normal: tuple[float, float]

    def same_line(self, other: PlannedContact) -> bool:
        """On the same contact line of the same body (a slide hands a contact over along
        its line from vertex to vertex)."""
        a, b = np.array(self.normal), np.array(other.normal)
        if self.other != other.other or float(a @ b) < math.cos(SAME_LINE_ANGLE_TOLERANCE):
            return False
        return abs(float(a @ np.array(self.point)) - float(a @ np.array(other.point))) <= (
            SAME_LINE_TOLERANCE
        )


@dataclass(frozen=True)
class PlannedStep:
    """An in-plane command matched to a step of the task model.

    Attributes
    ----------
    part
        The held part.
    step
        The task model's step.
    established, maintained
        Contacts the step makes, and keeps closed throughout.
    resisting
        The established contacts that oppose the motion.
    expected
        The contacts at the step's end (the bodies the part must touch then).
    controller
        The controller's name (:data:`~apo_sym.physics.controllers.CONTROLLERS`).
    lever
        For a rotation, the distance (inch) from its centre to the nearest resisting
        contact (the guard's lever arm); 1 otherwise.
    contact_at
        The fraction of the motion after which the part first comes within
        :data:`~apo_sym.physics.parameters.CONTACT_PRESENCE_TOLERANCE` of a body it
        did not touch at the start (1: at its end): where a guarded or compliant move
        meets its contact, and slows down for it.
    """

    part: str
    step: Step
    established: tuple[PlannedContact, ...]
    maintained: tuple[PlannedContact, ...]
    resisting: tuple[PlannedContact, ...]
    expected: tuple[PlannedContact, ...]
    controller: str
    lever: float = 1.0
    contact_at: float = 1.0

    @property
    def name(self) -> str:
        """The step as the plan prints it: ``"S -> A1 T4 translate to touch"``."""
        s = self.step
        return f"{s.source.value} -> {s.target.value} {s.label} {s.macro}"


def controller_for(rotation: bool, established: bool, maintained: bool) -> str:
    """The controller of a step: see the module docstring.

    >>> controller_for(False, True, False), controller_for(True, True, True)
    ('guarded move', 'compliant rotation')
    >>> controller_for(False, False, True), controller_for(True, False, False)
    ('compliant slide', 'position move')
    """
    if maintained:
        return "compliant rotation" if rotation else "compliant slide"
    return "guarded move" if established else "position move"


def _twist(motion: Translation | Rotation) -> np.ndarray:
    """The motion's unit twist ``(vx, vy, omega)`` in this project's convention."""
    if isinstance(motion, Translation):
        d = np.array(motion.direction, dtype=float)
        return np.array([d[0], d[1], 0.0])
    cx, cy = (float(v) for v in motion.centre)
    w = math.copysign(1.0, motion.angle)
    return np.array([w * cy, -w * cx, w])


def _resists(contact: PlannedContact, twist: np.ndarray) -> bool:
    """Would continuing the motion drive into ``contact``?  Its row ``(n, p × n)`` on the
    twist is the normal speed of the contact point: negative is into the contact."""
    (px, py), (nx, ny) = contact.point, contact.normal
    speed = float(np.array([nx, ny, px * ny - py * nx]) @ twist)
    velocity = np.array([twist[0] - twist[2] * py, twist[1] + twist[2] * px])
    scale = float(np.linalg.norm(velocity))
    return scale > 1e-9 and speed < -RESIST_TOLERANCE * scale


def _contacts(frame: KeyFrame, part: str, names: Mapping[str, str], shift) -> list:
    out = []
    for d in frame.features:
        other = d.vertex_part if d.vertex_owner == "environment" else d.edge_part
        (px, py), (nx, ny) = (tuple(map(float, d.contact.point)), map(float, d.contact.normal))
        norm = math.hypot(nx, ny)
        out.append(
            PlannedContact(
                names.get(other, other), (px + shift[0], py + shift[1]), (nx / norm, ny / norm)
            )
        )
    return out


@dataclass(frozen=True)
class _Table:
    """A table at one moment of the plan: its spec and what lies on it."""

    spec: object
    environment: tuple[Part, ...]
    names: Mapping[str, str]


def _recognised(shape: Part, pose: Pose, table: _Table) -> list[PlannedContact]:
    """The contacts of ``shape`` at the robot-frame ``pose`` on ``table``."""
    local = robot_to_table(pose, table.spec)  # type: ignore[arg-type]
    frame = recognise(shape, local, table.environment, noise=EXECUTION_NOISE)
    shift = (float(pose.x) - float(local.x), float(pose.y) - float(local.y))
    return _contacts(frame, shape.name, table.names, shift)


def _planned_step(part: str, step: Step, shape: Part, table: _Table) -> PlannedStep:
    """The contacts and controller of one step of ``part`` on ``table``."""
    start = _recognised(shape, step.start, table)
    end = _recognised(shape, step.end, table)
    motion = step.motion
    assert not isinstance(motion, GlobalMove)
    if isinstance(motion, Translation) and motion.distance == 0:
        # lowered along Z into its contacts: the descent made them, nothing moves here
        return PlannedStep(part, step, (), (), (), tuple(end), "position move")
    twist = _twist(motion)
    resisting = tuple(c for c in end if _resists(c, twist))
    # kept: on a line of the start that the motion does not drive into (a corner landing
    # on the line a turn pivots on is established, not kept)
    maintained = tuple(c for c in end if c not in resisting and any(c.same_line(s) for s in start))
    established = tuple(c for c in end if c not in maintained)
    rotation = isinstance(motion, Rotation)
    lever = 1.0
    if rotation and resisting:
        centre = tuple(float(v) for v in motion.centre)
        lever = min(math.dist(c.point, centre) for c in resisting)
    name = controller_for(rotation, bool(established), bool(maintained))
    touching = {c.other for c in start}
    others = [b for b in table.environment if table.names.get(b.name, b.name) not in touching]
    reach = _first_contact(shape, step, others, table) if established else 1.0
    return PlannedStep(
        part, step, established, maintained, resisting, tuple(end), name, lever, reach
    )


def _first_contact(shape: Part, step: Step, others: Sequence[Part], table: _Table) -> float:
    """The fraction of ``step``'s motion after which ``shape`` first comes within the
    contact presence tolerance of one of ``others`` (their table-frame parts)."""
    if not others:
        return 1.0
    ox, oy = (float(v) for v in table.spec.origin)  # type: ignore[attr-defined]
    union = unary_union([b.placed(Pose(ox, oy)).shape for b in others])
    motion = step.motion

    def near(t: float) -> bool:
        pose = motion.pose_after(step.start.as_float(), t)  # type: ignore[union-attr]
        return shape.placed(pose).shape.distance(union) <= CONTACT_PRESENCE_TOLERANCE

    samples = np.linspace(0.0, 1.0, _CONTACT_SAMPLES + 1)
    hit = next((t for t in samples if near(float(t))), 1.0)
    low = max(0.0, float(hit) - 1.0 / _CONTACT_SAMPLES)
    high = float(hit)
    for _ in range(20):  # bisection to a millionth of the motion
        mid = (low + high) / 2
        low, high = (low, mid) if near(mid) else (mid, high)
    return high


def _tables(plan: TaskModel, k: int) -> dict[Stage, _Table]:
    """Both tables while task ``k`` runs: the parts table with the parts still stored,
    the work table with the parts placed before."""
    scene = plan.scene
    names = fixture_names(scene)
    out = {}
    for stage, spec, others in (
        (Stage.DISASSEMBLY, scene.parts_table, [t.storage.part for t in plan.tasks[k + 1 :]]),
        (Stage.ASSEMBLY, scene.work_table, [t.final.part for t in plan.tasks[:k]]),
    ):
        local = {f.name: names[spec.name, f.name] for f in spec.fixtures}
        out[stage] = _Table(spec, (*table_fixtures(spec), *others), local)
    return out


def _held_pose(tool: Sequence[float], grip: Pose) -> Pose:
    """The part's pose when the tool (x, y, angle in degrees) holds it by ``grip``."""
    return compose(Pose(tool[0], tool[1], math.radians(tool[2])), invert(grip))


def _displacement(shape: Part, a: Pose, b: Pose) -> float:
    pa, pb = shape.placed(a).world, shape.placed(b).world
    return max(
        math.dist(tuple(map(float, u)), tuple(map(float, v))) for u, v in zip(pa, pb, strict=True)
    )


def plan_schedule(plan: TaskModel, program: Program) -> dict[int, PlannedStep]:
    """The planned step of every in-plane command (by command number, from 1) that
    ends where the next step of its part ends; other commands have none."""
    low = float(plan.scene.robot.grasp_height)
    tool = [*HOME, float(plan.scene.robot.safe_height), 0.0]
    held: int | None = None
    pending = {
        k: [s for s in t.steps if s.stage is not Stage.GLOBAL] for k, t in enumerate(plan.tasks)
    }
    out: dict[int, PlannedStep] = {}
    for n, c in enumerate(program.commands, start=1):
        if c.op == "CLOSE":
            held = next((k for k, t in enumerate(plan.tasks) if pending[k]), None)
            continue
        if c.op == "OPEN":
            held = None
            continue
        x, y, z = c.position  # type: ignore[misc]
        target = [x, y, z, tool[3] if c.angle is None else c.angle]
        in_plane = abs(z - low) < 0.005 and abs(tool[2] - low) < 0.005
        if held is not None and in_plane and pending[held]:
            task = plan.tasks[held]
            g = task.grasp
            grip = Pose(float(g.x), float(g.y), math.radians(g.angle))
            shape = Part(task.part.name, task.part.polygon)
            step = pending[held][0]
            if _displacement(shape, _held_pose((x, y, target[3]), grip), step.end) <= (
                POSE_TOLERANCE
            ):
                pending[held].pop(0)
                tables = _tables(plan, held)
                out[n] = _planned_step(task.part.name, step, shape, tables[step.stage])
        tool = target
    return out


def macro_controllers(graph: nx.MultiDiGraph) -> list[tuple[str, str, str, str]]:
    """Every macro of the transition graph with the controller that executes it:
    ``(label, description, controller, ends on)``, by the rule of
    :func:`controller_for` applied to the macro's own contacts and motion."""
    from apo_sym.transitions.macros import macro_table

    rows = []
    for m in macro_table(graph):
        twist = _twist(m.motion)
        established = [_as_planned(c) for c in m.established]
        resists = any(_resists(c, twist) for c in established)
        rotation = m.kind == "R"
        name = controller_for(rotation, bool(m.established), bool(m.maintained))
        ends = "a contact force" if resists else "its planned end"
        if resists and rotation:
            ends = "a torque about its centre"
        rows.append((m.label, m.description, name, ends))
    return rows


def _as_planned(contact) -> PlannedContact:
    (px, py), (nx, ny) = (tuple(map(float, contact.point)), map(float, contact.normal))
    norm = math.hypot(nx, ny)
    return PlannedContact("", (px, py), (nx / norm, ny / norm))
