"""Polygon geometry: poses, parts and scenes, contact detection and finite motions."""

from __future__ import annotations

from .poses import (
    ROTATION_ANGLE_TOLERANCE,
    PoseTuple,
    apply_pose,
    compose,
    interpolate_rotation,
    invert,
    is_rotation,
    normalise_angle,
    rotate_about,
    rotation_between,
)
from .scene import (
    AREA_TOLERANCE,
    CONTACT_DISTANCE_TOLERANCE,
    NORMAL_ANGLE_TOLERANCE,
    DetectedContact,
    Part,
    Pose,
    Scene,
    detect_contacts,
)
from .simulate import (
    MAX_SWEEP_SAMPLES,
    PENETRATION_AREA_TOLERANCE,
    SWEEP_CHORD_TOLERANCE,
    MotionResult,
    Rotation,
    Translation,
    execute,
    move,
    penetration_area,
    sweep_penetration_area,
)

__all__ = [
    "AREA_TOLERANCE",
    "CONTACT_DISTANCE_TOLERANCE",
    "MAX_SWEEP_SAMPLES",
    "NORMAL_ANGLE_TOLERANCE",
    "PENETRATION_AREA_TOLERANCE",
    "ROTATION_ANGLE_TOLERANCE",
    "SWEEP_CHORD_TOLERANCE",
    "DetectedContact",
    "MotionResult",
    "Part",
    "Pose",
    "PoseTuple",
    "Rotation",
    "Scene",
    "Translation",
    "apply_pose",
    "compose",
    "detect_contacts",
    "execute",
    "interpolate_rotation",
    "invert",
    "is_rotation",
    "move",
    "normalise_angle",
    "penetration_area",
    "rotate_about",
    "rotation_between",
    "sweep_penetration_area",
]
