"""What the sub-command modules share: the parser class and declaring a sub-command.

Building the parser imports no library module, so ``apo-sym -h`` and a mistyped
command answer at once.  An option whose choices or default come from the library
(a registry's names, a library constant) is completed by a function given to
:meth:`Parser.when_used`, which runs when its sub-command's parser first parses or
formats its help.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

__all__ = [
    "WORKERS_LIMIT",
    "Parser",
    "command",
    "file_command",
    "flag",
    "input_path",
    "output_path",
    "printable",
    "workers",
]

#: Most threads or processes one ``--workers`` option starts: beyond the machine's
#: cores they only add overhead, and a huge number would exhaust it.
WORKERS_LIMIT = 256


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr (exit status 2)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._pending: list[Callable[[], None]] = []
        #: The sub-commands' parsers by name (set on the top-level parser).
        self.commands: dict[str, argparse.ArgumentParser] = {}

    def when_used(self, complete: Callable[[], None]) -> None:
        """Run *complete()* before this parser first parses or formats its help or usage."""
        self._pending.append(complete)

    def _complete(self) -> None:
        while self._pending:
            self._pending.pop(0)()

    def parse_known_args(  # type: ignore[override]
        self, args: Sequence[str] | None = None, namespace: argparse.Namespace | None = None
    ) -> tuple[argparse.Namespace, list[str]]:
        self._complete()
        return super().parse_known_args(args, namespace)

    def format_usage(self) -> str:
        self._complete()
        return super().format_usage()

    def format_help(self) -> str:
        self._complete()
        return super().format_help()

    def error(self, message: str):  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see {self.prog} -h)\n")


def output_path(text: str) -> Path:
    """The argument type of an output option (``--out``, ``-o``, ``--plot``): a non-empty path.

    An empty path would mean the current directory, never what was meant.

    >>> output_path("figures")
    PosixPath('figures')
    >>> output_path(" ")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: an empty path: name the output
    """
    if not text.strip():
        raise argparse.ArgumentTypeError("an empty path: name the output")
    return Path(text)


def workers(text: str) -> int:
    """The argument type of ``--workers``: a whole number from 1 to :data:`WORKERS_LIMIT`.

    >>> workers("2")
    2
    >>> workers("0")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: must be from 1 to 256, got 0
    """
    try:
        count = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if not 1 <= count <= WORKERS_LIMIT:
        raise argparse.ArgumentTypeError(f"must be from 1 to {WORKERS_LIMIT}, got {count}")
    return count


def input_path(text: str) -> Path:
    """The argument type of an input file: a non-empty path."""
    if not text.strip():
        raise argparse.ArgumentTypeError("an empty path: name the file")
    return Path(text)


def printable(label: object) -> str:
    """*label* for a line of text output: control characters (a tab, a line break) as
    their escapes, so one configuration stays one line of its tab-separated columns.

    >>> printable("part\\n2"), printable(7)
    ('part\\\\n2', '7')
    """
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(label))


def command(
    sub: argparse._SubParsersAction,
    name: str,
    run: Callable[[argparse.Namespace], int],
    help: str,
    *,
    description: str | None = None,
    doc: str | None = None,
) -> Parser:
    """Add the sub-command *name* with the one-line *help*, run by ``run(args)``.

    With *doc* (the sub-command module's docstring) the description is everything
    after its first paragraph, printed as written.
    """
    options: dict[str, Any] = {}
    if doc is not None:
        options["description"] = doc.split("\n\n", 1)[1]
        options["formatter_class"] = argparse.RawDescriptionHelpFormatter
    elif description is not None:
        options["description"] = description
    parser = sub.add_parser(name, help=help, **options)
    parser.set_defaults(func=run)
    return parser


def file_command(
    sub: argparse._SubParsersAction,
    name: str,
    run: Callable[[argparse.Namespace], int],
    help: str,
    doc: str,
    file_help: str,
) -> Parser:
    """A sub-command that reads one ``file`` (a :class:`~pathlib.Path`), described by *doc*."""
    parser = command(sub, name, run, help, doc=doc)
    parser.add_argument("file", type=input_path, help=file_help)
    return parser


def flag(parser: argparse.ArgumentParser, option: str, help: str) -> None:
    """Add the on/off option *option* (``args.<name>`` is False unless given)."""
    parser.add_argument(option, action="store_true", help=help)
