"""Contacts kept by an observed 3-D motion, and its mode (apo_sym.apo3d.spatial_kept):
a turn about a kept edge and a slide along a wall are compliant where they make
nothing, guarded where they make a contact, and say which contacts they keep."""

from __future__ import annotations

from fractions import Fraction

import yaml

from apo_sym.apo3d import (
    build_spatial_program,
    load_spatial_scene_file,
    plan_spatial_scene,
    spatial_scene_from_data,
)
from apo_sym.apo3d.spatial_kept import stays_tight
from apo_sym.apo3d.spatial_motions import SpatialMotion
from apo_sym.solids import Screw, SpatialPose
from tests.support.paths import ROOT

SPATIAL = ROOT / "examples" / "spatial"


def _assembly(plan):
    return [(s.source, s.target, s.mode, s.kept) for s in plan.model.tasks[0].steps
            if s.stage.name == "ASSEMBLY"]  # fmt: skip


def test_tipping_about_the_edge_on_the_table_keeps_it_and_complies():
    plan = plan_spatial_scene(load_spatial_scene_file(SPATIAL / "tip_over_edge_3d.yaml"))
    steps = _assembly(plan)
    # the face on the table shrinks to the edge (kept): nothing is made, comply there
    assert steps[-2] == ("A2", "A1", "compliant", ("table: edge-face",))
    # back onto the end face: the edge is kept, the rest of the face is made
    assert steps[-1] == ("A1", "A2", "guarded", ("table: edge-face",))
    screws = [c for c in plan.program.commands if c.op == "SCREW"]
    assert [c.mode for c in screws] == ["compliant", "guarded"]


def test_a_slide_along_a_wall_keeps_the_table_and_the_wall():
    data = yaml.safe_load((SPATIAL / "box_into_corner_3d.yaml").read_text())
    data["parts"], data["observations"] = data["parts"][:1], data["observations"][:1]
    frames = data["observations"][0]["frames"]
    frames[3:3] = [{"x": 6, "y": 8.5, "rest_on": "table"}]  # along the wall, not yet in
    plan = plan_spatial_scene(spatial_scene_from_data(data, "slide.yaml"), check=False)
    steps = _assembly(plan)
    both = ("table: face-face", "back_wall: face-face")
    assert steps[-3] == ("A2", "B3", "guarded", ("table: face-face",))
    assert steps[-2][:3] == ("B3", "B3", "compliant") and set(steps[-2][3]) == set(both)
    assert steps[-1][:3] == ("B3", "G3", "guarded") and set(steps[-1][3]) == set(both)
    program = build_spatial_program(plan.model)  # the six-axis program marks it
    assert "compliant" in {c.mode for c in program.commands}


def test_a_point_stays_tight_only_along_its_plane_or_on_the_axis():
    pose = SpatialPose()
    along = SpatialMotion("translation", pose, pose, vector=(1, 2, 0))
    up = SpatialMotion("translation", pose, pose, vector=(1, 0, Fraction(1, 10**9)))
    assert stays_tight(along, (3, 4, 0), (0, 0, 1)) and not stays_tight(up, (3, 4, 0), (0, 0, 1))
    turn = Screw((1, 0, 0), (0, 1, 0), Fraction(1, 3))
    m = SpatialMotion("screw", pose, turn.pose(), screw=turn)
    assert stays_tight(m, (1, 9, 0), (0, 0, 1)) and not stays_tight(m, (2, 9, 0), (0, 0, 1))
    # a point on the axis of a screw that advances across the plane leaves it
    lift = Screw((0, 0, 0), (0, 0, 1), Fraction(1, 3), advance=1)
    assert not stays_tight(SpatialMotion("screw", pose, lift.pose(), screw=lift), (0, 0, 0),
                           (0, 0, 1))  # fmt: skip
    # turning about the plane's normal keeps every point of the plane in it
    assert stays_tight(SpatialMotion("screw", pose, pose, screw=Screw((0, 0, 0), (0, 0, 1), 1)),
                       (5, 5, 0), (0, 0, 1))  # fmt: skip
