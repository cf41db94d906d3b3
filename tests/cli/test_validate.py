"""``apo-sym validate``: a summary of what was understood, or every problem on its own line."""

from __future__ import annotations

import pytest
import yaml

from apo_sym.cli.main import main

from ..support.paths import ROOT


@pytest.mark.parametrize("path", sorted((ROOT / "examples").glob("*.yaml")), ids=lambda p: p.name)
def test_every_example_is_valid(path, capsys):
    assert main(["validate", str(path)]) == 0
    out = capsys.readouterr()
    assert out.err == "" and out.out.startswith(f"{path}: valid scene")


def test_summary_says_what_was_understood(capsys):
    assert main(["validate", str(ROOT / "examples" / "peg_in_slot_mm.yaml")]) == 0
    out = capsys.readouterr().out
    assert "written and shown in mm and deg" in out  # the file's own unit
    assert (
        "part peg: 4 vertices, grasps (0, 0); stored at (50.8, 50.8, 0°) "
        "[rest_on shelf side bottom]" in out
    )
    assert "  frame 1 (final): (101.6, 50.8, 0°) [rest_on slot_floor side bottom]" in out


def test_every_problem_is_reported(tmp_path, capsys):
    data = yaml.safe_load((ROOT / "examples" / "stacked_blocks.yaml").read_text())
    data["parts"][0]["grasps"] = [{"x": 9, "y": 9}]  # off the part
    data["parts"][1]["storage"] = {"x": 3.5, "y": 1.5, "theta": 0}  # inside base_block
    data["observations"][1]["frames"][0]["rest_on"] = "lid"  # no such body
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["validate", str(path)]) == 2
    out = capsys.readouterr()
    lines = out.err.strip().split("\n")
    assert out.out == ""
    assert lines == [
        f"apo-sym validate: error: {path}: observations[1].frames[0].rest_on: unknown body "
        "'lid' at the work table (bodies: plate, base_block; an observation may refer to "
        "fixtures and parts assembled before it)",
        f"apo-sym validate: 1 problem in {path}",
    ]
    data["observations"][1]["frames"][0]["rest_on"] = "base_block.top"
    path.write_text(yaml.safe_dump(data))
    assert main(["validate", str(path)]) == 2
    lines = capsys.readouterr().err.strip().split("\n")
    assert lines == [
        f"apo-sym validate: error: {path}: parts[0].grasps[0]: grasp point (9, 9) inch is "
        "not on the part",
        f"apo-sym validate: error: {path}: parts[1].storage: cap overlaps base_block at the "
        "parts table (area 1 inch²)",
        f"apo-sym validate: 2 problems in {path}",
    ]


def test_malformed_and_missing_files(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text("parts: [")
    assert main(["validate", str(path)]) == 2
    assert "malformed YAML" in capsys.readouterr().err
    assert main(["validate", str(tmp_path / "none.yaml")]) == 2
    assert "No such file or directory" in capsys.readouterr().err


def test_summary_says_the_friction(tmp_path, capsys):
    assert main(["validate", str(ROOT / "examples" / "two_parts.yaml")]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "friction (default): 0.3 between bodies, 0.25 on the tables" in out
    data = yaml.safe_load((ROOT / "examples" / "two_parts.yaml").read_text())
    data["friction"] = 0.5
    data["parts"][1]["friction"] = 1.2
    data["tables"]["work_table"]["fixtures"][1]["friction"] = 0.05
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["validate", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert (
        "friction (given): 0.5 between bodies, 0.5 on the tables; own: block_b 1.2, post 0.05"
        in out
    )
    data["parts"][1]["friction"] = -1
    path.write_text(yaml.safe_dump(data))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err == [
        f"apo-sym validate: error: {path}: parts[1].friction: -1 is less than the minimum of 0",
        f"apo-sym validate: 1 problem in {path}",
    ]


def test_validate_spatial_starter(capsys):
    assert main(["validate", str(ROOT / "examples" / "spatial" / "peg_in_hole_3d.yaml")]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "valid spatial scene (z up, gravity along -z)" in out[0]
    assert "fixtures block (4 convex pieces, 24 faces)" in out[4]
    assert out[-1].startswith("  frame 1 (final): (") and "[rest_on block.top]" in out[-1]


def test_validate_spatial_problems_one_line_each(tmp_path, capsys):
    text = (ROOT / "examples" / "spatial" / "peg_in_hole_3d.yaml").read_text()
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace("touch: block.f5", "touch: block.f99").replace(
        "meshes/lid.obj", "meshes/none.obj"))  # fmt: skip
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[0] == f"apo-sym validate: error: {path}: parts[1].mesh: no mesh file " + repr(
        str(tmp_path / "meshes" / "none.obj")
    )
    assert err[1].endswith("observations[0].frames[2].touch: block has no face 'f99' (top, "
                           "bottom, left, right, front, back or f<i>)")  # fmt: skip
    assert err[2] == f"apo-sym validate: 2 problems in {path}"


def test_plot_writes_the_storyboards_of_a_spatial_scene(tmp_path, capsys):
    scene = ROOT / "examples" / "spatial" / "tip_over_edge_3d.yaml"
    assert main(["validate", str(scene), "--plot", str(tmp_path / "pictures")]) == 0
    out = capsys.readouterr().out
    assert "recognised block frames[2]: A1, 2 contacts" in out
    png = tmp_path / "pictures" / "block-storyboard.png"
    assert f"wrote {png}" in out
    assert png.read_bytes().startswith(b"\x89PNG") and png.stat().st_size > 20_000


def test_plot_of_a_planar_scene_is_refused(tmp_path, capsys):
    scene = ROOT / "examples" / "peg_in_slot_mm.yaml"
    assert main(["validate", str(scene), "--plot", str(tmp_path / "p")]) == 2
    err = capsys.readouterr().err.strip().split("\n")
    assert len(err) == 1 and "--plot draws spatial scenes (space: 3d)" in err[0]
    assert not (tmp_path / "p").exists()


def test_plot_of_a_frame_that_cannot_be_recognised_writes_nothing(tmp_path, capsys):
    data = yaml.safe_load((ROOT / "examples" / "spatial" / "tip_over_edge_3d.yaml").read_text())
    data["observations"][0]["frames"][1]["offset"] = [0, 0, -1]  # 1 mm into the table
    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump(data))
    assert main(["validate", str(scene), "--plot", str(tmp_path / "p")]) == 2
    out = capsys.readouterr()
    err = out.err.strip().split("\n")
    assert out.out == "" and len(err) == 1 and "block frames[1]: overlaps table by" in err[0]
    assert not list((tmp_path / "p").glob("*.png"))
