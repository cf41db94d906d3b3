"""Motion decisions under observation noise (:mod:`apo_sym.apo.decisions`): a turn or a
slide that only an error above the declared noise explains is flagged (and refused with
``strict``); a change the declared noise explains plans no motion."""

from __future__ import annotations

import copy
import math

import jsonschema
import pytest

from apo_sym import State
from apo_sym.apo.decisions import NearDecision, move_decision, turn_decision
from apo_sym.apo.execution import check_plan
from apo_sym.apo.plan import plan_scene
from apo_sym.apo.recognition import NEAR_STATE_FACTOR
from apo_sym.apo.report import PLAN_SCHEMA, plan_report
from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE, ObservationNoise, scene_from_data
from apo_sym.errors import PlanningError
from apo_sym.geometry.poses import Pose
from apo_sym.geometry.simulate import Rotation, Translation

# The minimal scene's block rests on the work table's base at y = 1 (A1); above it, free.
ABOVE, RESTING = (2, 2), {"x": 2, "y": 1, "theta": 0}


def scene(frames: list[dict], noise: dict | None = None):
    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    data["observations"][0]["frames"] = frames
    if noise is not None:
        data["observation_noise"] = noise
    return scene_from_data(data)


def assembly(task) -> list[tuple[str, str, str]]:
    return [
        (s.source.value, s.target.value, type(s.motion).__name__)
        for s in task.steps
        if s.stage == "assembly"
    ]


def deg(v: float) -> float:
    return math.radians(v)


# --- the decisions -----------------------------------------------------------------------


def test_a_change_of_angle_the_declared_noise_explains_is_no_turn():
    # default noise 0.1°: two observations differ by up to 0.2°
    assert turn_decision(Pose(0, 0, 0), Pose(0, 0, deg(0.19)), None) == (False, None)


@pytest.mark.parametrize("angle", [0.21, 0.4, 0.59])
def test_a_turn_only_a_larger_error_explains_is_near(angle):
    turns, near = turn_decision(Pose(0, 0, 0), Pose(0, 0, deg(angle)), None)
    assert turns and near is not None
    assert (near.planned, near.alternative, near.quantity) == ("rotation", "translation", "angle")
    assert near.observed == pytest.approx(angle) and near.threshold == pytest.approx(0.2)
    assert near.limit == pytest.approx(NEAR_STATE_FACTOR * 0.2)


def test_a_turn_beyond_the_factor_stands_clear():
    assert turn_decision(Pose(0, 0, 0), Pose(0, 0, deg(0.61)), None) == (True, None)


def test_the_decisions_follow_the_declared_noise():
    wide = ObservationNoise(position=0.02, angle=0.5)
    assert turn_decision(Pose(0, 0, 0), Pose(0, 0, deg(0.9)), wide) == (False, None)
    assert move_decision(Pose(0, 0, 0), Pose(0.039, 0, 0), wide) == (False, None)
    moved, near = move_decision(Pose(0, 0, 0), Pose(0.041, 0, 0), wide)
    assert moved and near.threshold == pytest.approx(0.04)


def test_a_displacement_within_the_noise_is_no_motion_and_beyond_the_factor_clear():
    assert move_decision(Pose(0, 0, 0), Pose(0.006, 0.007, 0), None) == (False, None)
    moved, near = move_decision(Pose(0, 0, 0), Pose(0.02, 0, 0), None)
    assert moved and (near.planned, near.quantity) == ("motion", "displacement")
    assert move_decision(Pose(0, 0, 0), Pose(0.031, 0, 0), None) == (True, None)


def test_a_turn_in_place_that_only_a_larger_error_explains_is_a_near_motion():
    moved, near = move_decision(Pose(0, 0, 0), Pose(0, 0, deg(0.3)), None)
    assert moved and near.quantity == "angle"


def test_describe_names_the_scene_unit():
    near = NearDecision("motion", "no motion", "displacement", 0.02, 0.01, (1, 2))
    text = near.describe("mm")
    assert "0.508 mm" in text and "0.762 mm" in text and "inch" not in text


# --- attacks: the two unflagged changes of motion seen in the noise runs -------------------


def test_attack_a_rotation_planned_for_a_noisy_descent_is_flagged():
    # Lowered straight onto the base; the free frame's angle is 0.35° off (3.5 times the
    # declared 0.1°): planned as observed, a rotation, but flagged as near a translation.
    frames = [{"x": ABOVE[0], "y": ABOVE[1], "theta": 0.35}, RESTING]
    task = plan_scene(scene(frames)).tasks[0]
    assert assembly(task)[-1][2] == "Rotation"
    (near,) = task.near_motions
    assert near.frames == (0, 1) and near.planned == "rotation"
    with pytest.raises(PlanningError, match=r"observations\[0\]\.frames\[1\]: block key frames "
                       r"0 -> 1 planned as a rotation .*\(strict\)"):  # fmt: skip
        plan_scene(scene(frames), strict=True)


