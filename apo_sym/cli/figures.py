"""``apo-sym figures --out DIR [--spatial | --modes]``: Table 1 and Figures 20-23, the spatial
table and figure, or the contact-mode figures (see :mod:`apo_sym.viz`)."""

from __future__ import annotations

import argparse
from pathlib import Path

from apo_sym.cli._common import command, flag, input_path, output_path

DEFAULT_STATES = Path("proofs") / "states.json"


HELP = "regenerate Table 1 and Figures 20-23 from the proofs and the transition graph"


def register(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "figures", run, HELP)
    p.add_argument("--out", required=True, type=output_path, metavar="DIR", help="output directory")
    p.add_argument(
        "--states",
        type=input_path,
        default=None,
        metavar="PATH",
        help=f"state certificate written by 'apo-sym prove' (default {DEFAULT_STATES})",
    )
    p.add_argument(
        "--transitions",
        type=input_path,
        default=None,
        metavar="PATH",
        help="read the transition graph from a transitions.json written by 'apo-sym prove' "
        "(default: derive it)",
    )
    flag(
        p,
        "--spatial",
        "the spatial Table 1, witness-scene figure and transition-graph figure instead, "
        "from --states (default proofs/spatial/spatial_states.json) and the "
        "spatial_transitions.json beside it",
    )
    flag(p, "--modes", "the contact-mode figures instead (a box on a table and in a corner)")


def _refuse_unread(args: argparse.Namespace) -> None:
    """An input option the chosen figures do not read is an error, not silently ignored."""
    from apo_sym.errors import InvalidInputError

    if args.modes and args.spatial:
        raise InvalidInputError("--modes and --spatial draw different figures: give one")
    if args.modes and (args.states is not None or args.transitions is not None):
        raise InvalidInputError(
            "--modes draws the contact-mode figures from no file: --states and --transitions "
            "are not read"
        )
    if args.spatial and args.transitions is not None:
        raise InvalidInputError(
            "--spatial reads the spatial_transitions.json beside --states: --transitions is "
            "not read"
        )


def run(args: argparse.Namespace) -> int:
    _refuse_unread(args)
    if args.modes:
        from apo_sym.viz.modes import write_mode_figures

        for path in write_mode_figures(args.out):
            print(path)
        return 0
    if getattr(args, "spatial", False):
        return _spatial(args)
    from apo_sym.viz.figures import write_all  # matplotlib only when drawing

    for path in write_all(args.out, args.states or DEFAULT_STATES, args.transitions):
        print(path)
    return 0


def _spatial(args: argparse.Namespace) -> int:
    """The spatial table and figures, committed together or not at all."""
    from apo_sym._io import AtomicOutputs, read_json_file
    from apo_sym.viz.spatial import DEFAULT_SPATIAL_STATES, write_spatial

    states = DEFAULT_SPATIAL_STATES if args.states is None else args.states
    read_json_file(states, "spatial states file")  # bounded: a damaged file is one error
    graph = Path(states).parent / "spatial_transitions.json"
    with AtomicOutputs() as outputs:
        paths = write_spatial(args.out, states, outputs=outputs)
        if graph.exists():  # the transition graph's figure, from its verified certificate
            from apo_sym.spatial.proofs import _scene_from_json, load_spatial_states
            from apo_sym.transitions.spatial_certificate import load_spatial_transitions
            from apo_sym.viz.spatial_transitions import write_spatial_transitions_figure

            data = load_spatial_states(states)
            scenes = {e["name"]: _scene_from_json(e["scene"]) for e in data["states"]}
            cert = load_spatial_transitions(graph, scenes)
            stem = args.out / "spatial_transitions"
            paths += write_spatial_transitions_figure(cert, stem, outputs=outputs)
    for path in paths:
        print(path)
    return 0
