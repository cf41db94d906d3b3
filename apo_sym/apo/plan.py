"""Task recognition and task instantiation (paper sections 3.6, 4.2 and 4.3).

:func:`plan_scene` turns a scene's observations into the
:class:`~apo_sym.apo.taskmodel.TaskModel`:

* every key frame is recognised (:mod:`apo_sym.apo.recognition`): its exact
  contacts and contact state, in its table's frame;
* each transition between the recognised states is looked up in the transition
  graph (:mod:`apo_sym.apo.taskmodel`); when both a translation and a rotation
  can make it, the translation is taken unless the observations show a turn
  larger than their noise, and a transition the graph does not have, or a motion
  within one state, is planned from the observations when the simulator confirms
  it (``basis`` of :class:`~apo_sym.apo.taskmodel.Step`);
* each transition becomes a numeric motion swept in the simulator
  (:mod:`apo_sym.apo.motions`), taken off the storage at the parts table,
  carried along a collision-free global path with a grasp whose fingers clear
  both tables (:mod:`apo_sym.apo.workspace`), and turned as the rounded program
  will turn it (:mod:`apo_sym.apo.program`, whose
  :func:`~apo_sym.apo.program.build_program` writes the robot program).

Recognition and motions are in each table's own frame; the task model is in the
robot frame (:mod:`apo_sym.apo.tables`).  The names this module used to define
are importable from it still.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import networkx as nx

from apo_sym.apo.decisions import (
    NearDecision,
    _position_threshold,
    move_decision,
    turn_decision,
)

# This module once defined the whole planner: the names marked F401 are imported from it
# still (each is defined, and documented, in its own module).
from apo_sym.apo.motions import (
    _HALF_STEP,
    CONFIRM_DEPTH_TOLERANCE,  # noqa: F401
    DEFAULT_APPROACH_DISTANCE,  # noqa: F401
    DETACH_DISTANCE,  # noqa: F401
    PENETRATION_DEPTH_TOLERANCE,  # noqa: F401
    _approach,
    _confirm,
    _detach,
    _detach_direction,
    _detach_or_refuse,
    _observed_translation,
    _Planned,
    _reposition,
    _rotation,
    _xy,
)
from apo_sym.apo.program import (
    HOME,  # noqa: F401
    _as_executed,
    build_program,  # noqa: F401
)
from apo_sym.apo.recognition import (
    CONTACT_CONFIRM_TOLERANCE,  # noqa: F401
    MAX_CONTACT_HYPOTHESES,  # noqa: F401
    NEAR_STATE_FACTOR,
    NOISE_GATE,  # noqa: F401
    RECOGNITION_DEPTH_TOLERANCE,  # noqa: F401
    KeyFrame,
    candidate_distance,
    contact_candidates,  # noqa: F401
    noise_bounds,  # noqa: F401
    recognise,
)
from apo_sym.apo.scenefile import Grasp, ObservationNoise, PartSpec, SceneSpec, TableSpec
from apo_sym.apo.tables import table_fixtures, table_origin, table_to_robot
from apo_sym.apo.taskmodel import (
    Basis,
    GlobalMove,
    PartTask,
    Stage,
    Step,
    TaskModel,
    _graph_edge,
    _observed_names,
    _reverse_name,
    transition_options,
)
from apo_sym.apo.units import length_text, scene_units
from apo_sym.apo.workspace import (
    GLOBAL_CLEARANCE,  # noqa: F401
    _choose_grasp,
    global_path,
    grasp_reach,
    workspace_obstacles,
)
from apo_sym.core.states import State
from apo_sym.errors import NoPathError, PlanningError
from apo_sym.geometry.poses import Pose, compose
from apo_sym.geometry.scene import Part
from apo_sym.geometry.simulate import Rotation, Translation
from apo_sym.transitions.graph import disassembly_path, transition_graph

__all__ = ["LIFT_MACRO", "plan_scene"]

#: The macro of an assembly step lifted over an obstacle between two free key frames.
LIFT_MACRO = "lift over and lower"


def _step(
    stage: Stage,
    source: State,
    target: State,
    label: str,
    macro: str,
    planned: _Planned,
    table: TableSpec,
    basis: Basis = Basis.GRAPH,
) -> Step:
    """The step of a planned motion, moved into the robot frame."""
    motion = planned.motion
    if isinstance(motion, Rotation):
        ox, oy = table_origin(table)
        cx, cy = (float(v) for v in motion.centre)
        motion = Rotation.by_angle((cx + ox, cy + oy), motion.angle)
    return Step(
        stage=stage,
        source=source,
        target=target,
        label=label,
        macro=macro,
        motion=motion,
        start=table_to_robot(planned.start, table),
        end=table_to_robot(planned.end, table),
        centre_source=planned.centre_source,
        basis=basis,
    )


# --- assembly: through the observed key frames -------------------------------------------


@dataclass(frozen=True)
class _Assembly:
    """What the assembly motions of one part are planned against."""

    graph: nx.MultiDiGraph
    part: Part
    environment: Sequence[Part]
    table: TableSpec
    noise: ObservationNoise | None
    where: str
    strict: bool = False
    unit: str = "inch"

    @property
    def near(self) -> float:
        """How close a pole must be to a kept contact point to turn about it."""
        return candidate_distance(self.part, self.noise)

    def step(
        self, source: State, target: State, label: str, macro: str, planned: _Planned, basis: Basis
    ) -> Step:
        """An assembly step at this table."""
        return _step(Stage.ASSEMBLY, source, target, label, macro, planned, self.table, basis)


def _adds_no_motion(
    at: _Assembly, previous: KeyFrame | None, state: State, frame: KeyFrame
) -> tuple[bool, NearDecision | None]:
    """Is ``frame`` no step: free space before the first contact (where the part is
    lowered to), or the state kept with the part not moved by more than the noise?  And
    the decision, when a larger observation error could flip it."""
    if previous is None:
        return frame.state is State.S, None
    if frame.state is not state:
        return False, None
    moved, near = move_decision(previous.localised, frame.localised, at.noise)
    return not moved, near


def _named_step(
    at: _Assembly,
    source: State,
    frame: KeyFrame,
    planned: _Planned,
    edge: tuple[str, str, bool] | None,
    observed_only: bool,
    here: str,
) -> Step:
    """The step of a motion into ``frame``, confirmed by the simulator, named by the graph's
    ``edge`` when it is of the motion's kind (and the motion is not ``observed_only``)."""
    rotation = isinstance(planned.motion, Rotation)
    what = f"observed {'rotation' if rotation else 'translation'} {source.value} -> "
    _confirm(at.part, planned, at.environment, here, what + frame.state.value)
    if edge is not None and edge[2] is rotation and not observed_only:
        label, macro, basis = edge[0], edge[1], Basis.GRAPH
    else:
        label, macro, basis = _observed_names(at.graph, source, frame.state, rotation)
    return at.step(source, frame.state, label, macro, planned, basis)


