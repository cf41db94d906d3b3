"""Friction in the physics run: the scene's coefficients on the geoms and the tables, a
pair the larger, the parameters' override winning, and Coulomb's law on the table."""

from __future__ import annotations

import copy

import mujoco
import pytest

from apo_sym.apo.plan import plan_scene
from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE, scene_from_data
from apo_sym.physics import PhysicsParameters, build_model, initial_data

GRAVITY = 9.81  # m/s², as the model's


def minimal(friction=None, block=None, fence=None):
    """The minimal scene's plan with a scene friction and the block's and fence's own."""
    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    for where, value in (
        (data, friction),
        (data["parts"][0], block),
        (data["tables"]["parts_table"]["fixtures"][0], fence),
    ):
        if value is not None:
            where["friction"] = value
    return plan_scene(scene_from_data(data))


def coefficients(built):
    """Each owner's geom friction (sliding coefficient)."""
    out = {}
    for g, owner in enumerate(built.geom_owner):
        out.setdefault(owner, set()).add(float(built.model.geom_friction[g][0]))
    return out


def test_a_scene_friction_is_every_geoms_and_the_tables():
    built = build_model(minimal(friction=0.8))
    assert coefficients(built) == {"block": {0.8}, "fence": {0.8}, "base": {0.8}}
    weight = float(built.model.body_mass[1]) * GRAVITY
    assert built.table_friction["block"][:2] == pytest.approx((0.8 * weight, 0.8 * weight))
    assert built.friction == {"block": 0.8, "fence": 0.8, "base": 0.8}
    assert built.table_coefficients == {"block": 0.8}


def test_without_a_scene_friction_the_defaults_apply():
    built = build_model(minimal())
    assert coefficients(built) == {"block": {0.3}, "fence": {0.3}, "base": {0.3}}
    assert built.table_coefficients == {"block": 0.25}


def test_a_contact_takes_the_larger_coefficient_of_its_two_bodies():
    # the block is stored resting on the fence: MuJoCo lists their contact at the start
    for block, fence, expected in ((0.1, 1.2, 1.2), (0.9, 0.2, 0.9)):
        built = build_model(minimal(block=block, fence=fence))
        assert coefficients(built)["block"] == {block} and coefficients(built)["base"] == {0.3}
        _, data = initial_data(built)
        owners = {
            tuple(sorted((built.geom_owner[c.geom1], built.geom_owner[c.geom2])))
            for c in data.contact[: data.ncon]
        }
        assert owners == {("block", "fence")}
        assert {float(c.friction[0]) for c in data.contact[: data.ncon]} == {expected}
        # on the table: the larger of the table's (0.25 by default) and the block's own
        assert built.table_coefficients == {"block": max(0.25, block)}


def test_the_parameters_override_the_scene():
    plan = minimal(friction=0.8, block=1.5)
    built = build_model(plan, params=PhysicsParameters(friction=0.4))
    assert coefficients(built) == {"block": {0.4}, "fence": {0.4}, "base": {0.4}}
    assert built.table_coefficients == {"block": 0.8}  # friction does not reach the tables
    built = build_model(plan, params=PhysicsParameters(table_friction=0.1))
    assert coefficients(built)["block"] == {1.5} and coefficients(built)["fence"] == {0.8}
    assert built.table_coefficients == {"block": 0.1}


@pytest.mark.parametrize("mu", [0.05, 0.1])
def test_the_scenes_table_friction_stops_a_sliding_part_where_coulomb_says(mu):
    built = build_model(minimal(friction=mu))
    model, data = initial_data(built)
    x0, speed = float(data.qpos[0]), 0.05  # m/s along x
    data.qvel[0] = speed
    mujoco.mj_step(model, data, nstep=1000)  # 0.5 s: it stops within 0.1 s
    assert abs(data.qvel[0]) < 1e-9
    # the distance of a uniform deceleration mu g, v² / (2 mu g), to 5 %: MuJoCo's dry
    # friction is a soft constraint, it lets the part slip a little farther (0.5 %, 3 %)
    assert float(data.qpos[0]) - x0 == pytest.approx(speed**2 / (2 * mu * GRAVITY), rel=0.05)
