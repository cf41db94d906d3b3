"""Task recognition and task instantiation (paper sections 3.6, 4.2 and 4.3).

**Recognition.**  Every key frame -- a part's storage pose on the parts table
and each observed pose at the work table -- goes through the same steps
(:func:`recognise`):

1. *candidate contacts*: vertex-on-edge pairs (both ways; edge-on-edge shows as
   the two ends of the shared segment) between the part and its environment
   closer than the observation noise allows (:func:`candidate_distance`), and
   *hypotheses*, sets of candidates taken as real, judged by their localisation
   residuals against the scene's noise model (see :func:`recognise`);
2. *fine localisation* (:func:`apo_sym.apo.localisation.localise`): the most
   likely pose under the noise model that makes a hypothesis's contacts exact,
   then the exact rational pose (:func:`apo_sym.apo.localisation.rational_pose`);
   the largest hypotheses whose correction the noise explains and whose pose
   overlaps nothing win, and disagreeing winners make the key frame ambiguous
   (refused);
3. *contacts and state*: :func:`apo_sym.geometry.scene.detect_contacts` at the localised
   pose confirms the contacts (their features), which are then rebuilt exactly
   from the rational pose and classified exactly by :func:`apo_sym.classify`.

The task model of a part is its states and transitions: disassembly at the
parts table from its storage state to S, the global S-to-S move, and assembly
from S through the observed key-frame states to the final state.  Each
transition is looked up in the transition graph (:mod:`apo_sym.transitions.graph`);
when both a translation and a rotation can make it, the translation is taken
unless the observations show a turn larger than their noise.  A transition the
graph does not have, and a motion within one state, is planned from the
observations when the simulator confirms it; every step says which
(``basis`` of :class:`Step`).

**Instantiation.**  Each transition becomes a numeric motion:
a translation (direction, distance, start and end poses) or a rotation
(centre, sense, angle, start and end poses).  A rotation's angle comes from the
observations, rounded to what the program executes; its centre is the observed
pole (the exact contact point when the turn keeps a contact), and one that the
final contacts do not allow -- decided exactly -- is replaced by the centre of
the feasible rotation-centre area (:meth:`apo_sym.core.freedom.CentreRegion.centre`);
a step's ``executed_centre`` is the centre the rounded program turns about.
Translations to touch follow the mean contact normal, the paper's "opposite to
the normal of contact", with the observed distance; other translations follow
the observed displacement, kept to the contacts.  Every motion is swept in the
simulator before it is accepted.  :func:`build_program` turns the task model into
a robot :class:`~apo_sym.robot.program.Program` with grasps, approaches and a
collision-free global path (:func:`global_path`).

All recognition happens in each table's own frame; robot-frame coordinates are
the table origin plus table coordinates.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import networkx as nx
import numpy as np
from shapely.geometry import LineString, Point, Polygon

from apo_sym.apo.localisation import PointOnLine, correction_cost, localise, rational_pose
from apo_sym.apo.scenefile import Grasp, ObservationNoise, PartSpec, SceneSpec, TableSpec
from apo_sym.apo.tables import robot_to_table, table_fixtures, table_origin, table_to_robot
from apo_sym.core.classification import classify
from apo_sym.core.contact import Contact
from apo_sym.core.freedom import Sense, rotation_centre_region
from apo_sym.core.states import State
from apo_sym.errors import InvalidGeometryError, InvalidInputError, NoPathError, PlanningError
from apo_sym.geometry.poses import (
    ROTATION_ANGLE_TOLERANCE,
    Pose,
    compose,
    invert,
    normalise_angle,
    pole,
    rotate_about,
    rotation_between,
)
from apo_sym.geometry.scene import DetectedContact, Part, Scene, detect_contacts
from apo_sym.geometry.simulate import (
    Rotation,
    Translation,
    penetration_depth,
    sweep_penetration_depth,
)
from apo_sym.linalg import primitive
from apo_sym.robot.program import (
    ANGLE_RESOLUTION,
    STEPPER_RESOLUTION,
    Program,
    Section,
    approachs,
    close,
    moves,
    open_,
    rotates,
)
from apo_sym.transitions.graph import assembly_path, disassembly_path, transition_graph
from apo_sym.transitions.macros import macro_for_edge

__all__ = [
    "CONFIRM_DEPTH_TOLERANCE",
    "CONTACT_CONFIRM_TOLERANCE",
    "DEFAULT_APPROACH_DISTANCE",
    "DETACH_DISTANCE",
    "GLOBAL_CLEARANCE",
    "HOME",
    "MAX_CONTACT_HYPOTHESES",
    "NOISE_GATE",
    "PENETRATION_DEPTH_TOLERANCE",
    "RECOGNITION_DEPTH_TOLERANCE",
    "GlobalMove",
    "KeyFrame",
    "PartTask",
    "Step",
    "TaskModel",
    "build_program",
    "candidate_distance",
    "contact_candidates",
    "global_path",
    "grasp_reach",
    "noise_bounds",
    "plan_scene",
    "recognise",
    "table_fixtures",
    "transition_options",
    "workspace_obstacles",
]

#: The noise model when a scene file gives none: poses off by up to 0.005 inch and 0.1°.
DEFAULT_OBSERVATION_NOISE = ObservationNoise()
#: A contact hypothesis fits an observation when its correction spans at most this many
#: noise bounds (``√3`` covers the worst bounded error; the rest is margin), and
#: candidate contacts are searched this many noise displacements away.
NOISE_GATE = 2.0
#: Penetration (inch) a localised key frame may keep: the precision of geometry
#: written to 6 decimals, not a physical allowance.
RECOGNITION_DEPTH_TOLERANCE = 1e-5
#: A localised vertex this close (inch) to an edge is in contact (6-decimal geometry).
CONTACT_CONFIRM_TOLERANCE = 1e-5
#: Recognition refuses a key frame needing more contact hypotheses than this.
MAX_CONTACT_HYPOTHESES = 512
#: Penetration depth (inch) an executed motion may reach
#: (:func:`~apo_sym.geometry.simulate.penetration_depth`): the program's 0.01 inch
#: steps put a part up to about 0.0071 inch off its planned pose.
PENETRATION_DEPTH_TOLERANCE = 0.01
#: A planned motion is confirmed when its simulated sweep cuts at most this deep (inch):
#: the sweep's sampling precision, not an allowance.
CONFIRM_DEPTH_TOLERANCE = 1e-4
#: How far (inch) a part is translated off its storage contacts at the parts table.
DETACH_DISTANCE = Fraction(1, 2)
#: Clearance (inch) kept between a carried part and a workspace obstacle.
GLOBAL_CLEARANCE = 0.25
#: Translation distance (inch) used when no observation gives one.
DEFAULT_APPROACH_DISTANCE = Fraction(1, 2)


_HALF_STEP = float(STEPPER_RESOLUTION) / 2
_ANGLE_DECIMALS = -ANGLE_RESOLUTION.as_tuple().exponent


# --- recognition -------------------------------------------------------------------------


@dataclass(frozen=True)
class KeyFrame:
    """One recognised key frame of a part (in its table's frame).

    Attributes
    ----------
    observed
        The pose as observed.
    localised
        The fine-localised pose as floats of the exact ``pose``.
    pose
        The exact rational pose nearest ``localised``.
    part
        The part placed exactly at ``pose``.
    features
        The contacts found at ``localised`` with the features making them.
    contacts
        The same contacts rebuilt exactly from ``pose``.
    state
        The contact state of ``contacts``.
    cost
        The localisation's correction in noise bounds
        (:func:`~apo_sym.apo.localisation.correction_cost`).
    """

    observed: Pose
    localised: Pose
    pose: Pose
    part: Part
    features: tuple[DetectedContact, ...]
    contacts: tuple[Contact, ...]
    state: State
    cost: float = 0.0


def contact_candidates(
    part: Part, pose: Pose, environment: Sequence[Part], tolerance: float
) -> list[PointOnLine]:
    """Contact equations for a rough pose: vertex-on-edge pairs closer than ``tolerance``
    (found by :func:`apo_sym.geometry.scene.detect_contacts` with that tolerance)."""
    placed = part.placed(pose)
    by_name = {e.name: e for e in environment}
    body = [(float(x), float(y)) for x, y in part.vertices]
    out = []
    for d in detect_contacts(placed, environment, tolerance=tolerance):
        if d.vertex_owner == "object":
            ew = [(float(x), float(y)) for x, y in by_name[d.edge_part].world]
            edge = (ew[d.edge_index], ew[(d.edge_index + 1) % len(ew)])
            out.append(PointOnLine(True, body[d.vertex_index], edge))
        else:
            vw = by_name[d.vertex_part].world[d.vertex_index]
            edge = (body[d.edge_index], body[(d.edge_index + 1) % len(body)])
            out.append(PointOnLine(False, (float(vw[0]), float(vw[1])), edge))
    return out


def _exact_contact(d: DetectedContact, obj: Part, env: dict[str, Part]) -> Contact:
    """The contact of feature pair ``d`` computed exactly from exact parts."""
    vertex_body = obj if d.vertex_owner == "object" else env[d.vertex_part]
    edge_body = env[d.edge_part] if d.vertex_owner == "object" else obj
    pts = edge_body.world
    a, b = pts[d.edge_index], pts[(d.edge_index + 1) % len(pts)]
    outward = (b[1] - a[1], a[0] - b[0])
    normal = outward if d.vertex_owner == "object" else (-outward[0], -outward[1])
    return Contact(vertex_body.world[d.vertex_index], primitive(normal))


def noise_bounds(noise: ObservationNoise | None) -> tuple[float, float]:
    """``(position inch, angle radians)`` of a noise model (the default one for None)."""
    noise = DEFAULT_OBSERVATION_NOISE if noise is None else noise
    return float(noise.position), math.radians(float(noise.angle))


def candidate_distance(part: Part, noise: ObservationNoise | None = None) -> float:
    """How close (inch) a vertex must be to an edge in an observed pose of ``part`` to be a
    candidate contact: :data:`NOISE_GATE` times the farthest a vertex can be moved by the
    noise (``√2 · position`` plus ``angle ·`` the vertex's distance from the part origin).

    >>> square = Part("square", [(0, 0), (1, 0), (1, 1), (0, 1)])
    >>> round(candidate_distance(square), 4)
    0.0191
    """
    p, a = noise_bounds(noise)
    reach = max(math.hypot(float(x), float(y)) for x, y in part.vertices)
    return NOISE_GATE * (math.sqrt(2) * p + reach * a)


def _deepest(part: Part, environment: Sequence[Part]) -> tuple[float, str | None]:
    worst, name = 0.0, None
    shape = part.shape
    for e in environment:
        d = penetration_depth(shape, e.shape)
        if d > worst:
            worst, name = d, e.name
    return worst, name


def _frame(
    part: Part, observed: Pose, localised: Pose, cost: float, environment: Sequence[Part]
) -> KeyFrame:
    exact_pose = rational_pose(localised)
    exact = part.placed(exact_pose)
    floating = part.placed(localised)
    features = detect_contacts(floating, environment, tolerance=CONTACT_CONFIRM_TOLERANCE)
    by_name = {e.name: e for e in environment}
    contacts = tuple(_exact_contact(d, exact, by_name) for d in features)
    state = classify(contacts).state if contacts else State.S
    return KeyFrame(
        observed, exact_pose.as_float(), exact_pose, exact, features, contacts, state, cost
    )


def recognise(
    part: Part,
    observed: Pose,
    environment: Sequence[Part],
    *,
    where: str = "pose",
    noise: ObservationNoise | None = None,
) -> KeyFrame:
    """Recognise one key frame: contact hypotheses, fine localisation, exact contact state.

    The observation noise (bounds on the position and angle error, default
    ``DEFAULT_OBSERVATION_NOISE``) is the model.  Every vertex-edge pair
    closer than :func:`candidate_distance` is a candidate contact; a *hypothesis*
    is a set of candidates taken as real contacts.  It is localised (the most
    likely pose satisfying it) and kept if its correction spans at most
    :data:`NOISE_GATE` noise bounds (:func:`~apo_sym.apo.localisation.correction_cost`)
    and the localised part overlaps nothing (deeper than
    :data:`RECOGNITION_DEPTH_TOLERANCE`).  The largest kept hypotheses win (a
    demonstrated part is in the contacts the observation allows); if they disagree
    on the contact state, the evidence is ambiguous and the key frame is refused.

    Parameters
    ----------
    part
        The manipulated part (its polygon; its own pose is ignored).
    observed
        The observed pose in the table frame.
    environment
        Exact environment parts in the same frame.
    where
        A name for the key frame, used in error messages.
    noise
        The observation noise model.

    Raises
    ------
    PlanningError
        No hypothesis fits (contacts that contradict each other, an overlap the
        noise cannot explain), or hypotheses with different states fit.
    InvalidGeometryError
        An environment part is not exact.

    Examples
    --------
    A unit square seen 0.006 inch above a table and tilted 0.1 degree rests on it:

    >>> table = Part("table", [(-5, -1), (5, -1), (5, 0), (-5, 0)])
    >>> square = Part("square", [(0, 0), (1, 0), (1, 1), (0, 1)])
    >>> frame = recognise(square, Pose(0.25, 0.006, math.radians(0.1)), [table])
    >>> frame.state.value, frame.pose.y, frame.pose.sin, len(frame.contacts)
    ('A1', Fraction(0, 1), Fraction(0, 1), 2)
    """
    inexact = [e.name for e in environment if not e.exact]
    if inexact:
        raise InvalidGeometryError(
            f"{where}: environment parts must be exact (rational vertices and poses); "
            f"{', '.join(inexact)} are not"
        )
    bounds = noise_bounds(noise)
    verts = [(float(x), float(y)) for x, y in part.vertices]
    tol = candidate_distance(part, noise)
    candidates = contact_candidates(part, observed, environment, tol)

    def attempt(idx: tuple[int, ...], check_depth: bool = True) -> tuple[float, Pose] | None:
        try:
            loc = localise(observed, [candidates[k] for k in idx], verts, noise=bounds)
        except PlanningError:
            return None
        cost = correction_cost(observed, loc, bounds)
        if cost > NOISE_GATE:
            return None
        if check_depth and _deepest(part.placed(loc), environment)[0] > RECOGNITION_DEPTH_TOLERANCE:
            return None
        return cost, loc

    # adding contacts never shrinks the correction: a candidate whose own correction
    # is too large is in no hypothesis
    alive = [k for k in range(len(candidates)) if attempt((k,), check_depth=False)]
    tried, passing = 0, []
    for size in range(len(alive), -1, -1):
        for idx in itertools.combinations(alive, size):
            tried += 1
            if tried > MAX_CONTACT_HYPOTHESES:
                raise PlanningError(
                    f"{where}: {len(alive)} candidate contacts of {part.name} give more than "
                    f"{MAX_CONTACT_HYPOTHESES} hypotheses; the observation is too rough for "
                    "this geometry (lower observation_noise if the sensor allows)"
                )
            found = attempt(idx)
            if found is not None:
                passing.append(found)
        if passing:
            break
    if not passing:
        try:
            localise(observed, candidates, verts, noise=bounds)
            contradiction = False
        except PlanningError:
            contradiction = True
        p, a = bounds
        model = f"position {p:g} inch, angle {math.degrees(a):g} deg"
        if contradiction:
            raise PlanningError(
                f"{where}: the {len(candidates)} contacts of {part.name} detected within "
                f"{tol:.3g} inch contradict each other, and no subset of them places it "
                f"without overlap within the observation noise ({model})"
            )
        depth, name = _deepest(part.placed(observed), environment)
        if name is not None:
            raise PlanningError(
                f"{where}: {part.name} overlaps {name} ({depth:.3g} inch deep at the observed "
                f"pose); no contact hypothesis within the observation noise ({model}) removes it"
            )
        raise PlanningError(
            f"{where}: no contact hypothesis for {part.name} fits the observation within the "
            f"observation noise ({model})"
        )
    frames = [_frame(part, observed, loc, cost, environment) for cost, loc in passing]
    readings = {(f.state.value, frozenset(d.key for d in f.features)) for f in frames}
    if len(readings) > 1:
        states = sorted({state for state, _ in readings})
        how = (
            f"in state {' or '.join(states)}"
            if len(states) > 1
            else f"in state {states[0]} with {len(readings)} different sets of contacts"
        )
        raise PlanningError(
            f"{where}: the observation of {part.name} is ambiguous: within the observation "
            f"noise it can be {how} (equally many contacts fit); observe it more precisely"
        )
    return min(frames, key=lambda f: f.cost)


# --- task model ----------------------------------------------------------------------------


@dataclass(frozen=True)
class GlobalMove:
    """The S-to-S move between the tables: tool waypoints at the safe height."""

    waypoints: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class Step:
    """One transition of a part's task model.

    Attributes
    ----------
    stage
        ``"disassembly"`` (parts table), ``"global"`` or ``"assembly"`` (work table).
    source, target
        The contact states before and after.
    label
        The transition's macro label in the procedure graph (``"move"`` for the global move).
    macro
        The macro's name, e.g. ``"translate to detach"``.
    motion
        The instantiated motion with its numbers (robot frame): a
        :class:`~apo_sym.geometry.simulate.Translation`, a
        :class:`~apo_sym.geometry.simulate.Rotation` or the :class:`GlobalMove`.
    start, end
        The part's poses before and after (robot frame).
    centre_source
        For a rotation, where its centre came from: ``"observed"`` (two
        consecutive observations) or ``"feasible-area centre"``; else None.
    basis
        Why the step is possible: ``"graph"`` (an edge of the transition graph),
        ``"graph (reversed)"`` (an edge taken backwards, e.g. lifting a part off),
        or ``"observed"`` (the observations show it and the simulator confirms it,
        though the derived graph has no such edge: a snug insertion, a push into a
        corner, a part lowered along Z, a motion within one state).
    executed_centre
        For a rotation, the centre the robot really turns about (robot frame): the
        pole of the program's rounded start and end tool poses, confirmed by the
        simulator.  It differs from ``motion.centre`` by at most about
        0.0071 / (2 sin(angle / 2)) inch.
    """

    stage: str
    source: State
    target: State
    label: str
    macro: str
    motion: Translation | Rotation | GlobalMove
    start: Pose
    end: Pose
    centre_source: str | None = None
    basis: str = "graph"
    executed_centre: tuple[float, float] | None = None


@dataclass(frozen=True)
class PartTask:
    """The task model of one part: its key frames, grasp and transitions."""

    part: PartSpec
    grasp: Grasp
    storage: KeyFrame
    frames: tuple[KeyFrame, ...]
    steps: tuple[Step, ...]

    @property
    def final(self) -> KeyFrame:
        """The recognised final key frame."""
        return self.frames[-1]


@dataclass(frozen=True)
class TaskModel:
    """The task model of a whole scene: one :class:`PartTask` per part, in assembly order."""

    scene: SceneSpec
    tasks: tuple[PartTask, ...]


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _detach_direction(frame: KeyFrame) -> np.ndarray | None:
    """The mean unit contact normal, if it strictly detaches every contact (else None)."""
    normals = [_unit(np.array([float(c.normal[0]), float(c.normal[1])])) for c in frame.contacts]
    total = np.sum(normals, axis=0)
    if np.linalg.norm(total) <= 1e-12:
        return None
    d = _unit(total)
    return d if min(float(n @ d) for n in normals) > 0 else None


def _detach_or_refuse(frame: KeyFrame, where: str) -> np.ndarray:
    """:func:`_detach_direction`, refusing when there is none."""
    d = _detach_direction(frame)
    if d is None:
        raise PlanningError(
            f"{where}: no translation along the contact normals detaches the part from state "
            f"{frame.state.value}"
        )
    return d


@dataclass(frozen=True)
class _Planned:
    """A motion with its start and end poses, in a table's frame."""

    motion: Translation | Rotation
    start: Pose
    end: Pose
    centre_source: str | None = None


def _xy(pose: Pose) -> tuple[float, float]:
    return (float(pose.x), float(pose.y))


def _shift(pose: Pose, d: Sequence[float], distance: float) -> Pose:
    return Pose(float(pose.x) + distance * d[0], float(pose.y) + distance * d[1], pose.theta)


def _translation(frame_from: KeyFrame | None, frame_to: KeyFrame) -> _Planned | None:
    """Translate to touch into ``frame_to`` (the paper's "opposite to the contact normal"),
    by the observed distance, or None when no translation detaches every contact."""
    end = frame_to.localised
    d = _detach_direction(frame_to)
    if d is None:
        return None
    distance = float(DEFAULT_APPROACH_DISTANCE)
    if frame_from is not None:
        observed = float((np.array(_xy(frame_from.localised)) - np.array(_xy(end))) @ d)
        distance = observed if observed > 0 else distance
    start = _shift(end, d, distance)
    return _Planned(Translation((-distance * d[0], -distance * d[1])), start, end)


def _normals(frame: KeyFrame) -> list[np.ndarray]:
    return [_unit(np.array([float(c.normal[0]), float(c.normal[1])])) for c in frame.contacts]


def _cone_projection(
    v: np.ndarray, keep_open: Sequence[np.ndarray], keep_closed: Sequence[np.ndarray]
) -> np.ndarray:
    """The vector nearest ``v`` with ``n · w ≥ 0`` for ``keep_open`` normals and
    ``n · w ≤ 0`` for ``keep_closed`` ones (a translation that cuts into no contact of
    the start, and ends in the contacts of the end)."""
    rows = [*keep_open, *(-n for n in keep_closed)]

    def feasible(w: np.ndarray) -> bool:
        return all(float(n @ w) >= -1e-12 for n in rows)

    if feasible(v):
        return v
    best = np.zeros(2)
    for n in rows:
        w = v - float(n @ v) * n
        if feasible(w) and np.linalg.norm(w - v) < np.linalg.norm(best - v):
            best = w
    return best


def _observed_translation(frame_from: KeyFrame, frame_to: KeyFrame) -> _Planned:
    """The observed displacement, at the angle of ``frame_to``, made consistent with the
    contacts: it cuts into none of ``frame_from``'s and ends in ``frame_to``'s (an
    entry into a snug slot is straight along its walls, whatever the noise)."""
    end = frame_to.localised
    if frame_to.state is State.S:
        # into free space: the angle is the one the contacts fixed, not the noise of S
        end = Pose(float(end.x), float(end.y), frame_from.localised.theta)
    observed = np.array(_xy(end)) - np.array(_xy(frame_from.localised))
    v = _cone_projection(observed, _normals(frame_from), _normals(frame_to))
    start = Pose(float(end.x) - float(v[0]), float(end.y) - float(v[1]), end.theta)
    return _Planned(Translation((float(v[0]), float(v[1]))), start, end)


def _kept_contact_point(frame_from: KeyFrame, frame_to: KeyFrame, near: float):
    """An exact contact point present in both frames (a turn about a kept contact)."""
    for c in frame_to.contacts:
        for d in frame_from.contacts:
            if math.dist(_xy_of(c.point), _xy_of(d.point)) <= near:
                return c.point
    return None


def _xy_of(point: Sequence) -> tuple[float, float]:
    return (float(point[0]), float(point[1]))


def _rotation(frame_from: KeyFrame, frame_to: KeyFrame, where: str, near: float = 0.0) -> _Planned:
    """Rotate into ``frame_to``: angle from the observations (rounded to what the robot
    executes), centre observed if feasible.

    Feasibility is decided exactly: the final contacts are exact, and the centre tested
    is exact -- the kept contact point when the observed pole lies within ``near`` of
    one, else the observed pole as a rational.
    """
    end = frame_to.localised
    pole_xy, angle = rotation_between(frame_from.localised, end)
    angle = math.radians(round(math.degrees(angle), _ANGLE_DECIMALS))  # what is executed
    undo = Sense.CW if angle > 0 else Sense.CCW
    region = rotation_centre_region(frame_to.contacts, undo)
    if region.is_empty:
        raise PlanningError(
            f"{where}: the observations show a {'CCW' if angle > 0 else 'CW'} rotation into "
            f"state {frame_to.state.value}, but no such rotation is feasible there (the final "
            "contacts allow no rotation centre for it)"
        )
    kept = _kept_contact_point(frame_from, frame_to, near) if near > 0 else None
    if kept is not None and math.dist(_xy_of(kept), pole_xy) <= near:
        centre_exact = (Fraction(kept[0]), Fraction(kept[1]))
    else:
        centre_exact = (Fraction(pole_xy[0]), Fraction(pole_xy[1]))
    source = "observed"
    if not region.contains(centre_exact):
        centre_exact = tuple(Fraction(v) for v in region.centre())
        source = "feasible-area centre"
    centre = _xy_of(centre_exact)
    start = rotate_about(end, centre, -angle)
    return _Planned(Rotation.by_angle(centre, angle), start, end, source)


# --- grasps and the global path ------------------------------------------------------------


def _grasp_clear(grasp: Grasp, part: Part, environment: Sequence[Part], radius: float) -> bool:
    """Does the fingers' footprint around ``grasp`` (part placed) stay off the environment?"""
    x, y = (float(v) for v in part.pose.apply((grasp.x, grasp.y)))
    footprint = Point(x, y).buffer(radius).difference(part.shape)
    allowed = PENETRATION_DEPTH_TOLERANCE * 2 * math.pi * radius
    return all(footprint.intersection(e.shape).area <= allowed for e in environment)


def _choose_grasp(
    spec: PartSpec, placements: Sequence[tuple[Part, Sequence[Part]]], radius: float
) -> Grasp:
    for grasp in spec.grasps:
        if all(_grasp_clear(grasp, p, env, radius) for p, env in placements):
            return grasp
    raise PlanningError(
        f"part {spec.name!r}: every grasp point's finger footprint (radius {radius} inch) "
        f"touches another object at the parts table or the work table"
    )


def global_path(
    start: Sequence[float],
    goal: Sequence[float],
    obstacles: Sequence[Polygon],
    radius: float,
) -> tuple[tuple[float, float], ...]:
    """A short collision-free path for a disk of ``radius`` from ``start`` to ``goal``.

    The obstacles are grown by ``radius + GLOBAL_CLEARANCE``; the path is the
    shortest one through the grown obstacles' corners (a visibility graph,
    searched with networkx) and keeps at least ``radius + GLOBAL_CLEARANCE / 2``
    from every obstacle.  Returns the waypoints after ``start``, ending at ``goal``.

    Raises
    ------
    PlanningError
        ``start`` or ``goal`` is too close to an obstacle, or no path exists.

    Examples
    --------
    >>> wall = Polygon([(4, -1), (6, -1), (6, 1), (4, 1)])
    >>> [tuple(round(c, 2) for c in p) for p in global_path((0, 0), (10, 0), [wall], 0.5)]
    [(3.25, -1.75), (6.75, -1.75), (10.0, 0.0)]
    """
    grow = radius + GLOBAL_CLEARANCE
    nodes_from = [o.buffer(grow, join_style="mitre") for o in obstacles]
    keep_out = [o.buffer(radius + GLOBAL_CLEARANCE / 2, join_style="mitre") for o in obstacles]
    a, b = (float(start[0]), float(start[1])), (float(goal[0]), float(goal[1]))
    for name, p in (("start", a), ("goal", b)):
        if any(k.contains(Point(p)) for k in keep_out):
            raise PlanningError(
                f"global path: the {name} {p} is within {grow} inch of a workspace obstacle"
            )
    corners = [tuple(c) for g in nodes_from for c in g.exterior.coords[:-1]]
    nodes = [a, b, *(c for c in corners if not any(k.contains(Point(c)) for k in keep_out))]
    graph = nx.Graph()
    graph.add_nodes_from(nodes)
    for i, p in enumerate(nodes):
        for q in nodes[i + 1 :]:
            segment = LineString([p, q])
            if not any(segment.intersects(k) for k in keep_out):
                graph.add_edge(p, q, weight=math.dist(p, q))
    try:
        path = nx.shortest_path(graph, a, b, weight="weight")
    except nx.NetworkXNoPath:
        raise PlanningError(
            f"global path: no collision-free path from {a} to {b} around the obstacles"
        ) from None
    return tuple((float(x), float(y)) for x, y in path[1:])


def grasp_reach(part: PartSpec, grasp: Grasp) -> float:
    """Largest distance (inch) from the grasp point to the part's vertices."""
    return max(
        math.dist((float(grasp.x), float(grasp.y)), (float(x), float(y))) for x, y in part.polygon
    )


def workspace_obstacles(spec: SceneSpec) -> list[Polygon]:
    """The workspace obstacles as shapely polygons (robot frame)."""
    return [Polygon([(float(x), float(y)) for x, y in o.polygon]) for o in spec.obstacles]


# --- planning ------------------------------------------------------------------------------


def transition_options(
    source: State, target: State, graph: nx.MultiDiGraph | None = None
) -> list[tuple[str, str, str]]:
    """The assembly-direction edges ``source -> target`` of the transition graph.

    Returns ``(label, macro name, motion)`` triples, translation first, the name
    taken from the edge's motion macro (:func:`apo_sym.transitions.macros.macro_for_edge`), e.g.
    ``[("T4", "translate to touch", "T")]`` for S -> A1.  ``graph`` defaults to the
    derived graph (:func:`~apo_sym.transition_graph`, computed once and cached).
    """
    graph = transition_graph() if graph is None else graph
    out = []
    for m in ("T", "R"):
        if graph.has_edge(source, target, m):
            macro = macro_for_edge(graph, source, target, m)
            out.append((macro.label, macro.description.split(", ", 1)[-1], m))
    return out


def _graph_edge(
    graph: nx.MultiDiGraph, source: State, target: State, rotation: bool
) -> tuple[str, str, bool] | None:
    """``(label, macro name, is_rotation)`` of the graph edge ``source -> target`` of the
    wanted kind (a rotation if ``rotation``), else of the other kind, else None."""
    options = transition_options(source, target, graph)
    wanted = "R" if rotation else "T"
    for motion in (wanted, "T" if rotation else "R"):
        for label, macro, kind in options:
            if kind == motion:
                return label, macro, kind == "R"
    return None


def _edge(
    graph: nx.MultiDiGraph, source: State, target: State, rotation: bool, where: str
) -> tuple[str, str, bool]:
    """``(label, macro name, is_rotation)`` of the assembly-direction edge ``source -> target``.

    A translation is used unless ``rotation`` (the observations show a rotation);
    if only the other kind of edge exists, that one is used.

    Raises
    ------
    PlanningError
        The graph has no such edge; the message says whether a path exists.
    """
    found = _graph_edge(graph, source, target, rotation)
    if found is not None:
        return found
    try:
        chain = assembly_path(graph, source, target)
    except NoPathError:
        raise PlanningError(
            f"{where}: the transition graph has no edge {source.value} -> {target.value} (the "
            "path does not exist in the graph)"
        ) from None
    how = " -> ".join([source.value, *(e.target.value for e in chain)])
    raise PlanningError(
        f"{where}: the transition graph has no edge {source.value} -> {target.value} (the "
        f"path goes through {how}); observe the intermediate key frames"
    )


def _confirm(
    part: Part,
    planned: _Planned,
    environment: Sequence[Part],
    where: str,
    what: str,
    tolerance: float | None = None,
) -> None:
    """The simulator's verdict on a planned motion: its sweep must not cut into anything
    (deeper than ``tolerance``, by default :data:`CONFIRM_DEPTH_TOLERANCE`)."""
    tolerance = CONFIRM_DEPTH_TOLERANCE if tolerance is None else tolerance
    scene = Scene(part.placed(planned.start), tuple(environment))
    try:
        depth, hit = sweep_penetration_depth(scene, planned.motion)
    except InvalidGeometryError as exc:
        raise PlanningError(f"{where}: the {what} cannot be simulated: {exc}") from None
    if depth > tolerance:
        raise PlanningError(
            f"{where}: the {what} would cut {depth:.3g} inch into {hit} in the simulator"
        )


def _moved(a: Pose, b: Pose) -> bool:
    """Do two poses differ by more than what the robot can execute?"""
    return (
        math.dist(_xy(a), _xy(b)) > _HALF_STEP
        or abs(math.degrees(b.theta - a.theta)) >= 10**-_ANGLE_DECIMALS
    )


def _turns(a: Pose, b: Pose, noise: ObservationNoise | None) -> bool:
    """Is the change of angle a rotation rather than observation noise?  Two bounded
    errors differ by at most twice the angle bound (the paper: prefer translation)."""
    threshold = max(2 * noise_bounds(noise)[1], ROTATION_ANGLE_TOLERANCE)
    return abs(normalise_angle(b.theta - a.theta)) > threshold


def _recognise_frames(
    part: Part,
    poses: Sequence[Pose],
    environment: Sequence[Part],
    where: str,
    noise: ObservationNoise | None,
) -> tuple[KeyFrame, ...]:
    return tuple(
        recognise(part, pose, environment, where=f"{where}.frames[{j}]", noise=noise)
        for j, pose in enumerate(poses)
    )


def _assembly_steps(
    graph: nx.MultiDiGraph,
    part: Part,
    frames: Sequence[KeyFrame],
    environment: Sequence[Part],
    table: TableSpec,
    where: str,
    noise: ObservationNoise | None,
) -> tuple[Step, ...]:
    """The motions through the observed key frames, each confirmed by the simulator.

    A transition in the graph gets its macro (label ``T…``/``R…``); one the graph does not
    have (a snug peg entering a slot, a push into a corner, a part lifted off) is planned
    from the observed displacement and marked ``basis="observed"``.  Key frames that
    repeat a state with the part moved are real steps too (a slide, a turn).  A first
    key frame in contact with no in-plane approach (a part lowered into a pocket) is
    reached by lowering along Z.
    """
    steps: list[Step] = []
    previous: KeyFrame | None = None
    state = State.S
    near = candidate_distance(part, noise)
    for j, frame in enumerate(frames):
        here = f"{where}.frames[{j}]"
        if previous is None and frame.state is State.S:
            previous = frame  # where the part is lowered to
            continue
        if (
            previous is not None
            and frame.state is state
            and not _moved(previous.localised, frame.localised)
        ):
            previous = frame
            continue
        rotated = previous is not None and _turns(previous.localised, frame.localised, noise)
        edge = _graph_edge(graph, state, frame.state, rotated)
        basis = "graph"
        planned: _Planned | None = None
        if previous is None:
            # no observed approach: translate to touch if the graph has that edge and the
            # simulator allows it; else, when no in-plane edge exists, lower along Z
            if edge is not None and edge[2]:
                raise PlanningError(
                    f"{where}: reaching {frame.state.value} needs a rotation whose angle only an "
                    "intermediate observation can give"
                )
            planned = _translation(None, frame) if edge is not None else None
            if planned is not None:
                try:
                    _confirm(part, planned, environment, here, "approach")
                except PlanningError:
                    planned = None
            if planned is None:
                end = frame.localised
                planned = _Planned(Translation((0, 0)), end, end)
                steps.append(
                    _step("assembly", state, frame.state, "Z", "lower along Z to touch", planned,
                          table, "observed")
                )  # fmt: skip
                previous, state = frame, frame.state
                continue
        elif rotated:
            planned = _rotation(previous, frame, here, near)
        elif previous.state is State.S and frame.state is not State.S:
            planned = _translation(previous, frame)
            if planned is not None:
                try:
                    _confirm(part, planned, environment, here, "approach")
                except PlanningError:
                    planned = None
            if planned is None:
                planned = _observed_translation(previous, frame)
                basis = "observed"
        else:
            planned = _observed_translation(previous, frame)
        kind = "rotation" if isinstance(planned.motion, Rotation) else "translation"
        _confirm(part, planned, environment, here, f"observed {kind} {state.value} -> "
                 f"{frame.state.value}")  # fmt: skip
        if (
            edge is not None
            and edge[2] is isinstance(planned.motion, Rotation)
            and basis == "graph"
        ):
            label, macro = edge[0], edge[1]
        else:
            label, macro, basis = _observed_names(graph, state, frame.state, planned)
        if steps and math.dist(_xy(planned.start), _xy(previous.localised)) > _HALF_STEP:
            # the motion starts where its centre or contacts put it: reposition there first
            start = previous.localised
            bridge = _Planned(
                Translation((planned.start.x - start.x, planned.start.y - start.y)),
                start,
                Pose(float(planned.start.x), float(planned.start.y), start.theta),
            )
            _confirm(part, bridge, environment, here, "repositioning before the motion")
            steps.append(_step("assembly", state, state, "obs", "reposition for the next motion",
                               bridge, table, "observed"))  # fmt: skip
        steps.append(_step("assembly", state, frame.state, label, macro, planned, table, basis))
        previous, state = dataclasses.replace(frame, localised=planned.end), frame.state
    return tuple(steps)


def _observed_names(
    graph: nx.MultiDiGraph, source: State, target: State, planned: _Planned
) -> tuple[str, str, str]:
    """Label, macro name and basis of a motion planned from the observations."""
    rotation = isinstance(planned.motion, Rotation)
    if source is target:
        what = "turn about the kept contacts" if rotation else "slide along the kept contacts"
        if source is State.S:
            what = "turn in free space" if rotation else "move in free space"
        return "obs", what, "observed"
    reverse = _graph_edge(graph, target, source, rotation)
    if reverse is not None and reverse[2] is rotation:
        return reverse[0], _reverse_name(reverse[1]), "graph (reversed)"
    what = "rotate" if rotation else "translate"
    return "obs", f"{what} as observed", "observed"


def _step(
    stage: str,
    source: State,
    target: State,
    label: str,
    macro: str,
    planned: _Planned,
    table: TableSpec,
    basis: str = "graph",
) -> Step:
    """The step of a planned motion, moved into the robot frame."""
    motion = planned.motion
    if isinstance(motion, Rotation):
        ox, oy = table_origin(table)
        cx, cy = (float(v) for v in motion.centre)
        motion = Rotation.by_angle((cx + ox, cy + oy), motion.angle)
    return Step(
        stage,
        source,
        target,
        label,
        macro,
        motion,
        table_to_robot(planned.start, table),
        table_to_robot(planned.end, table),
        planned.centre_source,
        basis,
    )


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
    distance = float(DETACH_DISTANCE)
    start = storage.localised
    planned = _Planned(
        Translation((distance * d[0], distance * d[1])), start, _shift(start, d, distance)
    )
    _confirm(part, planned, environment, where, "detaching translation")
    if single:
        name = next(n for _, n, m in transition_options(State.S, storage.state, graph) if m == "T")
        label, macro, basis = chain[0].macro, _reverse_name(name), "graph"
    else:
        label, macro, basis = "obs", "translate to detach along the mean contact normal", "observed"
    return (_step("disassembly", storage.state, State.S, label, macro, planned, table, basis),)


def _reverse_name(macro: str) -> str:
    """The disassembly name of an assembly macro ("translate to touch" -> "... to detach")."""
    return macro.replace("to touch", "to detach")


def plan_scene(spec: SceneSpec, graph: nx.MultiDiGraph | None = None) -> TaskModel:
    """Recognise and instantiate the task of every observed part, in assembly order.

    Parameters
    ----------
    spec
        The scene.
    graph
        The transition graph to plan with; by default the derived graph
        (:func:`~apo_sym.transition_graph`, computed once per process and cached).

    Raises
    ------
    PlanningError
        An observation is inconsistent (overlaps, contacts that cannot be made
        exact), a final pose touches nothing, or a transition cannot be instantiated
        (:class:`~apo_sym.errors.NoPathError` when the graph has no path at all).
    """
    graph = transition_graph() if graph is None else graph
    noise = spec.observation_noise
    parts_env = table_fixtures(spec.parts_table)
    work_env = table_fixtures(spec.work_table)
    index = {p.name: i for i, p in enumerate(spec.parts)}
    shapes = {p.name: Part(p.name, p.polygon) for p in spec.parts}
    stored = {
        p.name: recognise(
            shapes[p.name],
            p.storage.as_pose(),
            parts_env,
            where=f"parts[{index[p.name]}].storage",
            noise=noise,
        ).part
        for p in spec.parts
    }
    observed = [o.part for o in spec.observations]
    robot_radius = float(spec.robot.gripper_radius)
    tasks = []
    for i, obs in enumerate(spec.observations):
        where = f"observations[{i}]"
        pspec, shape = spec.part(obs.part), shapes[obs.part]
        still_stored = [stored[n] for n in stored if n not in observed[: i + 1]]
        storage_env = parts_env + still_stored
        storage_where = f"parts[{index[obs.part]}].storage"
        storage = recognise(
            shape, pspec.storage.as_pose(), storage_env, where=storage_where, noise=noise
        )
        frames = _recognise_frames(shape, [f.as_pose() for f in obs.frames], work_env, where, noise)
        if frames[-1].state is State.S:
            raise PlanningError(
                f"{where}: the final pose of {obs.part} touches nothing (no vertex within "
                f"{candidate_distance(shape, noise):.3g} inch of an edge); a final key frame "
                "must show the "
                "part in contact with the assembly"
            )
        assembly = _assembly_steps(graph, shape, frames, work_env, spec.work_table, where, noise)
        disassembly = _disassembly_steps(
            graph, shape, storage, storage_env, spec.parts_table, storage_where
        )
        first = (
            assembly[0].start if assembly else table_to_robot(frames[-1].localised, spec.work_table)
        )
        last = (
            disassembly[-1].end
            if disassembly
            else table_to_robot(storage.localised, spec.parts_table)
        )
        grasp = _choose_grasp(
            pspec,
            [(storage.part, storage_env), (frames[-1].part, work_env)],
            robot_radius,
        )
        tool_start = compose(last, Pose(float(grasp.x), float(grasp.y), 0.0))
        tool_goal = compose(first, Pose(float(grasp.x), float(grasp.y), 0.0))
        reach = grasp_reach(pspec, grasp)
        waypoints = global_path(_xy(tool_start), _xy(tool_goal), workspace_obstacles(spec), reach)
        move = Step(
            "global", State.S, State.S, "move", "global move", GlobalMove(waypoints), last, first
        )
        assembly = tuple(
            _as_executed(s, grasp, shape, work_env, spec.work_table, where) for s in assembly
        )
        tasks.append(PartTask(pspec, grasp, storage, frames, (*disassembly, move, *assembly)))
        work_env = [*work_env, frames[-1].part]
    return TaskModel(spec, tuple(tasks))


def _program_tool(pose: Pose, grasp: Grasp) -> Pose:
    """The tool pose the program will command for a part at ``pose``: rounded as the
    program rounds (0.01 inch, 0.01 degree)."""
    x, y, a = _tool(pose, grasp)
    c = rotates(1, x, y, 0, a)
    return Pose(float(c.args[0]), float(c.args[1]), math.radians(float(c.args[3])))


def _as_executed(
    step: Step,
    grasp: Grasp,
    shape: Part,
    environment: Sequence[Part],
    table: TableSpec,
    where: str,
) -> Step:
    """A rotation as the program will execute it: the robot turns about the pole of its
    rounded start and end tool poses, which the simulator must confirm.  The task model
    records that executed centre (``executed_centre``)."""
    if not isinstance(step.motion, Rotation):
        return step
    t0, t1 = _program_tool(step.start, grasp), _program_tool(step.end, grasp)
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


# --- programs ------------------------------------------------------------------------------

#: Where the tool starts and ends (robot frame, at the safe height, angle 0).
HOME = (0.0, 0.0)


def _tool(pose: Pose, grasp: Grasp) -> tuple[float, float, float]:
    """Tool point and angle (degrees) holding ``grasp`` of a part at ``pose``."""
    tool = compose(pose, Pose(float(grasp.x), float(grasp.y), math.radians(grasp.angle)))
    return float(tool.x), float(tool.y), tool.degrees


def build_program(model: TaskModel) -> Program:
    """The robot program of a task model: per part, disassembly, global move and assembly.

    The arm starts at :data:`HOME` with the gripper open; free moves at the safe
    height go around workspace obstacles (:func:`global_path`).
    """
    spec = model.scene
    arm, safe, low = spec.robot.arm, float(spec.robot.safe_height), float(spec.robot.grasp_height)
    obstacles = workspace_obstacles(spec)
    here = HOME
    sections = []
    for task in model.tasks:
        g = task.grasp
        pick = _tool(table_to_robot(task.storage.localised, spec.parts_table), g)
        cmds = [open_(arm)]
        path = global_path(here, pick[:2], obstacles, float(spec.robot.gripper_radius))
        cmds += [moves(arm, x, y, safe) for x, y in path]
        cmds += [
            rotates(arm, pick[0], pick[1], safe, pick[2]),
            approachs(arm, *pick[:2], low, pick[2]),
        ]
        cmds.append(close(arm))
        tool = pick
        for step in task.steps:
            if step.stage == "global":
                cmds.append(approachs(arm, tool[0], tool[1], safe, tool[2]))
                sections.append(
                    Section("Disassembly at the parts table", task.part.name, tuple(cmds))
                )
                start = _tool(step.end, g)
                cmds = [moves(arm, x, y, safe) for x, y in step.motion.waypoints]
                cmds.append(rotates(arm, start[0], start[1], safe, start[2]))
                sections.append(
                    Section("Global motion to the work table", task.part.name, tuple(cmds))
                )
                cmds = [approachs(arm, start[0], start[1], low, start[2])]
                tool = start
                continue
            tool = _tool(step.end, g)
            if isinstance(step.motion, Rotation):
                cmds.append(rotates(arm, tool[0], tool[1], low, tool[2]))
            elif step.stage == "assembly":
                cmds.append(approachs(arm, tool[0], tool[1], low, tool[2]))
            else:
                cmds.append(moves(arm, tool[0], tool[1], low))
        cmds += [open_(arm), approachs(arm, tool[0], tool[1], safe, tool[2])]
        sections.append(Section("Assembly at the work table", task.part.name, tuple(cmds)))
        here = tool[:2]
    return Program(arm, tuple(sections))


# --- JSON ----------------------------------------------------------------------------------
