"""Assembly Plan from Observation in space: spatial scene files and recognition.

The spatial sibling of :mod:`apo_sym.apo`: a scene file that says ``space: 3d``
(:doc:`/scenefile3d`) describes solids on two tables and the observed poses of each
part; :func:`load_spatial_scene_file` builds it exactly, and :func:`recognise_spatial`
finds each key frame's contacts and its spatial contact state (one of the 95 of
:mod:`apo_sym.spatial`).
"""

from __future__ import annotations

from .mesh_contacts import mesh_contacts
from .mesh_decomposition import MESH_PIECE_LIMIT, convex_decomposition, volume6
from .meshes import CUBE_OBJ, MESH_FACE_LIMIT, MESH_FILE_LIMIT, mesh_pieces, mesh_text_obj
from .spatial_building import (
    EXAMPLE_SPATIAL_SCENE,
    check_spatial_scene_data,
    load_spatial_scene_file,
    parse_spatial_scene_text,
    spatial_scene_from_data,
)
from .spatial_localisation import (
    SPATIAL_LOCALISATION_FLOOR,
    SPATIAL_LOCALISATION_ITERATIONS,
    SPATIAL_POSE_DENOMINATOR,
    ContactEquation,
    FloatPose,
    localise_spatial,
    rational_spatial_pose,
)
from .spatial_recognition import (
    MAX_SPATIAL_HYPOTHESES,
    SPATIAL_CONFIRM_TOLERANCE,
    SPATIAL_DEPTH_TOLERANCE,
    SPATIAL_NOISE_GATE,
    SpatialKeyFrame,
    recognise_spatial,
    recognise_spatial_frame,
    spatial_noise_reach,
)
from .spatial_rules import FACE_AXIS_TOLERANCE, FACE_NAMES, face_plane
from .spatial_schema import SPACE_3D, SPATIAL_SCENE_SCHEMA, is_spatial_scene
from .spatial_shapes import SHAPE_KEYS
from .spatial_spec import (
    SpatialObservation,
    SpatialObservedPose,
    SpatialPartSpec,
    SpatialSceneSpec,
    SpatialTableSpec,
)

__all__ = [
    "CUBE_OBJ",
    "EXAMPLE_SPATIAL_SCENE",
    "FACE_AXIS_TOLERANCE",
    "FACE_NAMES",
    "MAX_SPATIAL_HYPOTHESES",
    "MESH_FACE_LIMIT",
    "MESH_FILE_LIMIT",
    "MESH_PIECE_LIMIT",
    "SHAPE_KEYS",
    "SPACE_3D",
    "SPATIAL_CONFIRM_TOLERANCE",
    "SPATIAL_DEPTH_TOLERANCE",
    "SPATIAL_LOCALISATION_FLOOR",
    "SPATIAL_LOCALISATION_ITERATIONS",
    "SPATIAL_NOISE_GATE",
    "SPATIAL_POSE_DENOMINATOR",
    "SPATIAL_SCENE_SCHEMA",
    "ContactEquation",
    "FloatPose",
    "SpatialKeyFrame",
    "SpatialObservation",
    "SpatialObservedPose",
    "SpatialPartSpec",
    "SpatialSceneSpec",
    "SpatialTableSpec",
    "check_spatial_scene_data",
    "convex_decomposition",
    "face_plane",
    "is_spatial_scene",
    "load_spatial_scene_file",
    "localise_spatial",
    "mesh_contacts",
    "mesh_pieces",
    "mesh_text_obj",
    "parse_spatial_scene_text",
    "rational_spatial_pose",
    "recognise_spatial",
    "recognise_spatial_frame",
    "spatial_noise_reach",
    "spatial_scene_from_data",
    "volume6",
]
