"""The states in no edge of the spatial graph, and why, from their witness scenes.

A state is in no edge when its witness shows no outcome (every motion of M1–M3 is
discarded, keeps the state, or is not shown by the finite motion) and no other
witness's outcome reaches it.  :func:`states_without_edges` says which case holds per
state, counting the candidate motions of its witness by the reason each is dropped.
A state with ``A* = {0}`` has no motion, and no outcome can reach it: a scene whose
contacts include its contacts has a smaller ``A*``, so it is immobile too.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from typing import Any

from apo_sym.linalg import cross3
from apo_sym.spatial import spatial_state
from apo_sym.spatial.witnesses import SpatialScene
from apo_sym.transitions.spatial_derivation import (
    _screw_twists,
    _translation_motions,
    screw_verdict,
)
from apo_sym.transitions.spatial_graph import SpatialGraph
from apo_sym.transitions.spatial_motion import SceneGeometry

__all__ = ["motion_census", "states_without_edges"]


def motion_census(scene: SpatialScene) -> dict[str, Any]:
    """The candidate motions of rules M1–M3 on *scene*, and why screws are discarded.

    >>> from apo_sym.spatial.witnesses import build_scene
    >>> c = motion_census(build_scene([((0, 0, 0), (0, 0, 1))]))   # state A: lift off
    >>> c["translations"], c["screws"], c["screws kept"]
    (1, 16, 12)
    >>> c["screws discarded"]     # the tip tight and digging in at second order
    {'a tight contact penetrating at second order': 4}
    """
    geom = SceneGeometry(scene)
    rows = [(*c.normal, *cross3(c.point, c.normal)) for c in geom.contacts]
    twists = _screw_twists(geom, rows)
    verdicts = [screw_verdict(geom, x, rows) for x in twists]
    return {
        "translations": len(_translation_motions(geom)),
        "screws": len(twists),
        "screws kept": sum(kept is not None for kept, _ in verdicts),
        "screws discarded": dict(
            sorted(Counter(why for kept, why in verdicts if kept is None).items())
        ),
    }


def _n(k: int, noun: str) -> str:
    return f"{k} {noun}{'' if k == 1 else 's'}"


def _why(name: str, scene: SpatialScene, outcomes: int) -> str:
    if spatial_state(name).signature.lineality == 6:  # dim A* = 6 − lineality
        return "A* = {0}: no motion, and every scene containing its contacts is immobile too"
    c = motion_census(scene)
    dropped = [f"{n} with {why}" for why, n in c["screws discarded"].items()]
    moves = c["translations"] + c["screws kept"]
    parts = [f"{_n(c['translations'], 'translation')}, {_n(c['screws'], 'candidate screw')}"]
    if dropped:
        parts.append("screws discarded by M3: " + ", ".join(dropped))
    if moves > outcomes:
        parts.append(
            f"{_n(moves - outcomes, 'motion')} keeping the state or not shown by the finite motion"
        )
    return "; ".join(parts) + "; no other scene's outcome reaches it"


def states_without_edges(
    graph: SpatialGraph, witnesses: Sequence[tuple[str, SpatialScene]]
) -> list[dict[str, Any]]:
    """Per state in no edge: its contacts, the outcomes from and into it, and why."""
    used = {e.source.name for e in graph.edges} | {e.target.name for e in graph.edges}
    out = []
    for name, scene in witnesses:
        if name in used:
            continue
        start = sum(o.source.name == name for o in graph.outcomes)
        into = sum(o.target.name == name for o in graph.outcomes)
        if start or into:
            why = "every outcome from or into it was dropped by M4 or M5"
        else:
            why = _why(name, scene, start)
        out.append({"state": name, "contacts": len(scene.contacts), "outcomes from it": start,
                    "outcomes into it": into, "why": why})  # fmt: skip
    return out