def test_attack_the_same_descent_declared_with_its_noise_is_a_translation():
    frames = [{"x": ABOVE[0], "y": ABOVE[1], "theta": 0.35}, RESTING]
    task = plan_scene(scene(frames, {"position": 0.005, "angle": 0.2})).tasks[0]
    assert assembly(task) == [("S", "A1", "Translation")] and task.near_motions == ()


def test_attack_no_slide_is_made_of_noise():
    # Two free frames 0.008 inch apart: within two declared bounds (0.01 inch), no step.
    frames = [
        {"x": ABOVE[0], "y": ABOVE[1], "theta": 0},
        {"x": ABOVE[0] + 0.008, "y": ABOVE[1], "theta": 0},
        RESTING,
    ]
    task = plan_scene(scene(frames), strict=True).tasks[0]
    assert assembly(task) == [("S", "A1", "Translation")] and task.near_motions == ()


def test_attack_a_slide_only_a_larger_error_explains_is_flagged_and_refused_strict():
    frames = [
        {"x": ABOVE[0], "y": ABOVE[1], "theta": 0},
        {"x": ABOVE[0] + 0.02, "y": ABOVE[1], "theta": 0},
        RESTING,
    ]
    task = plan_scene(scene(frames)).tasks[0]
    assert ("S", "S", "Translation") in assembly(task)
    # the slide, and the slide back to where the descent starts
    assert [n.frames for n in task.near_motions] == [(0, 1), (1, 2)]
    near = task.near_motions[0]
    assert (near.planned, near.quantity) == ("motion", "displacement")
    with pytest.raises(PlanningError, match=r"frames 0 -> 1 planned as a motion"):
        plan_scene(scene(frames), strict=True)


def test_a_clear_slide_is_planned_unflagged():
    frames = [
        {"x": ABOVE[0], "y": ABOVE[1], "theta": 0},
        {"x": ABOVE[0] + 1, "y": ABOVE[1], "theta": 0},
        {"x": 3, "y": 1, "theta": 0},
    ]
    task = plan_scene(scene(frames), strict=True).tasks[0]
    moves = assembly(task)
    assert moves[0] == ("S", "S", "Translation") and task.near_motions == ()
    assert all(not isinstance(s.motion, Rotation) for s in task.steps)
    assert isinstance(task.steps[-1].motion, Translation)


def test_the_json_lists_near_motions_in_scene_units():
    frames = [
        {"x": ABOVE[0], "y": ABOVE[1], "theta": 0},
        {"x": ABOVE[0] + 0.02, "y": ABOVE[1], "theta": 0},
        RESTING,
    ]
    data = plan_report(model=plan_scene(scene(frames)), checked=False)
    jsonschema.validate(data, PLAN_SCHEMA)
    near = data["parts"][0]["near_motions"][0]
    assert near == {
        "from_frame": 0,
        "to_frame": 1,
        "planned": "motion",
        "alternative": "no motion",
        "quantity": "displacement",
        "observed": pytest.approx(0.02),
        "threshold": pytest.approx(0.01),
        "limit": pytest.approx(0.03),
    }


def test_attack_no_repositioning_slide_is_made_of_noise():
    # Slid over in free space, then lowered onto the base 0.008 inch further on: the
    # offset is noise, so the slide is extended to where the descent starts (no third
    # slide), and the program passes the check.
    frames = [{"x": 2, "y": 2, "theta": 0}, {"x": 4, "y": 2, "theta": 0}, {**RESTING, "x": 4.008}]
    model = plan_scene(scene(frames), strict=True)
    task = model.tasks[0]
    assert assembly(task) == [("S", "S", "Translation"), ("S", "A1", "Translation")]
    slide, descent = task.steps[-2:]
    assert slide.end == descent.start and slide.motion.distance == pytest.approx(2.008)
    assert check_plan(model).final_states == {"block": State.A1}


def test_attack_a_repositioning_only_a_larger_error_explains_is_flagged():
    frames = [{"x": 2, "y": 2, "theta": 0}, {"x": 4, "y": 2, "theta": 0}, {**RESTING, "x": 4.02}]
    task = plan_scene(scene(frames)).tasks[0]
    assert [s.macro for s in task.steps][-2] == "reposition for the next motion"
    (near,) = task.near_motions
    assert (near.frames, near.quantity) == ((1, 2), "displacement")
    assert near.observed == pytest.approx(0.02)
    with pytest.raises(PlanningError, match=r"block key frames 1 -> 2 planned as a motion"):
        plan_scene(scene(frames), strict=True)
