"""Assembly Plan from Observation: scene files, localisation, recognition,
the task model, workspace paths, program building, the execution check and the
plan's self-describing JSON report.
"""

from __future__ import annotations

from .execution import (
    EXECUTION_POSE_TOLERANCE,
    ExecutionReport,
    check_plan,
    run_program,
)
from .localisation import (
    LOCALISATION_FLOOR,
    LOCALISATION_MAX_ITERATIONS,
    LOCALISATION_STALL_STEPS,
    LOCALISATION_TOLERANCE,
    POSE_DENOMINATOR,
    PointOnLine,
    contact_residuals,
    correction_cost,
    localise,
    rational_pose,
)
from .motions import (
    CONFIRM_DEPTH_TOLERANCE,
    DEFAULT_APPROACH_DISTANCE,
    DETACH_DISTANCE,
    PENETRATION_DEPTH_TOLERANCE,
)
from .plan import LIFT_MACRO, plan_scene
from .program import HOME, build_program
from .recognition import (
    CONTACT_CONFIRM_TOLERANCE,
    MAX_CONTACT_HYPOTHESES,
    NEAR_STATE_FACTOR,
    NOISE_GATE,
    RECOGNITION_DEPTH_TOLERANCE,
    KeyFrame,
    NearReading,
    candidate_distance,
    contact_candidates,
    merge_coincident,
    noise_bounds,
    recognise,
)
from .report import (
    PLAN_FORMAT,
    PLAN_SCHEMA,
    PLAN_SCHEMA_VERSION,
    REPORT_DIGITS,
    error_object,
    plan_report,
)
from .scene_building import check_scene_data, load_scene_file, parse_scene_text, scene_from_data
from .scene_checks import STORAGE_OVERLAP_TOLERANCE, scene_problems
from .scene_reading import (
    SCENE_DECIMALS_LIMIT,
    SCENE_NUMBER_DIGITS,
    SCENE_SIZE_LIMIT,
    SCENE_VALUES_LIMIT,
    read_scene_data,
)
from .scene_rules import SNAP_SLAB_TOLERANCE, TURN_START_TOLERANCE
from .scene_schema import ANGLE_UNITS, LENGTH_UNITS, MM_PER_INCH, SCENE_FORMAT, SCENE_SCHEMA
from .scene_shapes import (
    EDGE_AXIS_TOLERANCE,
    REGULAR_POLYGON_DENOMINATOR,
    edge_of,
    regular_polygon_points,
)
from .scene_spec import (
    Fixture,
    Grasp,
    Observation,
    ObservationNoise,
    ObservedPose,
    PartSpec,
    RobotSpec,
    SceneSpec,
    TableSpec,
)
from .scenefile import EXAMPLE_MINIMAL_SCENE, EXAMPLE_STARTER_SCENE
from .tables import robot_to_table, table_fixtures, table_origin, table_to_robot
from .taskmodel import Basis, GlobalMove, PartTask, Stage, Step, TaskModel, transition_options
from .workspace import GLOBAL_CLEARANCE, global_path, grasp_reach, workspace_obstacles

__all__ = [
    "ANGLE_UNITS",
    "CONFIRM_DEPTH_TOLERANCE",
    "CONTACT_CONFIRM_TOLERANCE",
    "DEFAULT_APPROACH_DISTANCE",
    "DETACH_DISTANCE",
    "EDGE_AXIS_TOLERANCE",
    "EXAMPLE_MINIMAL_SCENE",
    "EXAMPLE_STARTER_SCENE",
    "EXECUTION_POSE_TOLERANCE",
    "GLOBAL_CLEARANCE",
    "HOME",
    "LENGTH_UNITS",
    "LIFT_MACRO",
    "LOCALISATION_FLOOR",
    "LOCALISATION_MAX_ITERATIONS",
    "LOCALISATION_STALL_STEPS",
    "LOCALISATION_TOLERANCE",
    "MAX_CONTACT_HYPOTHESES",
    "MM_PER_INCH",
    "NEAR_STATE_FACTOR",
    "NOISE_GATE",
    "PENETRATION_DEPTH_TOLERANCE",
    "PLAN_FORMAT",
    "PLAN_SCHEMA",
    "PLAN_SCHEMA_VERSION",
    "POSE_DENOMINATOR",
    "RECOGNITION_DEPTH_TOLERANCE",
    "REGULAR_POLYGON_DENOMINATOR",
    "REPORT_DIGITS",
    "SCENE_DECIMALS_LIMIT",
    "SCENE_FORMAT",
    "SCENE_NUMBER_DIGITS",
    "SCENE_SCHEMA",
    "SCENE_SIZE_LIMIT",
    "SCENE_VALUES_LIMIT",
    "SNAP_SLAB_TOLERANCE",
    "STORAGE_OVERLAP_TOLERANCE",
    "TURN_START_TOLERANCE",
    "Basis",
    "ExecutionReport",
    "Fixture",
    "GlobalMove",
    "Grasp",
    "KeyFrame",
    "NearReading",
    "Observation",
    "ObservationNoise",
    "ObservedPose",
    "PartSpec",
    "PartTask",
    "PointOnLine",
    "RobotSpec",
    "SceneSpec",
    "Stage",
    "Step",
    "TableSpec",
    "TaskModel",
    "build_program",
    "candidate_distance",
    "check_plan",
    "check_scene_data",
    "contact_candidates",
    "contact_residuals",
    "correction_cost",
    "edge_of",
    "error_object",
    "global_path",
    "grasp_reach",
    "load_scene_file",
    "localise",
    "merge_coincident",
    "noise_bounds",
    "parse_scene_text",
    "plan_report",
    "plan_scene",
    "rational_pose",
    "read_scene_data",
    "recognise",
    "regular_polygon_points",
    "robot_to_table",
    "run_program",
    "scene_from_data",
    "scene_problems",
    "table_fixtures",
    "table_origin",
    "table_to_robot",
    "transition_options",
    "workspace_obstacles",
]
