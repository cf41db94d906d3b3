"""Recognition: the exact contacts and contact state of an observed key frame (paper 4.2).

Every key frame -- a part's storage pose on the parts table and each observed
pose at the work table -- goes through the same steps (:func:`recognise`):

1. *candidate contacts*: vertex-on-edge pairs (both ways; edge-on-edge shows as
   the two ends of the shared segment) between the part and its environment
   closer than the observation noise allows (:func:`candidate_distance`), and
   *hypotheses*, sets of candidates taken as real, judged by their localisation
   residuals against the scene's noise model;
2. *fine localisation* (:func:`apo_sym.apo.localisation.localise`): the most
   likely pose under the noise model that makes a hypothesis's contacts exact,
   then the exact rational pose (:func:`apo_sym.apo.localisation.rational_pose`);
   the largest hypotheses whose correction the noise explains and whose pose
   overlaps nothing win, and disagreeing winners make the key frame ambiguous
   (refused);
3. *contacts and state*: :func:`apo_sym.geometry.scene.detect_contacts` at the localised
   pose confirms the contacts (their features); coincident contacts are one contact
   (:func:`merge_coincident`); they are then rebuilt exactly from the rational pose
   and classified exactly by :func:`apo_sym.classify`;
4. *near readings* (:class:`NearReading`): every other reading with at least as many
   contacts that an observation up to :data:`NEAR_STATE_FACTOR` times the declared
   noise off would give is listed with the key frame, so that a reading that real
   error beyond the declared noise could have changed is never silent.

The tie principle: a demonstrated part is in the contacts the observation allows, so
among the hypotheses the declared noise explains the one with *more contacts* wins
(a part resting flat rather than balanced on a corner); hypotheses with equally many
contacts but different readings make the key frame ambiguous, and it is refused.

All recognition happens in the table's own frame.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

from apo_sym.apo.localisation import PointOnLine, correction_cost, localise, rational_pose
from apo_sym.apo.scenefile import ObservationNoise
from apo_sym.apo.units import length_text
from apo_sym.core.classification import classify
from apo_sym.core.contact import Contact
from apo_sym.core.states import State
from apo_sym.errors import InvalidGeometryError, PlanningError
from apo_sym.geometry.poses import Pose
from apo_sym.geometry.scene import DetectedContact, Part, detect_contacts
from apo_sym.geometry.simulate import penetration_depth
from apo_sym.linalg import primitive

__all__ = [
    "CONTACT_CONFIRM_TOLERANCE",
    "MAX_CONTACT_HYPOTHESES",
    "NEAR_STATE_FACTOR",
    "NOISE_GATE",
    "RECOGNITION_DEPTH_TOLERANCE",
    "KeyFrame",
    "NearReading",
    "candidate_distance",
    "contact_candidates",
    "merge_coincident",
    "noise_bounds",
    "recognise",
]

#: The noise model when a scene file gives none: poses off by up to 0.005 inch and 0.1°.
DEFAULT_OBSERVATION_NOISE = ObservationNoise()
#: A contact hypothesis fits an observation when its correction spans at most this many
#: noise bounds (``√3`` covers the worst bounded error; the rest is margin), and
#: candidate contacts are searched this many noise displacements away (unit: noise bounds).
NOISE_GATE = 2.0
#: Penetration (inch) a localised key frame may keep: the precision of geometry
#: written to 6 decimals, not a physical allowance.
RECOGNITION_DEPTH_TOLERANCE = 1e-5
#: A localised vertex this close (inch) to an edge is in contact (6-decimal geometry).
CONTACT_CONFIRM_TOLERANCE = 1e-5
#: Recognition refuses a key frame needing more contact hypotheses than this.
MAX_CONTACT_HYPOTHESES = 512
#: A key frame is flagged when another reading with at least as many contacts fits an
#: observation off by up to this many times the declared noise (unit: multiples of the
#: declared noise bounds; the gate and the candidate search widen by it).
NEAR_STATE_FACTOR = 3


@dataclass(frozen=True)
class NearReading:
    """Another reading of a key frame that the observation nearly fits.

    Attributes
    ----------
    state
        Its contact state; None when the nearby contacts give more than
        :data:`MAX_CONTACT_HYPOTHESES` hypotheses, so that not every reading was tried.
    contacts
        Its number of contacts.
    cost
        Its correction in declared noise bounds
        (:func:`~apo_sym.apo.localisation.correction_cost`; at most
        :data:`NEAR_STATE_FACTOR` times :data:`NOISE_GATE`).
    touches
        The bodies its contacts touch, sorted.
    """

    state: State | None
    contacts: int
    cost: float
    touches: tuple[str, ...] = ()

    def describe(self) -> str:
        """One line: what the other reading is and how far it is.

        >>> NearReading(State.A1, 2, 2.41, ("base",)).describe()
        'A1 with 2 contacts (touching base) fits with a correction of 2.41 noise bounds'
        """
        if self.state is None:
            return "too many nearby contacts to try every reading"
        plural = "" if self.contacts == 1 else "s"
        touching = f" (touching {', '.join(self.touches)})" if self.touches else ""
        return (
            f"{self.state.value} with {self.contacts} contact{plural}{touching} fits with a "
            f"correction of {self.cost:.2f} noise bounds"
        )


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
    near
        The other readings with at least as many contacts within
        :data:`NEAR_STATE_FACTOR` times the declared noise, nearest first; empty
        when the reading stands clear of every other.
    """

    observed: Pose
    localised: Pose
    pose: Pose
    part: Part
    features: tuple[DetectedContact, ...]
    contacts: tuple[Contact, ...]
    state: State
    cost: float = 0.0
    near: tuple[NearReading, ...] = ()

    @property
    def reading(self) -> tuple[str, frozenset[tuple[str, str, int, str, int]]]:
        """The state and the features touching: what two readings must share to agree."""
        return self.state.value, frozenset(d.key for d in self.features)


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


