"""Spatial contact states: 3-D point contacts, 6-D rows, classification into states.

A contact in R³ gives the row ``(n, p × n)`` (derived in :mod:`apo_sym.spatial.screw`);
the state is the pair of face-dimension sets of ``A* ⊂ R⁶`` and ``A* ∩ T ⊂ R³``.
The partition into states is proved by ``apo-sym prove --spatial``.  Float input is
decided with a tolerance (:mod:`apo_sym.spatial.tolerance`), many configurations at
once by :func:`classify_batch` (:mod:`apo_sym.spatial.batch`), whole files by
:func:`classify_spatial_file` (:mod:`apo_sym.spatial.files`).
"""

from __future__ import annotations

from .batch import (
    SPATIAL_BACKENDS,
    SPATIAL_STATE_CODES,
    SpatialBatchDecision,
    active_spatial_backend,
    classify_batch,
    classify_batch_codes,
    classify_floats,
    decide_batch,
)
from .classification import (
    LP_ENTRY_BITS,
    SpatialClassification,
    classify,
    classify_by_double_description,
    decide_rows,
    exact_rank,
    lineality_support,
    normalised_rows,
    signature_of_rows,
    translation_equalities,
    twist_cones,
)
from .contact import SpatialContact, SpatialContactLike, as_spatial_contacts, spatial_row
from .files import (
    ClassifiedSpatialConfiguration,
    SpatialFileClassification,
    classify_spatial_chunks,
    classify_spatial_file,
)
from .lemmas import FACTS, SpatialFact, check_fact
from .proofs import (
    SPATIAL_FILES,
    load_spatial_states,
    run_spatial_proofs,
    verify_spatial,
)
from .report import render_spatial_report, spatial_table_rows
from .screw import (
    SPATIAL_TWIST_SYMBOLS,
    planar_reduction,
    spatial_row_expr,
    spatial_row_function,
    spatial_twist,
)
from .states import (
    CONTACT_LEMMAS,
    GENERAL_LEMMAS,
    SPATIAL_STATES,
    TRANSLATION_LETTERS,
    SpatialSignature,
    SpatialState,
    candidate_signatures,
    contact_lemmas_violated,
    general_lemmas_violated,
    planar_to_spatial,
    spatial_state,
    translation_type_to_spatial,
)
from .tolerance import (
    DEFAULT_SPATIAL_TOLERANCE,
    SPATIAL_BAND,
    FloatDecision,
    decide_configuration,
    unit_plucker_rows,
)
from .witnesses import (
    SEARCH_SEED,
    Line,
    SpatialScene,
    build_scene,
    contact_kind,
    infinity_candidates,
    min_contacts_lower_bound,
    search_infinity_witnesses,
    search_witnesses,
    verify_scene,
)

__all__ = [
    "CONTACT_LEMMAS",
    "DEFAULT_SPATIAL_TOLERANCE",
    "FACTS",
    "GENERAL_LEMMAS",
    "LP_ENTRY_BITS",
    "SEARCH_SEED",
    "SPATIAL_BACKENDS",
    "SPATIAL_BAND",
    "SPATIAL_FILES",
    "SPATIAL_STATES",
    "SPATIAL_STATE_CODES",
    "SPATIAL_TWIST_SYMBOLS",
    "TRANSLATION_LETTERS",
    "ClassifiedSpatialConfiguration",
    "FloatDecision",
    "Line",
    "SpatialBatchDecision",
    "SpatialClassification",
    "SpatialContact",
    "SpatialContactLike",
    "SpatialFact",
    "SpatialFileClassification",
    "SpatialScene",
    "SpatialSignature",
    "SpatialState",
    "active_spatial_backend",
    "as_spatial_contacts",
    "build_scene",
    "candidate_signatures",
    "check_fact",
    "classify",
    "classify_batch",
    "classify_batch_codes",
    "classify_by_double_description",
    "classify_floats",
    "classify_spatial_chunks",
    "classify_spatial_file",
    "contact_kind",
    "contact_lemmas_violated",
    "decide_batch",
    "decide_configuration",
    "decide_rows",
    "exact_rank",
    "general_lemmas_violated",
    "infinity_candidates",
    "lineality_support",
    "load_spatial_states",
    "min_contacts_lower_bound",
    "normalised_rows",
    "planar_reduction",
    "planar_to_spatial",
    "render_spatial_report",
    "run_spatial_proofs",
    "search_infinity_witnesses",
    "search_witnesses",
    "signature_of_rows",
    "spatial_row",
    "spatial_row_expr",
    "spatial_row_function",
    "spatial_state",
    "spatial_table_rows",
    "spatial_twist",
    "translation_equalities",
    "translation_type_to_spatial",
    "twist_cones",
    "unit_plucker_rows",
    "verify_scene",
    "verify_spatial",
]
