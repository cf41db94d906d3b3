"""``apo-sym plan``: task model and program as text and as self-describing JSON (checked
against its published schema), every example planned, errors as one line or a JSON object."""

from __future__ import annotations

import json
import re
from pathlib import Path

import jsonschema
import pytest
import yaml

from apo_sym.apo.report import PLAN_SCHEMA
from apo_sym.apo.scenefile import EXAMPLE_STARTER_SCENE, parse_scene_text
from apo_sym.cli.main import main
from apo_sym.errors import VerificationError
from apo_sym.robot.program import parse_robotworld, program_from_json

from ..support.paths import ROOT

EXAMPLE = str(ROOT / "examples" / "three_part_assembly.yaml")
VALIDATOR = jsonschema.Draft202012Validator(PLAN_SCHEMA)

#: Every example scene and the transitions its parts must be planned with.
EXAMPLES = {
    "three_part_assembly.yaml": {
        "part1": ["A1->S T4", "S->S move", "S->A1 T4"],
        "part2": ["A1->S T4", "S->S move", "S->A1 T4"],
        "part3": ["A1->S T4", "S->S move", "S->E R6"],
    },
    "peg_in_slot.yaml": {"peg": ["A1->S T4", "S->S move", "S->A1 T4"]},
    "peg_in_slot_mm.yaml": {"peg": ["A1->S T4", "S->S move", "S->A1 T4"]},
    "latch_rotation_about_contact.yaml": {
        "latch": ["A1->S T4", "S->S move", "S->A T1", "A->A1 R4"]
    },
    "rhombus_rotation_about_centre.yaml": {"rhombus": ["A1->S T4", "S->S move", "S->E R6"]},
    "stacked_blocks.yaml": {
        "base_block": ["A1->S T4", "S->S move", "S->A1 T4"],
        "cap": ["A1->S T4", "S->S move", "S->A1 T4"],
    },
    "noisy_observations.yaml": {"block": ["A1->S T4", "S->S move", "S->A1 T4"]},
    "snug_peg_in_slot.yaml": {"peg": ["A1->S T4", "S->S move", "S->C1 obs", "C1->D1 T14"]},
    "tile_into_pocket.yaml": {"tile": ["A1->S T4", "S->S move", "S->A T1", "A->A1 R4"]},
    "two_parts.yaml": {
        "block_a": ["B1->S obs", "S->S move", "S->A1 T4", "A1->B1 obs"],
        "block_b": ["A1->S T4", "S->S move", "S->A1 T4", "A1->S T4", "S->S obs", "S->A1 T4"],
    },
}


def run_json(capsys, *argv):
    status = main(["plan", *argv, "--json"])
    out = capsys.readouterr()
    data = json.loads(out.out)
    VALIDATOR.validate(data)
    return status, data, out.err


#: The complete scene of the scene-file reference page (every field of the format).
COMPLETE = {name: ["A1->S T4", "S->S move", "S->A1 T4"] for name in ("bracket", "nut", "bar")}
SCENES = {
    **{f"examples/{name}": steps for name, steps in EXAMPLES.items()},
    "docs/data/complete_scene.yaml": COMPLETE,
}


def test_every_example_is_in_the_table():
    assert sorted(p.name for p in (ROOT / "examples").glob("*.yaml")) == sorted(EXAMPLES)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(SCENES))
def test_every_example_plans_and_passes_the_check(capsys, name):
    # strict: no key frame of an example is near another reading
    status, data, _ = run_json(capsys, str(ROOT / name), "--strict")
    assert status == 0 and data["status"] == "ok" and data["error"] is None
    steps = {
        p["name"]: [f"{t['from']}->{t['to']} {t['label']}" for t in p["transitions"]]
        for p in data["parts"]
    }
    assert steps == SCENES[name]
    check = data["check"]
    assert check["verdict"] == "passed"
    assert check["final_states"] == {p["name"]: p["final_state"] for p in data["parts"]}
    assert check["worst_penetration"] <= 0.01
    for part in data["parts"]:
        for frame in [part["storage"], *part["key_frames"]]:
            assert (frame["state"] == "S") == (frame["contacts"] == [])
            assert frame["near_readings"] == []
            # a correction is what localisation moved: at most twice the observation tolerance
            assert frame["correction"]["max_vertex_displacement"] <= 0.04


