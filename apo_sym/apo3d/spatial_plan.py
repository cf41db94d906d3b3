"""The 3-D task model of an observed assembly: recognition, transitions, exact motions.

:func:`plan_spatial_scene` follows the planar planner (:func:`apo_sym.apo.plan_scene`)
in space:

* every key frame is recognised (:func:`~apo_sym.apo3d.recognise_spatial_frame`):
  storage among the parts table's bodies and the parts still stored, observations
  among the work table's bodies and the parts placed before; a final key frame must
  touch something.  A contact candidate within :data:`NEAR_FACTOR` noise reaches that
  the reading did not take is a **near reading**, listed in the output (``--strict``
  refuses it);
* between consecutive key frames the motion is the exact translation or screw that
  maps one localised pose to the next (:func:`~apo_sym.apo3d.motion_between`) — the
  observed motion, never another; its macro is the spatial graph's edge of that kind
  (:mod:`~apo_sym.apo3d.spatial_edges`); an observed transition between two states that
  is not an edge is planned as observed and flagged (``in_graph`` False; refused
  under ``strict``), unless the derivation executed it and M4 skipped it (basis
  ``derived, not gradual``: shown, not refused); every motion is swept exactly
  against the tables, fixtures and parts placed before
  (:func:`~apo_sym.apo3d.motion_is_free`) and refused if blocked — unless the body
  is one a localised key frame overlaps only by rounding (within
  :data:`~apo_sym.apo3d.SPATIAL_DEPTH_TOLERANCE`) and the motion is proved to stay
  within ``robot.max_penetration`` of it;
* a final key frame must be supported against gravity (some contact normal points up;
  otherwise the part would fall along −z when released) and is refused if not;
* a part is taken off its storage along the sum of its contact normals (every
  contact strictly opens), lifted to the safe height (the scene's
  ``robot.safe_height``, or the highest body plus the part's reach plus
  :data:`SAFE_CLEARANCE`), turned there to the work
  orientation, carried across and lowered to its first key frame, or, when that frame
  is already in contact, to :data:`APPROACH_DISTANCE` above it and then lowered
  along −z to touch (flagged in the step's ``note``: no observation shows it).

Lengths are inches (robot frame) whatever the scene's units; messages give them in
the scene's unit, named (:func:`~apo_sym.apo.units.length_text`).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from fractions import Fraction
from pathlib import Path

from apo_sym.apo.recognition import NEAR_STATE_FACTOR
from apo_sym.apo.taskmodel import Basis, Stage
from apo_sym.apo.units import length_text, scene_units
from apo_sym.apo3d.spatial_edges import (
    SpatialEdge,
    spatial_edge,
    spatial_edges,
    spatial_skipped,
    spatial_skipped_outcome,
)
from apo_sym.apo3d.spatial_kept import contact_mode
from apo_sym.apo3d.spatial_motions import (
    SpatialMotion,
    motion_between,
    motion_is_free,
    penetrating_share,
)
from apo_sym.apo3d.spatial_recognition import (
    SPATIAL_DEPTH_TOLERANCE,
    SPATIAL_NOISE_GATE,
    SpatialKeyFrame,
    _candidates,
    recognise_spatial_frame,
    spatial_noise_reach,
)
from apo_sym.apo3d.spatial_spec import SpatialSceneSpec, SpatialTableSpec
from apo_sym.apo3d.spatial_taskmodel import (
    SpatialBasis,
    SpatialGlobalMove,
    SpatialPartTask,
    SpatialStep,
    SpatialTaskModel,
    table_pose,
)
from apo_sym.errors import PlanningError
from apo_sym.linalg import dot
from apo_sym.solids import (
    Solid,
    SpatialPose,
    penetration_depth,
    screw_depth_within,
    swept_by_translation,
)

__all__ = [
    "APPROACH_DISTANCE",
    "DETACH_DISTANCE",
    "NEAR_FACTOR",
    "SAFE_CLEARANCE",
    "plan_spatial_task_model",
]

#: How far (inch) a part is taken off its storage contacts before it is lifted, unless
#: the scene's ``robot.detach_distance`` says otherwise (0.5 inch: 12.70 mm in a mm scene).
DETACH_DISTANCE = Fraction(1, 2)
#: Height (inch) above a first key frame in contact from which the part is lowered to it.
APPROACH_DISTANCE = Fraction(1, 2)
#: Clearance (inch) of the safe height above the highest body, beyond the part's reach.
SAFE_CLEARANCE = Fraction(1)
#: A candidate contact within this many noise reaches that the reading did not take is
#: reported as a near reading (unit: noise reaches; the planar NEAR_STATE_FACTOR).
NEAR_FACTOR = NEAR_STATE_FACTOR


def _robot_bodies(table: SpatialTableSpec, bodies: Mapping[str, Solid]) -> dict[str, Solid]:
    shift = SpatialPose(translation=table.origin)
    return {f"{table.name}.{n}": b.transformed(shift) for n, b in bodies.items()}


def _reach(part: Solid) -> Fraction:
    """An exact bound on how far a vertex is from the part's frame origin (inch)."""
    return max(sum(abs(c) for c in v) for p in part.pieces for v in p.vertices)


