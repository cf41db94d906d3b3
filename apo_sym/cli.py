"""The ``apo-sym`` command line.

Each sub-command is a function ``_cmd_<name>(args) -> int``; any
:class:`~apo_sym.errors.ApoSymError` is printed as one line on stderr and the
command exits with status 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .errors import ApoSymError

__all__ = ["main"]


def _cmd_states(args: argparse.Namespace) -> int:
    from .states import STATE_TABLE

    print(f"{'state':<6}{'rank':<6}{'faces A*':<12}{'faces A*∩T':<12}freedom")
    for state, info in STATE_TABLE.items():
        faces = ",".join(map(str, info.astar_face_dims))
        t_faces = ",".join(map(str, info.t_face_dims))
        print(f"{state.value:<6}{info.rank:<6}{faces:<12}{t_faces:<12}{info.description}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every sub-command."""
    parser = argparse.ArgumentParser(
        prog="apo-sym",
        description="Exact planar contact-state analysis (Paul & Ikeuchi 1994) and APO planning.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    p = sub.add_parser("states", help="print the table of the 18 contact states")
    p.set_defaults(func=_cmd_states)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ApoSymError as exc:
        print(f"apo-sym {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("apo-sym: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
