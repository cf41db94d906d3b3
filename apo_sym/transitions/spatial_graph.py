"""The spatial transition graph: the motion model's outcomes on the scenes of every state.

:func:`spatial_transition_graph` applies rules M1–M3
(:func:`~apo_sym.transitions.spatial_derivation.spatial_outcomes`) to every scene it
is given — the witness scenes of ``spatial_states.json`` and the extra scenes of
:mod:`apo_sym.transitions.spatial_scenes`; given an executor, M5 (an outcome whose execution
is blocked, whose sweep is not proved free, or whose contacts re-detected after it are
not the predicted ones, is no edge); then M4 among the rest (per state and kind of
motion, only the outcomes reaching the highest level of the minimum number of contacts
are edges).  M5 comes first, so a blocked outcome leaves its level to the executed ones.
Edges run in the assembly direction, as in the plane: the edge ``u → v`` is the
disassembly outcome ``v → u`` reversed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from apo_sym.spatial import SPATIAL_STATES, SpatialState, spatial_state
from apo_sym.spatial.witnesses import SpatialScene, min_contacts_lower_bound
from apo_sym.transitions.spatial_derivation import SpatialOutcome, spatial_outcomes

__all__ = [
    "Execution",
    "Executor",
    "SpatialGraph",
    "SpatialTransition",
    "spatial_level",
    "spatial_transition_graph",
]


@dataclass(frozen=True)
class Execution:
    """The execution of one outcome in a 3-D simulator (rule M5).

    ``blocked``: the sweep runs into the environment; ``state_after``: the state of
    the contacts detected after the motion (``None`` when blocked or unproved);
    ``sweep``: how the sweep was checked (``"exact"`` for a translation,
    ``"certified"`` for a screw proved free, ``"sampled"`` for one found penetrating at
    a sampled pose, ``"unproved"`` for one neither proved nor found penetrating: no
    execution).
    """

    blocked: bool
    state_after: SpatialState | None
    detected_after: int = 0
    note: str = ""
    sweep: str = ""


Executor = Callable[[SpatialOutcome], Execution]


def spatial_level(state: SpatialState) -> int:
    """The state's minimum number of contacts (Theorem M's bound, met by its witness).

    >>> spatial_level(spatial_state("A")), spatial_level(spatial_state("S"))
    (1, 0)
    """
    return min_contacts_lower_bound(state.signature)


@dataclass(frozen=True)
class SpatialTransition:
    """One edge (assembly direction ``source → target``) and the outcome that shows it."""

    source: SpatialState
    target: SpatialState
    motion: str
    macro: str
    outcome: SpatialOutcome
    execution: Execution | None
    motions: int


@dataclass
class SpatialGraph:
    """The derived edges and the outcomes that are not edges, with the counts."""

    edges: list[SpatialTransition]
    skipped: list[SpatialOutcome] = field(default_factory=list)
    blocked: list[tuple[SpatialOutcome, Execution]] = field(default_factory=list)
    outcomes: list[SpatialOutcome] = field(default_factory=list)
    executed: bool = False
    mismatched: list[tuple[SpatialOutcome, Execution]] = field(default_factory=list)
    unproved: list[tuple[SpatialOutcome, Execution]] = field(default_factory=list)
    runs: list[tuple[SpatialOutcome, Execution]] = field(default_factory=list)

    def counts(self) -> dict[str, dict[str, int]]:
        """Per motion kind: derived, executed (the sweep proved), blocked (M5), sweep not
        proved (M5), re-detected otherwise, skipped (M4)."""
        kinds = ("detach", "run-off", "screw")
        names = ("derived", "executed", "blocked", "re-detected otherwise", "skipped")
        names += ("sweep certified", "sweep unproved")
        out = {k: dict.fromkeys(names, 0) for k in kinds}
        for o in self.outcomes:
            out[o.kind]["derived"] += 1
        for o, run in self.runs:
            out[o.kind]["executed"] += run.sweep != "unproved"
            if run.blocked:
                continue
            if run.sweep in ("exact", "certified"):
                out[o.kind]["sweep certified"] += 1
            elif run.sweep == "unproved":
                out[o.kind]["sweep unproved"] += 1
        for o, _ in self.blocked:
            out[o.kind]["blocked"] += 1
        for o, _ in self.mismatched:
            out[o.kind]["re-detected otherwise"] += 1
        for o in self.skipped:
            out[o.kind]["skipped"] += 1
        return out


_ORDER = {s.name: i for i, s in enumerate(SPATIAL_STATES)}


def _m4(outcomes: Sequence[SpatialOutcome]) -> tuple[list[SpatialOutcome], list[SpatialOutcome]]:
    """Split the outcomes into those at the highest level per (state, T/R) and the rest."""
    best: dict[tuple[str, str], int] = {}
    for o in outcomes:
        key = (o.source.name, o.motion.motion)
        best[key] = max(best.get(key, -1), spatial_level(o.target))
    kept = [
        o for o in outcomes if spatial_level(o.target) == best[(o.source.name, o.motion.motion)]
    ]
    return kept, [o for o in outcomes if o not in kept]


def _labels(keys: Sequence[tuple[str, str, str]], planar: dict[tuple[str, str, str], str]) -> dict:
    """Macro names: the planar label for an embedded planar edge, then T/R numbers after it."""
    out, used = {}, set(planar.values())
    top = {m: max((int(v[1:]) for v in used if v[0] == m), default=0) for m in "TR"}
    for key in sorted(keys, key=lambda k: (k[2] != "T", _ORDER[k[0]], _ORDER[k[1]])):
        if key in planar:
            out[key] = planar[key]
        else:
            top[key[2]] += 1
            out[key] = f"{key[2]}{top[key[2]]}"
    return out


def spatial_transition_graph(
    witnesses: Sequence[tuple[str, SpatialScene]],
    *,
    planar_labels: dict[tuple[str, str, str], str] | None = None,
    execute: Executor | None = None,
) -> SpatialGraph:
    """The spatial transition graph derived from scenes ``(name, scene)``.

    Rule M4 compares the outcomes of a state over all its scenes (the witness first:
    an edge shown on several scenes keeps the first).

    *planar_labels* maps embedded planar edges ``(source, target, motion)`` (spatial
    names) to their planar macro labels, which the same spatial edges keep.  Without
    *execute* the edges are derived only (``executed`` is False).
    """
    outcomes = [o for name, scene in witnesses for o in spatial_outcomes(name, scene)]
    runs = [execute(o) if execute is not None else None for o in outcomes]
    graph = SpatialGraph([], [], [], outcomes, execute is not None)
    graph.runs = [(o, r) for o, r in zip(outcomes, runs, strict=True) if r is not None]
    executed = []
    for o, run in zip(outcomes, runs, strict=True):
        if run is not None and run.blocked:
            graph.blocked.append((o, run))
        elif run is not None and run.sweep == "unproved":
            graph.unproved.append((o, run))
        elif run is not None and run.note:
            graph.mismatched.append((o, run))
        else:
            executed.append((o, run))
    by_id = {id(o): run for o, run in executed}
    candidates, graph.skipped = _m4([o for o, _ in executed])  # M5 first, then M4
    chosen: dict[tuple[str, str, str], tuple[SpatialOutcome, Execution | None]] = {}
    count: dict[tuple[str, str, str], int] = {}
    for o in candidates:
        key = (o.target.name, o.source.name, o.motion.motion)  # assembly direction
        count[key] = count.get(key, 0) + 1
        chosen.setdefault(key, (o, by_id[id(o)]))
    labels = _labels(list(chosen), planar_labels or {})
    for key in sorted(chosen, key=lambda k: (k[2] != "T", int(labels[k][1:]))):
        o, run = chosen[key]
        graph.edges.append(
            SpatialTransition(
                spatial_state(key[0]),
                spatial_state(key[1]),
                key[2],
                labels[key],
                o,
                run,
                count[key],
            )
        )
    return graph
