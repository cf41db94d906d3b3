"""``apo-sym transitions [--spatial]``: derive, validate and export the transition graph.

With ``--spatial`` the spatial graph's certificate is read, verified against the
witness scenes, printed, and exported (JSON, DOT) with ``--out``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from apo_sym.cli._common import command, input_path, output_path

HELP = "derive the transition graph from witness scenes, validate it by execution"


def register(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "transitions", run, HELP)
    p.add_argument(
        "--out",
        type=output_path,
        help="write transitions.json, transitions.graphml and transitions.dot here "
        "(with --spatial: spatial_transitions.json and spatial_transitions.dot)",
    )
    p.add_argument("--samples", type=int, default=1, help="random placements per witness scene")
    p.add_argument("--seed", type=int, default=0, help="seed of the random placements")
    p.add_argument(
        "--spatial",
        action="store_true",
        help="the spatial graph instead: read and verify --certificate against --states",
    )
    p.add_argument(
        "--certificate",
        type=input_path,
        help="spatial transition certificate (only with --spatial; default "
        f"{_CERTIFICATE}); the planar graph is derived, not read, so it is refused without",
    )
    p.add_argument(
        "--states",
        type=input_path,
        help="spatial state certificate holding the witness scenes (only with --spatial; "
        f"default {_STATES})",
    )


#: The committed spatial certificates, read by ``--spatial`` when none is given.
_CERTIFICATE = Path("proofs") / "spatial" / "spatial_transitions.json"
_STATES = Path("proofs") / "spatial" / "spatial_states.json"


def run_spatial(args: argparse.Namespace) -> int:
    """Print the verified spatial certificate; export it as JSON and DOT with --out."""
    from apo_sym._io import AtomicOutputs, write_json
    from apo_sym.spatial.proofs import _scene_from_json, load_spatial_states
    from apo_sym.transitions.spatial_certificate import load_spatial_transitions
    from apo_sym.transitions.spatial_formats import spatial_table, spatial_to_dot

    # As the planar graph's: the output directory is staged before the work (an
    # unwritable one fails at once), and the table printed only once all is written.
    with AtomicOutputs() as outputs:
        stage = None if args.out is None else outputs.directory(args.out)
        states = load_spatial_states(args.states or _STATES)
        scenes = {e["name"]: _scene_from_json(e["scene"]) for e in states["states"]}
        cert = load_spatial_transitions(args.certificate or _CERTIFICATE, scenes)
        lines = list(spatial_table(cert))
        if stage is not None:  # both files renamed into place together
            write_json(stage / "spatial_transitions.json", cert)
            (stage / "spatial_transitions.dot").write_text(spatial_to_dot(cert), encoding="utf-8")
    edges = cert["transitions"]
    n_t = sum(t["motion"] == "T" for t in edges)
    done = "executed" if cert["executed"] else "derived, not executed"
    lines.append(
        f"{len(edges)} spatial edges ({n_t} T, {len(edges) - n_t} R), {done}; certificate verified"
    )
    print("\n".join(lines))
    if args.out is not None:
        print(f"wrote {args.out / 'spatial_transitions.json'}, spatial_transitions.dot")
    return 0


def run(args: argparse.Namespace) -> int:
    if args.spatial:
        return run_spatial(args)
    from apo_sym.errors import InvalidInputError

    for option in ("certificate", "states"):
        if getattr(args, option) is not None:
            raise InvalidInputError(
                f"--{option} is read only with --spatial (the planar graph is derived and "
                "executed, not read from a certificate)"
            )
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
