"""The example scenes made for the planner: observed operations, rotations about a kept
contact, corner storage, re-grasps, observation noise and ambiguity."""

from __future__ import annotations

import copy
import math
import re
from dataclasses import replace
from fractions import Fraction

import numpy as np
import pytest
import yaml

from apo_sym import State
from apo_sym.apo.execution import check_plan
from apo_sym.apo.plan import plan_scene, recognise
from apo_sym.apo.program import build_program
from apo_sym.apo.scenefile import scene_from_data
from apo_sym.core.freedom import Sense
from apo_sym.errors import PlanningError, SceneFileError, VerificationError
from apo_sym.geometry.poses import Pose
from apo_sym.geometry.scene import Part
from apo_sym.geometry.simulate import Rotation, Translation

from ..support.paths import ROOT

EXAMPLES = ROOT / "examples"


def raw(name: str) -> dict:
    return yaml.safe_load((EXAMPLES / f"{name}.yaml").read_text())


def plan(data: dict):
    model = plan_scene(scene_from_data(data))
    return model, check_plan(model)


def steps(model) -> list:
    return [
        [(s.stage, s.source.value, s.target.value, s.label, s.basis) for s in t.steps]
        for t in model.tasks
    ]


def test_a_snug_peg_enters_its_slot_as_observed():
    model, report = plan(raw("snug_peg_in_slot"))
    assert steps(model) == [
        [
            ("disassembly", "A1", "S", "T4", "graph"),
            ("global", "S", "S", "move", "graph"),
            ("assembly", "S", "C1", "obs", "observed"),  # both walls at once: not in the graph
            ("assembly", "C1", "D1", "T14", "graph"),
        ]
    ]
    entry = model.tasks[0].steps[2].motion
    assert isinstance(entry, Translation) and entry.direction == pytest.approx((0, -1))
    assert report.final_states == {"peg": State.D1}
    assert report.step_states["peg"][-3:] == [State.S, State.C1, State.D1]


def test_a_peg_lowered_along_z_straight_into_the_slot():
    data = raw("snug_peg_in_slot")
    data["observations"][0]["frames"] = data["observations"][0]["frames"][-1:]
    model, report = plan(data)
    step = model.tasks[0].steps[-1]
    assert (step.source, step.target, step.label, step.basis) == (
        State.S,
        State.D1,
        "Z",
        "observed",
    )
    assert step.motion.distance == 0 and step.macro == "lower along Z to touch"
    assert report.final_states == {"peg": State.D1}


def test_a_tile_turns_into_its_pocket_about_the_kept_corner():
    model, report = plan(raw("tile_into_pocket"))
    assert steps(model)[0][2:] == [
        ("assembly", "S", "A", "T1", "graph"),
        ("assembly", "A", "A1", "R4", "graph"),
    ]
    turn = model.tasks[0].steps[-1]
    assert isinstance(turn.motion, Rotation) and turn.motion.sense is Sense.CW
    assert turn.centre_source == "observed"
    # the centre is the exact contact point of the kept corner on the floor (robot frame)
    corner = model.tasks[0].frames[2].contacts[0].point
    assert isinstance(corner[0], Fraction) and abs(corner[1] - 1) < 1e-9
    assert turn.motion.centre == pytest.approx((20 + float(corner[0]), 2 + float(corner[1])))
    # the angle is what the program executes: a multiple of 0.01 degree
    degrees = math.degrees(turn.motion.angle)
    assert degrees == pytest.approx(round(degrees, 2), abs=1e-9)
    assert report.final_states == {"tile": State.A1}


