"""Polyhedral geometry in space: exact poses, convex polyhedra and solids, contacts, sweeps.

The spatial sibling of :mod:`apo_sym.geometry`: a :class:`SpatialPose` is an exact
rigid motion (rational rotation matrix and translation), a :class:`Solid` a union of
exact :class:`ConvexPolyhedron` pieces, and :func:`detect_contacts` finds the contacts
of a moving solid with a fixed one, exactly, as the point contacts that
:func:`apo_sym.spatial.classify` takes.
"""

from __future__ import annotations

from .contacts import Feature, SpatialDetectedContact, detect_contacts
from .penetration import (
    Penetration,
    candidate_axes,
    penetrates,
    penetration,
    penetration_depth,
)
from .polyhedra import (
    MAX_HULL_POINTS,
    ConvexPolyhedron,
    Face,
    Solid,
    as_solid,
    box,
    common_integer_vertices,
    convex_hull,
    prism,
)
from .polynomials import count_real_roots, nonnegative_on
from .poses import POSE_DENOMINATOR, ROTATION_MATRIX_TOLERANCE, Matrix3, SpatialPose, Vector3
from .screw_depth import (
    DEPTH_PROOF_AXES,
    MAX_DEPTH_PROOF_DEPTH,
    MAX_DEPTH_PROOF_INTERVALS,
    ScrewDepthProof,
    screw_depth_within,
)
from .sweep import (
    ATAN_ENCLOSURE_TOLERANCE,
    MAX_SWEEP_DEPTH,
    MAX_SWEEP_INTERVALS,
    SCREW_MAGNITUDE_LIMIT,
    SCREW_PATHS,
    SWEEP_RATIO_DENOMINATOR,
    Screw,
    screw_is_free,
    screw_motion_is_free,
    swept_by_translation,
    translation_is_free,
    translation_vector,
)
from .turning import turning_plane_separates

__all__ = [
    "ATAN_ENCLOSURE_TOLERANCE",
    "DEPTH_PROOF_AXES",
    "MAX_DEPTH_PROOF_DEPTH",
    "MAX_DEPTH_PROOF_INTERVALS",
    "MAX_HULL_POINTS",
    "MAX_SWEEP_DEPTH",
    "MAX_SWEEP_INTERVALS",
    "POSE_DENOMINATOR",
    "ROTATION_MATRIX_TOLERANCE",
    "SCREW_MAGNITUDE_LIMIT",
    "SCREW_PATHS",
    "SWEEP_RATIO_DENOMINATOR",
    "ConvexPolyhedron",
    "Face",
    "Feature",
    "Matrix3",
    "Penetration",
    "Screw",
    "ScrewDepthProof",
    "Solid",
    "SpatialDetectedContact",
    "SpatialPose",
    "Vector3",
    "as_solid",
    "box",
    "candidate_axes",
    "common_integer_vertices",
    "convex_hull",
    "count_real_roots",
    "detect_contacts",
    "nonnegative_on",
    "penetrates",
    "penetration",
    "penetration_depth",
    "prism",
    "screw_depth_within",
    "screw_is_free",
    "screw_motion_is_free",
    "swept_by_translation",
    "translation_is_free",
    "translation_vector",
    "turning_plane_separates",
]