def _top(bodies: Mapping[str, Solid]) -> Fraction:
    return max(v[2] for b in bodies.values() for p in b.pieces for v in p.vertices)


def _key(name: str, d) -> tuple:
    return (name, d.moving_touching, d.fixed_touching)


def _near(frame: SpatialKeyFrame, part: Solid, bodies, noise) -> tuple[str, ...]:
    """Candidate contacts within NEAR_FACTOR noise reaches that the reading left out."""
    reach = spatial_noise_reach(part, noise)
    tol = Fraction(max(NEAR_FACTOR, SPATIAL_NOISE_GATE) * reach).limit_denominator(10**9)
    taken = {_key(n, d) for n, d in frame.contacts}
    placed = part.transformed(frame.observed)
    out = []
    for (name, _), (_, d) in _candidates(placed, part, bodies, tol).items():
        if _key(name, d) not in taken:
            out.append(
                f"a {d.kind} contact with {name} within {NEAR_FACTOR} times the declared "
                "observation_noise is not taken"
            )
    return tuple(dict.fromkeys(out))


def _beyond(frame: SpatialKeyFrame, part: Solid, noise) -> tuple[str, ...]:
    """A correction larger than the declared noise can move a vertex: the reading is
    accepted up to SPATIAL_NOISE_GATE noise reaches (margin for rounding, as in the
    plane), but beyond one reach only an error above the declared bound explains it."""
    reach = spatial_noise_reach(part, noise)
    if frame.correction <= reach:
        return ()
    return (
        f"localisation moved it by {length_text(frame.correction, '.3g')}, more than the "
        f"declared observation_noise explains ({length_text(reach, '.3g')})",
    )