def _first_contact(at: _Assembly, frame: KeyFrame, here: str) -> tuple[_Planned, Step]:
    """The first key frame in contact, with no observed approach: translate to touch if the
    graph has that edge and the simulator allows it; else, when no in-plane edge exists,
    lower along Z."""
    edge = _graph_edge(at.graph, State.S, frame.state, False)
    if edge is not None and edge[2]:
        raise PlanningError(
            f"{at.where}: reaching {frame.state.value} needs a rotation whose angle only an "
            "intermediate observation can give"
        )
    planned = None if edge is None else _approach(at.part, at.environment, None, frame, here)
    if planned is not None:
        return planned, _named_step(at, State.S, frame, planned, edge, False, here)
    end = frame.localised
    planned = _Planned(Translation((0, 0)), end, end)
    lowering = "lower along Z to touch"
    return planned, at.step(State.S, frame.state, "Z", lowering, planned, Basis.OBSERVED)


def _observed_motion(
    at: _Assembly, previous: KeyFrame, rotated: bool, frame: KeyFrame, here: str
) -> tuple[_Planned, bool]:
    """The motion from ``previous`` into ``frame``, and whether only the observations
    support it (an approach from free space that no translation to touch makes)."""
    if rotated:
        return _rotation(previous, frame, here, at.near), False
    if previous.state is State.S and frame.state is not State.S:
        planned = _approach(at.part, at.environment, previous, frame, here)
        if planned is not None:
            return planned, False
        return _observed_translation(previous, frame), True
    return _observed_translation(previous, frame), False