def _convex_at(points: Sequence[tuple[float, float]], i: int) -> bool:
    """Is vertex ``i`` of the counter-clockwise polygon ``points`` convex?"""
    (ax, ay), (bx, by) = points[i - 1], points[i]
    cx, cy = points[(i + 1) % len(points)]
    return (bx - ax) * (cy - by) - (by - ay) * (cx - bx) > 0


def _vertex_point(d: DetectedContact, body: list[tuple[float, float]], env: dict) -> tuple:
    if d.vertex_owner == "object":
        return body[d.vertex_index]
    x, y = env[d.vertex_part].world[d.vertex_index]
    return float(x), float(y)


def merge_coincident(
    features: Sequence[DetectedContact], placed: Part, environment: Sequence[Part]
) -> tuple[DetectedContact, ...]:
    """The contacts of ``placed`` with coincident contacts made one.

    Where a vertex of the part and an environment vertex coincide (within
    :data:`CONTACT_CONFIRM_TOLERANCE`), the contacts are those of the vertex that sits
    in the other side's corner: a convex part vertex on two or more environment edges
    (a vertex in a concave corner, state B) keeps its own contacts, and an environment
    vertex lying on the part's edges there is the same contact, dropped; a reflex part
    vertex around an environment vertex on two or more of its edges keeps the
    environment vertex's.  Otherwise rounding would put two copies of one contact a
    hair apart and raise the rank (B read as B1).

    >>> base = Part("base", [(0, 0), (10, 0), (10, 1), (0, 1)])
    >>> post = Part("post", [(4, 1), (5, 1), (5, 3), (4, 3)])
    >>> wedge = Part("wedge", [(0, 0), (-1, 1), (-2, 0.5)]).placed(Pose(4, 1, 0))
    >>> found = detect_contacts(wedge, [base, post], tolerance=1e-5)
    >>> len(found), len(merge_coincident(found, wedge, [base, post]))
    (3, 2)
    """
    body = [(float(x), float(y)) for x, y in placed.world]
    env = {e.name: e for e in environment}
    points = [_vertex_point(d, body, env) for d in features]
    drop: set[int] = set()
    for i, p in enumerate(body):
        here = [k for k, q in enumerate(points) if math.dist(p, q) <= CONTACT_CONFIRM_TOLERANCE]
        own = [k for k in here if features[k].vertex_owner == "object"]
        other = [k for k in here if features[k].vertex_owner != "object"]
        if not own or not other:
            continue
        if _convex_at(body, i):
            drop |= set(other) if len(own) >= 2 else set()
        elif len(other) >= 2:
            drop |= set(own)
    return tuple(d for k, d in enumerate(features) if k not in drop)


def _frame(
    part: Part, observed: Pose, localised: Pose, cost: float, environment: Sequence[Part]
) -> KeyFrame:
    exact_pose = rational_pose(localised)
    exact = part.placed(exact_pose)
    floating = part.placed(localised)
    found = detect_contacts(floating, environment, tolerance=CONTACT_CONFIRM_TOLERANCE)
    features = merge_coincident(found, floating, environment)
    by_name = {e.name: e for e in environment}
    contacts = tuple(_exact_contact(d, exact, by_name) for d in features)
    state = classify(contacts).state if contacts else State.S
    return KeyFrame(
        observed, exact_pose.as_float(), exact_pose, exact, features, contacts, state, cost
    )


