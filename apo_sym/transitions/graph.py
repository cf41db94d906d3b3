"""The transition graph of the contact states, derived from a stated motion model.

The graph is derived, not drawn: every polygon witness scene of every state
(:mod:`apo_sym.transitions.witnesses`, minimal and sampled) is taken apart by the
motions of the model below, and each motion's outcome is classified exactly.
Edges are stored in the **assembly** direction (the reverse of the motion that
was executed); the paper names them so ("S-to-A, translate to touch").

The motion model is stated in :data:`MOTION_MODEL` (rules M1–M5).

Every edge carries the witnesses that produced it: the scene, the exact
disassembly motion and the contacts before and after.  :func:`validate_graph`
executes them all in the simulator (sweep penetration checked, contacts
re-detected and re-classified).
"""

from __future__ import annotations

import functools
import itertools
import json
import pathlib
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import networkx as nx
import numpy as np

from apo_sym._io import atomic_path, atomic_write, read_json_list
from apo_sym.core.classification import classify
from apo_sym.core.contact import Contact
from apo_sym.core.states import State
from apo_sym.errors import InvalidInputError, NoPathError, VerificationError
from apo_sym.geometry.scene import DetectedContact, Scene
from apo_sym.geometry.simulate import (
    PENETRATION_AREA_TOLERANCE,
    Rotation,
    Translation,
    execute,
    move,
)
from apo_sym.linalg import dot
from apo_sym.transitions.witnesses import WITNESS_SCENES, WitnessScene, sampled_witness_scenes