def _lift(at: _Assembly, previous: KeyFrame, frame: KeyFrame) -> tuple[_Planned, Step]:
    """Between two free key frames whose straight path is blocked: up to the safe height,
    across, and down (its tool waypoints are filled in once the grasp is known)."""
    planned = _Planned(Translation((0, 0)), previous.localised, frame.localised)
    step = _step(Stage.ASSEMBLY, State.S, State.S, "lift", LIFT_MACRO, planned, at.table)
    return planned, dataclasses.replace(step, motion=GlobalMove(()), basis=Basis.OBSERVED)


def _next_motion(
    at: _Assembly, previous: KeyFrame, state: State, frame: KeyFrame, here: str
) -> tuple[_Planned, Step, NearDecision | None]:
    """The motion from the key frame ``previous`` (in ``state``) into ``frame``; between
    two free key frames a lift over what blocks the straight path.  Also the turn
    decision, when a larger observation error could flip it."""
    rotated, near = turn_decision(previous.localised, frame.localised, at.noise)
    edge = _graph_edge(at.graph, state, frame.state, rotated)
    planned, observed_only = _observed_motion(at, previous, rotated, frame, here)
    try:
        return planned, _named_step(at, state, frame, planned, edge, observed_only, here), near
    except PlanningError:
        if state is not State.S or frame.state is not State.S:
            raise
        return (*_lift(at, previous, frame), near)


def _noted(at: _Assembly, near: NearDecision | None, frames: tuple[int, int]) -> list:
    """A near decision between key frames ``frames``, as a list to collect; refused when
    ``strict``."""
    if near is None:
        return []
    near = dataclasses.replace(near, frames=frames)
    if at.strict:
        raise PlanningError(
            f"{at.where}.frames[{frames[1]}]: {at.part.name} key frames {frames[0]} -> "
            f"{frames[1]} {near.describe(at.unit)} (strict)"
        )
    return [near]


def _extended(at: _Assembly, last: tuple[Step, _Planned], to: Pose, here: str) -> Step | None:
    """The last step, a free translation, ending where ``to`` is instead (confirmed by the
    simulator), or None when it cannot be."""
    step, done = last
    if step.target is not State.S or not isinstance(step.motion, Translation):
        return None
    longer = _reposition(done.start, to)
    try:
        _confirm(at.part, longer, at.environment, here, "translation")
    except PlanningError:
        return None
    return at.step(step.source, step.target, step.label, step.macro, longer, step.basis)


def _repositioning(
    at: _Assembly,
    previous: KeyFrame,
    state: State,
    planned: _Planned,
    last: tuple[Step, _Planned],
    here: str,
) -> tuple[list[Step], NearDecision | None]:
    """The steps replacing the ``last`` one (the step and its planned motion) when the next
    motion starts away from where it ended (its centre or contacts put it there), and
    the decision when a larger observation error could flip it.

    An offset the declared noise explains is no motion of its own: a last free
    translation is extended to where the next motion starts.  Otherwise a slide bridges
    the offset, flagged when the declared noise explains it (or nearly does)."""
    start = Pose(float(planned.start.x), float(planned.start.y), previous.localised.theta)
    if math.dist(_xy(start), _xy(previous.localised)) <= _HALF_STEP:
        return [last[0]], None
    moved, near = move_decision(previous.localised, start, at.noise)
    if not moved:
        longer = _extended(at, last, start, here)
        if longer is not None:
            return [longer], None
        offset = math.dist(_xy(start), _xy(previous.localised))
        near = NearDecision(
            "motion", "no motion", "displacement", offset, _position_threshold(at.noise)
        )
    bridge = _reposition(previous.localised, planned.start)
    _confirm(at.part, bridge, at.environment, here, "repositioning before the motion")
    slide = at.step(state, state, "obs", "reposition for the next motion", bridge, Basis.OBSERVED)
    return [last[0], slide], near