class _Planner:
    """One scene being planned: the graph, the bodies and the safe height."""

    def __init__(self, spec: SpatialSceneSpec, strict: bool, graph: Path | None) -> None:
        self.spec, self.strict, self.edges = spec, strict, spatial_edges(graph)
        self.skipped = spatial_skipped(graph)
        self.noise = spec.observation_noise
        self.allowed = spec.robot.max_penetration  # inch, as the execution check's
        self.parts_bodies = dict(spec.parts_table.bodies())
        self.work_bodies = dict(spec.work_table.bodies())
        self.storage: dict[str, SpatialKeyFrame] = {}
        self.near: dict[str, tuple[str, ...]] = {}
        for i, p in enumerate(spec.parts):
            frame = self.recognise(
                p.solid, p.storage.pose, self.parts_bodies, f"parts[{i}]", "storage"
            )
            self.storage[p.name] = frame
            self.parts_bodies[p.name] = p.solid.transformed(frame.pose)
        everything = {
            **_robot_bodies(spec.parts_table, spec.parts_table.bodies()),
            **_robot_bodies(spec.work_table, spec.work_table.bodies()),
        }
        stored = {
            p.name: p.solid.transformed(table_pose(spec.parts_table, self.storage[p.name].pose))
            for p in spec.parts
        }
        lowest = _top({**everything, **stored}) + max(_reach(p.solid) for p in spec.parts)
        self.safe = lowest + SAFE_CLEARANCE
        given = spec.robot.safe_height
        if given is not None and given < lowest:
            raise PlanningError(
                f"robot.safe_height: {length_text(given, '.6g')} is below the highest body "
                f"plus the reach of the largest part ({length_text(lowest, '.6g')}): a part "
                "carried there could hit something"
            )
        if given is not None:
            self.safe = given

    def recognise(self, solid, pose, bodies, where: str, label: str) -> SpatialKeyFrame:
        try:
            frame = recognise_spatial_frame(solid, pose, bodies, self.noise, label)
        except PlanningError as exc:  # the field first, as the planar messages have it
            text = str(exc).removeprefix(f"{solid.name} {label}: ")
            raise PlanningError(f"{where}.{label}: {solid.name}: {text}") from None
        near = _near(frame, solid, bodies, self.noise) + _beyond(frame, solid, self.noise)
        if near:
            self.near[f"{where}.{label}"] = near
            if self.strict:
                raise PlanningError(
                    f"{where}.{label}: {solid.name} read as {frame.state_name}, "
                    f"but {near[0]} (strict)"
                )
        return frame

    def world(self, placed: Mapping[str, Solid], stored: set[str], held: str) -> dict[str, Solid]:
        """Every body in the robot frame: tables, fixtures, parts placed, parts stored."""
        spec = self.spec
        out = {
            **_robot_bodies(spec.parts_table, spec.parts_table.bodies()),
            **_robot_bodies(spec.work_table, spec.work_table.bodies()),
        }
        for p in spec.parts:
            if p.name in stored and p.name != held:
                pose = table_pose(spec.parts_table, self.storage[p.name].pose)
                out[p.name] = p.solid.transformed(pose)
        return {**out, **{n: s for n, s in placed.items() if n != held}}


def _check(part: Solid, motion: SpatialMotion, bodies, where: str, what: str, allowed) -> None:
    """Refuse a blocked motion, unless the body it meets is one a localised key frame
    overlaps only by rounding and the sweep is proved within *allowed* (inch)."""
    left = dict(bodies)
    while (blocked := motion_is_free(part, motion, left)) is not None:
        rounded = _rounding(part, motion, left.pop(blocked))
        if rounded is None:
            break
        if not _within(part, motion, bodies[blocked], allowed):
            raise PlanningError(
                f"{where}: {part.name}: the {what} ({motion.kind}) overlaps {blocked} by "
                f"{length_text(rounded, '.2g')} at a localised key frame (the rounding of an "
                "irrational rotation), and its sweep is not proved within robot.max_penetration "
                f"({length_text(allowed, '.3g')}); allow more or observe a key frame between"
            )
    if blocked is None:
        return
    share = penetrating_share(part, motion, bodies[blocked])
    if share is None:  # certified intervals gave up, and no sample penetrates
        raise PlanningError(
            f"{where}: {part.name}: the {what} ({motion.kind}) cannot be proved free of "
            f"{blocked} (no sample penetrates, the certified sweep gives up); observe a key "
            "frame between"
        )
    at = "" if motion.screw is None else f" {share:.0%} of the way"
    raise PlanningError(
        f"{where}: {part.name}: the {what} ({motion.kind}) runs into {blocked}{at} (exact "
        "sweep); observe the key frames between"
    )


def _rounding(part: Solid, motion: SpatialMotion, body: Solid) -> float | None:
    """The overlap of an end pose with *body* when it is a localised pose's rounding
    (within SPATIAL_DEPTH_TOLERANCE, not a collision), else None."""
    ends = (penetration_depth(part.transformed(p), body) for p in (motion.start, motion.end))
    depth = max(ends)
    return depth if 0 < depth <= SPATIAL_DEPTH_TOLERANCE else None