def test_corner_storage_a_push_into_a_corner_and_a_lift_off():
    model, report = plan(raw("two_parts"))
    a, b = steps(model)
    assert a[0] == ("disassembly", "B1", "S", "obs", "observed")
    assert a[-1] == ("assembly", "A1", "B1", "obs", "observed")
    assert [s[1:4] for s in b[2:]] == [
        ("S", "A1", "T4"),  # set down on the base
        ("A1", "S", "T4"),  # lifted off: the graph's S -> A1 backwards
        ("S", "S", "obs"),  # carried over block_a
        ("S", "A1", "T4"),  # stacked on it
    ]
    assert b[3][4] == "graph (reversed)"
    detach = model.tasks[0].steps[0].motion
    assert detach.direction == pytest.approx((math.sqrt(0.5), math.sqrt(0.5)))
    assert report.final_states == {"block_a": State.B1, "block_b": State.A1}


def test_a_corner_stored_part_refusal_names_its_storage():
    data = raw("two_parts")
    data["tables"]["parts_table"]["fixtures"].append(
        {"name": "lid", "polygon": [[1, 2], [3, 2], [3, 3], [1, 3]]}  # closes the corner
    )
    with pytest.raises(PlanningError, match=r"parts\[0\]\.storage: "):
        plan_scene(scene_from_data(data))


def test_a_peg_with_clearance_on_both_sides_is_ambiguous():
    # the slot is 0.01 inch wider than the peg; seen centred, the peg can lean on
    # either wall within the observation noise: refuse rather than guess
    data = raw("snug_peg_in_slot")
    data["tables"]["work_table"]["fixtures"][2]["polygon"] = [
        [6.01, 1], [7, 1], [7, 3], [6.01, 3]
    ]  # fmt: skip
    data["observations"][0]["frames"] = [{"x": 5.505, "y": 1.75, "theta": 0}]
    with pytest.raises(PlanningError, match=r"frames\[0\]: the observation of peg is ambiguous"):
        plan_scene(scene_from_data(data))


def test_geometry_written_to_six_decimals_localises():
    # an equilateral triangle (√3 written as 1.732051) point down in a triangular pocket
    # twice its size, touching the middle of each wall: the contacts agree only to ~1e-7
    r3 = Fraction("1.732051")
    pocket = [
        Part("bottom", [(0, 0), (4, 0), (4, -1), (0, -1)]),
        Part("left", [(0, 0), (2, 2 * r3), (0, 2 * r3)]),
        Part("right", [(4, 0), (4, 2 * r3), (2, 2 * r3)]),
    ]
    c = r3 * 2 / 3  # the centroid's height
    tile = Part("tile", [(0, -c), (1, r3 - c), (-1, r3 - c)])
    frame = recognise(tile, Pose(2.002, float(c) - 0.003, math.radians(0.05)), pocket)
    assert len(frame.contacts) == 3 and frame.state is not State.S
    assert frame.localised.theta == pytest.approx(0, abs=1e-6)


@pytest.mark.parametrize("name", ["three_part_assembly", "snug_peg_in_slot", "tile_into_pocket"])
def test_noisy_copies_plan_right_or_are_refused(name):
    """0.01 inch and 0.5 degree on every pose: never a wrong plan that passes the check."""
    data = raw(name)
    reference = [(t.storage.state, [f.state for f in t.frames]) for t in plan(data)[0].tasks]
    rng = np.random.default_rng(17)
    right = 0
    for _ in range(3):
        noisy = copy.deepcopy(data)
        noisy["observation_noise"] = {"position": 0.014, "angle": 0.6}
        poses = [p["storage"] for p in noisy["parts"]]
        poses += [f for o in noisy["observations"] for f in o["frames"]]
        for pose in poses:
            pose["x"] = float(pose["x"]) + float(rng.uniform(-0.01, 0.01))
            pose["y"] = float(pose["y"]) + float(rng.uniform(-0.01, 0.01))
            pose["theta"] = float(pose["theta"]) + float(rng.uniform(-0.5, 0.5))
        try:
            model, _ = plan(noisy)
        except (PlanningError, VerificationError):
            continue
        states = [(t.storage.state, [f.state for f in t.frames]) for t in model.tasks]
        assert states == reference  # a plan that passes the check has the right states
        right += 1
    assert right >= 2


