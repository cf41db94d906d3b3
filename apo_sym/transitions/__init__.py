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
from .witnesses import (
    WITNESS_SCENES,
    WitnessScene,
    place_scene,
    sampled_witness_scenes,
)

__all__ = [
    "DETACH_STEP",
    "MAX_SLIDE_EVENTS",
    "MOTION_MODEL",
    "PAPER_FIGURE_22",
    "ROTATION_HALF_TAN",
    "RUN_OFF_OVERSHOOT",
    "WITNESS_SCENES",
    "EdgeStep",
    "Macro",
    "Outcome",
    "Validation",
    "WitnessScene",
    "assembly_path",
    "comparison_page",
    "contract_nodes",
    "disassembly_path",
    "load_transitions",
    "macro_for_edge",
    "macro_from_outcome",
    "macro_order",
    "macro_table",
    "merged_nodes",
    "outcomes",
    "place_scene",
    "procedure_graph",
    "sampled_witness_scenes",
    "to_dot",
    "transition_graph",
    "validate_graph",
    "write_comparison_page",
    "write_graphml",
    "write_transitions_json",
]
