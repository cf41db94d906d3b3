"""Motion macros and the procedure graph (paper section 3.5, Figure 23).

The paper's Appendix A, which listed its 28 macros, is lost, so the macros here
are this project's definitions: one per edge of the derived transition graph
(:func:`~apo_sym.transition_graph`), named by the edge's label (``T1…`` for
translations, ``R1…`` for rotations) and described in the assembly direction.
Each macro's parameters are taken from the edge's first witness (the finite
motion the simulator executed, reversed):

* a translation macro — direction, magnitude, the exact displacement, the
  final position of the object;
* a rotation macro — sense (:class:`~apo_sym.core.freedom.Sense`, CCW positive),
  centre, magnitude, the exact half-angle tangent, the final position.

Both are one :class:`Macro` type holding the finite motion; both name the
contacts the macro *establishes* (new at the end) and *maintains*
(closed throughout), and give force-control notes: the motion is a guarded move
that ends when a reaction along a new contact's normal (translation) or a torque
about the centre (rotation) is felt, while maintained contacts are kept closed by
a light force along their normals.  A planner replaces the witness numbers by
the observed ones (docs/reconstructed.rst: a rotation's centre from observation or the
centre of the feasible-centre region).

The procedure graph is the transition graph with these macros attached
(:func:`procedure_graph`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import networkx as nx

from apo_sym.core.contact import Contact
from apo_sym.core.freedom import Sense
from apo_sym.core.states import State
from apo_sym.errors import InvalidInputError
from apo_sym.exact import rational_str
from apo_sym.geometry.scene import Pose
from apo_sym.geometry.simulate import Rotation, Translation, move
from apo_sym.transitions.derivation import Outcome
from apo_sym.transitions.graph import macro_order

__all__ = [
    "Macro",
    "macro_for_edge",
    "macro_from_outcome",
    "macro_table",
    "procedure_graph",
]


def _fmt_vec(v) -> str:
    return "(" + ", ".join(rational_str(Fraction(x)) for x in v) + ")"


def _fmt_normals(contacts: tuple[Contact, ...]) -> str:
    return ", ".join(f"n={_fmt_vec(c.normal)} at {_fmt_vec(c.point)}" for c in contacts)


@dataclass(frozen=True)
class Macro:
    """A motion macro (assembly direction): one finite motion and what it does.

    Attributes
    ----------
    label, source, target
        Edge label and its states (assembly direction).
    description
        What the macro does, in words.
    motion
        The exact witness motion in the assembly direction, a
        :class:`~apo_sym.geometry.simulate.Translation` or
        :class:`~apo_sym.geometry.simulate.Rotation` (the one family of finite
        motions; the planner instantiates the same types with observed numbers).
    final_position
        The object's pose at the end of the macro (in the witness scene).
    established, maintained
        Contacts made by the macro, and contacts kept closed while it runs.
    force_control
        Which axes are force-controlled and what ends the motion.
    """

    label: str
    source: State
    target: State
    description: str
    motion: Translation | Rotation
    final_position: Pose
    established: tuple[Contact, ...]
    maintained: tuple[Contact, ...]
    force_control: str

    @property
    def kind(self) -> str:
        """``"T"`` (translation) or ``"R"`` (rotation), the edge key in the graph."""
        return "T" if isinstance(self.motion, Translation) else "R"

    @property
    def direction(self) -> tuple[Fraction, Fraction] | None:
        """A translation's direction, exact and of unit max-norm (None for a rotation)."""
        if not isinstance(self.motion, Translation):
            return None
        dx, dy = self.motion.vector
        m = max(abs(dx), abs(dy))
        return (dx / m, dy / m)

    @property
    def sense(self) -> Sense | None:
        """A rotation's sense (None for a translation)."""
        return self.motion.sense if isinstance(self.motion, Rotation) else None

    @property
    def magnitude(self) -> float:
        """Euclidean length (translation) or angle in radians, positive (rotation)."""
        if isinstance(self.motion, Translation):
            return math.hypot(*(float(v) for v in self.motion.vector))
        return abs(self.motion.angle)

    @property
    def displacement(self) -> tuple[Fraction, Fraction]:
        """A translation's exact displacement."""
        return self.motion.vector  # type: ignore[union-attr]

    @property
    def centre(self) -> tuple[Fraction, Fraction]:
        """A rotation's exact centre."""
        return self.motion.centre  # type: ignore[union-attr]

    @property
    def half_tan(self) -> Fraction:
        """A rotation's exact signed half-angle tangent."""
        return self.motion.half_tan  # type: ignore[union-attr]


