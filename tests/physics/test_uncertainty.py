"""Perturbed starts and success rates: within the declared noise, clear of the fixtures,
the same for the same seed."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import Polygon

from apo_sym.errors import InvalidInputError
from apo_sym.geometry.scene import Part
from apo_sym.physics import noise_allowance, perturbed_starts, storage_poses, success_rate

from .scenes import POST_SCENE, example, scene_plan


@pytest.mark.parametrize("name", ["three_part_assembly.yaml", "two_parts.yaml"])
def test_starts_stay_within_the_noise_and_clear_of_everything(name):
    plan = example(name)
    noise = plan.scene.observation_noise
    nominal = storage_poses(plan)
    for seed in range(5):
        starts, offsets = perturbed_starts(plan, np.random.default_rng(seed))
        shapes = []
        for task in plan.tasks:
            n = task.part.name
            dx, dy, dtheta = offsets[n]
            assert abs(dtheta) <= float(noise.angle)
            # the push out of an overlap is along the storage normals, at most the noise
            assert math.hypot(dx, dy) <= 2 * math.sqrt(2) * float(noise.position)
            assert float(starts[n].x) - float(nominal[n].x) == pytest.approx(dx)
            shapes.append(Part(n, task.part.polygon).placed(starts[n]).shape)
        fixtures = [f.polygon for f in plan.scene.parts_table.fixtures]
        ox, oy = (float(v) for v in plan.scene.parts_table.origin)
        env = [Polygon([(float(x) + ox, float(y) + oy) for x, y in f]) for f in fixtures]
        for i, s in enumerate(shapes):
            assert all(s.intersection(e).area < 1e-12 for e in env + shapes[:i])


def test_the_same_seed_gives_the_same_start():
    plan = example("two_parts.yaml")
    a = perturbed_starts(plan, np.random.default_rng(7))[1]
    b = perturbed_starts(plan, np.random.default_rng(7))[1]
    assert a == b != perturbed_starts(plan, np.random.default_rng(8))[1]


def test_the_allowance_is_what_the_noise_can_move_a_vertex():
    plan = example("peg_in_slot.yaml")  # peg 0.75 x 2: farthest vertex at 1.0717
    expected = math.sqrt(2) * 0.005 + math.hypot(0.375, 1.0) * math.radians(0.1)
    assert noise_allowance(plan, "peg") == pytest.approx(expected)


def test_success_rates_count_the_runs():
    rate = success_rate(scene_plan(POST_SCENE), seeds=[0, 1])
    assert (rate.runs, rate.passed, rate.rate) == (2, 2, 1.0)
    assert rate.as_dict() == {"feedback": True, "runs": 2, "passed": 2, "rate": 1.0,
                              "failures": {}}  # fmt: skip
    with pytest.raises(InvalidInputError, match="at least one seed"):
        success_rate(scene_plan(POST_SCENE), seeds=[])