def test_plan_prints_task_model_program_and_check(capsys):
    assert main(["plan", EXAMPLE]) == 0
    out = capsys.readouterr().out
    model, rest = out.split("\nProgram (robotworld)\n")
    program, check = rest.rsplit("\n\n", 1)
    assert "part3: stored in A1, observed S -> E" in model
    assert "S -> E   R6    rotate to touch      CCW 20.00 deg about (30.000, 4.000)" in model
    assert model.count("A1 -> S   T4    translate to detach") == 3
    assert len(parse_robotworld(program).sections) == 9
    assert check.startswith("Execution check: 6 part motions simulated; worst penetration 0.0000")
    assert "inch (allowed 0.01); final poses" in check
    assert "(part1 A1, part2 A1, part3 E)" in check


def test_a_mm_scene_prints_its_lengths_in_mm(capsys):
    # the starter scene is written in mm: a 12.7 mm detach, a 25.4 mm descent, the
    # penetration allowed (0.01 inch) as 0.254 mm; the program stays in the robot's inches
    assert main(["plan", str(ROOT / "examples" / "peg_in_slot_mm.yaml")]) == 0
    model, rest = capsys.readouterr().out.split("\nProgram (robotworld)\n")
    assert "peg: stored in A1, observed S -> A1; grasp (0, 0) mm" in model
    assert "translate to detach  direction (0.000, 1.000), 12.70 mm" in model
    assert "translate to touch   direction (-0.000, -1.000), 25.40 mm" in model
    assert "inch" not in model
    assert "worst penetration 0.000 mm (allowed 0.254); final poses" in rest
    assert "MOVES(1,[2.00, 2.00, 4.00])" in rest  # above the peg at x 50.8 mm, 101.6 mm up


def test_a_mm_scene_gets_mm_in_its_json(capsys):
    status, data, _ = run_json(capsys, str(ROOT / "examples" / "peg_in_slot_mm.yaml"))
    assert status == 0 and data["units"]["length"] == "mm"
    assert data["scene"]["tables"]["work_table"]["origin"] == {"x": 381.0, "y": 0.0}
    peg = data["parts"][0]
    final = peg["key_frames"][-1]
    # x 101.6 mm on the work table at 381 mm, resting on the 25.4 mm floor: y 25.4 + 25.4
    assert final["localised_part_pose"] == {"x": 482.6, "y": 50.8, "theta": 0.0}
    assert (final["exact_part_pose"]["x"], final["exact_part_pose"]["y"]) == ("2413/5", "254/5")
    assert {c["point"]["y"] for c in final["contacts"]} == {25.4}
    assert peg["transitions"][0]["motion"]["distance"] == pytest.approx(12.7)
    assert data["check"]["allowed_penetration"] == pytest.approx(0.254)
    assert data["program"]["length_unit"] == "inch"  # the robot's numbers are inches
    assert data["program"]["commands"]["sections"][0]["commands"][1]["args"] == [2.0, 2.0, 4.0]


