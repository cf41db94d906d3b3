"""One exception hierarchy for everything apo_sym raises on purpose.

Every error a user can provoke with bad input is an :class:`ApoSymError`, so
callers (and the command line) can catch one class.  The subclasses say *what
kind* of thing went wrong; the message says what was wrong and what was expected.
"""

from __future__ import annotations

__all__ = [
    "ApoSymError",
    "DegenerateInputError",
    "InexactInputError",
    "InputFileError",
    "InvalidContactError",
    "InvalidGeometryError",
    "InvalidInputError",
    "NoPathError",
    "OutputError",
    "PlanningError",
    "SceneFileError",
    "VerificationError",
]


class ApoSymError(Exception):
    """Base class of every error apo_sym raises deliberately."""


class InvalidInputError(ApoSymError, ValueError):
    """An argument has the wrong type, shape or value."""


class InvalidContactError(InvalidInputError):
    """A contact is malformed: wrong shape, a non-number, NaN/inf or a zero normal."""


class InexactInputError(InvalidInputError, TypeError):
    """A float (or other inexact number) was given where exact arithmetic is required."""


class DegenerateInputError(InvalidInputError):
    """Input is well formed but degenerate where it must not be (e.g. a zero-area polygon)."""


class InvalidGeometryError(InvalidInputError):
    """A polygon or pose is invalid: too few vertices, self-intersection, overlap."""


class InputFileError(ApoSymError):
    """A data file (contact configurations, mode matrices, ...) cannot be read or does
    not follow its format."""


class SceneFileError(InputFileError):
    """A scene file cannot be read or does not follow its schema."""


class PlanningError(ApoSymError):
    """Valid input that cannot be planned: an observation the planner cannot explain or
    realise, or a motion the simulator refuses."""


class NoPathError(PlanningError):
    """No chain of transitions leads from one contact state to another (the outcome,
    as networkx's ``NetworkXNoPath``, not a malformed input)."""


class VerificationError(ApoSymError):
    """A computed result failed its own re-verification (a certificate did not check)."""


class OutputError(ApoSymError):
    """An output file could not be written or failed its check; the previous file is kept."""
