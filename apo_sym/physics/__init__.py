"""Closed-loop execution of robot programs in the MuJoCo physics engine.

The kinematic check (:mod:`apo_sym.apo.execution`) proves a program free of
penetration; this layer runs it against physics: parts with mass and friction,
soft contacts, a gripper that holds by a weld, and controllers that use the wrist's
force sensor where the plan's macros ask for feedback.  It is the only part of
apo_sym that imports ``mujoco`` (headless: nothing is rendered, so no display or
OpenGL setting is needed; pictures are drawn by :mod:`apo_sym.viz` from the
recorded states).

* :mod:`~apo_sym.physics.model` -- the MJCF model of a planned scene, built in code;
  :mod:`~apo_sym.physics.pieces` -- the convex pieces of a part.
* :mod:`~apo_sym.physics.world` -- the running simulation: the tool's command, the
  wrist sensor, what is watched and recorded.
* :mod:`~apo_sym.physics.controllers` -- position moves, guarded moves, compliant
  slides and rotations, each written once.
* :mod:`~apo_sym.physics.schedule` -- which plan step each command executes and
  which controller runs it.
* :mod:`~apo_sym.physics.run` -- :func:`run_physics`, the verdicts; its report in
  :mod:`~apo_sym.physics.report`.
* :mod:`~apo_sym.physics.uncertainty` and :mod:`~apo_sym.physics.trials` --
  starts perturbed within the scene's observation noise, success rates.

>>> from apo_sym.apo.plan import plan_scene
>>> from apo_sym.apo.scenefile import scene_from_data, EXAMPLE_MINIMAL_SCENE
>>> report = run_physics(plan_scene(scene_from_data(EXAMPLE_MINIMAL_SCENE)))
>>> report.ok, report.failure
(True, None)
"""

from __future__ import annotations

from .controllers import (
    CONTROLLERS,
    ControlOutcome,
    Path,
    compliant_rotation,
    compliant_slide,
    guarded_move,
    line,
    position_move,
    turn,
)
from .friction import body_friction, pair_friction, table_friction
from .model import BuiltModel, build_model, fixture_names, initial_data, storage_poses
from .parameters import (
    CONTACT_PRESENCE_TOLERANCE,
    INCH,
    KNOCK_TOLERANCE,
    MAX_CONTROL_PERIOD,
    MAX_STEPS_PER_SECOND,
    PENETRATION_TOLERANCE,
    POSE_TOLERANCE,
    RESIST_TOLERANCE,
    REST_HEIGHT_TOLERANCE,
    PhysicsParameters,
)
from .pieces import CONVEXITY_TOLERANCE, convex_pieces, prism_vertices
from .report import PHYSICS_SCHEMA, PLAN_PHYSICS_SCHEMA, PartVerdict, PhysicsReport, StepVerdict
from .run import run_physics
from .schedule import (
    SAME_LINE_ANGLE_TOLERANCE,
    SAME_LINE_TOLERANCE,
    PlannedContact,
    PlannedStep,
    controller_for,
    macro_controllers,
    plan_schedule,
)
from .trials import SuccessRate, success_rate
from .uncertainty import noise_allowance, perturbed_starts
from .world import BodyContact, Trajectory, Watch, World

__all__ = [
    "CONTACT_PRESENCE_TOLERANCE",
    "CONTROLLERS",
    "CONVEXITY_TOLERANCE",
    "INCH",
    "KNOCK_TOLERANCE",
    "MAX_CONTROL_PERIOD",
    "MAX_STEPS_PER_SECOND",
    "PENETRATION_TOLERANCE",
    "PHYSICS_SCHEMA",
    "PLAN_PHYSICS_SCHEMA",
    "POSE_TOLERANCE",
    "RESIST_TOLERANCE",
    "REST_HEIGHT_TOLERANCE",
    "SAME_LINE_ANGLE_TOLERANCE",
    "SAME_LINE_TOLERANCE",
    "BodyContact",
    "BuiltModel",
    "ControlOutcome",
    "PartVerdict",
    "Path",
    "PhysicsParameters",
    "PhysicsReport",
    "PlannedContact",
    "PlannedStep",
    "StepVerdict",
    "SuccessRate",
    "Trajectory",
    "Watch",
    "World",
    "body_friction",
    "build_model",
    "compliant_rotation",
    "compliant_slide",
    "controller_for",
    "convex_pieces",
    "fixture_names",
    "guarded_move",
    "initial_data",
    "line",
    "macro_controllers",
    "noise_allowance",
    "pair_friction",
    "perturbed_starts",
    "plan_schedule",
    "position_move",
    "prism_vertices",
    "run_physics",
    "storage_poses",
    "success_rate",
    "table_friction",
    "turn",
]
