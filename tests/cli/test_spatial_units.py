"""Lengths in a spatial scene's own unit: validate's summary, recognition's and the
planner's refusals of a millimetre scene say mm, never inch."""

from __future__ import annotations

import pytest
import yaml

from apo_sym.apo.units import length_text
from apo_sym.apo3d import (
    EXAMPLE_SPATIAL_SCENE,
    load_spatial_scene_file,
    plan_spatial_scene,
    recognise_spatial,
)
from apo_sym.cli.main import main
from apo_sym.errors import PlanningError

from ..support.paths import ROOT

TIPPED = ROOT / "examples" / "spatial" / "tip_over_edge_3d.yaml"  # units: mm


def _lowered(tmp_path, frame: int):
    data = yaml.safe_load(TIPPED.read_text())
    data["observations"][0]["frames"][frame]["offset"] = [0, 0, -1]  # 1 mm into the table
    path = tmp_path / "lowered.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_validate_shows_a_mm_scene_in_mm(capsys):
    assert main(["validate", str(TIPPED)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "written in mm and deg, shown in mm and degrees" in out[0]
    assert out[1] == "observation noise: position 0.05 mm, angle 0.1°"
    assert (
        out[2] == "robot (mm): resolution 0.254, max penetration 0.254, safe height the planner's"
    )
    assert out[4].startswith("work_table: origin (500, 0, 0)")
    assert "stored at (100, 100, 0)" in out[5]
    assert out[7] == "  frame 0: (150, 150, 50), rpy (0, 0, 0)°"
    assert not any("inch" in line for line in out)


def test_validate_shows_a_robot_section_in_the_files_unit(capsys, tmp_path):
    data = yaml.safe_load(TIPPED.read_text())
    data["robot"] = {"resolution": 0.1, "max_penetration": 0.05, "safe_height": 150}
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["validate", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[2] == "robot (mm): resolution 0.1, max penetration 0.05, safe height 150"


def test_validate_shows_an_inch_scene_in_inch(capsys, tmp_path):
    path = tmp_path / "scene.yaml"  # the test scene, in inch (the CLI's starter is in mm)
    path.write_text(yaml.safe_dump(EXAMPLE_SPATIAL_SCENE))
    assert main(["validate", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "shown in inch and degrees" in out[0] and out[1].endswith("inch, angle 0.1°")


def test_recognition_refuses_in_mm_and_restores_the_unit(tmp_path):
    spec = load_spatial_scene_file(_lowered(tmp_path, 1))
    with pytest.raises(PlanningError) as info:
        recognise_spatial(spec)
    message = str(info.value)
    assert "overlaps table by 1 mm, more than the declared noise explains (" in message
    assert message.endswith(" mm)") and "inch" not in message
    assert length_text(1) == "1 inch"  # the scene's unit only for the work


def test_the_planner_refuses_in_mm(tmp_path):
    spec = load_spatial_scene_file(_lowered(tmp_path, 3))
    with pytest.raises(PlanningError, match=r"frames\[3\]: block: overlaps table by 1 mm"):
        plan_spatial_scene(spec, check=False)


def test_validate_plot_and_plan_say_mm(capsys, tmp_path):
    path = _lowered(tmp_path, 1)
    assert main(["validate", str(path), "--plot", str(tmp_path / "p")]) == 2
    assert "overlaps table by 1 mm" in capsys.readouterr().err
    assert main(["plan", str(path)]) == 2
    err = capsys.readouterr().err
    assert "overlaps table by 1 mm" in err and "inch" not in err
