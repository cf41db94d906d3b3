"""Motion macros of the spatial transition graph: the planar T…/R… macros extended to 3-D.

Each edge of :func:`~apo_sym.transitions.spatial_graph.spatial_transition_graph` gets
a :class:`SpatialMacro` named by its label: an embedded planar edge keeps its planar
name (``T1``: S-to-A, translate to touch), new spatial edges continue the numbering
(``T17…``, ``R15…``).  The macro is described in the assembly direction (the
witness's disassembly motion reversed) with its exact parameters and a
force-control note, as the planar macros (:mod:`apo_sym.transitions.macros`) have:

* a translation is a guarded move along ``−d`` that ends on the reaction along the
  normals of the contacts it establishes, with a light force held along the normals
  of the contacts it maintains (comply there);
* a screw is a guarded screw motion about its axis (point, direction, pitch) that
  ends on the wrench the established contacts exert about the axis, holding the
  maintained contacts (on the axis, or turning in their plane) closed.
"""

from __future__ import annotations

from dataclasses import dataclass

from apo_sym.exact import parse_rational, rational_str
from apo_sym.transitions.spatial_graph import SpatialTransition

__all__ = ["SpatialMacro", "spatial_macro", "spatial_macro_from_json", "spatial_macro_table"]

_WORDS = {"detach": "translate to touch", "run-off": "slide until a contact is made", "screw": ""}


def _v(v) -> str:
    return "(" + ", ".join(rational_str(x) for x in v) + ")"


@dataclass(frozen=True)
class SpatialMacro:
    """A named spatial motion macro (assembly direction) with its force-control note."""

    label: str
    source: str
    target: str
    description: str
    parameters: str
    force_control: str


def _contacts(points) -> str:
    return ", ".join(f"n={_v(n)} at {_v(p)}" for p, n in points) or "none"


def spatial_macro(edge: SpatialTransition) -> SpatialMacro:
    """The macro of one spatial edge, from its witness motion reversed.

    In the assembly direction the contacts the disassembly motion detached are
    *established* and the kept ones *maintained*.
    """
    o, m = edge.outcome, edge.outcome.motion
    screw = None if m.motion == "T" else (m.axis_point, m.omega, m.pitch, m.cayley)
    ends = (edge.macro, edge.source.name, edge.target.name)
    return _macro(ends, o.kind, o.before, o.kept, m.twist, m.translation, screw)


def spatial_macro_from_json(t: dict) -> SpatialMacro:
    """The macro of one transition of ``spatial_transitions.json`` (as :func:`spatial_macro`
    gives it for the edge the certificate was written from).

    Examples
    --------
    >>> t = {"macro": "T1", "source": "S", "target": "A", "kind": "detach", "motion": "T",
    ...      "witness": [["0", "0", "-2", "0", "0", "1"]], "kept": [],
    ...      "twist": ["0", "0", "1", "0", "0", "0"], "displacement": ["0", "0", "1/8"]}
    >>> spatial_macro_from_json(t).parameters
    'direction (0, 0, -1), displacement (0, 0, -1/8)'
    """

    def q(v):
        return tuple(parse_rational(x, "certificate number") for x in v)

    before = [(q(c[:3]), q(c[3:])) for c in t["witness"]]
    if t["motion"] == "T":
        shift, screw = q(t["displacement"]), None
    else:
        shift = q(t["advance"])
        pitch, cayley = (parse_rational(t[k], k) for k in ("pitch", "cayley"))
        screw = (q(t["axis_point"]), q(t["axis_direction"]), pitch, cayley)
    ends = (t["macro"], t["source"], t["target"])
    return _macro(ends, t["kind"], before, t["kept"], q(t["twist"]), shift, screw)


def _macro(ends, kind, before, kept_indices, twist, shift, screw) -> SpatialMacro:
    """The macro text: *screw* is ``None`` for a translation, else (point, ω, pitch, s)."""
    label, source, target = ends
    kept = set(kept_indices)
    made = [c for i, c in enumerate(before) if i not in kept]
    held = [c for i, c in enumerate(before) if i in kept]
    word = _WORDS[kind]
    if screw is None:
        d = tuple(-x for x in twist[:3])
        what = f"{source}-to-{target}, {word}"
        params = f"direction {_v(d)}, displacement {_v(tuple(-x for x in shift))}"
        force = f"guarded move along {_v(d)}: stop on a reaction force along {_contacts(made)}"
    else:
        point, omega, pitch, cayley = screw
        w = tuple(-x for x in omega)
        turn = "rotate" if pitch == 0 else "screw"
        what = f"{source}-to-{target}, {turn} about the axis to touch"
        params = (
            f"axis through {_v(point)} along {_v(w)}, pitch {rational_str(pitch)}, "
            f"Cayley parameter {rational_str(cayley)} (quaternion (1, s ω))"
        )
        force = (
            f"guarded {turn} about the axis: stop on the wrench about the axis from "
            f"{_contacts(made)}"
        )
    if held:
        force += f"; keep a light force along {_contacts(held)} (comply there)"
    return SpatialMacro(label, source, target, what, params, force)


def spatial_macro_table(edges: list[SpatialTransition]) -> list[SpatialMacro]:
    """The macros of all edges, translations first, by label number."""
    return [spatial_macro(e) for e in edges]