@dataclass(frozen=True)
class _Observation:
    """One observed pose of a part with its candidate contacts and noise model."""

    part: Part
    vertices: list[tuple[float, float]]
    observed: Pose
    environment: Sequence[Part]
    where: str
    bounds: tuple[float, float]
    tolerance: float
    candidates: list[PointOnLine]

    def localise(self, idx: Sequence[int]) -> Pose:
        """The most likely pose making the candidates ``idx`` exact (PlanningError if none)."""
        chosen = [self.candidates[k] for k in idx]
        return localise(self.observed, chosen, self.vertices, noise=self.bounds)

    def attempt(
        self, idx: tuple[int, ...], check_depth: bool = True, gate: float = NOISE_GATE
    ) -> tuple[float, Pose | None] | None:
        """``(cost, localised pose)`` of the hypothesis ``idx`` if its correction spans at
        most ``gate`` noise bounds; the pose is None when, with ``check_depth``, the
        localised part overlaps something.  None if it does not fit."""
        try:
            loc = self.localise(idx)
        except PlanningError:
            return None
        cost = correction_cost(self.observed, loc, self.bounds)
        if cost > gate:
            return None
        depth = _deepest(self.part.placed(loc), self.environment)[0] if check_depth else 0.0
        return (cost, None if depth > RECOGNITION_DEPTH_TOLERANCE else loc)


def _largest_fitting(obs: _Observation) -> list[tuple[float, Pose]]:
    """The localisations of the largest hypotheses that fit (none if none fits)."""
    # adding contacts never shrinks the correction: a candidate whose own correction
    # is too large is in no hypothesis
    alive = [k for k in range(len(obs.candidates)) if obs.attempt((k,), check_depth=False)]
    tried, passing = 0, []
    for size in range(len(alive), -1, -1):
        for idx in itertools.combinations(alive, size):
            tried += 1
            if tried > MAX_CONTACT_HYPOTHESES:
                raise PlanningError(
                    f"{obs.where}: {len(alive)} candidate contacts of {obs.part.name} give more "
                    f"than {MAX_CONTACT_HYPOTHESES} hypotheses; the observation is too rough for "
                    "this geometry (lower observation_noise if the sensor allows)"
                )
            found = obs.attempt(idx)
            if found is not None and found[1] is not None:
                passing.append((found[0], found[1]))
        if passing:
            break
    return passing


def _no_fit(obs: _Observation) -> PlanningError:
    """Why no hypothesis fits: contradicting contacts, an overlap, or neither."""
    try:
        obs.localise(range(len(obs.candidates)))
        contradiction = False
    except PlanningError:
        contradiction = True
    p, a = obs.bounds
    model = f"position {length_text(p, 'g')}, angle {math.degrees(a):g} deg"
    name = obs.part.name
    if contradiction:
        return PlanningError(
            f"{obs.where}: the {len(obs.candidates)} contacts of {name} detected within "
            f"{length_text(obs.tolerance)} contradict each other, and no subset of them places it "
            f"without overlap within the observation noise ({model})"
        )
    depth, other = _deepest(obs.part.placed(obs.observed), obs.environment)
    if other is not None:
        return PlanningError(
            f"{obs.where}: {name} overlaps {other} ({length_text(depth)} deep at the observed "
            f"pose); no contact hypothesis within the observation noise ({model}) removes it"
        )
    return PlanningError(
        f"{obs.where}: no contact hypothesis for {name} fits the observation within the "
        f"observation noise ({model})"
    )


def _one_reading(frames: Sequence[KeyFrame], obs: _Observation) -> None:
    """Refuse winning hypotheses that disagree on the state or the contacts."""
    readings = {f.reading for f in frames}
    if len(readings) > 1:
        states = sorted({state for state, _ in readings})
        how = (
            f"in state {' or '.join(states)}"
            if len(states) > 1
            else f"in state {states[0]} with {len(readings)} different sets of contacts"
        )
        raise PlanningError(
            f"{obs.where}: the observation of {obs.part.name} is ambiguous: within the "
            f"observation noise it can be {how} (equally many contacts fit); observe it more "
            "precisely"
        )


def _touched(features: Sequence[DetectedContact]) -> tuple[str, ...]:
    """The environment bodies a part's contacts touch, sorted."""
    return tuple(
        sorted({d.edge_part if d.vertex_owner == "object" else d.vertex_part for d in features})
    )


def _wider(obs: _Observation) -> _Observation:
    """The observation with the noise bounds and the candidate search widened by
    :data:`NEAR_STATE_FACTOR` (the gate stays in declared noise bounds)."""
    tolerance = NEAR_STATE_FACTOR * obs.tolerance
    candidates = contact_candidates(obs.part, obs.observed, obs.environment, tolerance)
    return dataclasses.replace(obs, tolerance=tolerance, candidates=candidates)


