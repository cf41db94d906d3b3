"""The non-convex STL example: an L-bracket set down onto a block and slid against a wall.

The STL file is reproduced byte for byte by its generator (scripts/bracket_stl.py), the
scene validates, and each key frame is recognised to the state a person expects, checked
against contacts written by hand and classified independently (double description).
"""

from __future__ import annotations

import importlib.util
from fractions import Fraction

import pytest

from apo_sym.apo3d import load_spatial_scene_file, recognise_spatial, volume6
from apo_sym.cli import main
from apo_sym.spatial import classify_by_double_description
from tests.support.paths import ROOT

from ..support.modes import box_obj

pytest.importorskip("trimesh")

SCENE = ROOT / "examples" / "spatial" / "bracket_on_block.yaml"
STL = ROOT / "examples" / "spatial" / "meshes" / "bracket.stl"


def _generator():
    spec = importlib.util.spec_from_file_location(
        "bracket_stl", ROOT / "scripts" / "bracket_stl.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_committed_stl_is_what_the_script_writes(tmp_path):
    out = tmp_path / "bracket.stl"
    assert _generator().main([str(out)]) == 0
    assert out.read_bytes() == STL.read_bytes()


@pytest.fixture(scope="module")
def frames():
    return recognise_spatial(load_spatial_scene_file(SCENE))


def test_the_bracket_is_two_exact_convex_pieces():
    (part,) = load_spatial_scene_file(SCENE).parts
    pieces = part.solid.pieces
    # the foot 40 x 30 x 5 and the upright 5 x 30 x 30 above it (mm, scaled to inches)
    inch3 = Fraction(254, 10) ** 3
    assert sorted(volume6(p) / 6 * inch3 for p in pieces) == [4500, 6000]


def test_scene_validates_and_reports_the_pieces(capsys):
    assert main(["validate", str(SCENE)]) == 0
    out = capsys.readouterr().out
    assert "part bracket: 2 convex pieces, 12 faces" in out


def test_each_frame_is_the_state_a_person_expects(frames):
    got = [(f.label, f.state_name, len(f.contacts)) for f in frames]
    assert got == [
        ("storage", "A2", 4),  # the foot flat on the table
        ("frames[0]", "S", 0),  # in the air above the block
        ("frames[1]", "A2", 4),  # the foot flat on the block: one plane
        ("frames[2]", "B3", 10),  # and the upright flat on the wall: two planes
    ]
    assert not any(f.snapped for f in frames)
    for f in frames:
        contacts = [d.contact for _, d in f.contacts]
        assert classify_by_double_description(contacts).name == f.state_name


def test_the_final_contacts_are_the_ones_drawn_by_hand(frames):
    final = frames[-1]
    normals = sorted({d.contact.normal for _, d in final.contacts})
    assert normals == [(0, 0, 1), (1, 0, 0)]  # up from the block, +x out of the wall
    # the same state from contacts written by hand, in the bracket's own frame (mm):
    # the foot's four bottom corners on z = 0, the upright's back face on x = -20
    floor = [((x, y, 0), (0, 0, 1)) for x in (-20, 20) for y in (-15, 15)]
    wall = [((-20, y, z), (1, 0, 0)) for y in (-15, 15) for z in (0, 35)]
    by_hand = classify_by_double_description(floor + wall)
    assert by_hand.name == final.state_name == "B3"


def test_cli_modes_takes_the_non_convex_bracket(tmp_path, capsys):
    block = tmp_path / "block.obj"
    block.write_text(box_obj((-50, -50, -10), (50, 50, 0)))
    wall = tmp_path / "wall.obj"
    wall.write_text(box_obj((-30, -50, 0), (-20, 50, 60)))
    assert main(["modes", str(STL), "--on", str(block), "--on", str(wall)]) == 0
    out = capsys.readouterr().out.splitlines()
    listed = [line for line in out if line.startswith("# contact ")]
    assert len(listed) == 10  # 4 on the block, 6 on the wall (the pieces meet at z = 5)
    assert sum("normal (0, 0, 1)" in line for line in listed) == 4
    assert any(line.startswith("# bracket.stl on block.obj, wall.obj: ") for line in out)
