"""``apo-sym plan --physics``: the run's verdicts as text and JSON, its failure as one
line, its picture beside the plan's."""

from __future__ import annotations

import json

import jsonschema
import pytest
import yaml

import apo_sym.physics
from apo_sym.apo.report import PLAN_SCHEMA
from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE
from apo_sym.cli.main import main
from apo_sym.physics import PLAN_PHYSICS_SCHEMA

from ..support.paths import ROOT
from .scenes import POST_SCENE, corner_cut

PEG = str(ROOT / "examples" / "peg_in_slot.yaml")


def test_text_ends_with_the_physics_verdicts(capsys):
    assert main(["plan", PEG, "--physics"]) == 0
    lines = capsys.readouterr().out.rstrip().splitlines()
    assert lines[-1].startswith("Physics (MuJoCo 4.1.0, closed loop): 13 commands")
    assert any("guarded move" in line and "[S -> A1 T4 translate to touch]" in line
               for line in lines)  # fmt: skip
    assert any(line.startswith("Execution check: 2 part motions") for line in lines)


def test_json_has_the_run_and_follows_the_extended_schema(capsys):
    assert main(["plan", PEG, "--physics", "--json", "--no-check"]) == 0
    data = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator(PLAN_PHYSICS_SCHEMA).validate(data)
    assert data["check"]["verdict"] == "skipped" and data["physics"]["verdict"] == "passed"
    assert [s["controller"] for s in data["physics"]["steps"] if s["step"]] == [
        "position move",
        "guarded move",
    ]
    assert main(["plan", PEG, "--json"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert "physics" not in plain
    jsonschema.Draft202012Validator(PLAN_SCHEMA).validate(plain)


def test_schema_with_physics_is_the_extended_one(capsys):
    assert main(["plan", "--schema", "--physics"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(json.dumps(PLAN_PHYSICS_SCHEMA))


@pytest.fixture
def cut_corner(tmp_path, monkeypatch):
    """The post scene, with the physics run given the corner-cutting program."""
    path = tmp_path / "post.yaml"
    path.write_text(POST_SCENE, encoding="utf-8")
    real = apo_sym.physics.run_physics

    def swung(plan, program=None, **kw):
        return real(plan, corner_cut(program)[0], **kw)

    monkeypatch.setattr(apo_sym.physics, "run_physics", swung)
    return str(path)


def test_a_failed_run_is_one_error_line_and_the_json_says_where(cut_corner, capsys, tmp_path):
    out = tmp_path / "program.txt"
    assert main(["plan", cut_corner, "--physics", "-o", str(out)]) == 2
    captured = capsys.readouterr()
    (line,) = captured.err.splitlines()
    assert line.startswith("apo-sym plan: error: physics: program command 12 [APPROACHS(1,")
    assert "post" in line and not out.exists()
    assert "FAILED: jammed against post" in captured.out
    assert main(["plan", cut_corner, "--physics", "--json"]) == 2
    data = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator(PLAN_PHYSICS_SCHEMA).validate(data)
    assert data["error"]["stage"] == "physics" and data["error"]["message"].startswith("physics:")
    assert data["physics"]["verdict"] == "failed" and data["physics"]["failed_command"] == 12


def test_plot_draws_the_run_beside_the_plan(tmp_path, capsys):
    scene = tmp_path / "minimal.yaml"  # one part, one key frame: few pictures to draw
    scene.write_text(yaml.safe_dump(EXAMPLE_MINIMAL_SCENE), encoding="utf-8")
    pictures = tmp_path / "pictures"
    assert main(["plan", str(scene), "--physics", "--plot", str(pictures)]) == 0
    capsys.readouterr()
    names = {p.name for p in pictures.iterdir()}
    assert {"physics.png", "physics.svg", "storyboard.png"} <= names