def _assembly_steps(
    at: _Assembly, frames: Sequence[KeyFrame]
) -> tuple[tuple[Step, ...], tuple[NearDecision, ...]]:
    """The motions through the observed key frames, each confirmed by the simulator.

    A transition in the graph gets its macro (label ``T…``/``R…``); one the graph does not
    have (a snug peg entering a slot, a push into a corner, a part lifted off) is planned
    from the observed displacement and marked ``basis="observed"``.  Key frames that
    repeat a state with the part moved are real steps too (a slide, a turn).  A first
    key frame in contact with no in-plane approach (a part lowered into a pocket) is
    reached by lowering along Z.  Returned with the motion decisions that a larger
    observation error could flip (:mod:`apo_sym.apo.decisions`).
    """
    steps: list[Step] = []
    nears: list[NearDecision] = []
    previous: KeyFrame | None = None
    last: _Planned | None = None
    state, i = State.S, 0
    for j, frame in enumerate(frames):
        here = f"{at.where}.frames[{j}]"
        still, near = _adds_no_motion(at, previous, state, frame)
        nears += _noted(at, near, (i, j))
        if still:
            previous = frame
            continue
        if previous is None:
            planned, step = _first_contact(at, frame, here)
        else:
            planned, step, near = _next_motion(at, previous, state, frame, here)
            nears += _noted(at, near, (i, j))
            if steps and last is not None:
                bridged, near = _repositioning(
                    at, previous, state, planned, (steps[-1], last), here
                )
                steps[-1:] = bridged
                nears += _noted(at, near, (i, j))
        steps.append(step)
        previous, state, i = dataclasses.replace(frame, localised=planned.end), frame.state, j
        last = planned
    return tuple(steps), tuple(nears)


# --- disassembly: off the storage --------------------------------------------------------


def _disassembly_steps(
    graph: nx.MultiDiGraph,
    part: Part,
    storage: KeyFrame,
    environment: Sequence[Part],
    table: TableSpec,
    where: str,
) -> tuple[Step, ...]:
    """Translate to detach from the storage state along the mean contact normal.

    The graph's edge is named when its path back to S is that one translation; a
    storage the graph leaves only by several transitions (a part in a corner) is
    still taken out by one translation when the mean normal strictly detaches every
    contact, confirmed by the simulator (``basis="observed"``).
    """
    if storage.state is State.S:
        return ()
    try:
        chain = disassembly_path(graph, storage.state, State.S)
    except NoPathError:
        chain = []
    single = len(chain) == 1 and chain[0].motion == "T"
    d = _detach_direction(storage)
    if d is None:
        if chain and not single:
            steps = ", ".join(f"{e.source.value}->{e.target.value} {e.macro}" for e in chain)
            raise PlanningError(
                f"{where}: taking the part out of its storage state {storage.state.value} needs "
                f"{steps}; only a single translation can be planned without observations, and "
                "no translation along the contact normals detaches it"
            )
        _detach_or_refuse(storage, where)
    planned = _detach(storage, d)
    _confirm(part, planned, environment, where, "detaching translation")
    if single:
        name = next(n for _, n, m in transition_options(State.S, storage.state, graph) if m == "T")
        label, macro, basis = chain[0].macro, _reverse_name(name), Basis.GRAPH
    else:
        label, macro = "obs", "translate to detach along the mean contact normal"
        basis = Basis.OBSERVED
    return (_step(Stage.DISASSEMBLY, storage.state, State.S, label, macro, planned, table, basis),)


