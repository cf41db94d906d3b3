"""Success rates over perturbed starts: how often the program works when the parts are
not quite where they were observed.

:func:`success_rate` runs the program from starts perturbed within the scene's
declared observation noise (:func:`~apo_sym.physics.uncertainty.perturbed_starts`),
once per seed, closed loop or open loop, and counts the runs that pass.

Examples
--------
>>> from apo_sym.apo.plan import plan_scene
>>> from apo_sym.apo.scenefile import scene_from_data, EXAMPLE_MINIMAL_SCENE
>>> plan = plan_scene(scene_from_data(EXAMPLE_MINIMAL_SCENE))
>>> rate = success_rate(plan, seeds=(0, 1))
>>> rate.passed, rate.runs, rate.rate
(2, 2, 1.0)
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from apo_sym.apo.taskmodel import TaskModel
from apo_sym.errors import InvalidInputError
from apo_sym.physics.parameters import PhysicsParameters
from apo_sym.physics.run import run_physics
from apo_sym.robot.program import Program

__all__ = ["SuccessRate", "success_rate"]


@dataclass(frozen=True)
class SuccessRate:
    """The outcome of perturbed runs.

    Attributes
    ----------
    feedback
        Closed loop (True) or open loop.
    seeds
        The seeds run, in order.
    failures
        Per seed, the run's failure (None: it passed).
    """

    feedback: bool
    seeds: tuple[int, ...]
    failures: tuple[str | None, ...]

    @property
    def runs(self) -> int:
        """How many runs."""
        return len(self.seeds)

    @property
    def passed(self) -> int:
        """How many runs passed."""
        return sum(f is None for f in self.failures)

    @property
    def rate(self) -> float:
        """The fraction of runs that passed."""
        return self.passed / self.runs

    def as_dict(self) -> dict[str, Any]:
        """The rate as JSON data."""
        return {
            "feedback": self.feedback,
            "runs": self.runs,
            "passed": self.passed,
            "rate": self.rate,
            "failures": {str(s): f for s, f in zip(self.seeds, self.failures, strict=True) if f},
        }


def success_rate(
    plan: TaskModel,
    seeds: Iterable[int] = range(5),
    *,
    program: Program | None = None,
    feedback: bool = True,
    params: PhysicsParameters | None = None,
) -> SuccessRate:
    """Run ``program`` (default: the plan's) once per seed from a perturbed start.

    Raises
    ------
    InvalidInputError
        No seeds were given.
    """
    seeds = tuple(int(s) for s in seeds)
    if not seeds:
        raise InvalidInputError("a success rate needs at least one seed")
    failures = tuple(
        run_physics(plan, program, seed=s, perturb=True, feedback=feedback, params=params).failure
        for s in seeds
    )
    return SuccessRate(feedback, seeds, failures)
