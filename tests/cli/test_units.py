"""Every length a person reads is in the scene's unit, the unit named: planning and check
errors, ``apo-sym validate`` (summary and problems) and the physics text of a millimetre
scene speak millimetres, not inches."""

from __future__ import annotations

import copy
import re

import pytest
import yaml

from apo_sym.apo.units import area_text, length_text, point_text, scene_units
from apo_sym.cli.main import main
from apo_sym.errors import InvalidInputError

from ..support.paths import ROOT

MM_SCENE = ROOT / "examples" / "peg_in_slot_mm.yaml"


@pytest.fixture
def mm_scene():
    return yaml.safe_load(MM_SCENE.read_text())


def written(tmp_path, data, name="scene.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return str(path)


def error_line(capsys, *argv) -> str:
    assert main(list(argv)) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err
    return err


def no_inch(text: str) -> bool:
    return re.search(r"\binch", text) is None


def test_lengths_in_the_scene_unit_and_back():
    with scene_units("mm"):
        assert length_text(1) == "25.4 mm"
        assert point_text((0.5, -1), "g") == "(12.7, -25.4) mm"
        assert area_text(1, ".5g") == "645.16 mm²"
        with scene_units("inch"):
            assert length_text(0.25, "g") == "0.25 inch"
        assert length_text(0.25, "g") == "6.35 mm"
    assert length_text(0.25, "g") == "0.25 inch"
    with pytest.raises(InvalidInputError, match="unknown length unit 'cm'"):
        with scene_units("cm"):
            pass


def test_validate_shows_a_mm_scene_in_mm(capsys):
    assert main(["validate", str(MM_SCENE)]) == 0
    out = capsys.readouterr().out
    assert "written and shown in mm and deg" in out
    assert "safe height 101.6, grasp height 25.4, gripper radius 6.35" in out
    assert "work_table: origin (381, 0)" in out
    assert "stored at (50.8, 50.8, 0°)" in out
    assert "frame 0: (101.6, 76.2, 0°) [rest_on slot_floor side bottom; offset (0, 25.4)]" in out


def test_validate_problems_of_a_mm_scene_are_in_mm(capsys, tmp_path, mm_scene):
    peg = mm_scene["parts"][0]
    peg["grasps"] = [{"x": 30, "y": 0}]  # off the 19.05 mm wide peg
    peg["storage"] = {"x": 50.8, "y": 30, "theta": 0}  # its bottom at 4.6 mm, in the shelf
    path = written(tmp_path, mm_scene)
    assert main(["validate", path]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines[0].endswith("parts[0].grasps[0]: grasp point (30, 0) mm is not on the part")
    # 19.05 mm wide, 25.4 - (30 - 25.4) = 20.8 mm into the shelf: 396.24 mm²
    assert lines[1].endswith("peg overlaps shelf at the parts table (area 396.2 mm²)")


def test_a_rest_on_that_misses_its_edge_names_the_edge_in_mm(capsys, tmp_path, mm_scene):
    mm_scene["observations"][0]["frames"][-1]["x"] = 300  # beyond the 25.4 mm slot floor
    assert main(["validate", written(tmp_path, mm_scene)]) == 2
    err = capsys.readouterr().err.splitlines()[0]
    assert "(from (114.3, 25.4) mm to (88.9, 25.4) mm)" in err and no_inch(err)


def test_a_planning_error_of_a_mm_scene_is_in_mm(capsys, tmp_path, mm_scene):
    mm_scene["observations"][0]["frames"] = [{"x": 101.6, "y": 120, "theta": 0}]
    err = error_line(capsys, "plan", written(tmp_path, mm_scene))
    assert re.search(r"touches nothing \(no vertex within 0\.\d+ mm of an edge\)", err)
    assert no_inch(err)


def test_a_grasp_refusal_of_a_mm_scene_is_in_mm(capsys, tmp_path, mm_scene):
    mm_scene["robot"]["gripper_radius"] = 40
    err = error_line(capsys, "plan", written(tmp_path, mm_scene))
    assert "finger footprint (radius 40 mm)" in err and no_inch(err)


def test_a_check_refusal_of_a_mm_scene_is_in_mm(capsys, tmp_path, mm_scene):
    # a 20 mm peg into a 20.1 mm slot: the robot's 0.254 mm steps cannot verify it
    mm_scene["observation_noise"] = {"position": 0.01, "angle": 0.01}
    mm_scene["tables"]["work_table"]["fixtures"] = [
        {"name": "left_block", "rectangle": {"width": 88.9, "height": 38.1, "corner": [0, 0]}},
        {"name": "right_block", "rectangle": {"width": 145, "height": 38.1, "corner": [109, 0]}},
        {"name": "slot_floor", "rectangle": {"width": 20.1, "height": 25.4, "corner": [88.9, 0]}},
    ]
    mm_scene["parts"][0]["rectangle"] = {"width": 20, "height": 50.8}
    for frame in mm_scene["observations"][0]["frames"]:
        frame["x"] = 98.95
    err = error_line(capsys, "plan", written(tmp_path, mm_scene))
    assert "the robot's steps (0.254 mm, robot.resolution; 0.01 deg) place a part only " in err
    assert "within 0.152 mm and 0.01 deg" in err and no_inch(err)


def test_a_penetration_refusal_of_a_mm_scene_is_in_mm(capsys, tmp_path):
    # the rounded program leaves the rhombus about 0.0017 inch (0.04 mm) in a wall
    data = yaml.safe_load((ROOT / "examples" / "rhombus_rotation_about_centre.yaml").read_text())
    mm = copy.deepcopy(data)
    mm["units"] = {"length": "mm", "angle": data.get("units", {}).get("angle", "deg")}
    scale = 25.4

    def scaled(value):
        if isinstance(value, bool) or not isinstance(value, int | float | list | dict):
            return value
        if isinstance(value, list):
            return [scaled(v) for v in value]
        if isinstance(value, dict):
            return {
                k: (v if k in ("theta", "angle", "arm") else scaled(v)) for k, v in value.items()
            }
        return value * scale

    for key in ("robot", "tables", "parts", "observations", "workspace"):
        if key in mm:
            mm[key] = scaled(mm[key])
    mm["observation_noise"] = {
        "position": data.get("observation_noise", {}).get("position", 0.005) * scale,
        "angle": data.get("observation_noise", {}).get("angle", 0.1),
    }
    mm["robot"]["max_penetration"] = 0.0254
    mm["robot"].pop("resolution", None)
    err = error_line(capsys, "plan", written(tmp_path, mm))
    assert re.search(r"cuts 0\.0\d+ mm into .* \(the scene allows 0\.0254 mm", err), err
    assert no_inch(err)


@pytest.mark.slow
def test_the_physics_text_of_a_mm_scene_is_in_mm(capsys):
    assert main(["plan", str(MM_SCENE), "--physics"]) == 0
    out = capsys.readouterr().out
    physics = out[out.index("\n   1 ") :]
    assert "depth 0 mm" in physics and "from its observed pose (tolerance 0.508 mm)" in physics
    assert re.search(r"deepest contact \d\.\d+(e-\d+)? mm\)$", physics.strip())
    assert no_inch(physics)
