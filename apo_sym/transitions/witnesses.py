"""Polygon scenes realising the contact states: the witnesses of the transition graph.

Each scene is built from the geometry of its state (a part resting on a floor,
pinched under a tooth, jammed between walls, ...), in exact integer and
rational coordinates, so the contacts found by :func:`~apo_sym.detect_contacts`
are exact and classify exactly.  :data:`WITNESS_SCENES` holds one or more
minimal scenes per state (F is left out, as in the transition graph); a state
gets a second scene where the geometry offers a different way out (which
contact runs off its edge first, a pair of contacts made by object vertices
rather than by an environment tooth).  The principle: a state whose feasible
translations keep two opposed contacts on one normal line (C, D, C2, D2) has a
scene where that pair is pinched between object vertices and one where an
environment tooth makes one of them, because a slide keeps such a pair on one
line only in the first case; and a state whose translations are all slides has
scenes in which each role of sliding contact (alone on its side, one of two on
one side, a member of an opposed pair) runs off its edge first wherever that can
lead to a different state.  Coincident events (two contacts running off at the
same instant) are avoided.  :func:`sampled_witness_scenes` places
the catalogue at random exact rigid poses, so everything derived from it can be
checked for invariance.

Names used below: the object is usually the *wedge*, an inverted triangle with
its tip at the origin resting on the *floor* ``y ≤ 0`` and a flat top at
``y = 2``; a *tooth* is a small environment triangle whose tip presses on an
object edge.

Examples
--------
>>> from apo_sym import classify
>>> [(s.name, classify(s.scene.contacts()).name) for s in WITNESS_SCENES[State.C1]]
[('wedge under two teeth', 'C1'), ('block under one tooth', 'C1')]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from apo_sym.core.states import State
from apo_sym.errors import InvalidInputError
from apo_sym.geometry.scene import Part, Pose, Scene
from apo_sym.linalg import cos_sin_from_half_tan

__all__ = ["WITNESS_SCENES", "WitnessScene", "place_scene", "sampled_witness_scenes"]

F = Fraction


@dataclass(frozen=True)
class WitnessScene:
    """A named polygon scene meant to realise ``state``."""

    name: str
    state: State
    scene: Scene


def _box(name: str, x0, y0, x1, y1) -> Part:
    return Part(name, [(x0, y0), (x1, y0), (x1, y1), (x0, y1)])


FLOOR = _box("floor", -20, -2, 20, 0)
WEDGE = Part("wedge", [(-2, 2), (0, 0), (2, 2)])
BLOCK = Part("block", [(0, 0), (2, 0), (2, 1), (0, 1)])


def _tooth(x, y=2, name: str = "tooth") -> Part:
    """An environment triangle pressing down on ``(x, y)`` with its tip."""
    return Part(name, [(x, y), (x + F(1, 2), y + 1), (x - F(1, 2), y + 1)])


def _wedge_scene(*teeth, extra: Sequence[Part] = ()) -> Scene:
    parts = [FLOOR, *(_tooth(x, name=f"tooth at x={x}") for x in teeth), *extra]
    return Scene(WEDGE, tuple(parts))


LEFT_WALL_AT_WEDGE = _box("left wall", -4, 1, -2, 5)  # touches the wedge's corner (-2, 2)


def _e_scene(extra: Sequence[Part] = ()) -> Scene:
    """A triangle whose three vertices rest on lines whose normals meet at the origin."""
    tri = Part("triangle", [(0, -1), (1, 1), (-1, 1)])
    floor = _box("floor", -20, -3, 20, -1)
    left = Part("left slope", [(-2, 0), (-F(1, 2), F(3, 2)), (-2, F(3, 2))])  # on y = x + 2
    right = Part("right slope", [(2, 0), (2, F(3, 2)), (F(1, 2), F(3, 2))])  # on x + y = 2
    return Scene(tri, (floor, left, right, *extra))


DIAMOND = Part("diamond", [(0, 0), (2, 1), (0, 2), (-2, F(3, 2))])
CEILING = _box("ceiling", -10, 2, 10, 4)  # shorter than the floor: no coincident run-off


def _diamond_e2() -> Scene:
    walls = (
        _box("left wall", -4, F(1, 2), -2, F(7, 4)),
        _box("right wall", 2, F(1, 2), 4, F(3, 2)),
    )
    return Scene(DIAMOND, (FLOOR, CEILING, *walls))


def _diamond_d() -> Scene:
    return Scene(DIAMOND, (FLOOR, CEILING, _box("left wall", -4, F(1, 2), -2, F(7, 4))))


def _shelf_c2() -> Scene:
    """Pinched between floor and ceiling, with a downward spike resting on a short shelf."""
    obj = Part(
        "spiked heptagon",
        [(0, 0), (F(1, 2), 1), (1, F(1, 2)), (F(3, 2), 1), (F(3, 2), F(3, 2)), (0, 2), (-1, 1)],
    )
    return Scene(obj, (FLOOR, CEILING, _box("shelf", F(3, 4), F(1, 4), F(5, 4), F(1, 2))))


def _pentagon_d2() -> Scene:
    obj = Part("pentagon", [(0, 0), (2, 1), (0, 2), (-2, F(3, 2)), (-2, F(1, 2))])
    return Scene(obj, (FLOOR, CEILING, _box("left wall", -4, F(1, 4), -2, F(7, 4))))


def _hexagon_d2() -> Scene:
    obj = Part(
        "hexagon",
        [(0, 0), (2, 1), (1, 2), (-1, 2), (-2, F(3, 2)), (-2, F(1, 2))],
    )
    wall = _box("left wall", -4, F(1, 4), -2, F(7, 4))
    return Scene(obj, (FLOOR, _tooth(0, name="tooth at x=0"), wall))


CORNER = Part("corner", [(-2, -2), (20, -2), (20, 0), (0, 0), (0, 20), (-2, 20)])
TILTED_SQUARE = Part("tilted square", [(1, 0), (3, 2), (2, 3), (0, 1)])


def _e3_scene() -> Scene:
    obj = Part("triangle", [(-2, -1), (1, -3), (1, 2)])
    wall = _box("left wall", -4, -2, -2, 0)
    floor = _box("floor", -20, -5, 20, -3)
    slope = Part("slope", [(2, 1), (2, 3), (0, 3)])  # its edge lies on x + y = 3
    return Scene(obj, (wall, floor, slope))


def _b1_scene() -> Scene:
    tooth = Part("corner tooth", [(F(1, 4), F(3, 4)), (F(1, 8), F(1, 2)), (F(1, 4), F(3, 8))])
    return Scene(TILTED_SQUARE, (CORNER, tooth))


def _catalogue() -> dict[State, tuple[WitnessScene, ...]]:
    raw: dict[State, list[tuple[str, Scene]]] = {
        State.S: [("block in the air", Scene(BLOCK.placed(Pose(0, 2)), (FLOOR,)))],
        State.A: [
            ("triangle on one vertex", Scene(Part("tri", [(0, 0), (3, 1), (1, 3)]), (FLOOR,)))
        ],
        State.C: [
            ("wedge under a tooth", _wedge_scene(0)),
            ("diamond between floor and ceiling", Scene(DIAMOND, (FLOOR, CEILING))),
        ],
        State.A1: [("block on the floor", Scene(BLOCK, (FLOOR,)))],
        State.C3: [("wedge under an offset tooth", _wedge_scene(1))],
        State.B: [("square in a corner", Scene(TILTED_SQUARE, (CORNER,)))],
        State.E: [("triangle on three slopes", _e_scene())],
        State.C1: [
            ("wedge under two teeth", _wedge_scene(-1, 1)),
            ("block under one tooth", Scene(BLOCK, (FLOOR, _tooth(1, 1)))),
        ],
        State.D: [
            ("wedge under a tooth against a wall", _wedge_scene(0, extra=[LEFT_WALL_AT_WEDGE])),
            ("diamond between floor and ceiling against a wall", _diamond_d()),
        ],
        State.C2: [
            ("wedge under a centred and an offset tooth", _wedge_scene(0, 1)),
            ("spiked heptagon between floor and ceiling on a shelf", _shelf_c2()),
        ],
        State.E1: [
            (
                "triangle on three slopes under a tooth",
                _e_scene([_tooth(-F(1, 2), 1, "top tooth").placed(Pose())]),
            )
        ],
        State.D1: [
            (
                "wedge under two teeth against a wall",
                _wedge_scene(-1, 1, extra=[LEFT_WALL_AT_WEDGE]),
            )
        ],
        State.E2: [("diamond jammed between walls at two heights", _diamond_e2())],
        State.D2: [
            ("pentagon flat against a wall, floor and ceiling", _pentagon_d2()),
            ("hexagon flat against a wall under a tooth", _hexagon_d2()),
        ],
        State.E3: [("triangle against a wall, a floor and a slope", _e3_scene())],
        State.D3: [
            (
                "wedge under an offset tooth against a wall",
                _wedge_scene(1, extra=[LEFT_WALL_AT_WEDGE]),
            )
        ],
        State.B1: [("square in a corner on a tooth", _b1_scene())],
    }
    return {s: tuple(WitnessScene(n, s, sc) for n, sc in items) for s, items in raw.items()}


#: Minimal polygon scenes per state (every state but F).
WITNESS_SCENES: dict[State, tuple[WitnessScene, ...]] = _catalogue()


def place_scene(scene: Scene, pose: Pose) -> Scene:
    """Apply the rigid motion *pose* to every part of *scene* (object and environment)."""

    def moved(part: Part) -> Part:
        p = part.pose
        composed = Pose(
            pose.cos * p.x - pose.sin * p.y + pose.x,
            pose.sin * p.x + pose.cos * p.y + pose.y,
            0,
            pose.cos * p.cos - pose.sin * p.sin,
            pose.sin * p.cos + pose.cos * p.sin,
        )
        return part.placed(composed)

    return Scene(moved(scene.obj), tuple(moved(e) for e in scene.environment))


def _random_exact_pose(rng: np.random.Generator) -> Pose:
    cos, sin = cos_sin_from_half_tan(F(int(rng.integers(-12, 13)), int(rng.integers(1, 13))))
    x, y = (F(int(rng.integers(-24, 25)), int(rng.integers(1, 7))) for _ in range(2))
    return Pose(x, y, 0, cos, sin)


def sampled_witness_scenes(
    state: State, rng: np.random.Generator, count: int = 1
) -> tuple[WitnessScene, ...]:
    """*count* copies of each catalogue scene of *state* at random exact rigid poses.

    Examples
    --------
    >>> from apo_sym import classify
    >>> rng = np.random.default_rng(0)
    >>> {classify(w.scene.contacts()).name for w in sampled_witness_scenes(State.B1, rng, 3)}
    {'B1'}
    """
    if not isinstance(rng, np.random.Generator):
        raise InvalidInputError("rng must be a numpy.random.Generator")
    if state not in WITNESS_SCENES:
        raise InvalidInputError(f"no witness scenes for state {state}")
    out = []
    for w in WITNESS_SCENES[state]:
        for k in range(count):
            pose = _random_exact_pose(rng)
            out.append(WitnessScene(f"{w.name} (sample {k})", state, place_scene(w.scene, pose)))
    return tuple(out)
