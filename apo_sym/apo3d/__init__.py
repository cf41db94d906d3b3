"""Assembly Plan from Observation in space: spatial scene files and recognition.

The spatial sibling of :mod:`apo_sym.apo`: a scene file that says ``space: 3d``
(:doc:`/scenefile3d`) describes solids on two tables and the observed poses of each
part; :func:`load_spatial_scene_file` builds it exactly, and :func:`recognise_spatial`
finds each key frame's contacts and its spatial contact state (one of the 95 of
:mod:`apo_sym.spatial`); :func:`plan_spatial_scene` plans the assembly — the task
model over the spatial transition graph, the six-axis program and its exact check
(:doc:`/planning3d`).
"""

from __future__ import annotations

from .mesh_contacts import mesh_contacts
from .mesh_decomposition import MESH_PIECE_LIMIT, convex_decomposition, volume6
from .mesh_files import check_obj, check_stl, stl_is_binary
from .meshes import CUBE_OBJ, MESH_FACE_LIMIT, MESH_FILE_LIMIT, mesh_pieces, mesh_text_obj
from .spatial_building import (
    EXAMPLE_SPATIAL_SCENE,
    check_spatial_scene_data,
    load_spatial_scene_file,
    parse_spatial_scene_text,
    spatial_scene_from_data,
)
from .spatial_edges import (
    SPATIAL_GRAPH_FILE,
    SpatialEdge,
    SpatialSkipped,
    spatial_edge,
    spatial_edges,
    spatial_skipped,
    spatial_skipped_outcome,
)
from .spatial_execution import (
    EXECUTION_DEVIATION_FLOOR,
    GRASP_TOLERANCE,
    SPATIAL_PENETRATION_ALLOWANCE,
    SPATIAL_POSE_TOLERANCE,
    SpatialExecutionReport,
    check_spatial_plan,
)
from .spatial_kept import contact_mode, stays_tight
from .spatial_localisation import (
    SPATIAL_LOCALISATION_FLOOR,
    SPATIAL_LOCALISATION_ITERATIONS,
    SPATIAL_POSE_DENOMINATOR,
    ContactEquation,
    FloatPose,
    localise_spatial,
    rational_spatial_pose,
)
from .spatial_motions import (
    SpatialMotion,
    bodies_within,
    motion_between,
    motion_is_free,
    penetrating_share,
    screw_reach,
    screw_sample,
)
from .spatial_plan import (
    APPROACH_DISTANCE,
    DETACH_DISTANCE,
    NEAR_FACTOR,
    SAFE_CLEARANCE,
    plan_spatial_task_model,
)
from .spatial_planning import SpatialPlan, plan_spatial_scene
from .spatial_program import build_spatial_program, quaternion_of, tool_pose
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
from .spatial_report import (
    SPATIAL_PLAN_SCHEMA,
    SPATIAL_PLAN_SCHEMA_VERSION,
    spatial_plan_lines,
    spatial_plan_report,
)
from .spatial_rules import FACE_AXIS_TOLERANCE, FACE_NAMES, face_plane
from .spatial_schema import SPACE_3D, SPATIAL_SCENE_SCHEMA, is_spatial_scene
from .spatial_shapes import SHAPE_KEYS
from .spatial_spec import (
    SpatialObservation,
    SpatialObservedPose,
    SpatialPartSpec,
    SpatialRobotSpec,
    SpatialSceneSpec,
    SpatialTableSpec,
)
from .spatial_starter import EXAMPLE_SPATIAL_STARTER
from .spatial_taskmodel import (
    SpatialBasis,
    SpatialGlobalMove,
    SpatialPartTask,
    SpatialStep,
    SpatialTaskModel,
    table_pose,
)

__all__ = [
    "APPROACH_DISTANCE",
    "CUBE_OBJ",
    "DETACH_DISTANCE",
    "EXAMPLE_SPATIAL_SCENE",
    "EXAMPLE_SPATIAL_STARTER",
    "EXECUTION_DEVIATION_FLOOR",
    "FACE_AXIS_TOLERANCE",
    "FACE_NAMES",
    "GRASP_TOLERANCE",
    "MAX_SPATIAL_HYPOTHESES",
    "MESH_FACE_LIMIT",
    "MESH_FILE_LIMIT",
    "MESH_PIECE_LIMIT",
    "NEAR_FACTOR",
    "SAFE_CLEARANCE",
    "SHAPE_KEYS",
    "SPACE_3D",
    "SPATIAL_CONFIRM_TOLERANCE",
    "SPATIAL_DEPTH_TOLERANCE",
    "SPATIAL_GRAPH_FILE",
    "SPATIAL_LOCALISATION_FLOOR",
    "SPATIAL_LOCALISATION_ITERATIONS",
    "SPATIAL_NOISE_GATE",
    "SPATIAL_PENETRATION_ALLOWANCE",
    "SPATIAL_PLAN_SCHEMA",
    "SPATIAL_PLAN_SCHEMA_VERSION",
    "SPATIAL_POSE_DENOMINATOR",
    "SPATIAL_POSE_TOLERANCE",
    "SPATIAL_SCENE_SCHEMA",
    "ContactEquation",
    "FloatPose",
    "SpatialBasis",
    "SpatialEdge",
    "SpatialExecutionReport",
    "SpatialGlobalMove",
    "SpatialKeyFrame",
    "SpatialMotion",
    "SpatialObservation",
    "SpatialObservedPose",
    "SpatialPartSpec",
    "SpatialPartTask",
    "SpatialPlan",
    "SpatialRobotSpec",
    "SpatialSceneSpec",
    "SpatialSkipped",
    "SpatialStep",
    "SpatialTableSpec",
    "SpatialTaskModel",
    "bodies_within",
    "build_spatial_program",
    "check_obj",
    "check_spatial_plan",
    "check_spatial_scene_data",
    "check_stl",
    "contact_mode",
    "convex_decomposition",
    "face_plane",
    "is_spatial_scene",
    "load_spatial_scene_file",
    "localise_spatial",
    "mesh_contacts",
    "mesh_pieces",
    "mesh_text_obj",
    "motion_between",
    "motion_is_free",
    "parse_spatial_scene_text",
    "penetrating_share",
    "plan_spatial_scene",
    "plan_spatial_task_model",
    "quaternion_of",
    "rational_spatial_pose",
    "recognise_spatial",
    "recognise_spatial_frame",
    "screw_reach",
    "screw_sample",
    "spatial_edge",
    "spatial_edges",
    "spatial_noise_reach",
    "spatial_plan_lines",
    "spatial_plan_report",
    "spatial_scene_from_data",
    "spatial_skipped",
    "spatial_skipped_outcome",
    "stays_tight",
    "stl_is_binary",
    "table_pose",
    "tool_pose",
    "volume6",
]
