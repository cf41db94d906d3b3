"""Exact contact-mode enumeration: cs modes (faces of ``A*``) and ss modes (their
sliding/sticking cells), planar and spatial, one or several bodies (:doc:`/modes`).

networkx is imported only when a mode graph is asked for.
"""

from __future__ import annotations

from .contacts import (
    contact_modes,
    planar_rows,
    spatial_rows,
    tangent_directions,
)
from .enumeration import (
    Mode,
    ModeSet,
    enumerate_modes,
    mode_signs,
    modes_of_rows,
)
from .formats import (
    FORMATS,
    from_contact_modes,
    from_matlab,
    from_modus,
    load_npz,
    modes_from_npz,
    to_contact_modes,
    to_matlab,
    to_modus,
)
from .matrix import (
    SNAP_TOLERANCE,
    ExactMatrix,
    SnappedEntry,
    as_exact_matrix,
    simplest_rational,
)
from .reference import (
    brute_force_modes,
    cell_witness,
    lp_refinement_modes,
)

__all__ = [
    "FORMATS",
    "SNAP_TOLERANCE",
    "ExactMatrix",
    "Mode",
    "ModeSet",
    "SnappedEntry",
    "as_exact_matrix",
    "brute_force_modes",
    "cell_witness",
    "contact_modes",
    "enumerate_modes",
    "from_contact_modes",
    "from_matlab",
    "from_modus",
    "load_npz",
    "lp_refinement_modes",
    "mode_signs",
    "modes_from_npz",
    "modes_of_rows",
    "planar_rows",
    "simplest_rational",
    "spatial_rows",
    "tangent_directions",
    "to_contact_modes",
    "to_matlab",
    "to_modus",
]
