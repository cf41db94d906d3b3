"""The task model (paper section 4.3): per part, its key frames and the steps between them.

The task model of a part is its states and transitions: disassembly at the
parts table from its storage state to S, the global S-to-S move, and assembly
from S through the observed key-frame states to the final state.  Each
transition is looked up in the transition graph (:mod:`apo_sym.transitions.graph`,
:func:`transition_options`); a transition the graph does not have, and a motion
within one state, is planned from the observations when the simulator confirms
it.  Every :class:`Step` says at which :class:`Stage` it happens and on which
:class:`Basis` it is possible.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import networkx as nx

from apo_sym.apo.decisions import NearDecision
from apo_sym.apo.recognition import KeyFrame
from apo_sym.apo.scenefile import Grasp, PartSpec, SceneSpec
from apo_sym.core.states import State
from apo_sym.errors import NoPathError, PlanningError
from apo_sym.geometry.poses import Pose
from apo_sym.geometry.simulate import Rotation, Translation
from apo_sym.transitions.graph import assembly_path, transition_graph
from apo_sym.transitions.macros import macro_for_edge

__all__ = [
    "Basis",
    "GlobalMove",
    "PartTask",
    "Stage",
    "Step",
    "TaskModel",
    "transition_options",
]


class Stage(StrEnum):
    """Where a :class:`Step` happens; its value is the name in the plan's text and JSON.

    >>> Stage.ASSEMBLY == "assembly", f"{Stage.GLOBAL:<8}|"
    (True, 'global  |')
    """

    #: At the parts table, taking the part out of its storage state.
    DISASSEMBLY = "disassembly"
    #: The S-to-S move between the tables.
    GLOBAL = "global"
    #: At the work table, through the observed key frames.
    ASSEMBLY = "assembly"


class Basis(StrEnum):
    """Why a :class:`Step` is possible; its value is the name in the plan's text and JSON."""

    #: An edge of the transition graph.
    GRAPH = "graph"
    #: An edge taken backwards, e.g. lifting a part off.
    GRAPH_REVERSED = "graph (reversed)"
    #: The observations show it and the simulator confirms it, though the derived graph
    #: has no such edge: a snug insertion, a push into a corner, a part lowered along Z,
    #: a motion within one state.
    OBSERVED = "observed"


@dataclass(frozen=True)
class GlobalMove:
    """The S-to-S move between the tables: tool waypoints at the safe height."""

    waypoints: tuple[tuple[float, float], ...]


@dataclass(frozen=True, kw_only=True)
class Step:
    """One transition of a part's task model (built with keywords only).

    Attributes
    ----------
    stage
        The :class:`Stage`: disassembly (parts table), global or assembly (work table).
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
        The :class:`Basis`: an edge of the transition graph, one taken backwards, or
        observed (the observations show it and the simulator confirms it).
    executed_centre
        For a rotation, the centre the robot really turns about (robot frame): the
        pole of the program's rounded start and end tool poses, confirmed by the
        simulator.  It differs from ``motion.centre`` by at most about
        0.0071 / (2 sin(angle / 2)) inch.

    Examples
    --------
    ``stage`` and ``basis`` may be given by their values:

    >>> step = Step(stage="global", source=State.S, target=State.S, label="move",
    ...             macro="global move", motion=GlobalMove(()), start=Pose(), end=Pose())
    >>> step.stage is Stage.GLOBAL, step.basis is Basis.GRAPH
    (True, True)
    """

    stage: Stage
    source: State
    target: State
    label: str
    macro: str
    motion: Translation | Rotation | GlobalMove
    start: Pose
    end: Pose
    centre_source: str | None = None
    basis: Basis = Basis.GRAPH
    executed_centre: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        # a value names its member; anything else is refused (ValueError)
        object.__setattr__(self, "stage", Stage(self.stage))
        object.__setattr__(self, "basis", Basis(self.basis))


@dataclass(frozen=True)
class PartTask:
    """The task model of one part: its key frames, grasp and transitions, and the motion
    decisions between key frames that a larger observation error could flip
    (``near_motions``, :mod:`apo_sym.apo.decisions`)."""

    part: PartSpec
    grasp: Grasp
    storage: KeyFrame
    frames: tuple[KeyFrame, ...]
    steps: tuple[Step, ...]
    near_motions: tuple[NearDecision, ...] = ()

    @property
    def final(self) -> KeyFrame:
        """The recognised final key frame."""
        return self.frames[-1]


@dataclass(frozen=True)
class TaskModel:
    """The task model of a whole scene: one :class:`PartTask` per part, in assembly order."""

    scene: SceneSpec
    tasks: tuple[PartTask, ...]


# --- transitions from the graph ----------------------------------------------------------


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


def _reverse_name(macro: str) -> str:
    """The disassembly name of an assembly macro ("translate to touch" -> "... to detach")."""
    return macro.replace("to touch", "to detach")


def _observed_names(
    graph: nx.MultiDiGraph, source: State, target: State, rotation: bool
) -> tuple[str, str, Basis]:
    """Label, macro name and basis of a motion (a rotation if ``rotation``) planned from
    the observations."""
    if source is target:
        what = "turn about the kept contacts" if rotation else "slide along the kept contacts"
        if source is State.S:
            what = "turn in free space" if rotation else "move in free space"
        return "obs", what, Basis.OBSERVED
    reverse = _graph_edge(graph, target, source, rotation)
    if reverse is not None and reverse[2] is rotation:
        return reverse[0], _reverse_name(reverse[1]), Basis.GRAPH_REVERSED
    what = "rotate" if rotation else "translate"
    return "obs", f"{what} as observed", Basis.OBSERVED
