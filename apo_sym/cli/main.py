"""The ``apo-sym`` command line.

Sub-commands live in :mod:`apo_sym.cli`, one module each.  Any
:class:`~apo_sym.errors.ApoSymError` (and any unreadable file) is printed as one
line on stderr and the command exits with status 2; so is a malformed command
line (argparse's usage text is left to ``--help``).  Floating-point warnings of
NumPy and shapely (overflow in an intermediate product and the like) are not
printed: every answer is decided, or refused, by the library itself.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
import warnings
from collections.abc import Sequence

import apo_sym.cli as commands
from apo_sym.cli._common import Parser
from apo_sym.errors import ApoSymError

__all__ = ["build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every sub-command of :mod:`apo_sym.cli`."""
    parser = Parser(
        prog="apo-sym",
        description="Exact planar contact-state analysis (Paul & Ikeuchi 1994) and APO planning.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        if info.name == "main" or info.name.startswith("_"):
            continue  # the entry point, and what the sub-commands share
        importlib.import_module(f"{commands.__name__}.{info.name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            for module in ("numpy", "shapely"):
                warnings.filterwarnings("ignore", module=module)
            return args.func(args)
    except ApoSymError as exc:
        print(f"apo-sym {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # The reader (e.g. `head`) closed the pipe: not an error of ours; silence the flush.
        sys.stdout = None
        return 0
    except OSError as exc:
        where = f": {exc.filename}" if exc.filename is not None else ""
        print(f"apo-sym {args.command}: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("apo-sym: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