def test_plan_json_is_self_describing(capsys):
    status, data, _ = run_json(capsys, EXAMPLE)
    assert status == 0
    assert data["format"] == "apo-sym-plan" and data["schema_version"] == 4
    assert data["units"] == {"length": "inch", "angle": "deg", "frame": "robot"}
    assert data["scene"]["tables"]["work_table"]["origin"] == {"x": 24.0, "y": 2.0}
    assert [p["final_state"] for p in data["parts"]] == ["A1", "A1", "E"]
    part3 = data["parts"][2]
    rotation = part3["transitions"][-1]
    assert rotation["label"] == "R6" and rotation["motion"]["kind"] == "rotation"
    assert rotation["motion"]["angle"] == pytest.approx(20.0, abs=1e-4)
    assert rotation["motion"]["centre"] == pytest.approx({"x": 30.0, "y": 4.0})
    final = part3["key_frames"][-1]
    assert final["state"] == "E" and {c["touches"] for c in final["contacts"]} == {
        "left_post",
        "right_post",
        "base",
        "part2",
    }
    # the observed pose was 0.05 degree off; the correction says so, in degrees
    assert final["correction"]["dtheta"] == pytest.approx(-0.05, abs=1e-6)
    assert final["localised_part_pose"]["theta"] == 0.0
    assert final["exact_part_pose"] == {"x": "30", "y": "4", "cos": "1", "sin": "0"}
    # the gripper holds the grasp point, here the part frame's origin
    assert final["gripper_pose"] == final["localised_part_pose"]
    assert len(program_from_json(data["program"]["commands"]).sections) == 9
    assert parse_robotworld(data["program"]["text"]).sections
    assert data["check"]["final_states"] == {"part1": "A1", "part2": "A1", "part3": "E"}


def test_help_lists_the_dialects(capsys):
    with pytest.raises(SystemExit):
        main(["plan", "--help"])
    assert "robot dialect of the program: robotworld, json" in " ".join(
        capsys.readouterr().out.split()
    )


