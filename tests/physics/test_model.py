"""The MuJoCo model of a plan: bodies, geoms, joints, welds and units as documented."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from apo_sym.errors import InvalidInputError
from apo_sym.geometry.poses import Pose
from apo_sym.physics import INCH, PhysicsParameters, World, build_model, fixture_names
from apo_sym.physics.model import initial_data, storage_poses

from .scenes import example


def test_three_part_scene_has_every_body_named_and_pieces_for_the_l_shape():
    plan = example("three_part_assembly.yaml")
    built = build_model(plan)
    assert built.parts == ("part1", "part2", "part3")
    owners = sorted(set(built.geom_owner))
    assert owners == sorted(["part1", "part2", "part3", "shelf", "wedge", "base", "left_post",
                             "right_post", "column"])  # fmt: skip
    assert built.geom_owner.count("part1") == 2  # the L-shaped part: two convex pieces
    model = built.model
    assert model.nbody == 5 and model.neq == 3 and model.njnt == 12
    assert all(model.body_mass[1:4] > 0)
    xml = built.spec.to_xml()
    assert '<body name="part1">' in xml and 'mocap="true"' in xml and "weld" in xml


def test_joints_put_a_part_at_its_pose_and_the_world_reads_it_back():
    plan = example("tile_into_pocket.yaml")
    start = {"tile": Pose(3.0, 2.0, 0.3)}
    built = build_model(plan, start)
    world = World(built, PhysicsParameters(), 4.0)
    assert world.pose("tile") == pytest.approx([3.0, 2.0, 0.3])
    assert world.height("tile") == 0.0
    geom = built.geom_owner.index("tile")
    # the tile's geom (a box 1.6 x 0.5, shrunk by the clearance) is centred on its pose
    assert world.data.geom_xpos[geom][:2] / INCH == pytest.approx([3.0, 2.0])
    size = built.model.geom_size[geom] / INCH
    assert size[:2] == pytest.approx([0.8 - 0.0005, 0.25 - 0.0005])


def test_storage_poses_are_the_localised_ones_in_the_robot_frame():
    plan = example("snug_peg_in_slot.yaml")
    (pose,) = storage_poses(plan).values()
    assert (float(pose.x), float(pose.y)) == pytest.approx((5.0, 3.75))  # origin (2, 2)


def test_fixture_names_are_qualified_only_when_two_tables_share_one():
    plan = example("peg_in_slot.yaml")
    names = fixture_names(plan.scene)
    assert set(names.values()) == {"shelf", "left_wall", "right_wall", "slot_floor"}


def test_the_table_holds_a_resting_part_and_its_friction_stops_it():
    plan = example("peg_in_slot.yaml")
    built = build_model(plan)
    model, data = initial_data(built)
    assert model is not built.model  # a run changes its own copy
    weight = built.table_friction["peg"][0] / 0.25  # m g (table_friction 0.25)
    assert weight == pytest.approx(float(built.model.body_mass[1]) * 9.81)
    data.qvel[0] = 0.05  # slide it along x at 5 cm/s
    mujoco.mj_step(model, data, nstep=400)  # 0.2 s: dry friction 0.25 g stops it in 20 ms
    assert abs(data.qvel[0]) < 1e-6 and abs(data.qpos[2]) < 1e-5  # on the table, to 0.0004 inch


def test_parameters_are_checked():
    with pytest.raises(Exception, match="contact_force 9 N must lie inside force_band"):
        PhysicsParameters(contact_force=9)
    with pytest.raises(Exception, match="timestep must be a finite number > 0"):
        PhysicsParameters(timestep=math.nan)
    for kwargs, message in [
        ({"timestep": 1e-30}, r"timestep must be at least 1 / MAX_STEPS_PER_SECOND = 1e-05 s"),
        ({"timestep": 10.0}, "at most half of contact_timeconst and weld_timeconst"),
        ({"contact_timeconst": 0.0005}, r"at most half .* \(0\.0005 s\)"),
        ({"control_steps": 10**9}, "must be at most MAX_CONTROL_PERIOD = 0.05 s"),
    ]:
        with pytest.raises(InvalidInputError, match=message):
            PhysicsParameters(**kwargs)
    assert PhysicsParameters().as_dict()["force_band"] == [0.1, 8.0]
    assert np.isclose(PhysicsParameters().control_period, 0.002)
