"""The ``apo-sym`` command line.

Sub-commands live in :mod:`apo_sym.cli`, one module each.  Any
:class:`~apo_sym.errors.ApoSymError` (and any unreadable file) is printed as one
line on stderr and the command exits with status 2; so is a malformed command
line (argparse's usage text is left to ``--help``).  Floating-point warnings of
NumPy and shapely (overflow in an intermediate product and the like) are not
printed: every answer is decided, or refused, by the library itself.

Ctrl-C (SIGINT) and a termination signal (SIGTERM, SIGHUP) stop the command the
same way: the unfinished outputs are removed, the previous ones are kept, and the
exit status is 128 plus the signal number.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import pkgutil
import signal
import sys
import threading
import warnings
from collections.abc import Iterator, Sequence

import apo_sym.cli as commands
from apo_sym._io import one_line
from apo_sym.cli._common import Parser
from apo_sym.errors import ApoSymError

__all__ = ["Terminated", "build_parser", "main"]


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
    parser.commands = sub.choices
    return parser


def _parse(argv: Sequence[str] | None) -> argparse.Namespace:
    """The parsed command line; an unknown option is the sub-command's error, on one line."""
    parser = build_parser()
    args, unknown = parser.parse_known_args(argv)
    if unknown:
        parser.commands[args.command].error(f"unrecognized arguments: {' '.join(unknown)}")
    return args


class Terminated(BaseException):
    """A termination signal, raised where the command is, as Ctrl-C raises KeyboardInterrupt.

    So the same clean-up runs (temporary outputs removed, previous outputs kept)
    instead of the process ending on the spot.
    """

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def _terminate(signum: int, frame: object) -> None:
    raise Terminated(signum)


@contextlib.contextmanager
def _termination_raises() -> Iterator[None]:
    """In the block, SIGTERM and SIGHUP raise :class:`Terminated` (where they would kill)."""
    installed = {}
    if threading.current_thread() is threading.main_thread():
        for name in ("SIGTERM", "SIGHUP"):
            signum = getattr(signal, name, None)
            if signum is not None and signal.getsignal(signum) is signal.SIG_DFL:
                installed[signum] = signal.signal(signum, _terminate)
    try:
        yield
    finally:
        for signum, previous in installed.items():
            signal.signal(signum, previous)


def _error(command: str, message: str) -> int:
    print(f"apo-sym {command}: error: {one_line(message)}", file=sys.stderr)
    return 2


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    args = _parse(argv)
    try:
        with _termination_raises(), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            for module in ("numpy", "shapely"):
                warnings.filterwarnings("ignore", module=module)
            return args.func(args)
    except ApoSymError as exc:
        return _error(args.command, str(exc))
    except BrokenPipeError:
        # The reader (e.g. `head`) closed the pipe: not an error of ours; silence the flush.
        sys.stdout = None
        return 0
    except OSError as exc:
        where = f": {exc.filename}" if exc.filename is not None else ""
        return _error(args.command, f"{exc.strerror or exc}{where}")
    except KeyboardInterrupt:
        print("apo-sym: interrupted", file=sys.stderr)
        return 128 + signal.SIGINT
    except Terminated as exc:
        print(f"apo-sym: terminated ({exc})", file=sys.stderr)
        return 128 + exc.signum


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
