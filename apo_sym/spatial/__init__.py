"""Spatial contact states: 3-D point contacts, 6-D rows, classification into states.

A contact in R³ gives the row ``(n, p × n)`` (derived in :mod:`apo_sym.spatial.screw`);
the state is the pair of face-dimension sets of ``A* ⊂ R⁶`` and ``A* ∩ T ⊂ R³``.
The partition into states is proved by ``apo-sym prove --spatial``.
"""

from __future__ import annotations

from .classification import (
    SpatialClassification,
    classify,
    classify_by_double_description,
    exact_rank,
    lineality_support,
    signature_of_rows,
)
from .contact import SpatialContact, SpatialContactLike, as_spatial_contacts, spatial_row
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

__all__ = [
    "CONTACT_LEMMAS",
    "GENERAL_LEMMAS",
    "SPATIAL_STATES",
    "TRANSLATION_LETTERS",
    "SpatialClassification",
    "SpatialContact",
    "SpatialContactLike",
    "SpatialSignature",
    "SpatialState",
    "as_spatial_contacts",
    "candidate_signatures",
    "classify",
    "classify_by_double_description",
    "contact_lemmas_violated",
    "exact_rank",
    "general_lemmas_violated",
    "lineality_support",
    "planar_to_spatial",
    "signature_of_rows",
    "spatial_row",
    "spatial_state",
    "translation_type_to_spatial",
]
