"""``apo-sym plan`` on a spatial scene file: text in the scene's units, JSON following the
3-D plan schema, --strict, --no-check, -o with the six-axis dialects, refusals."""

from __future__ import annotations

import json

import jsonschema
import pytest
import yaml

from apo_sym.apo3d import spatial_plan, spatial_skipped, spatial_skipped_outcome
from apo_sym.apo3d.spatial_report import SPATIAL_PLAN_SCHEMA
from apo_sym.cli.main import main
from apo_sym.robot.sixaxis import parse_apo6, program6_from_json

from ..support.paths import ROOT

EXAMPLE = ROOT / "examples" / "spatial" / "peg_in_hole_3d.yaml"


def _peg_only(tmp_path, **final):
    """The example with the peg alone, its final frame changed by *final*."""
    data = yaml.safe_load(EXAMPLE.read_text())
    data["parts"] = [p for p in data["parts"] if p["name"] == "peg"]
    data["observations"] = [o for o in data["observations"] if o["part"] == "peg"]
    data["observations"][0]["frames"][-1].update(final)
    path = tmp_path / "peg.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_plan_prints_the_model_program_and_check_in_mm(capsys, tmp_path):
    out = tmp_path / "peg.apo6"
    assert main(["plan", str(EXAMPLE), "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "(3-D, lengths in mm)" in text and "12.70 mm" in text
    derived = spatial_skipped_outcome(spatial_skipped(), "S", "B3", "T") is not None
    assert ("derived, not gradual" if derived else "not an edge of the spatial graph") in text
    assert "Execution check:" in text and "final poses and states match (peg B3, lid B3)" in text
    program = parse_apo6(out.read_text())
    assert [s.part for s in program.sections][:3] == ["peg"] * 3


def test_plan_json_is_self_describing(capsys):
    assert main(["plan", str(EXAMPLE), "--json", "--no-check", "--dialect", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    jsonschema.validate(data, SPATIAL_PLAN_SCHEMA)
    assert data["space"] == "3d" and data["units"]["length"] == "mm"
    assert data["check"]["verdict"] == "skipped"
    program = program6_from_json(json.loads(data["program"]["text"]))
    assert program6_from_json(data["program"]["commands"]) == program
    step = data["parts"][0]["transitions"][0]
    assert step["stage"] == "disassembly" and step["motion"]["vector"]["z"] == pytest.approx(12.7)


def test_strict_refuses_with_a_json_error_object(capsys, tmp_path, monkeypatch):
    monkeypatch.setattr(spatial_plan, "spatial_skipped", lambda graph: ())  # S -> B3: no edge
    path = _peg_only(tmp_path)
    assert main(["plan", str(path), "--strict", "--json"]) == 2
    data = json.loads(capsys.readouterr().out)
    jsonschema.validate(data, SPATIAL_PLAN_SCHEMA)
    assert data["status"] == "error" and data["error"]["stage"] == "recognition"
    assert data["error"]["field"] == "observations[0].frames[2]"


def test_a_raised_final_pose_is_refused_in_one_line(capsys, tmp_path):
    path = _peg_only(tmp_path, offset=[0, 0, 1])
    assert main(["plan", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not supported" in err


@pytest.mark.parametrize("flag", ["--physics", "--dialect"])
def test_unavailable_options_are_refused_before_the_work(capsys, tmp_path, flag):
    args = [flag] if flag == "--physics" else [flag, "robotworld"]
    assert main(["plan", str(EXAMPLE), *args]) == 2
    err = capsys.readouterr().err
    assert ("not available for spatial" in err) if flag == "--physics" else ("apo6" in err)


def test_spatial_schema_and_starter(capsys):
    assert main(["plan", "--schema", "--spatial"]) == 0
    assert json.loads(capsys.readouterr().out)["properties"]["space"] == {"const": "3d"}
    assert main(["plan", "--example", "--spatial"]) == 0
    assert yaml.safe_load(capsys.readouterr().out)["space"] == "3d"


def test_spatial_starter_is_commented_in_mm_validates_and_plans(capsys, tmp_path):
    assert main(["plan", "--example", "--spatial"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("# A starter spatial scene")
    assert "units: {length: mm, angle: deg}" in text
    scene = tmp_path / "scene.yaml"
    scene.write_text(text)
    assert main(["validate", str(scene)]) == 0
    assert "valid spatial scene" in capsys.readouterr().out
    assert main(["plan", str(scene), "--strict"]) == 0
    out = capsys.readouterr().out
    assert "(3-D, lengths in mm)" in out and "final poses and states match (block B3)" in out


def test_spatial_flag_alone_is_refused(capsys):
    assert main(["plan", str(EXAMPLE), "--spatial"]) == 2
    assert "--spatial goes with --schema or --example" in capsys.readouterr().err
