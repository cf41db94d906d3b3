"""Plans the physics tests share: the examples and two scenes of a block by a post (one
made to cut a corner, one to slide), each planned once per process (planning is the slow
part)."""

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


def block_by_post(
    post: tuple[float, float],
    half: tuple[float, float],
    frames: list[tuple[float, float]],
    *,
    grasp: bool = False,
) -> str:
    """The scene text of one block assembled onto a base plate beside a post.

    The post is 1 wide, its left side at ``post[0]`` and its top at ``post[1]`` (the
    plate's top is at y = 1); the block is ``2 * half[0]`` wide and ``2 * half[1]``
    high, stored resting on the parts table's shelf at x = 3; ``frames`` are its
    observed positions ``(x, y)`` at the work table, all at theta 0; ``grasp`` gives it
    a grasp at its centre.
    """
    (left, top), (w, h) = post, half
    post_polygon = (
        f"[[{left:g}, 1], [{left + 1:g}, 1], [{left + 1:g}, {top:g}], [{left:g}, {top:g}]]"
    )
    block = f"[[{-w:g}, {-h:g}], [{w:g}, {-h:g}], [{w:g}, {h:g}], [{-w:g}, {h:g}]]"
    observed = ", ".join(f"{{x: {x:g}, y: {y:g}, theta: 0}}" for x, y in frames)
    grasps = "    grasps: [{x: 0, y: 0}]\n" if grasp else ""
    return f"""
format: apo-sym-scene
version: 1
robot: {{arm: 1, safe_height: 4, grasp_height: 1}}
tables:
  parts_table:
    origin: [0, 0]
    outline: [[0, 0], [10, 0], [10, 8], [0, 8]]
    fixtures: [{{name: shelf, polygon: [[0, 0], [10, 0], [10, 1], [0, 1]]}}]
  work_table:
    origin: [20, 0]
    outline: [[0, 0], [12, 0], [12, 8], [0, 8]]
    fixtures:
      - {{name: base, polygon: [[0, 0], [12, 0], [12, 1], [0, 1]]}}
      - {{name: post, polygon: {post_polygon}}}
parts:
  - name: block
    polygon: {block}
{grasps}    storage: {{x: 3, y: {1 + h:g}, theta: 0}}
observations:
  - part: block
    frames: [{observed}]
"""


#: A block lowered beside a post onto a base plate: the plan approaches it from above
#: the post's right side; :func:`corner_cut` makes the program swing it through the post.
POST_SCENE = block_by_post((4, 3), (0.5, 0.25), [(6.5, 2.5), (6.5, 1.25)], grasp=True)

#: A block lowered onto a base plate and slid along it against a post: one compliant
#: slide (the plan's A1 -> B1), under the friction of :func:`scene_plan`.
SLIDE_SCENE = block_by_post((8, 4), (1, 0.5), [(5, 2.5), (5, 1.5), (7, 1.5)])


@functools.cache
def example(name: str) -> TaskModel:
    """The plan of ``examples/<name>``."""
    return plan_scene(load_scene_file(ROOT / "examples" / name))


@functools.cache
def scene_plan(text: str, friction: str | None = None) -> TaskModel:
    """The plan of the scene *text*, with the scene friction *friction* (as written) if given."""
    extra = "" if friction is None else f"friction: {friction}\n"
    return plan_scene(parse_scene_text(text + extra))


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
