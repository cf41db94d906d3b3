"""``apo-sym figures --out DIR``: Table 1 and Figures 20-23 (see :mod:`apo_sym.viz.figures`)."""

from __future__ import annotations

import argparse
from pathlib import Path

DEFAULT_STATES = Path("proofs") / "states.json"


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "figures",
        help="regenerate Table 1 and Figures 20-23 from the proofs and the transition graph",
    )
    p.add_argument("--out", required=True, type=Path, metavar="DIR", help="output directory")
    p.add_argument(
        "--states",
        type=Path,
        default=DEFAULT_STATES,
        metavar="PATH",
        help=f"state certificate written by 'apo-sym prove' (default {DEFAULT_STATES})",
    )
    p.add_argument(
        "--transitions",
        type=Path,
        default=None,
        metavar="PATH",
        help="read the transition graph from a transitions.json written by 'apo-sym prove' "
        "(default: derive it)",
    )
    p.add_argument(
        "--spatial",
        action="store_true",
        help="the spatial Table 1 and witness-scene figure instead, from --states "
        "(default proofs/spatial/spatial_states.json)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if getattr(args, "spatial", False):
        from apo_sym.viz.spatial import DEFAULT_SPATIAL_STATES, write_spatial

        states = DEFAULT_SPATIAL_STATES if args.states == DEFAULT_STATES else args.states
        for path in write_spatial(args.out, states):
            print(path)
        return 0
    from apo_sym.viz.figures import write_all  # matplotlib only when drawing

    for path in write_all(args.out, args.states, args.transitions):
        print(path)
    return 0
