"""``apo-sym transitions``: derive, validate and export the transition graph."""

from __future__ import annotations

import argparse
import pathlib

from apo_sym.cli._common import command

HELP = "derive the transition graph from witness scenes, validate it by execution"


def register(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "transitions", run, HELP)
    p.add_argument("--out", type=pathlib.Path, help="write transitions.json, .graphml, .dot here")
    p.add_argument("--samples", type=int, default=1, help="random placements per witness scene")
    p.add_argument("--seed", type=int, default=0, help="seed of the random placements")


def run(args: argparse.Namespace) -> int:
    from apo_sym._io import atomic_write
    from apo_sym.transitions.derivation import validate_graph
    from apo_sym.transitions.formats import to_dot, write_graphml, write_transitions_json
    from apo_sym.transitions.graph import macro_order, transition_graph

    graph = transition_graph(samples=args.samples, seed=args.seed)
    records = validate_graph(graph)  # raises VerificationError on any failed execution
    order = sorted(graph.edges(keys=True), key=lambda e: macro_order(graph.edges[e]["macro"]))
    print(f"{'macro':<7}{'edge':<12}{'rule':<10}witnesses")
    for u, v, k in order:
        d = graph.edges[u, v, k]
        edge = f"{u.value} -> {v.value}"
        print(f"{d['macro']:<7}{edge:<12}{','.join(d['kinds']):<10}{len(d['witnesses'])}")
    n_t = sum(1 for e in order if e[2] == "T")
    print(
        f"{len(order)} edges ({n_t} T, {len(order) - n_t} R); "
        f"{len(records)} witness motions executed, all valid"
    )
    if args.out is not None:
        write_transitions_json(args.out, graph)
        write_graphml(graph, args.out / "transitions.graphml")
        atomic_write(args.out / "transitions.dot", to_dot(graph))
        print(f"wrote {args.out / 'transitions.json'}, transitions.graphml, transitions.dot")
    return 0
