"""The spatial graph against the planar one, through the embedding ``planar_to_spatial``.

A planar edge ``u → v`` (motion T or R) *appears* in space when the spatial graph has
the edge ``u' → v'`` between the embedded states by the same kind of motion.  When
it does not, :func:`planar_relation` says which rule removed it (M4: a scene of
``v'`` also reaches a state with more contacts; M5: blocked) or that no scene of
``v'`` shows it (the certified witness and the extra scenes of
:mod:`apo_sym.transitions.spatial_scenes`, among them the planar witnesses embedded in
space: what they do reach is listed).
"""

from __future__ import annotations

from typing import Any

import networkx as nx

from apo_sym.spatial import planar_to_spatial
from apo_sym.transitions.spatial_graph import SpatialGraph

__all__ = ["planar_labels", "planar_relation"]

Json = Any


def _planar_edges(planar: nx.MultiDiGraph) -> list[tuple[str, str, str, str]]:
    out = []
    for u, v, key, data in planar.edges(keys=True, data=True):
        out.append((planar_to_spatial(u).name, planar_to_spatial(v).name, key, str(data["macro"])))
    return sorted(out, key=lambda e: (e[3][0], int(e[3][1:])))


def planar_labels(planar: nx.MultiDiGraph) -> dict[tuple[str, str, str], str]:
    """``(source, target, motion)`` in spatial names → the planar macro label."""
    return {(u, v, k): m for u, v, k, m in _planar_edges(planar)}


def planar_relation(planar: nx.MultiDiGraph, graph: SpatialGraph) -> list[Json]:
    """One record per planar edge: whether it appears in space and, if not, why."""
    edges = {(e.source.name, e.target.name, e.motion): e.macro for e in graph.edges}
    skipped = {(o.target.name, o.source.name, o.motion.motion) for o in graph.skipped}
    blocked = {(o.target.name, o.source.name, o.motion.motion) for o, _ in graph.blocked}
    reached: dict[tuple[str, str], set[str]] = {}
    scenes: dict[str, set[str]] = {}
    for o in graph.outcomes:
        reached.setdefault((o.source.name, o.motion.motion), set()).add(o.target.name)
        scenes.setdefault(o.source.name, set()).add(o.witness)
    out = []
    for u, v, k, macro in _planar_edges(planar):
        key = (u, v, k)
        entry: Json = {"planar": macro, "source": u, "target": v, "motion": k}
        if key in edges:
            entry.update(status="edge", spatial=edges[key])
        elif key in skipped:
            entry.update(
                status="skipped (M4)",
                why=f"a scene of {v} also reaches, by {k}, a state with more contacts than "
                f"{u}; gradual decrease keeps that one",
            )
        elif key in blocked:
            entry.update(status="blocked (M5)", why="its execution runs into the environment")
        else:
            shown = sorted(reached.get((v, k), ()))
            seen = sorted(scenes.get(v, ()))
            entry.update(
                status="not shown",
                why=f"no scene of {v} shows it: its scenes with outcomes ("
                + (", ".join(seen) if seen else "none")
                + f") reach by {k} "
                + (", ".join(shown) if shown else "no other state"),
            )
        out.append(entry)
    return out
