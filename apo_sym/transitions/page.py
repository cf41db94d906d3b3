"""The comparison of the derived transition graph with the paper's Figure 22, as Markdown.

:func:`comparison_page` builds the page from the code (the derived graph, its
validation by execution, the macros); :func:`write_comparison_page` writes it,
by default to ``proofs/TRANSITIONS.md``, whose checked-in copy a test keeps
current.
"""

from __future__ import annotations

import functools
import pathlib
import re
from collections import Counter
from collections.abc import Iterable

import networkx as nx

from apo_sym.core.states import State
from apo_sym.exact import rational_str
from apo_sym.transitions.derivation import MOTION_MODEL, validate_graph
from apo_sym.transitions.graph import contract_nodes, macro_order, merged_nodes, transition_graph
from apo_sym.transitions.macros import macro_table

__all__ = ["PAPER_FIGURE_22", "comparison_page", "write_comparison_page"]

#: What the extracted text of the paper preserves about Figure 22 (docs/reconstructed.rst).
PAPER_FIGURE_22 = {
    "states": 17,
    "transitions": 28,
    "translations": 16,
    "rotations": 12,
    "drawn nodes": 13,
    "merged": ((State.C, State.C1), (State.D, State.D1), (State.E, State.E1, State.E2)),
    "known edges": (
        (State.S, State.A, "T", "T1, translate to touch"),
        (State.S, State.A, "R", "R1, rotate to touch"),
        (State.S, State.A1, "T", "the L-shaped part placed on the table"),
        (State.S, State.E, "R", "part 3 of the APO example"),
    ),
}


def _names(states: Iterable[State]) -> str:
    return ", ".join(s.value for s in states)


def _count(graph: nx.MultiDiGraph, motion: str) -> int:
    return sum(1 for _, _, k in graph.edges(keys=True) if k == motion)


_RST_ROLE = re.compile(r":[a-z]+:`(~?)([^`]+)`")


def _markdown(rst: str) -> str:
    """Inline reStructuredText (roles, double back-quotes) as Markdown code spans."""

    def role(m: re.Match) -> str:
        target = m.group(2).rsplit(".", 1)[-1] if m.group(1) else m.group(2)
        return f"`{target}`"

    return _RST_ROLE.sub(role, rst).replace("``", "`")


def _model_list() -> list[str]:
    """MOTION_MODEL as a Markdown list, one item per rule.

    >>> _markdown(":func:`~apo_sym.execute` keeps ``blocked``")
    '`execute` keeps `blocked`'
    """
    items: list[str] = []
    for line in _markdown(MOTION_MODEL).strip().splitlines():
        if line[:1] == "M":
            rule, text = line.split(maxsplit=1)
            items.append(f"- **{rule}** {text.strip()}")
        else:
            items[-1] += " " + line.strip()
    return items


def _summary(graph, merged) -> list[str]:
    p = PAPER_FIGURE_22
    rows = [
        ("states (F excluded)", p["states"], graph.number_of_nodes(), graph.number_of_nodes()),
        ("nodes as drawn", p["drawn nodes"], "—", merged.number_of_nodes()),
        ("transitions", p["transitions"], graph.number_of_edges(), merged.number_of_edges()),
        ("translation edges", p["translations"], _count(graph, "T"), _count(merged, "T")),
        ("rotation edges", p["rotations"], _count(graph, "R"), _count(merged, "R")),
    ]
    out = [
        "| quantity | paper (Figure 22) | derived | derived, paper's groups merged |",
        "|---|---|---|---|",
    ]
    for name, paper, derived, as_drawn in rows:
        out.append(f"| {name} | {paper} | {derived} | {as_drawn} |")
    return out


def _known_edges(graph) -> list[str]:
    out = ["| edge | motion | paper | derived |", "|---|---|---|---|"]
    for u, v, k, why in PAPER_FIGURE_22["known edges"]:
        found = graph.has_edge(u, v, k)
        label = graph.edges[u, v, k]["macro"] if found else "—"
        verdict = f"yes ({label})" if found else "**missing**"
        out.append(f"| {u.value} → {v.value} | {k} | {why} | {verdict} |")
    return out


def _out_edges(graph, s: State) -> str:
    items = sorted(
        (f"{v.value} by {k}" for _, v, k in graph.out_edges(s, keys=True)),
    )
    into = sorted(f"from {u.value} by {k}" for u, _, k in graph.in_edges(s, keys=True))
    return "; ".join(items + into) or "none"


