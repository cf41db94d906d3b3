"""The ``apo-sym`` command: :func:`main` and one module per sub-command.

Each sub-command module has ``register(subparsers)``; :func:`build_parser`
collects them.  A sub-command parses its arguments, calls the library and prints:
file readers and results live in the library (``apo-sym classify`` is
:func:`apo_sym.core.classify_file`), and what the sub-commands share (the parser
class, declaring a command) is in ``apo_sym.cli._common``.  Nothing in the library
imports this package.
"""

from __future__ import annotations

from .main import Terminated, build_parser, main

__all__ = ["Terminated", "build_parser", "main"]
