"""The controllers on a block held above a base plate: position moves go where they are
told, guarded moves stop on contact, compliant moves keep their force band."""

from __future__ import annotations

import math

import numpy as np
import pytest

from apo_sym.apo.plan import plan_scene
from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE, scene_from_data
from apo_sym.geometry.poses import Pose
from apo_sym.physics import (
    PhysicsParameters,
    World,
    build_model,
    compliant_rotation,
    compliant_slide,
    guarded_move,
    line,
    position_move,
    turn,
)

PARAMS = PhysicsParameters()
# the minimal scene's work table is at (20, 0), its base plate's top at y = 0.5; the block
# is 2 x 1 inch, held at its centre
HOVER = 1.25  # the block's underside 0.25 inch above the plate


@pytest.fixture(scope="module")
def plan():
    return plan_scene(scene_from_data(EXAMPLE_MINIMAL_SCENE))


@pytest.fixture
def world(plan):
    built = build_model(plan, {"block": Pose(24.0, HOVER, 0.0)})
    w = World(built, PARAMS, 1.0)  # the tool starts at the grasp height
    w.command(np.array([24.0, HOVER, 1.0, 0.0]))
    w.advance()
    assert w.part_under_tool(1.0) == "block"
    w.close("block")
    w.start_watch(1)
    return w


def test_paths_are_lines_and_turns_about_their_centre():
    p = line(np.array([0, 0, 1, 0.0]), np.array([3, 4, 1, 0.0]))
    assert p.length == 5 and p.at(2.5) == pytest.approx([1.5, 2, 1, 0])
    assert p.twist(np.zeros(2)) == pytest.approx([0.6, 0.8, 0])
    t = turn(np.array([1, 0, 1, 0.0]), (0, 0), math.pi / 2)
    assert t.end == pytest.approx([0, 1, 1, math.pi / 2])
    assert t.twist(np.array([1.0, 0.0])) == pytest.approx([0, 1, 1])  # CCW about the origin


def test_a_position_move_in_free_space_ends_where_it_was_sent(world):
    out = position_move(
        world, line(world.tool, world.tool + np.array([1, 0.1, 0, 0])), PARAMS.move_speed
    )
    assert (
        out.stop == "end" and world.displacement("block", np.array([25, 1.35, 0])) < 2e-3
    )  # the weld trails by ~0.001


def test_a_guarded_move_stops_on_the_plate(world):
    down = line(
        world.tool, world.tool - np.array([0, 0.25, 0, 0])
    )  # planned to end touching the plate
    out = guarded_move(world, down)
    assert out.stop == "contact" and out.controller == "guarded move"
    assert PARAMS.guard_force <= world.watch.force < 3 * PARAMS.force_limit / 4
    assert world.pose("block")[1] == pytest.approx(1.0, abs=2e-3)
    assert world.watch.pushed_by == "base"


def test_a_guarded_move_that_finds_nothing_says_so(world):
    short = line(world.tool, world.tool - np.array([0, 0.1, 0, 0]))  # the plate is 0.25 away
    assert guarded_move(world, short).stop == "no contact"


def test_position_control_into_the_plate_jams(world):
    out = position_move(
        world, line(world.tool, world.tool - np.array([0, 0.5, 0, 0])), PARAMS.move_speed
    )
    assert out.stop == "jam" and world.watch.force > PARAMS.force_limit


def test_a_compliant_slide_keeps_its_force_band_on_the_plate(world):
    guarded_move(world, line(world.tool, world.tool - np.array([0, 0.25, 0, 0])))
    out = compliant_slide(
        world, line(world.tool, world.tool + np.array([1, 0, 0, 0])), np.array([[0, 1]])
    )
    assert out.stop == "end" and out.band is not None
    low, high = PARAMS.force_band
    assert low <= out.band[0] <= PARAMS.contact_force <= out.band[1] <= high
    assert world.pose("block")[0] == pytest.approx(25.0, abs=2e-3)


def test_a_compliant_rotation_turns_about_the_kept_corner(world):
    guarded_move(world, line(world.tool, world.tool - np.array([0, 0.25, 0, 0])))
    corner = (25 - 0.0005, 0.5)  # the block's lower right corner, on the plate
    # clockwise about its right corner lifts the block's left end off the plate
    out = compliant_rotation(world, turn(world.tool, corner, math.radians(-10)),
                             np.array([[0, 1]]))  # fmt: skip
    assert out.stop == "end"
    low, high = PARAMS.force_band
    assert out.band is not None and low <= out.band[0] and out.band[1] <= high
    x, y, theta = world.pose("block")
    assert math.degrees(theta) == pytest.approx(-10, abs=0.05)
    # the corner stayed put (within the wrist's compliance and the contact's give)
    c, s = math.cos(theta), math.sin(theta)
    assert (x + c + 0.5 * s, y + s - 0.5 * c) == pytest.approx(corner, abs=5e-3)


def test_a_turn_into_the_plate_under_position_control_jams(world):
    guarded_move(world, line(world.tool, world.tool - np.array([0, 0.25, 0, 0])))
    corner = (25 - 0.0005, 0.5)
    out = position_move(world, turn(world.tool, corner, math.radians(5)), PARAMS.move_speed)
    assert out.stop in ("jam", "penetration")


def test_an_insertion_landing_on_a_flat_plate_slides_the_wrist_travel_and_is_stuck(world):
    # an insertion expects no contact against it: on the plate it holds and slides
    # sideways looking for the opening, and there is none
    down = line(world.tool, world.tool - np.array([0, 0.5, 0, 0]))
    out = guarded_move(world, down, guard=False, contact_at=0.5)
    assert out.stop == "stuck" and out.travelled < 0.3
    moved = abs(world.tool[0] - 24.0)
    assert PARAMS.wrist_travel * 0.99 <= moved <= PARAMS.wrist_travel * 1.01
    assert world.watch.force < PARAMS.force_limit  # it held, it did not push on


def test_a_diverging_simulation_is_reported_not_reset(world, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    world.data.qvel[0] = np.inf  # as a blown-up solver would leave it
    out = position_move(world, line(world.tool, world.tool + np.array([1, 0, 0, 0])), 4.0)
    assert out.stop == "unstable" and world.watch.unstable and not world.stable()
    assert world.diverged.startswith("MuJoCo: NaN, Inf or huge value in Q")  # QPOS or QVEL
    assert not any(tmp_path.iterdir())  # MuJoCo wrote no MUJOCO_LOG.TXT
