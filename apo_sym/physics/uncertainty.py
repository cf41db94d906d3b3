"""Uncertain starts: the parts' storage poses perturbed within the declared noise.

The scene declares how far an observed or stored pose may be off
(``observation_noise``: a bound on each coordinate and on the angle).  A
perturbed run starts every part at its localised storage pose moved by an offset
drawn uniformly from those bounds (a ``numpy.random.Generator`` seeded by the
run's seed), then pushed straight out of whatever it would overlap, along its
storage contacts' mean normal, until it just clears it -- a part can be anywhere
the noise allows, but not inside a fixture.  The robot does not know: it grasps
where the plan says, so the part sits off its planned place in the gripper all
the way to the work table.

Examples
--------
>>> import numpy as np
>>> from apo_sym.apo.plan import plan_scene
>>> from apo_sym.apo.scenefile import scene_from_data, EXAMPLE_MINIMAL_SCENE
>>> plan = plan_scene(scene_from_data(EXAMPLE_MINIMAL_SCENE))
>>> starts, offsets = perturbed_starts(plan, np.random.default_rng(3))
>>> dx, dy, dtheta = offsets["block"]
>>> abs(dx) <= 0.005 and abs(dtheta) <= 0.1 and dy >= -0.005
True
>>> round(noise_allowance(plan, "block"), 5)   # √2 · 0.005 + 1.118 · 0.1°
0.00902
"""

from __future__ import annotations

import math

import numpy as np
from shapely.geometry import Polygon

from apo_sym.apo.tables import table_fixtures, table_origin
from apo_sym.apo.taskmodel import TaskModel
from apo_sym.errors import InvalidInputError
from apo_sym.geometry.poses import Pose
from apo_sym.geometry.scene import Part
from apo_sym.physics.model import storage_poses

__all__ = ["noise_allowance", "perturbed_starts"]

_CLEAR_STEPS = 40  # bisection steps of the push out of an overlap (to 1e-12 of it)


def noise_allowance(plan: TaskModel, part: str) -> float:
    """The largest vertex displacement (inch) the declared noise can give ``part``:
    ``√2`` times the position bound plus the angle bound times its farthest vertex."""
    noise = plan.scene.observation_noise
    polygon = plan.scene.part(part).polygon
    reach = max(math.hypot(float(x), float(y)) for x, y in polygon)
    return math.sqrt(2) * float(noise.position) + reach * math.radians(float(noise.angle))


def _overlap(shape: Polygon, others: list[Polygon]) -> float:
    return sum(shape.intersection(o).area for o in others)


def _cleared(part: Part, pose: Pose, direction: np.ndarray, others: list[Polygon]) -> Pose:
    """``pose`` pushed along ``direction`` just far enough to overlap nothing."""
    if _overlap(part.placed(pose).shape, others) <= 0:
        return pose
    far = 1.0
    while _overlap(part.placed(pose.shifted(*(far * direction))).shape, others) > 0:
        far *= 2
        if far > 1e3:
            raise InvalidInputError(f"cannot push {part.name} clear of its storage")
    near = 0.0
    for _ in range(_CLEAR_STEPS):
        mid = (near + far) / 2
        if _overlap(part.placed(pose.shifted(*(mid * direction))).shape, others) > 0:
            near = mid
        else:
            far = mid
    return pose.shifted(*(far * direction))


def perturbed_starts(
    plan: TaskModel, rng: np.random.Generator
) -> tuple[dict[str, Pose], dict[str, tuple[float, float, float]]]:
    """Every part's start pose perturbed within the scene's noise.

    Returns the start poses (robot frame) and each part's offset ``(dx, dy, dtheta)``
    (inch, inch, degrees) after the push out of any overlap.  The parts are drawn in
    assembly order, each cleared of the fixtures and of the parts drawn before it.
    """
    noise = plan.scene.observation_noise
    p, a = float(noise.position), float(noise.angle)
    table = plan.scene.parts_table
    ox, oy = table_origin(table)
    obstacles = [f.placed(Pose(ox, oy)).shape for f in table_fixtures(table)]
    nominal = storage_poses(plan)
    starts, offsets = {}, {}
    for task in plan.tasks:
        name = task.part.name
        shape = Part(name, task.part.polygon)
        dx, dy = rng.uniform(-p, p, size=2)
        dtheta = rng.uniform(-a, a)
        pose = nominal[name]
        moved = Pose(
            float(pose.x) + dx, float(pose.y) + dy, float(pose.theta) + math.radians(dtheta) or 0.0
        )
        normals = [
            np.array([float(c.normal[0]), float(c.normal[1])]) for c in task.storage.contacts
        ]
        direction = np.sum([n / np.linalg.norm(n) for n in normals], axis=0) if normals else None
        if direction is not None and np.linalg.norm(direction) > 1e-9:
            moved = _cleared(shape, moved, direction / np.linalg.norm(direction), obstacles)
        starts[name] = moved
        offsets[name] = (
            float(moved.x) - float(pose.x),
            float(moved.y) - float(pose.y),
            math.degrees(float(moved.theta) - float(pose.theta)),
        )
        obstacles.append(shape.placed(moved).shape)
    return starts, offsets