def _within(part: Solid, motion: SpatialMotion, body: Solid, allowed) -> bool:
    """Is the motion's penetration of *body* within *allowed* at every pose (a screw's
    proved, :func:`~apo_sym.solids.screw_depth_within`; a translation's swept hull)?"""
    placed = part.transformed(motion.start)
    if motion.screw is not None:
        return screw_depth_within(placed, body, motion.screw, Fraction(allowed)).proved
    return penetration_depth(swept_by_translation(placed, motion.vector), body) <= allowed


def _detach(pl: _Planner, p, i: int, world) -> tuple[SpatialStep, ...]:
    frame, where = pl.storage[p.name], f"parts[{i}].storage"
    if frame.state_name == "S":
        return ()
    normals = {d.contact.normal for _, d in frame.contacts}
    total = tuple(sum(Fraction(n[k]) for n in normals) for k in range(3))
    if not any(total) or any(dot(n, total) <= 0 for n in normals):
        raise PlanningError(
            f"{where}: {p.name} in {frame.state_name}: no translation along its contact "
            "normals opens every contact; take it out by hand or store it differently"
        )
    distance = pl.spec.robot.detach_distance or DETACH_DISTANCE
    scale = distance / max(abs(c) for c in total)
    start = table_pose(pl.spec.parts_table, frame.pose)
    end = SpatialPose(
        start.rotation, tuple(a + scale * b for a, b in zip(start.translation, total, strict=True))
    )
    motion = motion_between(start, end, where)
    _check(p.solid, motion, world, where, "detaching translation", pl.allowed)
    edge = spatial_edge(pl.edges, "S", frame.state_name, "T")
    label, macro, basis = ("obs", "translate to detach along the contact normals", Basis.OBSERVED)
    if edge is not None:
        label, macro, basis = edge.macro, "translate to detach", Basis.GRAPH_REVERSED
    return (
        SpatialStep(
            stage=Stage.DISASSEMBLY,
            source=frame.state_name,
            target="S",
            label=label,
            macro=macro,
            motion=motion,
            start=start,
            end=end,
            basis=basis,
            note="along the sum of the contact normals",
        ),
    )


def _at(
    pose: SpatialPose, z: Fraction | None = None, shift=(0, 0, 0), rotation=None
) -> SpatialPose:
    t = pose.translation
    t = (t[0] + shift[0], t[1] + shift[1], (t[2] if z is None else z) + shift[2])
    return SpatialPose(pose.rotation if rotation is None else rotation, t)


def _global(pl: _Planner, p, start: SpatialPose, goal: SpatialPose, world, where) -> SpatialStep:
    """Up to the safe height, turn there, across, down to *goal* (all swept exactly)."""
    up = _at(start, pl.safe)
    turned = _at(up, rotation=goal.rotation)
    over = _at(goal, pl.safe)
    poses = [start, up, turned, over, goal]
    motions = []
    for a, b in itertools.pairwise(poses):
        if a == b:
            continue
        m = motion_between(a, b, where)
        _check(p.solid, m, world, where, "global move", pl.allowed)
        motions.append(m)
    return SpatialStep(
        stage=Stage.GLOBAL,
        source="S",
        target="S",
        label="move",
        macro="global move",
        motion=SpatialGlobalMove(tuple(poses), tuple(motions)),
        start=start,
        end=goal,
    )


