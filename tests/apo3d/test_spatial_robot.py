"""The ``robot`` section of a spatial scene: defaults equal to the planner's fixed
values, a tighter max_penetration refuses what the default accepts, the resolution
and safe height read and checked, screws kept in contact proved within the allowance
(or refused, never sampled)."""

from __future__ import annotations

import math
from fractions import Fraction

import jsonschema
import pytest
import yaml

from apo_sym.apo3d import (
    EXAMPLE_SPATIAL_SCENE,
    SPATIAL_PENETRATION_ALLOWANCE,
    check_spatial_scene_data,
    plan_spatial_scene,
    spatial_scene_from_data,
)
from apo_sym.apo3d.spatial_execution import _Run
from apo_sym.apo3d.spatial_motions import motion_between, screw_sample
from apo_sym.apo3d.spatial_report import SPATIAL_PLAN_SCHEMA, _check_line, spatial_plan_report
from apo_sym.apo3d.spatial_spec import SpatialRobotSpec
from apo_sym.errors import PlanningError, SceneFileError, VerificationError
from apo_sym.robot.program import STEPPER_RESOLUTION
from apo_sym.robot.sixaxis import emit6
from apo_sym.solids import Screw, SpatialPose, penetration_depth, screw_depth

from ..support.paths import ROOT

TIPPED = ROOT / "examples" / "spatial" / "tip_over_edge_3d.yaml"  # units: mm


def _scene(data=EXAMPLE_SPATIAL_SCENE, **robot):
    return spatial_scene_from_data({**data, "robot": robot}, "robot.yaml")


def test_the_defaults_are_the_planners_former_fixed_values():
    robot = SpatialRobotSpec()
    assert robot.step == STEPPER_RESOLUTION and robot.safe_height is None
    assert float(robot.max_penetration) == SPATIAL_PENETRATION_ALLOWANCE
    assert spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE).robot == robot
    assert _scene().robot == robot  # an empty section keeps every default
    written = _scene(resolution=0.01, max_penetration=0.01)
    assert written.robot == robot
    plain = plan_spatial_scene(spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE))
    again = plan_spatial_scene(written)
    assert emit6(again.program, "apo6") == emit6(plain.program, "apo6")
    assert plain.model.safe_height == again.model.safe_height == Fraction(7, 2)


def test_a_tighter_max_penetration_refuses_what_the_default_accepts():
    data = yaml.safe_load(TIPPED.read_text())
    accepted = plan_spatial_scene(spatial_scene_from_data(data, "tip.yaml"))
    assert 0 < accepted.execution.worst_penetration < 0.01
    tight = _scene(data, max_penetration=0.001)  # mm
    assert tight.robot.max_penetration == Fraction(1, 1000) / Fraction(254, 10)
    with pytest.raises(VerificationError, match=r"more than the allowed 0\.001 mm"):
        plan_spatial_scene(tight)


def test_a_finer_resolution_puts_every_position_on_its_grid():
    plan = plan_spatial_scene(_scene(resolution=0.003))
    assert plan.execution is not None
    positions = [v for s in plan.program.sections for c in s.commands if c.position
                 for v in c.position]  # fmt: skip
    assert positions and all(Fraction(v) % Fraction(3, 1000) == 0 for v in positions)
    assert any(Fraction(v) % Fraction(1, 100) != 0 for v in positions)


def test_a_coarser_resolution_is_refused_naming_the_field():
    spec, problems = check_spatial_scene_data(
        {**EXAMPLE_SPATIAL_SCENE, "robot": {"resolution": 0.02}}
    )
    assert spec is None and len(problems) == 1
    assert "robot.resolution: 0.02 inch is outside 1e-6 to 0.01 inch" in problems[0]
    with pytest.raises(SceneFileError, match=r"robot: Additional properties"):
        spatial_scene_from_data({**EXAMPLE_SPATIAL_SCENE, "robot": {"arm": 1}}, "r.yaml")


