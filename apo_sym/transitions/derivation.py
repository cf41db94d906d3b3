"""The motion model of the transition graph: its outcomes on witness scenes, and validation.

Every motion the model allows from a witness scene's state (rules M1–M3 of
:data:`MOTION_MODEL`: detaching translations, run-off slides, rotations) is
carried out exactly on the scene (:func:`~apo_sym.geometry.simulate.execute`) and
the contacts after it are classified: :func:`outcomes`.  Which outcomes become
edges (rules M4 and M5) is decided when the graph is built
(:func:`~apo_sym.transitions.graph.transition_graph`); :func:`validate_graph` executes
every edge's witnesses again, forwards and back.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import networkx as nx

from apo_sym.core.classification import Classification, classify
from apo_sym.core.contact import Contact
from apo_sym.core.states import State
from apo_sym.errors import VerificationError
from apo_sym.geometry.scene import DetectedContact, Scene
from apo_sym.geometry.simulate import (
    PENETRATION_AREA_TOLERANCE,
    Rotation,
    Translation,
    execute,
    move,
)
from apo_sym.linalg import dot
from apo_sym.transitions.witnesses import WitnessScene

__all__ = [
    "DETACH_STEP",
    "MAX_SLIDE_EVENTS",
    "MOTION_MODEL",
    "ROTATION_HALF_TAN",
    "RUN_OFF_OVERSHOOT",
    "Outcome",
    "Validation",
    "outcomes",
    "validate_graph",
]

#: The motion model the graph is derived from (disassembly direction; the object
#: moves, the environment is fixed).
MOTION_MODEL = """\
M1  *Translations.*  A translation ``d`` in ``A* ∩ T`` keeps the contacts it slides
    along (``n · d = 0``) and detaches the rest; the target is the state of the
    kept contacts.  One direction is taken from every face of ``A* ∩ T`` (its
    generators and their sums).
M2  *Run-off.*  If every feasible translation is a slide (``A* ∩ T`` a line), the
    slide goes on until the state changes, which for polygons happens when a
    sliding contact's vertex runs off the end of its edge.  The slide is carried
    out on the witness to just past that event and the contacts are detected
    exactly.  (A hand-over, where the end of an edge-on-edge contact passes from
    an object vertex to an environment vertex, keeps the state and the slide
    continues.)
