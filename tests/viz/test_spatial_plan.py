"""Pictures of a 3-D plan: the tool centre's planned path, the motions picture (start
and end poses, screw axes), and the files written together."""

from __future__ import annotations

import math

import matplotlib.image
import numpy as np
import pytest

from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE, load_spatial_scene_file, spatial_scene_from_data
from apo_sym.apo3d.spatial_plan import plan_spatial_task_model
from apo_sym.errors import InvalidInputError
from apo_sym.viz.spatial_plan import (
    SCREW_AXIS_COLOUR,
    _axis_line,
    planned_path,
    spatial_motions_figure,
    write_spatial_plan_figures,
)

from ..support.paths import ROOT


@pytest.fixture(scope="module")
def block():
    return plan_spatial_task_model(spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE))


@pytest.fixture(scope="module")
def tipped():
    spec = load_spatial_scene_file(ROOT / "examples" / "spatial" / "tip_over_edge_3d.yaml")
    return plan_spatial_task_model(spec)


def test_the_path_follows_every_step_from_storage_to_the_final_pose(block):
    task = block.tasks[0]
    path = planned_path(block, "block")
    origin = [float(c) for c in block.scene.work_table.origin]
    grasp = [float(c) for c in task.grasp]

    def tool(pose):  # the grasp point at a robot-frame pose, in the work table's frame
        return [float(a) - b for a, b in zip(pose.apply(task.grasp), origin, strict=True)]

    assert path[0] == pytest.approx(tool(task.steps[0].start))
    assert path[-1] == pytest.approx(tool(task.steps[-1].end))
    # up to the safe height on the way: the global move's top is in the path
    assert max(p[2] for p in path) == pytest.approx(float(block.safe_height) + grasp[2], abs=1e-9)
    # every step's end pose is a vertex of the path
    for step in task.steps:
        assert any(math.dist(p, tool(step.end)) < 1e-9 for p in path)


def test_a_screw_is_drawn_along_its_turn(tipped):
    path = planned_path(tipped, "block")
    step = next(s for s in tipped.tasks[0].steps if getattr(s.motion, "screw", None))
    screw = step.motion.screw
    # the samples of a pure turn stay at one distance from the axis
    axis_pt = np.array([float(c) for c in screw.axis_point])
    d = np.array(step.motion.axis_unit())
    origin = np.array([float(c) for c in tipped.scene.work_table.origin])
    start = np.array([float(c) for c in step.start.apply(tipped.tasks[0].grasp)])
    radius = np.linalg.norm(np.cross(start - axis_pt, d))
    on = [p for p in path if abs(np.linalg.norm(np.cross(p + origin - axis_pt, d)) - radius) < 1e-6]
    assert len(on) > 10


def test_the_motions_picture_has_a_panel_per_assembly_motion_and_screw_axes(tipped):
    fig = spatial_motions_figure(tipped, "block")
    steps = [s for s in tipped.tasks[0].steps if s.stage.value == "assembly"]
    assert len(fig.axes) == len(steps) == 3
    assert fig.axes[0].get_title().startswith("motion 1: S → A2")
    assert "translation 50 mm" in fig.axes[0].get_title()
    assert "screw: turn 36.9° about the axis, no advance" in fig.axes[1].get_title()
    axis_lines = [
        ln for ax in fig.axes for ln in ax.get_lines() if ln.get_color() == SCREW_AXIS_COLOUR
    ]
    assert len(axis_lines) == 2  # the two screws, not the translation


def test_an_axis_is_clipped_to_the_box_or_left_out(tipped):
    step = next(s for s in tipped.tasks[0].steps if getattr(s.motion, "screw", None))
    back = __import__("apo_sym.viz.spatial_plan", fromlist=["_to_table"])._to_table(tipped)
    lo, hi = np.array([-1e3] * 3), np.array([1e3] * 3)
    line = _axis_line(step.motion, back, 1.0, lo, hi)
    assert line is not None and np.all(line >= lo - 1e-9) and np.all(line <= hi + 1e-9)
    assert np.linalg.norm(line[1] - line[0]) > 1e3
    assert _axis_line(step.motion, back, 1.0, lo + 5e3, hi + 5e3) is None


def test_unknown_part_is_refused(block):
    with pytest.raises(InvalidInputError, match="no part 'ghost'"):
        planned_path(block, "ghost")


def test_files_are_written_together_and_show_something(block, tmp_path):
    paths = write_spatial_plan_figures(block, tmp_path / "out")
    assert [p.name for p in paths] == ["block-storyboard.png", "block-motions.png"]
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == sorted(p.name for p in paths)
    for p in paths:
        image = matplotlib.image.imread(p)
        assert image.shape[0] > 300 and image.shape[1] > 300
        assert np.std(image[..., :3]) > 0.05  # not a blank picture


def test_a_path_leaving_the_panel_is_cut_at_its_box_not_dropped():
    from apo_sym.viz.spatial_scene import clipped_polyline

    lo, hi = np.zeros(3), np.ones(3)
    # from far above down into the box, out through a side, and back in
    pts = np.array([[0.5, 0.5, 9.0], [0.5, 0.5, 0.5], [3.0, 0.5, 0.5], [3.0, 0.5, 9.0],
                    [0.25, 0.25, 0.25], [0.75, 0.25, 0.25]])  # fmt: skip
    out = clipped_polyline(pts, lo, hi)
    pieces = np.split(out, np.where(np.isnan(out[:, 0]))[0])
    pieces = [p[~np.isnan(p[:, 0])] for p in pieces]
    assert len(pieces) == 2
    assert pieces[0].tolist() == [[0.5, 0.5, 1.0], [0.5, 0.5, 0.5], [1.0, 0.5, 0.5]]
    assert pieces[1][1:].tolist() == [[0.25, 0.25, 0.25], [0.75, 0.25, 0.25]]
    assert pieces[1][0][2] == pytest.approx(1.0)  # it comes back in through the top
    assert clipped_polyline(pts[2:4], lo, hi).shape == (0, 3)