def test_a_given_safe_height_is_used_and_a_low_one_refused():
    plan = plan_spatial_scene(_scene(safe_height=5))
    assert plan.model.safe_height == 5
    glob = plan.model.tasks[0].steps[1].motion
    assert max(p.translation[2] for p in glob.waypoints) == 5
    with pytest.raises(
        PlanningError, match=r"robot\.safe_height: 2 inch is below the highest body"
    ):
        plan_spatial_scene(_scene(safe_height=2))


def test_the_tipped_blocks_screws_are_proved_within_the_allowance_not_sampled():
    plan = plan_spatial_scene(spatial_scene_from_data(yaml.safe_load(TIPPED.read_text())))
    assert plan.execution.proved_screws == 2  # the two turns keep the edge on the table
    assert not hasattr(plan.execution, "sampled_screws")
    line = _check_line(plan)
    assert "2 screws kept in contact proved within the allowance" in line
    assert "(allowed 0.2540 mm)" in line and "sampled" not in line
    data = spatial_plan_report(plan.model.scene, plan=plan)
    jsonschema.validate(data, SPATIAL_PLAN_SCHEMA)
    assert data["check"]["screws_proved_within_allowance"] == 2
    assert "screws_sampled" not in data["check"]


def test_a_screw_not_proved_within_the_allowance_is_refused_not_sampled(monkeypatch):
    monkeypatch.setattr(screw_depth, "DEPTH_PROOF_AXES", 0)  # no axis: nothing is proved
    monkeypatch.setattr(screw_depth, "MAX_DEPTH_PROOF_DEPTH", 1)
    with pytest.raises(VerificationError, match=r"the screw of block along .* could not be "
                       r"proved to stay within the allowed 0\.254 mm"):  # fmt: skip
        plan_spatial_scene(spatial_scene_from_data(yaml.safe_load(TIPPED.read_text())))


def test_a_screw_dipping_between_the_old_sixteen_samples_is_refused():
    # a rod 4 inch long swung by 160 degrees about a line 3.985 inch above the work
    # table, starting 85 degrees off the vertical: its end is 0.015 inch into the table
    # (the allowance is 0.01) only near 85/160 of the turn, half way between two of
    # sixteen equal angle samples, where it is 0.004 inch above the table
    rod = {**EXAMPLE_SPATIAL_SCENE["parts"][0], "box": {"size": [0.1, 0.1, 4]}}
    seen = {
        "part": "block",
        "frames": [{"x": 2, "y": 1, "z": 5}, {"x": 2, "y": 1, "rest_on": "plate.top"}],
    }
    data = {**EXAMPLE_SPATIAL_SCENE, "parts": [rod], "observations": [seen]}
    spec = spatial_scene_from_data(data, "rod.yaml")
    run = _Run(plan_spatial_scene(spec, check=False).model)
    h = Fraction(3985, 1000)
    hang = SpatialPose(translation=(0, 0, -2))  # its top end at the body frame's origin
    axis = SpatialPose(translation=(24, 8, h))  # over the work table, off the plate

    def at(degrees):
        turn = Screw.from_angle((0, 0, 0), (1, 0, 0), 0, math.radians(degrees)).pose()
        return axis.compose(turn).compose(hang)

    motion = motion_between(at(-85), at(75))
    assert motion.kind == "screw" and round(motion.angle_degrees, 3) == 160
    bodies = run.bodies("block")
    olds = [screw_sample(motion.screw, k / 16).compose(motion.start) for k in range(17)]
    assert all(penetration_depth(run.solids["block"].transformed(p), b) <= 0.01
               for p in olds for b in bodies.values())  # fmt: skip
    with pytest.raises(
        VerificationError,
        match=r"block penetrates work_table\.table by 0\.01\d+ inch during its screw, 5\d% along",
    ):
        run.sweep(7, "block", motion)