M3  *Rotations.*  A rotation ``x ∈ A*`` (``ω ≠ 0``) about the centre
    ``(−vy/ω, vx/ω)`` keeps at most the contact at its centre: a vertex off the
    centre cannot stay on a straight edge.  Centres are taken at every contact
    point the cone allows and at the generators of ``A*`` and their sums.  A
    contact that the rotation keeps closed to first order but that is not at the
    centre leaves its edge on the side of the centre; the rotation is
    discarded when that side is inside the other body (exact second-order test,
    using which body owns the vertex), and when more than one contact sits at
    the centre (the paper's rule allows one).
M4  *Gradual decrease.*  Of the outcomes of one state by one kind of motion (T or
    R), the edges keep those whose target has the largest minimum number of
    contacts (:attr:`~apo_sym.core.states.StateInfo.min_contacts`, the order of
    Figure 21); outcomes that jump further down are recorded as ``skipped`` and
    shown on the comparison page.
    F is excluded (it allows no motion).
M5  *Blocking.*  A motion whose sweep runs into the environment in the simulator
    (:func:`~apo_sym.geometry.simulate.execute`) is no transition; it is recorded as ``blocked``.
"""

#: Length (max-norm, scene units) of a detaching translation.
DETACH_STEP = Fraction(1, 8)
#: Tangent of half the angle of a rotation edge's finite motion (about 5.7°).
ROTATION_HALF_TAN = Fraction(1, 20)
#: Largest distance (max-norm) a run-off slide goes past the run-off event.
RUN_OFF_OVERSHOOT = Fraction(1, 8)
#: Run-off slides give up after this many events without a change of state.
MAX_SLIDE_EVENTS = 8

Vec3 = tuple[Fraction, Fraction, Fraction]


@dataclass(frozen=True)
class Outcome:
    """One motion of the model applied to one witness scene (disassembly direction).

    Attributes
    ----------
    witness
        The witness scene (``witness.state`` is the source state).
    source, target
        States before and after the motion.
    motion
        ``"T"`` or ``"R"``.
    kind
        ``"detach"`` (M1), ``"run-off"`` (M2) or ``"rotate"`` (M3).
    twist
        The exact twist direction ``(vx, vy, ω)`` of the motion.
    finite
        The finite motion executed (a :class:`~apo_sym.Translation` or
        :class:`~apo_sym.Rotation`).
    before, after
        The exact contacts before and after the motion.
    penetration
        Overlap area of the motion's sweep with the environment (see
        :func:`~apo_sym.execute`); above the tolerance the motion is *blocked*.
    """

    witness: WitnessScene
    source: State
    target: State
    motion: str
    kind: str
    twist: Vec3
    finite: Translation | Rotation
    before: tuple[Contact, ...]
    after: tuple[Contact, ...]
    penetration: float

    @property
    def blocked(self) -> bool:
        """True when the finite motion runs into the environment on the way."""
        return self.penetration > PENETRATION_AREA_TOLERANCE


def _combinations(rays: Sequence[Vec3], lines: Sequence[Vec3]) -> list[Vec3]:
    """Generators of a cone and their sums: a point in every face's relative interior
    for the small cones met here (at most a few generators)."""
    out: list[Vec3] = []
    for ray_mask in itertools.product((0, 1), repeat=len(rays)):
        for line_signs in itertools.product((0, 1, -1), repeat=len(lines)):
            v = [Fraction(0)] * 3
            for k, g in zip(ray_mask, rays, strict=True):
                v = [a + k * b for a, b in zip(v, g, strict=True)]
            for k, g in zip(line_signs, lines, strict=True):
                v = [a + k * b for a, b in zip(v, g, strict=True)]
            if any(v) and tuple(v) not in out:
                out.append(tuple(v))
    return out


def _max_norm_unit(v: Sequence[Fraction]) -> tuple[Fraction, Fraction]:
    m = max(abs(v[0]), abs(v[1]))
    return (v[0] / m, v[1] / m)


def _execute(
    w: WitnessScene,
    cls: Classification,
    contacts: tuple[Contact, ...],
    motion: str,
    kind: str,
    twist: Vec3,
    finite: Translation | Rotation,
) -> Outcome:
    """Carry out *finite* on the witness scene (sweep checked) and classify what it leaves."""
    result = execute(w.scene, finite)
    target = classify(result.contacts).state
    return Outcome(
        w, cls.state, target, motion, kind, twist, finite, contacts, result.contacts,
        result.sweep_penetration,
    )  # fmt: skip


# --- M1, M2: translations --------------------------------------------------------------


def _leave_time(d: DetectedContact, scene: Scene, direction: Sequence[Fraction]) -> Fraction | None:
    """Distance along *direction* at which the contact's vertex leaves its edge (None: never)."""
    parts = {p.name: p for p in (scene.obj, *scene.environment)}
    edge_body = parts[d.edge_part].world
    a, b = edge_body[d.edge_index], edge_body[(d.edge_index + 1) % len(edge_body)]
    sign = 1 if d.vertex_owner == "object" else -1  # environment vertices move by −d
    u = (b[0] - a[0], b[1] - a[1])
    t0 = dot((d.contact.point[0] - a[0], d.contact.point[1] - a[1]), u) / dot(u, u)
    rate = sign * dot(direction, u) / dot(u, u)
    if rate == 0:  # the edge is not along the slide: the vertex does not move along it
        return None
    return (1 - t0) / rate if rate > 0 else -t0 / rate


def _run_off(
    scene: Scene, state: State, direction: tuple[Fraction, Fraction]
) -> Translation | None:
    """Slide along *direction* until the state changes: the exact finite slide, or None."""
    position, total = scene, Fraction(0)
    for _ in range(MAX_SLIDE_EVENTS):
        times = sorted(
            {
                t
                for d in position.detected()
                if (t := _leave_time(d, position, direction)) is not None
            }
        )
        if not times:
            return None
        first = times[0]
        past = min(RUN_OFF_OVERSHOOT, (times[1] - first) / 2) if len(times) > 1 else None
        step = first + (past if past is not None else RUN_OFF_OVERSHOOT)
        position = move(position, Translation((step * direction[0], step * direction[1])))
        total += step
        if classify(position.contacts()).state is not state:
            return Translation((total * direction[0], total * direction[1]))
    return None


def _translation_outcomes(
    w: WitnessScene, contacts: tuple[Contact, ...], cls: Classification
) -> list[Outcome]:
    rows = [c.row for c in contacts]
    out, done = [], set()  # kept sets already reached by an unblocked motion
    for v in _combinations(cls.translations.rays, cls.translations.lines):
        direction = _max_norm_unit(v)
        values = [dot(r, v) for r in rows]
        kept = [c for c, x in zip(contacts, values, strict=True) if x == 0]
        key = tuple(x == 0 for x in values) if len(kept) < len(contacts) else direction
        if key in done:
            continue
        if len(kept) < len(contacts):
            finite = Translation((DETACH_STEP * direction[0], DETACH_STEP * direction[1]))
            kind = "detach"
        elif cls.translations.is_linear:
            finite = _run_off(w.scene, cls.state, direction)
            if finite is None:
                continue
            kind = "run-off"
        else:
            continue  # a slide inside a state that also has detaching translations
        o = _execute(w, cls, contacts, "T", kind, (v[0], v[1], Fraction(0)), finite)
        if not o.blocked:
            done.add(key)
        if o.target is not o.source:
            out.append(o)
    return out


# --- M3: rotations ---------------------------------------------------------------------