def _feature(d) -> tuple:
    return (d.vertex_owner, d.vertex_part, d.vertex_index, d.edge_part, d.edge_index)


def _split_contacts(o: Outcome) -> tuple[tuple[Contact, ...], tuple[Contact, ...]]:
    """(established, maintained) in the assembly direction, matched by vertex and edge."""
    end = o.witness.scene.detected()  # assembly end = disassembly start
    start = {_feature(d) for d in move(o.witness.scene, o.finite).detected()}
    established = tuple(d.contact for d in end if _feature(d) not in start)
    maintained = tuple(d.contact for d in end if _feature(d) in start)
    return established, maintained


def _translation_text(o: Outcome, kind: str, maintained) -> str:
    src, dst = o.target.value, o.source.value
    if kind == "run-off":
        return f"{src}-to-{dst}, slide along the kept contacts until a vertex runs onto an edge"
    if maintained:
        return f"{src}-to-{dst}, slide along the kept contacts and translate to touch"
    return f"{src}-to-{dst}, translate to touch"


def macro_from_outcome(label: str, o: Outcome) -> Macro:
    """The macro of an edge, with parameters from its witness *o* (reversed).

    Examples
    --------
    >>> from apo_sym import State, transition_graph
    >>> g = transition_graph(samples=0)
    >>> m = macro_for_edge(g, State.S, State.A, "R")
    >>> m.label, m.sense.name, m.description
    ('R1', 'CW', 'S-to-A, rotate to touch')
    """
    established, maintained = _split_contacts(o)
    final = o.witness.scene.obj.pose
    if isinstance(o.finite, Translation):
        dx, dy = (-o.finite.vector[0], -o.finite.vector[1])
        m = max(abs(dx), abs(dy))
        force = (
            f"guarded move along {_fmt_vec((dx / m, dy / m))}: stop on a reaction force along "
            f"{_fmt_normals(established)}"
        )
        if maintained:
            force += f"; keep a light force along {_fmt_normals(maintained)} (comply there)"
        return Macro(
            label, o.target, o.source, _translation_text(o, o.kind, maintained),
            Translation((dx, dy)), final, established, maintained, force,
        )  # fmt: skip
    assert isinstance(o.finite, Rotation)
    back = Rotation(o.finite.centre, -o.finite.half_tan)
    direction = back.sense.name
    about = "about the contact " if maintained else ""
    text = f"{o.target.value}-to-{o.source.value}, rotate {about}to touch"
    force = (
        f"guarded {direction} rotation about {_fmt_vec(o.finite.centre)}: stop on a torque "
        f"about the centre from {_fmt_normals(established)}"
    )
    if maintained:
        force += f"; keep the centre contact closed with a force along {_fmt_normals(maintained)}"
    return Macro(label, o.target, o.source, text, back, final, established, maintained, force)


def _order(m: Macro) -> tuple[bool, int]:
    return macro_order(m.label)


def macro_table(graph: nx.MultiDiGraph) -> list[Macro]:
    """Every edge's macro, translations first, in label order."""
    out = [macro_from_outcome(d["macro"], d["witnesses"][0]) for _, _, d in graph.edges(data=True)]
    return sorted(out, key=_order)


def macro_for_edge(
    graph: nx.MultiDiGraph, source: State, target: State, motion: str | None = None
) -> Macro:
    """The macro of the assembly edge ``source → target`` (translation preferred).

    Raises
    ------
    InvalidInputError
        When the graph has no such edge.
    """
    keys = [motion] if motion is not None else ["T", "R"]
    for k in keys:
        if graph.has_edge(source, target, k):
            data = graph.edges[source, target, k]
            return macro_from_outcome(data["macro"], data["witnesses"][0])
    raise InvalidInputError(f"no {motion or 'T/R'} edge {source} -> {target} in the graph")


def procedure_graph(graph: nx.MultiDiGraph) -> nx.MultiDiGraph:
    """The transition graph with each edge's macro attached as attribute ``procedure``.

    >>> from apo_sym import State, transition_graph
    >>> p = procedure_graph(transition_graph(samples=0))
    >>> p.edges[State.S, State.A1, "T"]["procedure"].description
    'S-to-A1, translate to touch'
    """
    p = nx.MultiDiGraph(graph)
    for _, _, d in p.edges(data=True):
        d["procedure"] = macro_from_outcome(d["macro"], d["witnesses"][0])
    return p
