"""The ``apo-sym`` command: :func:`main` and one module per sub-command.

Each sub-command module has ``register(subparsers)``; :func:`build_parser`
collects them.  Nothing in the library imports this package.
"""

from __future__ import annotations

from .main import build_parser, main

__all__ = ["build_parser", "main"]
