"""Exports of the spatial transition certificate: Graphviz DOT (grouped by letter), text table.

Both read the certificate (``spatial_transitions.json``), so what is drawn or printed
is what was checked.  In the DOT file every translation letter (the type of
``A* ∩ T``) is a cluster; translation edges are solid, screw edges dashed.
"""

from __future__ import annotations

from typing import Any

__all__ = ["spatial_table", "spatial_to_dot"]

Json = Any


def spatial_to_dot(cert: Json) -> str:
    """The graph in Graphviz DOT, one cluster per translation letter.

    >>> cert = {"transitions": [{"source": "S", "target": "A", "motion": "T",
    ...     "macro": "T1", "kind": "detach"}]}
    >>> print(spatial_to_dot(cert))  # doctest: +NORMALIZE_WHITESPACE
    digraph spatial_transitions {
      rankdir=LR;
      subgraph cluster_A { label="A"; "A"; }
      subgraph cluster_S { label="S"; "S"; }
      "S" -> "A" [label="T1", style=solid];
    }
    """
    edges = cert["transitions"]
    nodes = sorted({t["source"] for t in edges} | {t["target"] for t in edges})
    letters: dict[str, list[str]] = {}
    for n in nodes:
        letters.setdefault(n[0], []).append(n)
    out = ["digraph spatial_transitions {", "  rankdir=LR;"]
    for letter, members in sorted(letters.items()):
        names = " ".join(f'"{m}";' for m in members)
        out.append(f'  subgraph cluster_{letter} {{ label="{letter}"; {names} }}')
    for t in edges:
        style = "solid" if t["motion"] == "T" else "dashed"
        out.append(f'  "{t["source"]}" -> "{t["target"]}" [label="{t["macro"]}", style={style}];')
    out.append("}")
    return "\n".join(out) + "\n"


def spatial_table(cert: Json) -> list[str]:
    """One line per transition: macro, edge, kind, kept contacts (a fixed-width table)."""
    lines = [f"{'macro':<7}{'edge':<14}{'kind':<9}kept"]
    for t in cert["transitions"]:
        edge = f"{t['source']} -> {t['target']}"
        lines.append(f"{t['macro']:<7}{edge:<14}{t['kind']:<9}{len(t['kept'])}")
    return lines
