"""The transition graph of the contact states, derived from a stated motion model.

The graph is derived, not drawn: every polygon witness scene of every state
(:mod:`apo_sym.transitions.witnesses`, minimal and sampled) is taken apart by the
motions of the model (:data:`~apo_sym.transitions.derivation.MOTION_MODEL`,
:func:`~apo_sym.transitions.derivation.outcomes`), and each motion's outcome is
classified exactly.  Edges are stored in the **assembly** direction (the reverse
of the motion that was executed); the paper names them so ("S-to-A, translate to
touch").  Of the outcomes, the gradual rule M4 and the blocking rule M5 decide
which are edges.

Every edge carries the witnesses that produced it: the scene, the exact
disassembly motion and the contacts before and after
(:func:`~apo_sym.transitions.derivation.validate_graph` executes them again).  The
queries on the graph are here too: paths for the planner, states with identical
edges, the graph with groups of states contracted.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import networkx as nx
import numpy as np

from apo_sym.core.states import State
from apo_sym.errors import InvalidInputError, NoPathError
from apo_sym.transitions.derivation import Outcome, outcomes
from apo_sym.transitions.witnesses import WITNESS_SCENES, WitnessScene, sampled_witness_scenes

__all__ = [
    "EdgeStep",
    "assembly_path",
    "contract_nodes",
    "disassembly_path",
    "macro_order",
    "merged_nodes",
    "transition_graph",
]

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
        ``T1…``/``R1…``), ``kinds`` and ``witnesses`` (the
        :class:`~apo_sym.transitions.derivation.Outcome` list, disassembly
        direction ``v → u``).  The graph attribute ``skipped`` lists the outcomes
        dropped by the gradual rule M4, ``blocked`` the motions that ran into the
        environment in the simulator.  Cached: do not mutate.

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
    _label_edges(g)
    return g


def _label_edges(g: nx.MultiDiGraph) -> None:
    """Number the edges of each motion ``T1, T2, …`` by level and state order; freeze them."""
    for motion in ("T", "R"):
        edges = sorted(((u, v) for u, v, k in g.edges(keys=True) if k == motion), key=_label_order)
        for i, (u, v) in enumerate(edges, start=1):
            data = g.edges[u, v, motion]
            data["macro"] = f"{motion}{i}"
            data["kinds"] = tuple(sorted(data["kinds"]))
            data["witnesses"] = tuple(data["witnesses"])


def macro_order(label: str) -> tuple[bool, int]:
    """Sort key of a macro label: translations ``T1, T2, …`` first, then ``R1, R2, …``.

    >>> sorted(["R2", "T10", "R1", "T2"], key=macro_order)
    ['T2', 'T10', 'R1', 'R2']
    """
    if len(label) < 2 or label[0] not in "TR" or not label[1:].isdigit():
        raise InvalidInputError(f"a macro label is T or R and a number, got {label!r}")
    return (label[0] == "R", int(label[1:]))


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


def contract_nodes(graph: nx.MultiDiGraph, groups: Iterable[Sequence[State]]) -> nx.MultiDiGraph:
    """The quotient of *graph* by *groups* of its states: each group drawn as one node.

    Nodes are tuples of states (a group's members present in *graph*, or one
    state).  Edges inside a group disappear; edges that become parallel with the
    same motion are one edge, keyed and attributed by its ``motion``, with the
    ``macro`` labels joined by ``/`` in edge order.

    >>> g = contract_nodes(transition_graph(samples=0), [(State.E, State.E1, State.E2)])
    >>> g.edges[(State.S,), (State.E, State.E1, State.E2), "R"]["macro"]
    'R6/R12/R13'
    """
    node_of = {s: (s,) for s in graph.nodes}
    for group in groups:
        members = tuple(s for s in group if s in graph)
        for s in members:
            node_of[s] = members
    joined: dict[tuple[tuple[State, ...], tuple[State, ...], str], list[str]] = {}
    for u, v, data in graph.edges(data=True):
        if node_of[u] != node_of[v]:
            macros = joined.setdefault((node_of[u], node_of[v], data["motion"]), [])
            if data["macro"] not in macros:
                macros.append(data["macro"])
    quotient = nx.MultiDiGraph()
    quotient.add_nodes_from(node_of[s] for s in graph.nodes)
    for (a, b, motion), macros in joined.items():
        quotient.add_edge(a, b, key=motion, motion=motion, macro="/".join(macros))
    return quotient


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