__all__ = [
    "DETACH_STEP",
    "MAX_SLIDE_EVENTS",
    "MOTION_MODEL",
    "ROTATION_HALF_TAN",
    "RUN_OFF_OVERSHOOT",
    "EdgeStep",
    "Outcome",
    "Validation",
    "assembly_path",
    "disassembly_path",
    "load_transitions",
    "macro_order",
    "merged_nodes",
    "outcomes",
    "to_dot",
    "transition_graph",
    "validate_graph",
    "write_graphml",
    "write_transitions_json",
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


def _run_off(scene: Scene, state: State, direction: tuple[Fraction, Fraction]):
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


def _translation_outcomes(w: WitnessScene, contacts, cls) -> list[Outcome]:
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
        result = execute(w.scene, finite)
        target = classify(result.contacts).state
        if not result.penetrates:
            done.add(key)
        if target is not cls.state:
            twist = (v[0], v[1], Fraction(0))
            out.append(
                Outcome(
                    w, cls.state, target, "T", kind, twist, finite, contacts,
                    result.contacts, result.sweep_penetration,
                )
            )  # fmt: skip
    return out


# --- M3: rotations ---------------------------------------------------------------------


def _second_order_ok(d: DetectedContact, centre: tuple[Fraction, Fraction]) -> bool:
    """A first-order-tight contact off the centre: does the vertex leave its edge freely?"""
    (px, py), n = d.contact.point, d.contact.normal
    lam = dot((centre[0] - px, centre[1] - py), n) / dot(n, n)  # centre = p + λ n
    return lam > 0 if d.vertex_owner == "object" else lam < 0


def _rotation_twists(contacts, cls) -> list[Vec3]:
    twists = []
    for c in contacts:  # rotations about each contact point
        px, py = c.point
        for sense in (1, -1):
            x = (sense * py, -sense * px, Fraction(sense))
            if cls.astar.contains(x) and x not in twists:
                twists.append(x)
    twists += [x for x in _combinations(cls.astar.rays, cls.astar.lines) if x[2] != 0]
    return twists


def _rotation_outcomes(w: WitnessScene, detected, contacts, cls) -> list[Outcome]:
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
        finite = Rotation(centre, sense * ROTATION_HALF_TAN)
        result = execute(w.scene, finite)
        target = classify(result.contacts).state
        if not result.penetrates:
            seen.add(key)
        if target is not cls.state:
            out.append(
                Outcome(
                    w, cls.state, target, "R", "rotate", x, finite, contacts,
                    result.contacts, result.sweep_penetration,
                )
            )  # fmt: skip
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


# --- the graph -------------------------------------------------------------------------

_ORDER = {s: i for i, s in enumerate(State)}


def _witness_pool(samples: int, seed: int) -> list[WitnessScene]:
    rng = np.random.default_rng(seed)
    pool = []
    for state, scenes in WITNESS_SCENES.items():
        pool += scenes
        if samples:
            pool += sampled_witness_scenes(state, rng, samples)
    return pool


def _gradual(found: list[Outcome]) -> tuple[list[Outcome], list[Outcome]]:
    """M4: per (source, motion), keep the outcomes whose target level is highest."""
    kept, skipped = [], []
    groups: dict[tuple[State, str], list[Outcome]] = {}
    for o in found:
        groups.setdefault((o.source, o.motion), []).append(o)
    for group in groups.values():
        best = max(o.target.info.min_contacts for o in group)
        for o in group:
            (kept if o.target.info.min_contacts == best else skipped).append(o)
    return kept, skipped


def _label_order(edge: tuple[State, State]) -> tuple[int, int, int, int]:
    u, v = edge  # assembly direction: u → v
    return (v.info.min_contacts, _ORDER[v], u.info.min_contacts, _ORDER[u])


def transition_graph(samples: int = 1, seed: int = 0) -> nx.MultiDiGraph:
    """Derive the transition graph (assembly direction) from the witness scenes.

    Parameters
    ----------
    samples
        Randomly placed copies of each catalogue scene added to the witnesses
        (``0``: the minimal catalogue only).
    seed
        Seed of the ``numpy.random.Generator`` that places them.

    Returns
    -------
    networkx.MultiDiGraph
        Nodes are :class:`~apo_sym.State` members (F excluded) with attribute
        ``min_contacts``.  Edges ``u → v`` (assembly direction) are keyed by
        their motion ``"T"`` or ``"R"`` and carry ``motion``, ``macro`` (label
        ``T1…``/``R1…``), ``kinds`` and ``witnesses`` (the :class:`Outcome` list,
        disassembly direction ``v → u``).  The graph attribute ``skipped`` lists
        the outcomes dropped by the gradual rule M4, ``blocked`` the motions that
        ran into the environment in the simulator.  Cached: do not mutate.

    Examples
    --------
    >>> g = transition_graph(samples=0)
    >>> g.edges[State.S, State.A, "T"]["macro"], g.edges[State.S, State.A, "R"]["macro"]
    ('T1', 'R1')
    """
    if not isinstance(samples, int) or isinstance(samples, bool) or samples < 0:
        raise InvalidInputError(f"samples must be a non-negative int, got {samples!r}")
    if not isinstance(seed, int) or isinstance(seed, bool):
        raise InvalidInputError(f"seed must be an int, got {seed!r}")
    return _derived_graph(samples, seed)


@functools.lru_cache(maxsize=8)
def _derived_graph(samples: int, seed: int) -> nx.MultiDiGraph:
    found = [o for w in _witness_pool(samples, seed) for o in outcomes(w)]
    blocked = tuple(o for o in found if o.blocked)
    kept, skipped = _gradual([o for o in found if not o.blocked])
    g = nx.MultiDiGraph(skipped=tuple(skipped), blocked=blocked, samples=samples, seed=seed)
    for state in State:
        if state is not State.F:
            g.add_node(state, min_contacts=state.info.min_contacts)
    for o in kept:
        u, v = o.target, o.source
        if not g.has_edge(u, v, o.motion):
            g.add_edge(u, v, key=o.motion, motion=o.motion, witnesses=[], kinds=set())
        g.edges[u, v, o.motion]["witnesses"].append(o)
        g.edges[u, v, o.motion]["kinds"].add(o.kind)
    for motion in ("T", "R"):
        edges = sorted(((u, v) for u, v, k in g.edges(keys=True) if k == motion), key=_label_order)
        for i, (u, v) in enumerate(edges, start=1):
            data = g.edges[u, v, motion]
            data["macro"] = f"{motion}{i}"
            data["kinds"] = tuple(sorted(data["kinds"]))
            data["witnesses"] = tuple(data["witnesses"])
    return g


def merged_nodes(graph: nx.MultiDiGraph) -> list[tuple[State, ...]]:
    """Groups of states (two or more) with the same outgoing and incoming edges.

    States are compared by their edges with the group members themselves
    identified, which is how Figure 22 can draw them as one node.
    """

    def signature(s: State, groups: dict[State, int]):
        outs = frozenset((groups[v], k) for _, v, k in graph.out_edges(s, keys=True))
        ins = frozenset((groups[u], k) for u, _, k in graph.in_edges(s, keys=True))
        return outs, ins

    groups = {s: 0 for s in graph.nodes}
    while True:  # refine a partition until stable (bisimulation-style)
        sigs = {s: (groups[s], signature(s, groups)) for s in graph.nodes}
        ids = {
            sig: i
            for i, sig in enumerate(
                dict.fromkeys(sigs[s] for s in sorted(graph.nodes, key=_ORDER.get))
            )
        }
        new = {s: ids[sigs[s]] for s in graph.nodes}
        if len(set(new.values())) == len(set(groups.values())):
            groups = new
            break
        groups = new
    classes: dict[int, list[State]] = {}
    for s in sorted(graph.nodes, key=_ORDER.get):
        classes.setdefault(groups[s], []).append(s)
    return [tuple(c) for c in classes.values() if len(c) > 1]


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


# --- paths for the planner -------------------------------------------------------------

#: Path weight of an edge by motion: translations are preferred to rotations.
_WEIGHT = {"T": 1.0, "R": 1.001}


@dataclass(frozen=True)
class EdgeStep:
    """One edge of a path: ``source → target`` by ``motion`` with macro ``macro``."""

    source: State
    target: State
    motion: str
    macro: str


def _state(x: State | str, what: str) -> State:
    try:
        return x if isinstance(x, State) else State(x)
    except ValueError as exc:
        raise InvalidInputError(f"{what} must be a state name, got {x!r}") from exc


def assembly_path(
    graph: nx.MultiDiGraph, source: State | str, target: State | str
) -> list[EdgeStep]:
    """The shortest chain of assembly edges from *source* to *target*.

    Shortest in number of edges; among equally short chains and between parallel
    edges, translations are preferred to rotations (docs/reconstructed.rst).

    Raises
    ------
    InvalidInputError
        For an argument that is not a state name.
    NoPathError
        When no path exists (also when a state has no edge in the graph).

    Examples
    --------
    >>> [s.macro for s in assembly_path(transition_graph(samples=0), "S", "A")]
    ['T1']
    """
    s, t = _state(source, "source"), _state(target, "target")
    for x in (s, t):
        if x not in graph:
            raise NoPathError(
                f"no assembly path from {s.value} to {t.value}: state {x.value} is not in the "
                "transition graph"
            )
    simple = nx.DiGraph()
    for u, v, k in graph.edges(keys=True):
        if not simple.has_edge(u, v) or _WEIGHT[k] < simple.edges[u, v]["weight"]:
            simple.add_edge(u, v, weight=_WEIGHT[k], key=k)
    try:
        nodes = nx.shortest_path(simple, s, t, weight="weight")
    except (nx.NetworkXNoPath, nx.NodeNotFound) as exc:
        raise NoPathError(f"no assembly path from {s.value} to {t.value}") from exc
    steps = []
    for u, v in itertools.pairwise(nodes):
        k = simple.edges[u, v]["key"]
        steps.append(EdgeStep(u, v, k, graph.edges[u, v, k]["macro"]))
    return steps


def disassembly_path(
    graph: nx.MultiDiGraph, source: State | str, target: State | str
) -> list[EdgeStep]:
    """The assembly path from *target* to *source*, reversed: the motions taking it apart.

    Each step names the assembly edge's macro; execute it backwards.

    >>> steps = disassembly_path(transition_graph(samples=0), "A1", "S")
    >>> [(s.source.value, s.target.value, s.macro) for s in steps]
    [('A1', 'S', 'T4')]
    """
    steps = assembly_path(graph, target, source)
    return [EdgeStep(s.target, s.source, s.motion, s.macro) for s in reversed(steps)]


# --- export ----------------------------------------------------------------------------


def _sorted_edges(graph: nx.MultiDiGraph):
    def key(e):
        return macro_order(graph.edges[e]["macro"])

    return sorted(graph.edges(keys=True), key=key)


def macro_order(label: str) -> tuple[bool, int]:
    """Sort key of a macro label: translations ``T1, T2, …`` first, then ``R1, R2, …``.

    >>> sorted(["R2", "T10", "R1", "T2"], key=macro_order)
    ['T2', 'T10', 'R1', 'R2']
    """
    if len(label) < 2 or label[0] not in "TR" or not label[1:].isdigit():
        raise InvalidInputError(f"a macro label is T or R and a number, got {label!r}")
    return (label[0] == "R", int(label[1:]))


def write_transitions_json(
    out_dir: str | pathlib.Path, graph: nx.MultiDiGraph | None = None
) -> pathlib.Path:
    """Write ``out_dir/transitions.json``: the edges of the derived graph.

    Each edge: ``source``, ``target`` (assembly direction), ``motion`` (``"T"``/``"R"``),
    ``macro``, ``witness`` (the contacts realising ``target`` from which the witness
    disassembly motion starts, as ``[px, py, nx, ny]`` rational strings),
    ``witness_after`` (the contacts after it, realising ``source``) and
    ``witness_scene`` (the scene's name).  T edges come first, then R, in label order.

    The graph is validated by execution first (:func:`validate_graph`); nothing is
    written if any witness fails.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    VerificationError
        When a witness execution fails.
    """
    graph = transition_graph() if graph is None else graph
    validate_graph(graph)
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    records = []
    for u, v, k in _sorted_edges(graph):
        data = graph.edges[u, v, k]
        w = data["witnesses"][0]
        records.append(
            {
                "source": u.value,
                "target": v.value,
                "motion": k,
                "macro": data["macro"],
                "witness": [c.as_strings() for c in w.before],
                "witness_after": [c.as_strings() for c in w.after],
                "witness_scene": w.witness.name,
            }
        )
    path = out / "transitions.json"
    atomic_write(path, json.dumps(records, indent=1) + "\n")
    return path


def _plain(graph: nx.MultiDiGraph) -> nx.MultiDiGraph:
    g = nx.MultiDiGraph()
    for s, data in graph.nodes(data=True):
        g.add_node(s.value, min_contacts=data["min_contacts"])
    for u, v, k, data in graph.edges(keys=True, data=True):
        g.add_edge(
            u.value,
            v.value,
            key=k,
            motion=k,
            macro=data["macro"],
            kinds=",".join(data["kinds"]),
            witnesses=len(data["witnesses"]),
        )
    return g


def write_graphml(graph: nx.MultiDiGraph, path: str | pathlib.Path) -> pathlib.Path:
    """Write the graph as GraphML (state names, motion, macro, kinds, witness count)."""
    path = pathlib.Path(path)
    with atomic_path(path) as tmp:
        nx.write_graphml(_plain(graph), tmp)
    return path


def to_dot(graph: nx.MultiDiGraph) -> str:
    """The graph in Graphviz DOT: translations solid, rotations dashed, labelled by macro.

    >>> print(to_dot(transition_graph(samples=0)).splitlines()[0])
    digraph transitions {
    """
    lines = ["digraph transitions {", "  rankdir=LR;"]
    for s in sorted(graph.nodes, key=_ORDER.get):
        lines.append(f'  "{s.value}" [label="{s.value} ({s.info.min_contacts})"];')
    for u, v, k in _sorted_edges(graph):
        style = "solid" if k == "T" else "dashed"
        label = graph.edges[u, v, k]["macro"]
        lines.append(f'  "{u.value}" -> "{v.value}" [label="{label}", style={style}];')
    lines.append("}")
    return "\n".join(lines) + "\n"


def load_transitions(path: pathlib.Path | str) -> nx.MultiDiGraph:
    """Read ``transitions.json`` (``apo-sym prove``) into a graph on :class:`State` nodes.

    Each entry has ``source``, ``target`` (state names, assembly direction), ``motion``
    (``"T"`` or ``"R"``), ``macro`` (its label) and ``witness`` (contacts as exact
    rational strings, realising ``target``: the disassembly motion starts there), and
    optionally ``witness_after`` (realising ``source``).  Every witness is classified
    again.

    Raises
    ------
    VerificationError
        If the file does not follow that format.
    VerificationError
        If a witness does not classify to its state.
    """
    path = pathlib.Path(path)
    entries = read_json_list(path, "transition")
    graph = nx.MultiDiGraph()
    for i, entry in enumerate(entries):
        where = f"{path}: entry {i}"
        keys = {"source", "target", "motion", "macro", "witness"}
        if not isinstance(entry, dict) or not keys <= set(entry):
            raise VerificationError(f"{where}: expected an object with keys {sorted(keys)}")
        try:
            u, v = State(entry["source"]), State(entry["target"])
        except (ValueError, TypeError) as exc:
            raise VerificationError(f"{where}: {exc}") from None
        if entry["motion"] not in ("T", "R"):
            raise VerificationError(f"{where}: motion must be 'T' or 'R', got {entry['motion']!r}")
        # the witness is where the disassembly motion starts (the target), witness_after
        # where it ends (the source)
        for key, expected in (("witness", v), ("witness_after", u)):
            if key not in entry:
                continue
            try:
                contacts = tuple(Contact.from_strings(item) for item in entry[key])
            except (ValueError, TypeError) as exc:
                raise VerificationError(f"{where}: {exc}") from None
            got = classify(contacts).state
            if got is not expected:
                raise VerificationError(
                    f"{where}: the {key} of {u}->{v} classifies as {got}, expected {expected}"
                )
        graph.add_edge(u, v, key=entry["motion"], motion=entry["motion"], macro=str(entry["macro"]))
    return graph
