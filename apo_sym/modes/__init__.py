"""Exact contact-mode enumeration: cs modes (faces of ``A*``) and ss modes (their
sliding/sticking cells), planar and spatial, one or several bodies (:doc:`/modes`).

networkx is imported only when a mode graph is asked for.
"""

from __future__ import annotations

from .enumeration import (
    Mode,
    ModeSet,
    enumerate_modes,
    mode_signs,
)
from .matrix import (
    SNAP_TOLERANCE,
    ExactMatrix,
    SnappedEntry,
    as_exact_matrix,
    simplest_rational,
)

__all__ = [
    "SNAP_TOLERANCE",
    "ExactMatrix",
    "Mode",
    "ModeSet",
    "SnappedEntry",
    "as_exact_matrix",
    "enumerate_modes",
    "mode_signs",
    "simplest_rational",
]