def _merged_section(graph) -> list[str]:
    derived = merged_nodes(graph)
    out = [
        "States drawn as one node must have the same edges once the group is identified. "
        "Each member's edges in the derived graph (assembly direction: *to* X, *from* Y):",
        "",
        "| paper's group | member | edges | group reproduced |",
        "|---|---|---|---|",
    ]
    for group in PAPER_FIGURE_22["merged"]:
        for s in group:
            same = "yes" if any(set(group) <= set(d) for d in derived) else "no"
            out.append(f"| ({_names(group)}) | {s.value} | {_out_edges(graph, s)} | {same} |")
    out += [
        "",
        "Groups of states with identical edges found in the derived graph: "
        + ("; ".join(f"({_names(g)})" for g in derived) or "none")
        + ".",
    ]
    return out


def _edge_table(graph) -> list[str]:
    out = [
        "| label | assembly edge | rule | witnesses | witness scenes |",
        "|---|---|---|---|---|",
    ]
    rows = []
    for u, v, d in graph.edges(data=True):
        scenes = sorted({w.witness.name for w in d["witnesses"] if "sample" not in w.witness.name})
        rows.append(
            (
                macro_order(d["macro"]),
                f"| {d['macro']} | {u.value} → {v.value} | {', '.join(d['kinds'])} "
                f"| {len(d['witnesses'])} | {'; '.join(scenes)} |",
            )
        )
    return out + [r for _, r in sorted(rows)]


def _vec(v) -> str:
    return "(" + ", ".join(rational_str(x) for x in v) + ")"


def _macro_table(graph) -> list[str]:
    out = [
        "| macro | description | parameters (witness) | force control |",
        "|---|---|---|---|",
    ]
    for m in macro_table(graph):
        pose = m.final_position
        final = f"final pose ({rational_str(pose.x)}, {rational_str(pose.y)}, θ={pose.theta:.4f})"
        if m.kind == "R":
            params = (
                f"{m.sense.name} about {_vec(m.centre)} by {m.magnitude:.4f} rad "
                f"(tan(θ/2) = {rational_str(abs(m.half_tan))}); {final}"
            )
        else:
            params = f"direction {_vec(m.direction)}, magnitude {m.magnitude:.4f}; {final}"
        out.append(f"| {m.label} | {m.description} | {params} | {m.force_control} |")
    return out


def _dropped(graph) -> list[str]:
    out = [
        "| dropped outcome (disassembly) | motion | rule | witnesses |",
        "|---|---|---|---|",
    ]
    counts = Counter(
        (o.source, o.target, o.motion, "M4, jumps past the gradual level")
        for o in graph.graph["skipped"]
    )
    counts.update(
        (o.source, o.target, o.motion, "blocked in the simulator") for o in graph.graph["blocked"]
    )
    order = {s: i for i, s in enumerate(State)}
    for (s, t, k, why), n in sorted(
        counts.items(), key=lambda x: (order[x[0][0]], order[x[0][1]], x[0][2])
    ):
        out.append(f"| {s.value} → {t.value} | {k} | {why} | {n} |")
    return out


def _states_without_rotation(graph) -> list[State]:
    """States whose witnesses' ``A*`` contains no twist with ``ω ≠ 0``."""
    from apo_sym.core.classification import classify
    from apo_sym.transitions.witnesses import WITNESS_SCENES

    out = []
    for s in graph.nodes:
        if s is State.S:
            continue
        astar = classify(WITNESS_SCENES[s][0].scene.contacts()).astar
        if all(g[2] == 0 for g in astar.rays + astar.lines):
            out.append(s)
    return sorted(out, key=list(State).index)


