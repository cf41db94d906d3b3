"""apo_sym: exact planar contact-state analysis by polyhedral convex cones.

The public API is re-exported here from the modules' ``__all__`` lists.
"""

from __future__ import annotations

from . import (
    certificates,
    classification,
    cone,
    contact,
    decision,
    enumeration,
    errors,
    execution,
    freedom,
    localisation,
    macros,
    numeric,
    plan,
    poses,
    proof_report,
    rational,
    robot,
    scene,
    scenefile,
    simulate,
    states,
    transition_page,
    transitions,
    witness_scenes,
)
from .certificates import *  # noqa: F403
from .classification import *  # noqa: F403
from .cone import *  # noqa: F403
from .contact import *  # noqa: F403
from .decision import *  # noqa: F403
from .enumeration import *  # noqa: F403
from .errors import *  # noqa: F403
from .execution import *  # noqa: F403
from .freedom import *  # noqa: F403
from .localisation import *  # noqa: F403
from .macros import *  # noqa: F403
from .numeric import *  # noqa: F403
from .plan import *  # noqa: F403
from .poses import *  # noqa: F403
from .proof_report import *  # noqa: F403
from .rational import *  # noqa: F403
from .robot import *  # noqa: F403
from .scene import *  # noqa: F403
from .scenefile import *  # noqa: F403
from .simulate import *  # noqa: F403
from .states import *  # noqa: F403
from .transition_page import *  # noqa: F403
from .transitions import *  # noqa: F403
from .witness_scenes import *  # noqa: F403

__version__ = "0.1.0"

__all__ = [
    *certificates.__all__,
    *classification.__all__,
    *cone.__all__,
    *contact.__all__,
    *decision.__all__,
    *enumeration.__all__,
    *errors.__all__,
    *execution.__all__,
    *freedom.__all__,
    *localisation.__all__,
    *macros.__all__,
    *numeric.__all__,
    *plan.__all__,
    *poses.__all__,
    *proof_report.__all__,
    *rational.__all__,
    *robot.__all__,
    *scene.__all__,
    *scenefile.__all__,
    *simulate.__all__,
    *states.__all__,
    *transition_page.__all__,
    *transitions.__all__,
    *witness_scenes.__all__,
]