def test_a_grasp_outside_its_part_and_a_fixture_off_its_table_are_caught_on_reading():
    from apo_sym.apo.scenefile import check_scene_data

    data = raw("two_parts")
    data["parts"][1]["grasps"] = [{"x": 0.7, "y": 0}]
    data["tables"]["work_table"]["fixtures"][1]["polygon"] = [[8, 1], [13, 1], [13, 4], [8, 4]]
    _, problems = check_scene_data(data, source="s.yaml")
    assert any(
        re.search(r"parts\[1\]\.grasps\[0\]: grasp point \(0\.7, 0\) inch is not on", p)
        for p in problems
    )
    assert any(
        re.search(r"work_table\.fixtures\[1\]: post is not on the table", p) for p in problems
    )


def test_planning_errors_name_the_observation_the_frame_and_the_part():
    data = raw("two_parts")
    data["observations"][0]["frames"][1]["y"] = 1.3  # block_a sunk into the base
    with pytest.raises(
        PlanningError, match=r"^observations\[0\]\.frames\[1\]: block_a overlaps base"
    ):
        plan_scene(scene_from_data(data, source="s.yaml"))


def test_an_enclosed_fit_is_lowered_along_z():
    # a lid closes the peg's slot above the floor: S -> F has no in-plane approach
    data = raw("snug_peg_in_slot")
    data["tables"]["work_table"]["fixtures"].append(
        {"name": "lid", "polygon": [[5, 2.5], [6, 2.5], [6, 3], [5, 3]]}
    )
    data["observations"][0]["frames"] = [{"x": 5.501, "y": 1.752, "theta": 0.03}]
    model, report = plan(data)
    assert steps(model)[0][-1] == ("assembly", "S", "F", "Z", "observed")
    assert report.final_states == {"peg": State.F}


def test_a_part_pushed_from_free_space_into_a_corner():
    data = raw("two_parts")
    data["observations"][0]["frames"] = [
        {"x": 6.5, "y": 2.0, "theta": 0},
        {"x": 7.002, "y": 1.499, "theta": 0.02},
    ]
    model, report = plan(data)
    step = model.tasks[0].steps[-1]
    assert (step.source, step.target, step.basis) == (State.S, State.B1, "observed")
    dx, dy = step.motion.direction
    assert dx > 0 and dy < 0  # diagonally down into the corner against the post
    assert report.final_states["block_a"] is State.B1


def test_a_slide_within_one_state_is_a_real_step():
    # part1 is set down on the base and then slid 0.8 inch along it: A1 -> A1
    data = raw("three_part_assembly")
    frames = data["observations"][0]["frames"]
    frames[0]["x"] = 1.2
    frames[1:1] = [{"x": 1.202, "y": 1.378, "theta": 0.05}]  # set down further left
    model, report = plan(data)
    slide = model.tasks[0].steps[-1]
    assert (slide.source, slide.target) == (State.A1, State.A1)
    assert slide.macro == "slide along the kept contacts"
    assert slide.motion.direction == pytest.approx((1, 0)) and slide.motion.distance > 0.75
    assert report.final_states["part1"] is State.A1