def _near_hypotheses(obs: _Observation) -> tuple[list[tuple[float, Pose]], bool]:
    """The localisations of every hypothesis fitting within :data:`NEAR_STATE_FACTOR`
    times the gate (overlap not yet checked), and whether all were tried (False past
    :data:`MAX_CONTACT_HYPOTHESES`).  Smallest first: a set whose correction is too
    large (or contradictory) has no superset that fits, so supersets of it are skipped."""
    gate = NEAR_STATE_FACTOR * NOISE_GATE
    alive: list[tuple[int, ...]] = [()]
    found, tried = [], 0
    for size in range(1, len(obs.candidates) + 1):
        fitting = set(alive)
        grown: list[tuple[int, ...]] = []
        for idx in itertools.combinations(range(len(obs.candidates)), size):
            if any(idx[:k] + idx[k + 1 :] not in fitting for k in range(size)):
                continue
            tried += 1
            if tried > MAX_CONTACT_HYPOTHESES:
                return found, False
            got = obs.attempt(idx, check_depth=False, gate=gate)  # depth: for the few kept
            if got is None:
                continue
            grown.append(idx)
            found.append((got[0], got[1]))
        if not grown:
            break
        alive = grown
    return found, True


def _near_readings(best: KeyFrame, obs: _Observation) -> tuple[NearReading, ...]:
    """The other readings with at least as many contacts as ``best`` that an observation
    off by up to :data:`NEAR_STATE_FACTOR` times the declared noise would give, one per
    reading (its smallest correction), nearest first."""
    wide = _wider(obs)
    found, complete = _near_hypotheses(wide)
    near: dict[tuple, NearReading] = {}
    cheapest: dict[frozenset, float] = {}  # contact sets seen, at their least cost
    for cost, loc in sorted(found, key=lambda f: f[0]):
        floating = obs.part.placed(loc)
        found_here = detect_contacts(floating, obs.environment, tolerance=CONTACT_CONFIRM_TOLERANCE)
        features = merge_coincident(found_here, floating, obs.environment)
        keys = frozenset(d.key for d in features)
        if len(features) < len(best.features) or keys == best.reading[1] or keys in cheapest:
            continue
        if _deepest(floating, obs.environment)[0] > RECOGNITION_DEPTH_TOLERANCE:
            continue
        cheapest[keys] = cost
        frame = _frame(obs.part, obs.observed, loc, cost, obs.environment)
        if frame.reading == best.reading or len(frame.contacts) < len(best.contacts):
            continue
        if frame.reading not in near or cost < near[frame.reading].cost:
            near[frame.reading] = NearReading(
                frame.state, len(frame.contacts), cost, _touched(frame.features)
            )
    out = sorted(near.values(), key=lambda r: r.cost)
    if not complete:
        out.append(NearReading(None, 0, NEAR_STATE_FACTOR * NOISE_GATE))
    return tuple(out)


def recognise(
    part: Part,
    observed: Pose,
    environment: Sequence[Part],
    *,
    where: str = "pose",
    noise: ObservationNoise | None = None,
    near: bool = True,
) -> KeyFrame:
    """Recognise one key frame: contact hypotheses, fine localisation, exact contact state.

    The observation noise (bounds on the position and angle error, default
    ``DEFAULT_OBSERVATION_NOISE``) is the model.  Every vertex-edge pair
    closer than :func:`candidate_distance` is a candidate contact; a *hypothesis*
    is a set of candidates taken as real contacts.  It is localised (the most
    likely pose satisfying it) and kept if its correction spans at most
    :data:`NOISE_GATE` noise bounds (:func:`~apo_sym.apo.localisation.correction_cost`)
    and the localised part overlaps nothing (deeper than
    :data:`RECOGNITION_DEPTH_TOLERANCE`).  The largest kept hypotheses win (the tie
    principle: a demonstrated part is in the contacts the observation allows, so more
    contacts win); if they disagree on the contact state, the evidence is ambiguous
    and the key frame is refused.  Every other reading with at least as many contacts
    that fits within :data:`NEAR_STATE_FACTOR` times the declared noise is listed in
    the key frame's ``near`` (real error beyond the declared noise could have given
    it; ``apo-sym plan --strict`` refuses such a frame).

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
    near
        Whether to look for the near readings (False leaves ``near`` empty: for a pose
        only needed localised).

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
    tolerance = candidate_distance(part, noise)
    candidates = contact_candidates(part, observed, environment, tolerance)
    verts = [(float(x), float(y)) for x, y in part.vertices]
    obs = _Observation(
        part, verts, observed, environment, where, noise_bounds(noise), tolerance, candidates
    )
    passing = _largest_fitting(obs)
    if not passing:
        raise _no_fit(obs)
    frames = [_frame(part, observed, loc, cost, environment) for cost, loc in passing]
    _one_reading(frames, obs)
    best = min(frames, key=lambda f: f.cost)
    return dataclasses.replace(best, near=_near_readings(best, obs)) if near else best