def _differences(graph, merged) -> list[str]:
    p = PAPER_FIGURE_22
    no_rotation = [
        s.value
        for s in graph.nodes
        if s is not State.S and not any(k == "R" for _, _, k in graph.in_edges(s, keys=True))
    ]
    no_translation = [
        s.value
        for s in graph.nodes
        if s is not State.S and not any(k == "T" for _, _, k in graph.in_edges(s, keys=True))
    ]
    t_d, r_d = _count(merged, "T"), _count(merged, "R")
    order = {s: i for i, s in enumerate(State)}
    skipped_t = sorted({o.source for o in graph.graph["skipped"] if o.motion == "T"}, key=order.get)
    skipped_r = sorted({o.source for o in graph.graph["skipped"] if o.motion == "R"}, key=order.get)
    in_t = [s.value for s in _states_without_rotation(graph)]
    return [
        f"* **Rotations.** Every state reached by a rotation is left by one (disassembly) "
        f"rotation edge, to A when a rotation about a contact point is feasible, else to S. "
        f"States without an R edge: {', '.join(no_rotation)}; states whose `A*` lies in `T` "
        f"(no rotation at all): {', '.join(in_t)}. With the paper's groups merged this "
        f"gives {r_d} rotation edges "
        f"(paper: {p['rotations']}).",
        f"* **Translations.** {t_d} translation edges after merging (paper: "
        f"{p['translations']}). States left by no translation: {', '.join(no_translation)} "
        "(`A* ∩ T = {0}`: every E state). The run-off targets depend on the witness "
        "geometry (which sliding contact reaches the end of its edge first); the catalogue "
        "realises the ones listed in the edge table and no others, so the translation count "
        "is a lower bound for this motion model, not a proof that the paper's extra edges "
        "are impossible.",
        "* **C is not kept by a slide unless both of its contacts are object vertices.** Two "
        "opposed contacts on one normal line (C) stay on one line while sliding only if both "
        "vertices move with the object (a part pinched between floor and ceiling). When one "
        "of them is an environment vertex (a tooth pressing on the part), the slide moves the "
        "other contact point away and the pair becomes C3. This is why, in the edge table, "
        "the same state reaches C3 from its tooth scene and C from its pinched scene.",
        "* **Merged nodes.** The paper draws (C, C1), (D, D1), (E, E1, E2) as single nodes; "
        "the table above lists each member's derived edges. C1 and D1 allow no rotation "
        "at all (their `A*` lies in `T`), so they cannot share the rotation edges of C and D; "
        "a group is reproduced only where the members' edges coincide. The paper's merges "
        "may reflect a coarser grouping (by translational freedom, the letter).",
        "* **Gradual decrease.** The rule is applied per state and motion type: of the "
        "outcomes of one state by translation (or by rotation), only those reaching the "
        "highest Figure 21 level are edges. Without it, "
        f"{_names(skipped_t)} would also have a translation straight to a lower level, and "
        f"{_names(skipped_r)} a rotation to S (see the outcomes that are not edges). "
        "A1 → S survives because A1's only detaching translations lift both "
        "contacts at once (its slides keep both and are no transition).",
        "* **Two contacts at a rotation centre.** A vertex in a concave corner keeps both "
        "contacts while turning about the corner; the paper's rule (at most one contact) "
        "excludes such rotations and the derivation follows it (M3).",
    ]


def comparison_page(graph: nx.MultiDiGraph | None = None) -> str:
    """The Markdown comparison page, generated from the derived graph.

    >>> comparison_page().splitlines()[0]
    '# Transition graph: derived vs. the paper (Figure 22)'
    """
    if graph is None:
        return _default_page()
    merged = contract_nodes(graph, PAPER_FIGURE_22["merged"])
    records = validate_graph(graph)
    levels = "; ".join(
        f"{n}: {_names(s for s in State if s.info.min_contacts == n)}" for n in range(5)
    )
    lines = [
        "# Transition graph: derived vs. the paper (Figure 22)",
        "",
        "Generated by `apo_sym.transitions.page.write_comparison_page()` from the derived "
        "graph (`apo_sym.transition_graph(samples="
        f"{graph.graph['samples']}, seed={graph.graph['seed']})`); do not edit by hand. "
        "Edges are in the assembly direction. The paper's Figure 22 and its Appendix A "
        "(the list of macros) are lost from the extracted text; what survives is listed in "
        "docs/reconstructed.rst and compared below.",
        "",
        "## Motion model",
        "",
        *_model_list(),
        "",
        f"Figure 21 levels (minimum number of contacts): {levels}.",
        "",
        "## Summary",
        "",
        *_summary(graph, merged),
        "",
        f"Validation by execution: {len(records)} witness motions executed in the simulator "
        f"(sweep checked for penetration, contacts re-detected and re-classified, rotations "
        f"keeping at most one contact, the reverse motion giving back the witness state); "
        f"{sum(r.ok for r in records)} passed.",
        "",
        "## Known edges",
        "",
        *_known_edges(graph),
        "",
        "## Merged nodes",
        "",
        *_merged_section(graph),
        "",
        "## Differences and why",
        "",
        *_differences(graph, merged),
        "",
        "## Edges",
        "",
        *_edge_table(graph),
        "",
        "## Macros",
        "",
        "Defined by this project (Appendix A is lost). Parameters are those of each edge's "
        "first witness, reversed into the assembly direction; a planner substitutes the "
        "observed values. Directions of rotation follow the project's checked sign "
        "convention (CCW positive), which is the opposite of the paper's equations 6–7.",
        "",
        *_macro_table(graph),
        "",
        "## Outcomes that are not edges",
        "",
        *_dropped(graph),
        "",
    ]
    return "\n".join(lines)


@functools.lru_cache(maxsize=1)
def _default_page() -> str:
    return comparison_page(transition_graph())


def write_comparison_page(path: str | pathlib.Path) -> pathlib.Path:
    """Write :func:`comparison_page` of the default graph to *path* (a file) and return it."""
    from apo_sym._io import atomic_write

    return atomic_write(pathlib.Path(path), comparison_page())
