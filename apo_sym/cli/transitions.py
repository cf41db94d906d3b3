"""``apo-sym transitions``: derive, validate and export the transition graph."""

from __future__ import annotations

import argparse

from apo_sym.cli._common import command, output_path

HELP = "derive the transition graph from witness scenes, validate it by execution"


def register(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "transitions", run, HELP)
    p.add_argument("--out", type=output_path, help="write transitions.json, .graphml, .dot here")
    p.add_argument("--samples", type=int, default=1, help="random placements per witness scene")
    p.add_argument("--seed", type=int, default=0, help="seed of the random placements")


def run(args: argparse.Namespace) -> int:
    from apo_sym._io import AtomicOutputs
    from apo_sym.transitions.derivation import validate_graph
    from apo_sym.transitions.formats import to_dot, write_graphml, write_transitions_json
    from apo_sym.transitions.graph import transition_graph

    # The output directory is staged first (an unwritable one fails before the work);
    # its three files are renamed into place together, and the table printed, at the end.
    with AtomicOutputs() as outputs:
        stage = None if args.out is None else outputs.directory(args.out)
        graph = transition_graph(samples=args.samples, seed=args.seed)
        records = validate_graph(graph)  # raises VerificationError on any failed execution
        if stage is not None:
            write_transitions_json(stage, graph)
            write_graphml(graph, stage / "transitions.graphml")
            (stage / "transitions.dot").write_text(to_dot(graph), encoding="utf-8")
    print("\n".join(_table(graph, len(records))))
    if args.out is not None:
        print(f"wrote {args.out / 'transitions.json'}, transitions.graphml, transitions.dot")
    return 0


def _table(graph, executed: int) -> list[str]:
    from apo_sym.transitions.graph import macro_order

    order = sorted(graph.edges(keys=True), key=lambda e: macro_order(graph.edges[e]["macro"]))
    lines = [f"{'macro':<7}{'edge':<12}{'rule':<10}witnesses"]
    for u, v, k in order:
        d = graph.edges[u, v, k]
        edge = f"{u.value} -> {v.value}"
        lines.append(f"{d['macro']:<7}{edge:<12}{','.join(d['kinds']):<10}{len(d['witnesses'])}")
    n_t = sum(1 for e in order if e[2] == "T")
    lines.append(
        f"{len(order)} edges ({n_t} T, {len(order) - n_t} R); "
        f"{executed} witness motions executed, all valid"
    )
    return lines