def _names(pl: _Planner, a: SpatialKeyFrame, b: SpatialKeyFrame, m: SpatialMotion):
    """Label, macro, basis and whether the graph has the transition (a motion within one
    state keeps every contact; one that changes them between two frames of the same
    state name passes through states no key frame shows, and is no edge)."""
    if a.state_name == b.state_name and _contact_keys(a) == _contact_keys(b):
        kept = (
            "turn about the kept contacts" if m.kind == "screw" else "slide along the kept contacts"
        )
        if a.state_name == "S":
            kept = "move in free space"
        return "obs", kept, Basis.OBSERVED, True
    edge = spatial_edge(pl.edges, a.state_name, b.state_name, m.letter)
    if edge is not None:
        return edge.macro, _macro_name(edge), Basis.GRAPH, True
    back = spatial_edge(pl.edges, b.state_name, a.state_name, m.letter)
    if back is not None:
        name = _macro_name(back).replace("to touch", "to detach")
        return back.macro, name, Basis.GRAPH_REVERSED, True
    what = "screw" if m.kind == "screw" else "translate"
    if _derived(pl, a.state_name, b.state_name, m.letter):
        return "drv", f"{what} as derived", SpatialBasis.DERIVED_NOT_GRADUAL, False
    return "obs", f"{what} as observed", Basis.OBSERVED, False


def _derived(pl: _Planner, source: str, target: str, motion: str) -> bool:
    """Is ``source → target`` an outcome the derivation executed but M4 skipped (either
    way round: the certificate executed it in the disassembly direction)?"""
    return any(spatial_skipped_outcome(pl.skipped, s, t, motion) is not None
               for s, t in ((source, target), (target, source)))  # fmt: skip


def _macro_name(edge: SpatialEdge) -> str:
    if edge.motion == "R":
        return "screw about the axis to touch"
    return {"detach": "translate to touch", "run-off": "slide until a contact is made"}.get(
        edge.kind, "translate to touch"
    )


def _contact_keys(frame: SpatialKeyFrame) -> set:
    return {_key(n, d) for n, d in frame.contacts}


def _assembly(
    pl, p, frames, first: SpatialPose, where: str, world, work
) -> tuple[SpatialStep, ...]:
    table = pl.spec.work_table
    steps: list[SpatialStep] = []
    if frames[0].state_name != "S":
        end = table_pose(table, frames[0].pose)
        m = motion_between(first, end, f"{where}.frames[0]")
        _check(p.solid, m, world, f"{where}.frames[0]", "approach from free space", pl.allowed)
        edge = spatial_edge(pl.edges, "S", frames[0].state_name, "T")
        label, macro, basis = "obs", "lower along -z to touch", Basis.OBSERVED
        if edge is not None:
            label, macro, basis = edge.macro, _macro_name(edge), Basis.GRAPH
        elif _derived(pl, "S", frames[0].state_name, "T"):
            label, basis = "drv", SpatialBasis.DERIVED_NOT_GRADUAL
        steps.append(
            SpatialStep(
                stage=Stage.ASSEMBLY,
                source="S",
                target=frames[0].state_name,
                label=label,
                macro=macro,
                motion=m,
                start=first,
                end=end,
                basis=basis,
                in_graph=edge is not None,
                mode="guarded",
                note="lowered along -z from free space: no key frame shows the approach",
            )
        )
    for j in range(1, len(frames)):
        a, b, here = frames[j - 1], frames[j], f"{where}.frames[{j}]"
        start, end = table_pose(table, a.pose), table_pose(table, b.pose)
        m = motion_between(start, end, here)
        if m.kind == "none":
            continue
        _check(
            p.solid, m, world, here, f"observed motion {a.state_name} -> {b.state_name}", pl.allowed
        )
        label, macro, basis, known = _names(pl, a, b, m)
        if not known and basis is not SpatialBasis.DERIVED_NOT_GRADUAL and pl.strict:
            raise PlanningError(
                f"{here}: {p.name}: the observed {m.kind} {a.state_name} -> {b.state_name} is "
                "not an edge of the derived spatial transition graph; observe the key frames "
                "between (strict)"
            )
        local = motion_between(a.pose, b.pose, here)  # the key frames' (table) frame
        mode, kept = contact_mode(p.solid, work, a.contacts, b.contacts, local)
        steps.append(
            SpatialStep(
                stage=Stage.ASSEMBLY,
                source=a.state_name,
                target=b.state_name,
                label=label,
                macro=macro,
                motion=m,
                start=start,
                end=end,
                basis=basis,
                in_graph=known,
                kept=kept,
                mode=mode,
            )
        )
    return tuple(steps)