def snug_mm_scene(x: float = 110.05, resolution: float | None = None) -> dict:
    """A 20 mm peg lowered into a 20.1 mm slot (0.05 mm per side), resting at ``x``."""
    robot = {"arm": 1, "safe_height": 101.6, "grasp_height": 38.1, "gripper_radius": 5}
    if resolution is not None:
        robot["resolution"] = resolution
    block = {"width": 100, "height": 50}
    return {
        "format": "apo-sym-scene",
        "version": 1,
        "units": {"length": "mm", "angle": "deg"},
        "robot": robot,
        "observation_noise": {"position": 0.01, "angle": 0.01},
        "tables": {
            "parts_table": {
                "origin": [0, 0],
                "outline": {"rectangle": {"width": 254, "height": 203.2, "corner": [0, 0]}},
                "fixtures": [
                    {"name": "shelf", "rectangle": {"width": 254, "height": 25.4, "corner": [0, 0]}}
                ],
            },
            "work_table": {
                "origin": [381, 0],
                "outline": {"rectangle": {"width": 254, "height": 203.2, "corner": [0, 0]}},
                "fixtures": [
                    {"name": "left_block", "rectangle": {**block, "corner": [0, 0]}},
                    {"name": "right_block", "rectangle": {**block, "corner": [120.1, 0]}},
                    {
                        "name": "floor",
                        "rectangle": {"width": 20.1, "height": 25, "corner": [100, 0]},
                    },
                ],
            },
        },
        "parts": [
            {
                "name": "peg",
                "rectangle": {"width": 20, "height": 50},
                "grasps": [{"x": 0, "y": 15}],
                "storage": {"x": 50, "rest_on": "shelf", "side": "bottom"},
            }
        ],
        "observations": [
            {
                "part": "peg",
                "frames": [
                    {"x": x, "rest_on": "floor", "side": "bottom", "offset": [0, 40]},
                    {"x": x, "rest_on": "floor", "side": "bottom"},
                ],
            }
        ],
    }


def test_the_snug_peg_needs_a_robot_that_fine_and_the_refusal_says_so():
    # at the default 0.01 inch steps the check cannot tell which wall the peg touches
    with pytest.raises(VerificationError) as caught:
        plan(snug_mm_scene(x=110.0))
    message = str(caught.value)
    # a millimetre scene: its numbers in mm (0.01 inch steps, 0.006 inch placement)
    assert "(0.254 mm, robot.resolution" in message and "0.152 mm" in message
    assert "a smaller robot.resolution" in message and "observe it more precisely" not in message


@pytest.mark.parametrize(("x", "state"), [(110.05, State.A1), (110.0, State.B1)])
def test_the_snug_peg_plans_and_passes_with_the_robot_resolution_declared(x, state):
    # 0.01 mm steps: the peg centred in the slot touches only the floor; against the
    # left wall it touches the floor and that wall
    model, report = plan(snug_mm_scene(x=x, resolution=0.01))
    assert model.scene.robot.resolution == Fraction(1, 2540)
    assert report.final_states == {"peg": state}
    assert report.worst_penetration <= 0.0001
    insertion = model.tasks[0].steps[-1]
    assert (insertion.source, insertion.target) == (State.S, state)
    assert insertion.motion.direction == pytest.approx((0, -1))


def test_the_declared_resolution_still_refuses_an_interference_fit():
    # the same robot and a 20.2 mm peg: the walls are 0.05 mm inside it on each side
    data = snug_mm_scene(resolution=0.01)
    data["parts"][0]["rectangle"]["width"] = 20.2
    with pytest.raises(PlanningError, match="overlaps right_block"):
        plan(data)


def test_a_program_coarser_than_the_declared_robot_fails_the_check():
    # the plan of the 0.01 mm robot, run as a 0.01 inch program: rounding x by 0.07 mm
    # pushes the peg into a wall, which the robot's own precision cannot explain away
    model = plan_scene(scene_from_data(snug_mm_scene(resolution=0.01)))
    spec = model.scene
    coarse = replace(spec, robot=replace(spec.robot, resolution=Fraction(1, 100)))
    program = build_program(replace(model, scene=coarse))
    with pytest.raises(VerificationError, match="overlaps"):
        check_plan(model, program)


@pytest.mark.parametrize("resolution", [0.5, 0.00001])
def test_a_robot_resolution_outside_the_supported_range_is_refused(resolution):
    with pytest.raises(SceneFileError, match=rf"robot\.resolution: {resolution:g} mm is outside"):
        scene_from_data(snug_mm_scene(resolution=resolution))


def test_heights_are_refused_in_the_scenes_unit():
    data = snug_mm_scene()
    data["robot"]["grasp_height"] = 120
    with pytest.raises(SceneFileError, match=r"120 mm must be below safe_height 101\.6 mm"):
        scene_from_data(data)
