"""Exact contact-mode enumeration: cs modes (faces of ``A*``) and ss modes (their
sliding/sticking cells), planar and spatial, one or several bodies (:doc:`/modes`).

networkx is imported only when a mode graph is asked for.
"""

from __future__ import annotations

from .contacts import (
    contact_modes,
    exact_vector,
    planar_rows,
    spatial_rows,
)
from .enumeration import (
    Mode,
    ModeSet,
    enumerate_modes,
    mode_signs,
    modes_of_rows,
)
from .files import (
    NPZ_SIZE_LIMIT,
    FileModes,
    StoredModes,
    file_modes,
    is_matrix_file,
    load_npz,
    modes_from_npz,
    stored_modes,
)
from .formats import (
    FORMATS,
    MODE_FORMATS,
    MODE_ITERATOR_LIMIT,
    ModeFormat,
    from_contact_modes,
    from_matlab,
    from_modus,
    read_modes,
    to_contact_modes,
    to_matlab,
    to_modus,
    write_modes,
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
from .tangents import (
    PLANES_LIMIT,
    TANGENT_ANGLE_TOLERANCE,
    tangent_directions,
)

__all__ = [
    "FORMATS",
    "MODE_FORMATS",
    "MODE_ITERATOR_LIMIT",
    "NPZ_SIZE_LIMIT",
    "PLANES_LIMIT",
    "SNAP_TOLERANCE",
    "TANGENT_ANGLE_TOLERANCE",
    "ExactMatrix",
    "FileModes",
    "Mode",
    "ModeFormat",
    "ModeSet",
    "SnappedEntry",
    "StoredModes",
    "as_exact_matrix",
    "brute_force_modes",
    "cell_witness",
    "contact_modes",
    "enumerate_modes",
    "exact_vector",
    "file_modes",
    "from_contact_modes",
    "from_matlab",
    "from_modus",
    "is_matrix_file",
    "load_npz",
    "lp_refinement_modes",
    "mode_signs",
    "modes_from_npz",
    "modes_of_rows",
    "planar_rows",
    "read_modes",
    "simplest_rational",
    "spatial_rows",
    "stored_modes",
    "tangent_directions",
    "to_contact_modes",
    "to_matlab",
    "to_modus",
    "write_modes",
]
