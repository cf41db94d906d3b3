"""The transition graph: witness scenes, derivation by the motion model, the graph and
its queries, its files, motion macros and the comparison page.
"""

from __future__ import annotations

from .derivation import (
    DETACH_STEP,
    MAX_SLIDE_EVENTS,
    MOTION_MODEL,
    ROTATION_HALF_TAN,
    RUN_OFF_OVERSHOOT,
    Outcome,
    Validation,
    outcomes,
    validate_graph,
)
from .formats import (
    load_transitions,
    to_dot,
    write_graphml,
    write_transitions_json,
)
from .graph import (
    EdgeStep,
    assembly_path,
    contract_nodes,
    disassembly_path,
    macro_order,
    merged_nodes,
    transition_graph,
)
from .macros import (
    Macro,
    macro_for_edge,
    macro_from_outcome,
    macro_table,
    procedure_graph,
)
from .page import (
    PAPER_FIGURE_22,
    comparison_page,
    write_comparison_page,
)
from .spatial_audit import (
    audit_spatial_transitions,
    check_model_motion,
)
from .spatial_certificate import (
    SPATIAL_TRANSITIONS_FILE,
    load_spatial_transitions,
    motion_json,
    run_spatial_transitions,
    spatial_transitions_certificate,
    verify_spatial_transitions,
    write_spatial_transitions,
)
from .spatial_cones import (
    ConeFace,
    cone_faces,
    cone_generators,
)
from .spatial_derivation import (
    SPATIAL_AMOUNT,
    SPATIAL_MOTION_MODEL,
    SpatialOutcome,
    screw_verdict,
    spatial_outcomes,
)
from .spatial_execution import (
    SCREW_SWEEP_SAMPLES,
    SEPARATION_FILTER_TOLERANCE,
    execute_outcome,
    interiors_meet,
)
from .spatial_formats import (
    spatial_table,
    spatial_to_dot,
)
from .spatial_graph import (
    Execution,
    Executor,
    SpatialGraph,
    SpatialTransition,
    spatial_level,
    spatial_transition_graph,
)
from .spatial_isolated import (
    motion_census,
    states_without_edges,
)
from .spatial_macros import (
    SpatialMacro,
    spatial_macro,
    spatial_macro_from_json,
    spatial_macro_table,
)
from .spatial_motion import (
    SceneContact,
    SceneGeometry,
    SpatialMotion,
    exit_time,
    moved_contact,
    second_order,
)
from .spatial_page import (
    SPATIAL_CHOICES,
    spatial_transitions_page,
)
from .spatial_relation import (
    planar_labels,
    planar_relation,
)
from .spatial_scenes import (
    EXTRA_SCENES_PER_STATE,
    NATURAL_BOX,
    ExtraScene,
    embedded_planar_scenes,
    extra_scenes,
    natural_scenes,
    scene_from_bodies,
)
from .witnesses import (
    WITNESS_SCENES,
    WitnessScene,
    place_scene,
    sampled_witness_scenes,
)

__all__ = [
    "DETACH_STEP",
    "EXTRA_SCENES_PER_STATE",
    "MAX_SLIDE_EVENTS",
    "MOTION_MODEL",
    "NATURAL_BOX",
    "PAPER_FIGURE_22",
    "ROTATION_HALF_TAN",
    "RUN_OFF_OVERSHOOT",
    "SCREW_SWEEP_SAMPLES",
    "SEPARATION_FILTER_TOLERANCE",
    "SPATIAL_AMOUNT",
    "SPATIAL_CHOICES",
    "SPATIAL_MOTION_MODEL",
    "SPATIAL_TRANSITIONS_FILE",
    "WITNESS_SCENES",
    "ConeFace",
    "EdgeStep",
    "Execution",
    "Executor",
    "ExtraScene",
    "Macro",
    "Outcome",
    "SceneContact",
    "SceneGeometry",
    "SpatialGraph",
    "SpatialMacro",
    "SpatialMotion",
    "SpatialOutcome",
    "SpatialTransition",
    "Validation",
    "WitnessScene",
    "assembly_path",
    "audit_spatial_transitions",
    "check_model_motion",
    "comparison_page",
    "cone_faces",
    "cone_generators",
    "contract_nodes",
    "disassembly_path",
    "embedded_planar_scenes",
    "execute_outcome",
    "exit_time",
    "extra_scenes",
    "interiors_meet",
    "load_spatial_transitions",
    "load_transitions",
    "macro_for_edge",
    "macro_from_outcome",
    "macro_order",
    "macro_table",
    "merged_nodes",
    "motion_census",
    "motion_json",
    "moved_contact",
    "natural_scenes",
    "outcomes",
    "place_scene",
    "planar_labels",
    "planar_relation",
    "procedure_graph",
    "run_spatial_transitions",
    "sampled_witness_scenes",
    "scene_from_bodies",
    "screw_verdict",
    "second_order",
    "spatial_level",
    "spatial_macro",
    "spatial_macro_from_json",
    "spatial_macro_table",
    "spatial_outcomes",
    "spatial_table",
    "spatial_to_dot",
    "spatial_transition_graph",
    "spatial_transitions_certificate",
    "spatial_transitions_page",
    "states_without_edges",
    "to_dot",
    "transition_graph",
    "validate_graph",
    "verify_spatial_transitions",
    "write_comparison_page",
    "write_graphml",
    "write_spatial_transitions",
    "write_transitions_json",
]
