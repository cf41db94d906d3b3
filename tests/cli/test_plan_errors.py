"""``apo-sym plan --json`` reports an error of every stage as the documented JSON object on
stdout (following the published schema) with exit status 2, never empty output."""

from __future__ import annotations

import copy
import json

import jsonschema
import pytest
import yaml

import apo_sym.apo.execution as execution
import apo_sym.apo.program as program
import apo_sym.physics as physics
import apo_sym.viz.plan as viz_plan
from apo_sym.apo.report import PLAN_SCHEMA, STAGES
from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE
from apo_sym.cli.main import main
from apo_sym.errors import InvalidGeometryError, InvalidInputError, PlanningError, VerificationError
from apo_sym.physics import PLAN_PHYSICS_SCHEMA


@pytest.fixture
def minimal(tmp_path):
    path = tmp_path / "minimal.yaml"
    path.write_text(yaml.safe_dump(EXAMPLE_MINIMAL_SCENE), encoding="utf-8")
    return path


def failed(capsys, *argv, schema=PLAN_SCHEMA):
    """Run ``apo-sym plan ... --json``: it must fail with status 2 and one JSON object."""
    status = main(["plan", *argv, "--json"])
    out = capsys.readouterr()
    assert status == 2, out
    data = json.loads(out.out)
    jsonschema.Draft202012Validator(schema).validate(data)
    assert data["status"] == "error" and data["error"]["stage"] in STAGES
    assert out.err.startswith("apo-sym plan: error: ") and out.err.count("\n") == 1
    return data


def test_no_file_is_a_load_error(capsys):
    data = failed(capsys)
    assert data["error"]["stage"] == "load" and data["error"]["type"] == "InvalidInputError"
    assert "a scene FILE is needed" in data["error"]["message"]


def test_an_unknown_dialect_is_a_load_error(capsys, minimal):
    data = failed(capsys, str(minimal), "--dialect", "val")
    assert data["error"]["stage"] == "load" and "unknown robot dialect" in data["error"]["message"]


def test_a_bad_scene_is_a_load_error(capsys, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("parts: [", encoding="utf-8")
    data = failed(capsys, str(path))
    assert data["error"]["stage"] == "load" and data["error"]["type"] == "SceneFileError"


def test_a_recognition_failure_is_a_recognition_error(capsys, tmp_path):
    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    data["observations"][0]["frames"] = [{"x": 2, "y": 3, "theta": 0}]  # touches nothing
    path = tmp_path / "floating.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    out = failed(capsys, str(path))
    assert out["error"]["stage"] == "recognition" and out["error"]["type"] == "PlanningError"
    assert out["error"]["field"] == "observations[0]"


def test_a_strict_refusal_of_a_near_motion_is_a_recognition_error(capsys, tmp_path):
    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    data["observations"][0]["frames"] = [{"x": 2, "y": 2, "theta": 0.35}, {"x": 2, "y": 1}]
    path = tmp_path / "tilted.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    out = failed(capsys, str(path), "--strict")
    assert out["error"]["stage"] == "recognition" and "(strict)" in out["error"]["message"]


def test_a_program_failure_is_a_program_error(capsys, minimal, monkeypatch):
    def refuse(*_):
        raise PlanningError("observations[0]: a motion the robot cannot execute")

    monkeypatch.setattr(program, "build_program", refuse)
    data = failed(capsys, str(minimal))
    assert data["error"]["stage"] == "program" and data["parts"] and data["program"] is None


def test_a_plot_failure_is_a_plot_error(capsys, minimal, tmp_path, monkeypatch):
    def refuse(*_, **__):
        raise InvalidInputError("cannot draw a GeometryCollection")

    monkeypatch.setattr(viz_plan, "write_plan_figures", refuse)
    data = failed(capsys, str(minimal), "--plot", str(tmp_path / "pictures"))
    assert data["error"]["stage"] == "plot" and data["program"] is not None
    assert not (tmp_path / "pictures").exists()


def test_a_check_failure_is_a_check_error(capsys, tmp_path):
    # the robot's 0.01 inch steps leave the rhombus 0.0017 inch in a wall; allowed 0.001
    from ..support.paths import ROOT

    data = yaml.safe_load((ROOT / "examples" / "rhombus_rotation_about_centre.yaml").read_text())
    data["robot"]["max_penetration"] = 0.001
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    out = failed(capsys, str(path))
    assert out["error"]["stage"] == "check" and out["check"]["verdict"] == "failed"


def test_a_check_that_raises_is_a_check_error(capsys, minimal, monkeypatch):
    def refuse(*_):
        raise VerificationError("program command 3: block penetrates base")

    monkeypatch.setattr(execution, "check_plan", refuse)
    data = failed(capsys, str(minimal))
    assert data["error"] == {
        "stage": "check",
        "type": "VerificationError",
        "message": "program command 3: block penetrates base",
        "command": 3,
    }


def test_a_physics_failure_is_a_physics_error(capsys, minimal, monkeypatch):
    def refuse(*_, **__):
        raise InvalidGeometryError("a part is too thin for the clearance 0.01 inch")

    monkeypatch.setattr(physics, "run_physics", refuse)
    data = failed(capsys, str(minimal), "--physics", schema=PLAN_PHYSICS_SCHEMA)
    assert data["error"]["stage"] == "physics" and data["physics"] is None
    assert data["check"]["verdict"] == "passed"  # the simulator's check ran before


def test_an_unwritable_output_is_an_output_error(capsys, minimal, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("", encoding="utf-8")
    data = failed(capsys, str(minimal), "-o", str(blocker / "program.txt"))
    assert data["error"]["stage"] == "output" and data["error"]["type"] == "OutputError"