def _second_order_ok(d: DetectedContact, centre: tuple[Fraction, Fraction]) -> bool:
    """A first-order-tight contact off the centre: does the vertex leave its edge freely?"""
    (px, py), n = d.contact.point, d.contact.normal
    lam = dot((centre[0] - px, centre[1] - py), n) / dot(n, n)  # centre = p + λ n
    return lam > 0 if d.vertex_owner == "object" else lam < 0


def _rotation_twists(contacts: tuple[Contact, ...], cls: Classification) -> list[Vec3]:
    twists = []
    for c in contacts:  # rotations about each contact point
        px, py = c.point
        for sense in (1, -1):
            x = (sense * py, -sense * px, Fraction(sense))
            if cls.astar.contains(x) and x not in twists:
                twists.append(x)
    twists += [x for x in _combinations(cls.astar.rays, cls.astar.lines) if x[2] != 0]
    return twists


def _rotation_outcomes(
    w: WitnessScene,
    detected: Sequence[DetectedContact],
    contacts: tuple[Contact, ...],
    cls: Classification,
) -> list[Outcome]:
    rows = [c.row for c in contacts]
    out, seen = [], set()
    for x in _rotation_twists(contacts, cls):
        centre = (-x[1] / x[2], x[0] / x[2])
        tight = [i for i, r in enumerate(rows) if dot(r, x) == 0]
        at_centre = [i for i in tight if contacts[i].point == centre]
        if len(at_centre) > 1:
            continue  # M3: a rotation keeps at most one contact
        if not all(_second_order_ok(detected[i], centre) for i in tight if i not in at_centre):
            continue
        sense = 1 if x[2] > 0 else -1
        key = (tuple(at_centre), sense)  # the model's outcome: what is kept, which way
        if key in seen:
            continue
        o = _execute(
            w, cls, contacts, "R", "rotate", x, Rotation(centre, sense * ROTATION_HALF_TAN)
        )
        if not o.blocked:
            seen.add(key)
        if o.target is not o.source:
            out.append(o)
    return out


def outcomes(witness: WitnessScene) -> list[Outcome]:
    """Every outcome of the motion model (M1–M3) on one witness scene.

    Examples
    --------
    >>> from apo_sym.transitions.witnesses import WITNESS_SCENES
    >>> sorted({(o.motion, o.kind, o.target.value) for o in outcomes(WITNESS_SCENES[State.B][0])})
    [('R', 'rotate', 'A'), ('R', 'rotate', 'S'), ('T', 'detach', 'A'), ('T', 'detach', 'S')]
    """
    detected = witness.scene.detected()
    contacts = tuple(d.contact for d in detected)
    cls = classify(contacts)
    if cls.state is not witness.state:
        raise VerificationError(
            f"witness scene {witness.name!r} realises {cls.name}, not {witness.state.value}"
        )
    if cls.state is State.F:
        return []
    return _translation_outcomes(witness, contacts, cls) + _rotation_outcomes(
        witness, detected, contacts, cls
    )


# --- validation by execution -----------------------------------------------------------


@dataclass(frozen=True)
class Validation:
    """The execution of one witness of one edge."""

    edge: tuple[State, State, str]
    witness: str
    penetration: float
    state_after: State
    contacts_after: int
    returns_to: State

    @property
    def ok(self) -> bool:
        """Sweep clear, target reached, rotations keep at most one contact, reversible."""
        u, v, motion = self.edge
        return (
            self.penetration <= PENETRATION_AREA_TOLERANCE
            and self.state_after is u
            and (motion == "T" or self.contacts_after <= 1)
            and self.returns_to is v
        )


def _inverse(motion: Translation | Rotation) -> Translation | Rotation:
    if isinstance(motion, Translation):
        return Translation((-motion.vector[0], -motion.vector[1]))
    return Rotation(motion.centre, -motion.half_tan)


def validate_graph(graph: nx.MultiDiGraph, *, strict: bool = True) -> list[Validation]:
    """Execute every witness of every edge in the simulator.

    The disassembly motion runs on the witness scene with its whole sweep checked
    for penetration; the contacts after it must classify to the edge's assembly
    source, a rotation must leave at most one contact, and the assembly motion
    (the inverse) from there must give back the witness's state.

    Raises
    ------
    VerificationError
        With ``strict`` (default), when any execution fails.
    """
    records = []
    for u, v, key, data in graph.edges(keys=True, data=True):
        for o in data["witnesses"]:
            result = execute(o.witness.scene, o.finite)
            back = move(result.scene, _inverse(o.finite)).contacts()
            records.append(
                Validation(
                    (u, v, key),
                    o.witness.name,
                    result.sweep_penetration,
                    classify(result.contacts).state,
                    len(result.contacts),
                    classify(back).state,
                )
            )
    bad = [r for r in records if not r.ok]
    if strict and bad:
        raise VerificationError(f"{len(bad)} edge executions failed, first: {bad[0]}")
    return records
