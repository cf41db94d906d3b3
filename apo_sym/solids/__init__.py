"""Polyhedral geometry in space: exact poses, convex polyhedra and solids, contacts, sweeps.

The spatial sibling of :mod:`apo_sym.geometry`: a :class:`SpatialPose` is an exact
rigid motion (rational rotation matrix and translation), a :class:`Solid` a union of
exact :class:`ConvexPolyhedron` pieces, and :func:`detect_contacts` finds the contacts
of a moving solid with a fixed one, exactly, as the point contacts that
:func:`apo_sym.spatial.classify` takes.
"""

from __future__ import annotations

from .contacts import Feature, SpatialDetectedContact, detect_contacts
from .polyhedra import (
    MAX_HULL_POINTS,
    ConvexPolyhedron,
    Face,
    Solid,
    as_solid,
    box,
    convex_hull,
    prism,
)
from .poses import POSE_DENOMINATOR, ROTATION_MATRIX_TOLERANCE, Matrix3, SpatialPose, Vector3

__all__ = [
    "MAX_HULL_POINTS",
    "POSE_DENOMINATOR",
    "ROTATION_MATRIX_TOLERANCE",
    "ConvexPolyhedron",
    "Face",
    "Feature",
    "Matrix3",
    "Solid",
    "SpatialDetectedContact",
    "SpatialPose",
    "Vector3",
    "as_solid",
    "box",
    "convex_hull",
    "detect_contacts",
    "prism",
]