def test_schema_is_a_valid_json_schema(capsys):
    assert main(["plan", "--schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema == json.loads(json.dumps(PLAN_SCHEMA))


def test_example_prints_the_starter_scene(capsys):
    assert main(["plan", "--example"]) == 0
    text = capsys.readouterr().out
    assert text == EXAMPLE_STARTER_SCENE
    assert parse_scene_text(text).units == ("mm", "deg")
    # the mm example in examples/ is the starter scene with a header
    assert (ROOT / "examples" / "peg_in_slot_mm.yaml").read_text().endswith(text)


def test_dialect_json_with_json_and_output_file(tmp_path, capsys):
    out = tmp_path / "program.json"
    status, data, _ = run_json(
        capsys, str(ROOT / "examples" / "peg_in_slot.yaml"), "--dialect", "json", "-o", str(out)
    )
    assert status == 0 and data["program"]["dialect"] == "json"
    assert json.loads(data["program"]["text"]) == data["program"]["commands"]
    assert json.loads(out.read_text()) == data["program"]["commands"]
    assert [p.name for p in tmp_path.iterdir()] == ["program.json"]  # no temporary left


def test_no_check_skips_the_simulation(capsys, monkeypatch):
    import apo_sym.apo.execution as execution

    def refuse(*_):
        raise AssertionError("the check ran")

    monkeypatch.setattr(execution, "check_plan", refuse)
    path = str(ROOT / "examples" / "peg_in_slot.yaml")
    status, data, _ = run_json(capsys, path, "--no-check")
    assert status == 0 and data["check"] == {"verdict": "skipped"}
    assert main(["plan", path, "--no-check"]) == 0
    assert capsys.readouterr().out.rstrip().endswith("Execution check: skipped (--no-check)")


def test_failed_check_is_reported_with_the_command_and_no_program_written(
    tmp_path, capsys, monkeypatch
):
    import apo_sym.apo.execution as execution

    def fail(*_):
        raise VerificationError("program command 7: peg penetrates the work_table scene")

    monkeypatch.setattr(execution, "check_plan", fail)
    out = tmp_path / "program.txt"
    status, data, err = run_json(
        capsys, str(ROOT / "examples" / "peg_in_slot.yaml"), "-o", str(out)
    )
    assert status == 2 and data["status"] == "error"
    assert data["error"]["stage"] == "check" and data["error"]["command"] == 7
    assert data["check"]["verdict"] == "failed"
    assert data["parts"] and data["program"] is not None  # what was done before is kept
    assert err.startswith("apo-sym plan: error: program command 7")
    assert not out.exists()


def test_the_check_refuses_more_penetration_than_the_scene_allows(tmp_path, capsys):
    # the rounded program leaves the rhombus 0.0017 inch in a wall: reported, and
    # refused by a scene that allows less
    example = ROOT / "examples" / "rhombus_rotation_about_centre.yaml"
    status, report, _ = run_json(capsys, str(example))
    worst = report["check"]["worst_penetration"]
    assert status == 0 and report["check"]["allowed_penetration"] == 0.01 and worst > 0.001
    data = yaml.safe_load(example.read_text())
    data["robot"]["max_penetration"] = 0.001
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(data))
    status, report, _ = run_json(capsys, str(path))
    assert status == 2 and report["check"]["verdict"] == "failed"
    assert "(the scene allows 0.001 inch, robot.max_penetration)" in report["error"]["message"]


def test_a_clearance_below_the_robots_step_names_the_robot_as_the_cause(tmp_path, capsys):
    # a 20 mm peg into a 20.1 mm slot, observed precisely: the plan is right, but the
    # robot's 0.01 inch steps cannot verify which wall the peg touches
    data = yaml.safe_load((ROOT / "examples" / "peg_in_slot_mm.yaml").read_text())
    data["observation_noise"] = {"position": 0.01, "angle": 0.01}
    data["tables"]["work_table"]["fixtures"] = [
        {"name": "left_block", "rectangle": {"width": 88.9, "height": 38.1, "corner": [0, 0]}},
        {"name": "right_block", "rectangle": {"width": 145, "height": 38.1, "corner": [109, 0]}},
        {"name": "slot_floor", "rectangle": {"width": 20.1, "height": 25.4, "corner": [88.9, 0]}},
    ]
    data["parts"][0]["rectangle"] = {"width": 20, "height": 50.8}
    for frame in data["observations"][0]["frames"]:
        frame["x"] = 98.95
    path = tmp_path / "snug.yaml"
    path.write_text(yaml.safe_dump(data))
    status, report, _ = run_json(capsys, str(path))
    assert status == 2 and report["error"]["stage"] == "check"
    message = report["error"]["message"]
    assert "the robot's steps (0.254 mm, robot.resolution; 0.01 deg) place a part" in message
    assert "observe it more precisely" not in message and "finer steps" in message
    # the same scene with the robot's resolution declared at 0.01 mm plans and passes
    data["robot"]["resolution"] = 0.01
    path.write_text(yaml.safe_dump(data))
    status, report, _ = run_json(capsys, str(path))
    assert status == 0 and report["check"]["verdict"] == "passed"
    assert report["check"]["final_states"] == {"peg": "A1"}
    assert re.search(r"MOVES\(1,\[\d+\.\d{6}, ", report["program"]["text"])  # 0.000394 inch


def stacked(tmp_path, change):
    data = yaml.safe_load((ROOT / "examples" / "stacked_blocks.yaml").read_text())
    change(data)
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


def three_part(tmp_path, change):
    data = yaml.safe_load(Path(EXAMPLE).read_text())
    change(data)
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


def test_a_reading_near_another_is_flagged_and_strict_refuses_it(tmp_path, capsys):
    def beyond_the_declared_noise(data):
        # part1 0.009 inch and 0.244 degree off with 0.005 inch and 0.2 degree declared
        data["observation_noise"] = {"position": 0.005, "angle": 0.2}
        data["observations"][0]["frames"][1] = {"x": 2.0, "y": 1.384, "theta": 0.244}

    path = three_part(tmp_path, beyond_the_declared_noise)
    assert main(["plan", path, "--no-check"]) == 0
    out = capsys.readouterr().out
    assert "part1: stored in A1, observed S -> A;" in out
    assert (
        "  warning: frame 1 read as A (1 contact), but A1 with 2 contacts (touching base) fits"
        in out
    )
    status, data, _ = run_json(capsys, path, "--no-check")
    near = data["parts"][0]["key_frames"][1]["near_readings"]
    assert status == 0 and "A1" in [r["state"] for r in near]
    assert all(r["cost"] > 2 and r["contacts"] >= 1 for r in near)
    status, data, err = run_json(capsys, path, "--strict")
    assert status == 2 and data["error"]["stage"] == "recognition"
    assert data["error"]["field"] == "observations[0].frames[1]"
    assert "(strict)" in data["error"]["message"] and "\n" not in err.strip()


def test_planning_failure_keeps_the_parts_before_it(tmp_path, capsys):
    def lift_cap(data):
        data["observations"][1]["frames"][-1]["offset"] = [0, 2]  # the cap touches nothing

    path = stacked(tmp_path, lift_cap)
    status, data, err = run_json(capsys, path)
    assert status == 2 and data["error"]["stage"] == "recognition"
    assert data["error"]["field"] == "observations[1]"
    assert "touches nothing" in data["error"]["message"]
    assert [p["name"] for p in data["parts"]] == ["base_block"]
    assert data["program"] is None and data["check"] == {"verdict": "not run"}
    assert "\n" not in err.strip()
    # as text: the parts planned before the failure, then one error line
    assert main(["plan", path]) == 2
    out = capsys.readouterr()
    assert out.out.startswith("Task model of") and "cap" not in out.out
    assert out.err.startswith("apo-sym plan: error: observations[1]: the final pose of cap")


def test_load_failure_is_a_json_error_object(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text("format: apo-sym-scene\nversion: 1\n")
    status, data, _ = run_json(capsys, str(path))
    assert status == 2 and data["scene"] is None and data["parts"] == []
    assert data["error"]["stage"] == "load" and data["error"]["type"] == "SceneFileError"
    assert "'robot' is a required property" in data["error"]["message"]
    status, data, _ = run_json(capsys, str(tmp_path / "none.yaml"))
    assert status == 2 and data["error"]["type"] == "FileNotFoundError"


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("parts: [", "malformed YAML"),
        ("format: apo-sym-scene\nversion: 1\n", "(top level): 'robot' is a required property"),
        (Path(EXAMPLE).read_text().replace("version: 1", "version: 2"), "version: 1 was expected"),
        (Path(EXAMPLE).read_text().replace("part: part2", "part: gear"), "unknown part 'gear'"),
    ],
)
def test_bad_scene_files_give_one_line(tmp_path, capsys, text, match):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    assert main(["plan", str(path)]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert err.startswith("apo-sym plan: error: ") and match in err and "\n" not in err
    assert captured.out == ""


def test_missing_file_unknown_dialect_and_no_file(tmp_path, capsys):
    assert main(["plan", str(tmp_path / "none.yaml")]) == 2
    assert "No such file or directory" in capsys.readouterr().err
    assert main(["plan", EXAMPLE, "--dialect", "val"]) == 2
    assert "unknown robot dialect 'val'" in capsys.readouterr().err
    assert main(["plan"]) == 2
    assert "a scene FILE is needed" in capsys.readouterr().err


def test_plot_writes_pictures(tmp_path, capsys):
    out = tmp_path / "pictures"
    assert main(["plan", str(ROOT / "examples" / "peg_in_slot.yaml"), "--plot", str(out)]) == 0
    names = sorted(p.name for p in out.iterdir())
    stems = ["motions", "peg-key-frames", "peg-localisation", "storyboard"]
    assert names == sorted(f"{s}.{e}" for s in stems for e in ("png", "svg"))


def test_the_planar_loader_refuses_a_spatial_scene_by_name():
    """The planar loader does not read a ``space: 3d`` file as a broken planar one (the
    command plans it with the 3-D planner: tests/cli/test_plan_spatial.py)."""
    from apo_sym.apo.scenefile import load_scene_file
    from apo_sym.errors import SceneFileError

    path = ROOT / "examples" / "spatial" / "peg_in_hole_3d.yaml"
    with pytest.raises(SceneFileError, match=r"a spatial scene \(space: 3d\)"):
        load_scene_file(path)
