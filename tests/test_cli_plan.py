"""``apo-sym plan``: task model and program, as text and as JSON; errors as one line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from apo_sym.cli.main import main
from apo_sym.robot.program import parse_robotworld, program_from_json

EXAMPLE = str(Path(__file__).resolve().parent.parent / "examples" / "three_part_assembly.yaml")


def test_plan_prints_task_model_program_and_check(capsys):
    assert main(["plan", EXAMPLE]) == 0
    out = capsys.readouterr().out
    model, rest = out.split("\nProgram (robotworld)\n")
    program, check = rest.rsplit("\n\n", 1)
    assert "part3: stored in A1, observed S -> E" in model
    assert "S -> E   R6    rotate to touch      CCW 20.00 deg about (30.000, 4.000)" in model
    assert model.count("A1 -> S   T4    translate to detach") == 3
    assert len(parse_robotworld(program).sections) == 9
    assert check.startswith("Execution check: 6 part motions simulated without penetration")
    assert "(part1 A1, part2 A1, part3 E)" in check


def test_plan_json(capsys):
    assert main(["plan", EXAMPLE, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [t["final_state"] for t in data["task_model"]] == ["A1", "A1", "E"]
    rotation = data["task_model"][2]["transitions"][-1]
    assert rotation["label"] == "R6" and rotation["motion"]["kind"] == "rotation"
    assert rotation["motion"]["angle"] == pytest.approx(20.0, abs=1e-4)
    assert len(program_from_json(data["program"]).sections) == 9
    assert data["execution"]["final_states"] == {"part1": "A1", "part2": "A1", "part3": "E"}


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
    err = capsys.readouterr().err.strip()
    assert err.startswith("apo-sym plan: error: ") and match in err and "\n" not in err


def test_missing_file_and_unknown_dialect(tmp_path, capsys):
    assert main(["plan", str(tmp_path / "none.yaml")]) == 2
    assert "No such file or directory" in capsys.readouterr().err
    assert main(["plan", EXAMPLE, "--dialect", "val"]) == 2
    assert "unknown robot dialect 'val'" in capsys.readouterr().err
