"""The 3-D planner's entry point: task model, six-axis program and execution check.

:func:`plan_spatial_scene` is the spatial :func:`apo_sym.apo.plan_scene`: it
recognises and instantiates the task model
(:func:`~apo_sym.apo3d.spatial_plan.plan_spatial_task_model`), writes the six-axis
program (:func:`~apo_sym.apo3d.build_spatial_program`) and, unless ``check=False``,
runs it on the exact solids (:func:`~apo_sym.apo3d.check_spatial_plan`).
"""

from __future__ import annotations

from dataclasses import dataclass
from decimal import Decimal
from pathlib import Path

from apo_sym.apo3d.spatial_execution import SpatialExecutionReport, check_spatial_plan
from apo_sym.apo3d.spatial_plan import plan_spatial_task_model
from apo_sym.apo3d.spatial_program import build_spatial_program
from apo_sym.apo3d.spatial_spec import SpatialSceneSpec
from apo_sym.apo3d.spatial_taskmodel import SpatialTaskModel
from apo_sym.robot.program import Program

__all__ = ["SpatialPlan", "plan_spatial_scene"]


@dataclass(frozen=True)
class SpatialPlan:
    """A planned spatial scene: the task model, the program and the check's report
    (None when the check was not run)."""

    model: SpatialTaskModel
    program: Program
    execution: SpatialExecutionReport | None


def plan_spatial_scene(
    spec: SpatialSceneSpec,
    *,
    strict: bool = False,
    check: bool = True,
    step: Decimal | None = None,
    graph: str | Path | None = None,
) -> SpatialPlan:
    """Plan a spatial scene: recognise, instantiate, write the program and check it.

    Parameters
    ----------
    spec
        The scene (:func:`~apo_sym.apo3d.load_spatial_scene_file`).
    strict
        Refuse a key frame with a near reading and an observed transition that is
        neither an edge of the spatial graph nor an outcome it derived and skipped (M4),
        instead of planning them with a warning.
    check
        Run the program on the exact solids (:func:`~apo_sym.apo3d.check_spatial_plan`).
    step
        The robot's position resolution (inch); None for the scene's
        (``robot.resolution``, by default :data:`~apo_sym.robot.program.STEPPER_RESOLUTION`).
    graph
        The spatial graph certificate; None for :data:`~apo_sym.apo3d.SPATIAL_GRAPH_FILE`.

    Raises
    ------
    PlanningError
        Recognition or instantiation fails (see
        :func:`~apo_sym.apo3d.spatial_plan.plan_spatial_task_model`).
    VerificationError
        The check refuses the program.

    Examples
    --------
    >>> from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE, spatial_scene_from_data
    >>> plan = plan_spatial_scene(spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE))
    >>> [s.label for s in plan.model.tasks[0].steps], plan.execution.final_states
    (['T17', 'move', 'T17'], {'block': 'A2'})
    """
    model = plan_spatial_task_model(spec, strict=strict, graph=graph)
    program = build_spatial_program(model, spec.robot.step if step is None else step)
    execution = check_spatial_plan(model, program) if check else None
    return SpatialPlan(model, program, execution)
