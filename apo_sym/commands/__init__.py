"""Sub-commands of ``apo-sym``: one module each, exposing ``register(subparsers)``.

``register`` adds a parser whose ``func`` default is ``(args) -> int``.  The
command line finds the modules here by name, so adding a command means adding a
module and nothing else.
"""