# --- the scene ---------------------------------------------------------------------------


class _Scene:
    """A scene being planned: the tables' fixtures, the parts' shapes and storage, and the
    transition graph."""

    def __init__(self, spec: SceneSpec, graph: nx.MultiDiGraph) -> None:
        self.spec, self.graph, self.noise = spec, graph, spec.observation_noise
        self.parts_env = table_fixtures(spec.parts_table)
        self.work_env = table_fixtures(spec.work_table)
        self.shapes = {p.name: Part(p.name, p.polygon) for p in spec.parts}
        # every part recognised on the parts table as stored, beside the fixtures only
        self.stored = {
            p.name: recognise(
                self.shapes[p.name],
                p.storage.as_pose(),
                self.parts_env,
                where=self.storage_where(p.name),
                noise=self.noise,
            ).part
            for p in spec.parts
        }

    def storage_where(self, name: str) -> str:
        """The scene-file field of a part's storage pose."""
        return f"parts[{[p.name for p in self.spec.parts].index(name)}].storage"

    def storage_environment(self, i: int) -> list[Part]:
        """The parts table when observation ``i`` starts: fixtures and the parts still there."""
        taken = {o.part for o in self.spec.observations[: i + 1]}
        return self.parts_env + [part for name, part in self.stored.items() if name not in taken]


def _observed_frames(
    shape: Part,
    poses: Sequence[Pose],
    environment: Sequence[Part],
    where: str,
    noise: ObservationNoise | None,
) -> tuple[KeyFrame, ...]:
    """The recognised key frames of one observation; the last must touch the assembly."""
    frames = tuple(
        recognise(shape, pose, environment, where=f"{where}.frames[{j}]", noise=noise)
        for j, pose in enumerate(poses)
    )
    if frames[-1].state is State.S:
        raise PlanningError(
            f"{where}: the final pose of {shape.name} touches nothing (no vertex within "
            f"{length_text(candidate_distance(shape, noise))} of an edge); a final key frame "
            "must show the part in contact with the assembly"
        )
    return frames


def _global_move(spec: SceneSpec, part: PartSpec, grasp: Grasp, last: Pose, first: Pose) -> Step:
    """The S-to-S move of the tool holding ``grasp``, from the part at ``last`` (parts
    table) to the part at ``first`` (work table), around the workspace obstacles."""
    grip = Pose(float(grasp.x), float(grasp.y), 0.0)
    tool_start, tool_goal = compose(last, grip), compose(first, grip)
    reach = grasp_reach(part, grasp)
    waypoints = global_path(_xy(tool_start), _xy(tool_goal), workspace_obstacles(spec), reach)
    return Step(
        stage=Stage.GLOBAL,
        source=State.S,
        target=State.S,
        label="move",
        macro="global move",
        motion=GlobalMove(waypoints),
        start=last,
        end=first,
    )


def _refuse_near(frame: KeyFrame, where: str) -> None:
    """``strict``: refuse a key frame that another reading nearly fits."""
    if frame.near:
        raise PlanningError(
            f"{where}: read as {frame.state.value} ({len(frame.contacts)} contact"
            f"{'' if len(frame.contacts) == 1 else 's'}), but "
            f"{frame.near[0].describe()}; an observation error up to {NEAR_STATE_FACTOR} "
            "times the declared observation_noise would change the reading (strict)"
        )


