"""apo_sym: exact contact-state analysis by polyhedral convex cones, and APO planning.

The top-level namespace holds what a README user calls; everything else is
imported from its subpackage, one per domain, in the order data flows:

``errors``, ``exact`` → ``core`` → ``proofs``, ``geometry`` → ``transitions`` →
``apo`` → ``robot``; ``viz`` and ``cli`` on top.

Names load on first use (PEP 562), so ``import apo_sym`` imports none of sympy,
shapely, networkx, jsonschema, yaml or matplotlib.

>>> import apo_sym
>>> apo_sym.classify([((0, 0), (0, 1)), ((3, 0), (0, 1))]).name
'A1'
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from .errors import (
    ApoSymError,
    InexactInputError,
    InputFileError,
    InvalidContactError,
    InvalidInputError,
    OutputError,
    PlanningError,
    SceneFileError,
    VerificationError,
)

if TYPE_CHECKING:  # the lazy names of _LAZY, for type checkers and editors (never run)
    from .apo import check_plan as check_plan
    from .apo import load_scene_file as load_scene_file
    from .apo import plan_scene as plan_scene
    from .apo3d import plan_spatial_scene as plan_spatial_scene
    from .core import STATE_TABLE as STATE_TABLE
    from .core import Classification as Classification
    from .core import Cone as Cone
    from .core import Contact as Contact
    from .core import State as State
    from .core import classify as classify
    from .core import classify_batch as classify_batch
    from .core import freedom_of as freedom_of
    from .core import polyhedral_cone as polyhedral_cone
    from .geometry import Part as Part
    from .geometry import Pose as Pose
    from .geometry import Scene as Scene
    from .modes import contact_modes as contact_modes
    from .proofs import verify_certificates as verify_certificates
    from .transitions import assembly_path as assembly_path
    from .transitions import transition_graph as transition_graph

__version__ = "0.1.0"

#: Each public name and the subpackage it is loaded from.
_LAZY = {
    "Classification": "core",
    "Cone": "core",
    "Contact": "core",
    "STATE_TABLE": "core",
    "State": "core",
    "classify": "core",
    "classify_batch": "core",
    "contact_modes": "modes",
    "freedom_of": "core",
    "polyhedral_cone": "core",
    "verify_certificates": "proofs",
    "Part": "geometry",
    "Pose": "geometry",
    "Scene": "geometry",
    "assembly_path": "transitions",
    "transition_graph": "transitions",
    "check_plan": "apo",
    "load_scene_file": "apo",
    "plan_scene": "apo",
    "plan_spatial_scene": "apo3d",
}

__all__ = [
    "ApoSymError",
    "InexactInputError",
    "InputFileError",
    "InvalidContactError",
    "InvalidInputError",
    "OutputError",
    "PlanningError",
    "SceneFileError",
    "VerificationError",
    *sorted(_LAZY),
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
        globals()[name] = value  # later look-ups skip this hook
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
