"""Robot programs: the command model and its dialects (RobotWorld, JSON)."""

from __future__ import annotations

from .program import (
    ANGLE_RESOLUTION,
    EMITTERS,
    OPS,
    STEP_DECIMALS,
    STEPPER_RESOLUTION,
    Command,
    Program,
    Section,
    approachs,
    close,
    emit,
    emit_json,
    emit_robotworld,
    moves,
    open_,
    parse_robotworld,
    program_from_json,
    program_step,
    program_to_json,
    rotates,
)

__all__ = [
    "ANGLE_RESOLUTION",
    "EMITTERS",
    "OPS",
    "STEPPER_RESOLUTION",
    "STEP_DECIMALS",
    "Command",
    "Program",
    "Section",
    "approachs",
    "close",
    "emit",
    "emit_json",
    "emit_robotworld",
    "moves",
    "open_",
    "parse_robotworld",
    "program_from_json",
    "program_step",
    "program_to_json",
    "rotates",
]