def _lift_path(spec: SceneSpec, part: PartSpec, grasp: Grasp, step: Step) -> Step:
    """A lift step with its tool waypoints at the safe height, around the workspace
    obstacles (any other step as it is)."""
    if not isinstance(step.motion, GlobalMove):
        return step
    grip = Pose(float(grasp.x), float(grasp.y), 0.0)
    tool_start, tool_goal = compose(step.start, grip), compose(step.end, grip)
    reach = grasp_reach(part, grasp)
    waypoints = global_path(_xy(tool_start), _xy(tool_goal), workspace_obstacles(spec), reach)
    return dataclasses.replace(step, motion=GlobalMove(waypoints))


def _part_task(scene: _Scene, i: int, work_env: list[Part], strict: bool) -> PartTask:
    """Recognise and instantiate observation ``i``, its part taken from storage and put
    among ``work_env`` (the fixtures and the parts placed before); ``strict`` refuses a
    key frame with a near reading."""
    spec, obs, where = scene.spec, scene.spec.observations[i], f"observations[{i}]"
    pspec, shape = spec.part(obs.part), scene.shapes[obs.part]
    storage_env, storage_where = scene.storage_environment(i), scene.storage_where(obs.part)
    storage = recognise(
        shape, pspec.storage.as_pose(), storage_env, where=storage_where, noise=scene.noise
    )
    poses = [f.as_pose() for f in obs.frames]
    frames = _observed_frames(shape, poses, work_env, where, scene.noise)
    if strict:
        _refuse_near(storage, storage_where)
        for j, frame in enumerate(frames):
            _refuse_near(frame, f"{where}.frames[{j}]")
    at = _Assembly(
        scene.graph, shape, work_env, spec.work_table, scene.noise, where, strict, spec.units[0]
    )
    assembly, near_motions = _assembly_steps(at, frames)
    disassembly = _disassembly_steps(
        scene.graph, shape, storage, storage_env, spec.parts_table, storage_where
    )
    placements = [(storage.part, storage_env), (frames[-1].part, work_env)]
    grasp = _choose_grasp(pspec, placements, float(spec.robot.gripper_radius))
    assembly = tuple(_lift_path(spec, pspec, grasp, s) for s in assembly)
    stored = table_to_robot(storage.localised, spec.parts_table)
    final = table_to_robot(frames[-1].localised, spec.work_table)
    last = disassembly[-1].end if disassembly else stored
    first = assembly[0].start if assembly else final
    move = _global_move(spec, pspec, grasp, last, first)
    assembly = tuple(
        _as_executed(s, grasp, shape, work_env, spec.work_table, where, spec.robot.step)
        for s in assembly
    )
    return PartTask(pspec, grasp, storage, frames, (*disassembly, move, *assembly), near_motions)


def plan_scene(
    spec: SceneSpec, graph: nx.MultiDiGraph | None = None, *, strict: bool = False
) -> TaskModel:
    """Recognise and instantiate the task of every observed part, in assembly order.

    Parameters
    ----------
    spec
        The scene.
    graph
        The transition graph to plan with; by default the derived graph
        (:func:`~apo_sym.transition_graph`, computed once per process and cached).
    strict
        Refuse a key frame that another reading nearly fits (its
        :attr:`~apo_sym.apo.recognition.KeyFrame.near` is not empty), and a motion
        decision that a larger observation error could flip
        (:class:`~apo_sym.apo.decisions.NearDecision`), instead of planning them and
        listing them.

    Raises
    ------
    PlanningError
        An observation is inconsistent (overlaps, contacts that cannot be made
        exact), a final pose touches nothing, or a transition cannot be instantiated
        (:class:`~apo_sym.errors.NoPathError` when the graph has no path at all);
        with ``strict``, a key frame has a near reading or a motion decision is near.
    """
    with scene_units(spec.units[0]):  # lengths in messages in the scene's unit
        scene = _Scene(spec, transition_graph() if graph is None else graph)
        work_env = scene.work_env
        tasks = []
        for i in range(len(spec.observations)):
            tasks.append(_part_task(scene, i, work_env, strict))
            work_env = [*work_env, tasks[-1].final.part]
    return TaskModel(spec, tuple(tasks))
