"""The transition graph in files: ``transitions.json`` (written and read back), GraphML, DOT.

``transitions.json`` is the certificate ``apo-sym prove`` writes into ``proofs/``:
each edge with the exact contacts of a witness before and after its motion.
:func:`load_transitions` reads it back and classifies every witness again.
"""

from __future__ import annotations

import json
import pathlib
from fractions import Fraction

import networkx as nx

from apo_sym._io import atomic_path, atomic_write, read_json_list
from apo_sym.core.classification import classify
from apo_sym.core.contact import Contact
from apo_sym.core.states import State
from apo_sym.errors import VerificationError
from apo_sym.geometry.simulate import Rotation, Translation
from apo_sym.transitions.derivation import validate_graph
from apo_sym.transitions.graph import macro_order, transition_graph

__all__ = ["load_transitions", "to_dot", "write_graphml", "write_transitions_json"]


def _sorted_edges(graph: nx.MultiDiGraph) -> list[tuple[State, State, str]]:
    """The edges in label order: ``T1, T2, …``, then ``R1, R2, …``."""
    return sorted(graph.edges(keys=True), key=lambda e: macro_order(graph.edges[e]["macro"]))


def write_transitions_json(
    out_dir: str | pathlib.Path, graph: nx.MultiDiGraph | None = None
) -> pathlib.Path:
    """Write ``out_dir/transitions.json``: the edges of the derived graph.

    Each edge: ``source``, ``target`` (assembly direction), ``motion`` (``"T"``/``"R"``),
    ``macro``, the witness disassembly motion -- ``kind`` (``"detach"``, ``"run-off"``
    or ``"rotate"``: rules M1-M3), ``twist`` (its direction ``[vx, vy, ω]`` in ``A*``)
    and ``finite_motion`` (what was executed: ``{"translation": [dx, dy]}`` or
    ``{"centre": [cx, cy], "half_tan": t}``, a turn by ``2 atan t``, CCW positive) --,
    ``witness`` (the contacts realising ``target`` from which that motion starts, as
    ``[px, py, nx, ny]``), ``witness_after`` (the contacts after it, realising
    ``source``) and ``witness_scene`` (the scene's name); every number an exact
    rational string.  T edges come first, then R, in label order.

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
                "kind": w.kind,
                "twist": [str(Fraction(x)) for x in w.twist],
                "finite_motion": _finite_motion(w.finite),
                "witness": [c.as_strings() for c in w.before],
                "witness_after": [c.as_strings() for c in w.after],
                "witness_scene": w.witness.name,
            }
        )
    path = out / "transitions.json"
    atomic_write(path, json.dumps(records, indent=1) + "\n")
    return path


def _finite_motion(motion: Translation | Rotation) -> dict[str, object]:
    """A witness's executed motion in exact strings (see :func:`write_transitions_json`)."""
    if isinstance(motion, Translation):
        return {"translation": [str(Fraction(x)) for x in motion.vector]}
    return {
        "centre": [str(Fraction(x)) for x in motion.centre],
        "half_tan": str(Fraction(motion.half_tan)),
    }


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
    for s in sorted(graph.nodes, key=list(State).index):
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
    graph = nx.MultiDiGraph()
    for i, entry in enumerate(read_json_list(path, "transition")):
        u, v = _read_edge(entry, f"{path}: entry {i}")
        graph.add_edge(u, v, key=entry["motion"], motion=entry["motion"], macro=str(entry["macro"]))
    return graph


def _read_edge(entry: object, where: str) -> tuple[State, State]:
    """The states of one entry, its format and witnesses checked."""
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
    return u, v
