"""Exact contact-mode enumeration: cs modes (faces of ``A*``) and ss modes (their
sliding/sticking cells), planar and spatial, one or several bodies (:doc:`/modes`);
counting and streaming them, their force balance, contacts of two polyhedra.

networkx is imported only when a mode graph is asked for.
"""

from __future__ import annotations

from .balance import (
    Balance,
    balanced_modes,
    force_balance,
)
from .contacts import (
    contact_modes,
    exact_vector,
    planar_rows,
    spatial_rows,
)
from .enumeration import (
    count_modes,
    enumerate_modes,
    iter_modes,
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
from .modeset import (
    Mode,
    ModeChunk,
    ModeSet,
)
from .polyhedra import (
    polyhedron_contacts,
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
    "Balance",
    "ExactMatrix",
    "FileModes",
    "Mode",
    "ModeChunk",
    "ModeFormat",
    "ModeSet",
    "SnappedEntry",
    "StoredModes",
    "as_exact_matrix",
    "balanced_modes",
    "brute_force_modes",
    "cell_witness",
    "contact_modes",
    "count_modes",
    "enumerate_modes",
    "exact_vector",
    "file_modes",
    "force_balance",
    "from_contact_modes",
    "from_matlab",
    "from_modus",
    "is_matrix_file",
    "iter_modes",
    "load_npz",
    "lp_refinement_modes",
    "mode_signs",
    "modes_from_npz",
    "modes_of_rows",
    "planar_rows",
    "polyhedron_contacts",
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