def _supported(frame: SpatialKeyFrame, where: str) -> None:
    """A released part must not be free to fall: some contact normal (fixed body into
    the part) must point up, or the translation along gravity (−z) opens every contact."""
    if not any(d.contact.normal[2] > 0 for _, d in frame.contacts):
        raise PlanningError(
            f"{where}: the final pose of {frame.part} ({frame.state_name}, "
            f"{len(frame.contacts)} contacts) is not supported: nothing under it stops it "
            "falling along -z once released; observe it resting on its support"
        )


def _grasp(part: Solid) -> tuple[Fraction, Fraction, Fraction]:
    """The tool centre in the part frame: the middle of the top of its bounding box."""
    vs = [v for pc in part.pieces for v in pc.vertices]
    mid = [(min(v[k] for v in vs) + max(v[k] for v in vs)) / 2 for k in range(2)]
    return (mid[0], mid[1], max(v[2] for v in vs))


def plan_spatial_task_model(
    spec: SpatialSceneSpec, *, strict: bool = False, graph: str | Path | None = None
) -> SpatialTaskModel:
    """The 3-D task model of *spec* (module text); ``strict`` refuses near readings and
    observed transitions that are neither edges of the spatial graph nor outcomes it
    derived and skipped (M4); *graph* is the certificate (default
    :data:`~apo_sym.apo3d.SPATIAL_GRAPH_FILE`).

    Raises
    ------
    PlanningError
        A key frame cannot be read, a final pose touches nothing, a motion is blocked
        or a storage cannot be left by one translation; with ``strict``, a near reading
        or a transition outside the graph.
    """
    try:
        with scene_units(spec.units[0]):
            return _plan(spec, strict, None if graph is None else Path(graph))
    except PlanningError as exc:  # the file first, then the field, as planar messages
        raise type(exc)(f"{spec.source}: {exc}") from None


def _plan(spec: SpatialSceneSpec, strict: bool, graph: Path | None) -> SpatialTaskModel:
    pl = _Planner(spec, strict, graph)
    placed: dict[str, Solid] = {}
    stored = {p.name for p in spec.parts}
    work = dict(pl.work_bodies)
    tasks = []
    for i, obs in enumerate(spec.observations):
        where = f"observations[{i}]"
        p = spec.part(obs.part)
        frames = tuple(
            pl.recognise(p.solid, f.pose, work, where, f"frames[{j}]")
            for j, f in enumerate(obs.frames)
        )
        if frames[-1].state_name == "S":
            raise PlanningError(
                f"{where}.frames[{len(frames) - 1}]: the final pose of {p.name} touches nothing "
                "within the declared observation_noise; a final key frame must show the part "
                "in contact with the assembly"
            )
        _supported(frames[-1], f"{where}.frames[{len(frames) - 1}]")
        world = pl.world(placed, stored, p.name)
        idx = [q.name for q in spec.parts].index(p.name)
        steps = list(_detach(pl, p, idx, world))
        start = steps[-1].end if steps else table_pose(spec.parts_table, pl.storage[p.name].pose)
        first = table_pose(spec.work_table, frames[0].pose)
        if frames[0].state_name != "S":
            first = _at(first, shift=(0, 0, APPROACH_DISTANCE))
        steps.append(_global(pl, p, start, first, world, where))
        steps += _assembly(pl, p, frames, first, where, world, work)
        stored.discard(p.name)
        final = table_pose(spec.work_table, frames[-1].pose)
        placed[p.name] = p.solid.transformed(final)
        work[p.name] = p.solid.transformed(frames[-1].pose)
        near = {k: v for k, v in pl.near.items() if k.startswith((where, f"parts[{idx}]"))}
        tasks.append(
            SpatialPartTask(p, _grasp(p.solid), pl.storage[p.name], frames, tuple(steps), near)
        )
    return SpatialTaskModel(spec, tuple(tasks), pl.safe)
