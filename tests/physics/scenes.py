"""Plans the physics tests share: the examples and a scene made to cut a corner, each
planned once per process (planning is the slow part)."""

from __future__ import annotations

import dataclasses
import functools

from apo_sym.apo.plan import plan_scene
from apo_sym.apo.scenefile import load_scene_file, parse_scene_text
from apo_sym.apo.taskmodel import TaskModel
from apo_sym.robot.program import Program, approachs, moves

from ..support.paths import ROOT

#: Every example scene file.
EXAMPLES = sorted(p.name for p in (ROOT / "examples").glob("*.yaml"))

#: A block lowered beside a post onto a base plate: the plan approaches it from above
#: the post's right side; :func:`corner_cut` makes the program swing it through the post.
POST_SCENE = """
format: apo-sym-scene
version: 1
robot: {arm: 1, safe_height: 4, grasp_height: 1}
tables:
  parts_table:
    origin: [0, 0]
    outline: [[0, 0], [10, 0], [10, 8], [0, 8]]
    fixtures: [{name: shelf, polygon: [[0, 0], [10, 0], [10, 1], [0, 1]]}]
  work_table:
    origin: [20, 0]
    outline: [[0, 0], [12, 0], [12, 8], [0, 8]]
    fixtures:
      - {name: base, polygon: [[0, 0], [12, 0], [12, 1], [0, 1]]}
      - {name: post, polygon: [[4, 1], [5, 1], [5, 3], [4, 3]]}
parts:
  - name: block
    polygon: [[-0.5, -0.25], [0.5, -0.25], [0.5, 0.25], [-0.5, 0.25]]
    grasps: [{x: 0, y: 0}]
    storage: {x: 3, y: 1.25, theta: 0}
observations:
  - part: block
    frames: [{x: 6.5, y: 2.5, theta: 0}, {x: 6.5, y: 1.25, theta: 0}]
"""


#: A block lowered onto a base plate and slid along it against a post: one compliant
#: slide (the plan's A1 -> B1), under the friction appended by :func:`slide_plan`.
SLIDE_SCENE = """
format: apo-sym-scene
version: 1
robot: {arm: 1, safe_height: 4, grasp_height: 1}
tables:
  parts_table:
    origin: [0, 0]
    outline: [[0, 0], [10, 0], [10, 8], [0, 8]]
    fixtures: [{name: shelf, polygon: [[0, 0], [10, 0], [10, 1], [0, 1]]}]
  work_table:
    origin: [20, 0]
    outline: [[0, 0], [12, 0], [12, 8], [0, 8]]
    fixtures:
      - {name: base, polygon: [[0, 0], [12, 0], [12, 1], [0, 1]]}
      - {name: post, polygon: [[8, 1], [9, 1], [9, 4], [8, 4]]}
parts:
  - name: block
    polygon: [[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]]
    storage: {x: 3, y: 1.5, theta: 0}
observations:
  - part: block
    frames: [{x: 5, y: 2.5, theta: 0}, {x: 5, y: 1.5, theta: 0}, {x: 7, y: 1.5, theta: 0}]
"""


@functools.cache
def example(name: str) -> TaskModel:
    """The plan of ``examples/<name>``."""
    return plan_scene(load_scene_file(ROOT / "examples" / name))


@functools.cache
def slide_plan(friction: str) -> TaskModel:
    """The plan of :data:`SLIDE_SCENE` with the scene friction ``friction`` (as written)."""
    return plan_scene(parse_scene_text(SLIDE_SCENE + f"friction: {friction}\n"))


@functools.cache
def post_plan() -> TaskModel:
    """The plan of :data:`POST_SCENE`."""
    return plan_scene(parse_scene_text(POST_SCENE))


def corner_cut(program: Program) -> tuple[Program, int]:
    """The post scene's program with its descent moved to the post's left: the last
    command, the planned translation to touch the base, then swings the block
    diagonally through the post's top.  Returns the program and the number of that
    command."""
    sections = list(program.sections)
    last = sections[-1]
    lower, *rest = last.commands
    *_, z, angle = (float(v) for v in lower.args)
    safe = float(sections[-2].commands[-1].args[2])
    detour = (moves(1, 23.5, 3.5, safe), approachs(1, 23.5, 3.5, z, angle))
    sections[-1] = dataclasses.replace(last, commands=(*detour, *rest))
    bad = Program(program.arm, tuple(sections))
    touch = len(bad.commands) - 2  # the touch, before OPEN and the retreat
    return bad, touch
