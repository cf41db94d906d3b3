"""Edge names of scene-file shapes: read in the body's frame, and kept under small errors."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest

from apo_sym import SceneFileError
from apo_sym.apo.scene_shapes import EDGE_NAME_ANGLE_TOLERANCE, edge_of
from apo_sym.apo.scenefile import parse_scene_text

SCENE = """\
format: apo-sym-scene
version: 1
robot: {arm: 1, safe_height: 4, grasp_height: 1}
tables:
  parts_table:
    origin: [0, 0]
    outline: {rectangle: {width: 10, height: 8, corner: [0, 0]}}
    fixtures:
      - {name: shelf, rectangle: {width: 10, height: 1, corner: [0, 0]}}
  work_table:
    origin: [14, 0]
    outline: {rectangle: {width: 10, height: 8, corner: [0, 0]}}
    frames: {corner: {x: 6, y: 1, theta: 90}, flat: {x: 6, y: 1, theta: 0}}
    fixtures:
      - {name: base, rectangle: {width: 10, height: 1, corner: [0, 0]}}
      - {name: wall, frame: FRAME, rectangle: {width: 3, height: 1, corner: [0, 0]}}
parts:
  - {name: block, rectangle: {width: 2, height: 1}, storage: {x: 3, rest_on: shelf}}
  - {name: cap, rectangle: {width: 1, height: 0.5}, storage: {x: 7, rest_on: shelf}}
observations:
OBSERVATIONS
"""


def finals(frame, observations):
    text = SCENE.replace("FRAME", frame).replace("OBSERVATIONS", observations)
    return [o.final for o in parse_scene_text(text).observations]


def turned(points, degrees):
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return [(c * x - s * y, s * x + c * y) for x, y in points]


SQUARE = [(Fraction(x), Fraction(y)) for x, y in [(0, 0), (2, 0), (2, 2), (0, 2)]]
NAMES = ("bottom", "right", "top", "left")


# --- a body in a named frame ------------------------------------------------------------------


def test_a_turned_frames_fixture_is_named_in_that_frames_axes():
    # corner is turned a quarter turn: the wall (x 5..6, y 1..4 on the table) has its
    # top toward the frame's +y, the table's -x, so the block rests at x 4..5
    [block] = finals(
        "corner", "  - {part: block, frames: [{frame: corner, x: 1, rest_on: wall.top}]}"
    )
    assert (block.x, block.y, block.theta) == (Fraction(9, 2), 2, 90)
    assert block.rule == "in frame corner; rest_on wall.top"


def test_an_unturned_frames_fixture_is_named_in_the_tables_axes():
    [block] = finals("flat", "  - {part: block, frames: [{frame: flat, x: 1, rest_on: wall.top}]}")
    assert (block.x, block.y, block.theta) == (7, Fraction(5, 2), 0)


def test_a_part_placed_in_a_turned_frame_is_named_in_that_frames_axes():
    _, cap = finals(
        "corner",
        "  - {part: block, frames: [{frame: corner, x: 1, rest_on: wall.top}]}\n"
        "  - {part: cap, frames: [{frame: corner, x: 1, rest_on: block.top}]}",
    )
    assert (cap.x, cap.y, cap.theta) == (Fraction(15, 4), 2, 90)  # on the block's x = 4 face


def test_edge_of_reads_names_in_the_given_axes():
    quarter = [edge_of(SQUARE, n, axes=(Fraction(0), Fraction(1))) for n in NAMES]
    assert quarter == [1, 2, 3, 0]  # the frame's up is the table's -x
    assert [edge_of(SQUARE, n, axes=(1, 0)) for n in NAMES] == [0, 1, 2, 3]


# --- names under a small observation error ------------------------------------------------------


@pytest.mark.parametrize(
    "pose",
    ["{x: 4, y: 1.5, theta: 0.05}", "{x: 4, rest_on: base, side: bottom, turn: {angle: 0.05}}"],
)
def test_a_block_observed_turned_a_little_keeps_its_top(pose):
    block, cap = finals(
        "flat",
        f"  - {{part: block, frames: [{pose}]}}\n"
        "  - {part: cap, frames: [{x: 4, rest_on: block.top, side: bottom}]}",
    )
    assert float(block.theta) == pytest.approx(0.05)
    assert float(cap.y) == pytest.approx(2.25, abs=1e-3) and float(cap.theta) == pytest.approx(
        0, abs=1e-9
    )


@pytest.mark.parametrize("degrees", [0.05, -0.05, 29.9, -29.9])
def test_names_survive_a_rotation_within_the_angle(degrees):
    assert [edge_of(turned(SQUARE, degrees), n) for n in NAMES] == [0, 1, 2, 3]
    ell = [(0, 0), (3, 0), (3, 1), (1, 1), (1, 2), (0, 2)]
    assert edge_of(turned(ell, degrees), "top") == 4  # the outermost of two parallel tops


@pytest.mark.parametrize("degrees", [30.1, 45, -45, 59.9])
def test_a_body_turned_beyond_the_angle_has_no_names(degrees):
    assert EDGE_NAME_ANGLE_TOLERANCE == 30
    with pytest.raises(SceneFileError, match=r"no top edge \(none faces within 30 degrees"):
        edge_of(turned(SQUARE, degrees), "top")


def test_an_exact_slanted_edge_is_named_only_within_the_angle():
    def q(*pts):
        return tuple((Fraction(x), Fraction(y)) for x, y in pts)

    assert edge_of(q((0, 0), (4, -1), (4, 5), (0, 5)), "bottom") == 0  # 14.0 degrees
    with pytest.raises(SceneFileError, match="no bottom edge"):
        edge_of(q((0, 0), (4, -3), (4, 5), (0, 5)), "bottom")  # 36.9 degrees


def test_a_tie_names_both_candidates():
    roof = [(Fraction(x), Fraction(y)) for x, y in [(0, 0), (4, 0), (2, Fraction(1, 2))]]
    with pytest.raises(
        SceneFileError, match=r"top is ambiguous \(e1 and e2 face equally near top\)"
    ):
        edge_of(roof, "top")
    with pytest.raises(
        SceneFileError, match=r"top is ambiguous \(e1 and e2 face equally near top\)"
    ):
        edge_of(turned(roof, 1e-10), "top")  # a tie within float rounding
    notch = [(0, 0), (3, 0), (3, 2), (2, 2), (2, 1), (1, 1), (1, 2), (0, 2)]
    level = r"top is ambiguous \(e2 and e6 are equally outermost\)"
    with pytest.raises(SceneFileError, match=level):
        edge_of(turned(notch, 0.05), "top")
    with pytest.raises(SceneFileError, match=level):
        edge_of([(Fraction(x), Fraction(y)) for x, y in notch], "top")
