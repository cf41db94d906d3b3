"""The storyboard's panels share one coordinate frame: per part, the key frames at the work
table and the assembly motions show the same square of the robot frame, and the storage
panel a square of the same size, so that a person can compare them."""

from __future__ import annotations

import matplotlib
import pytest

from apo_sym.apo.plan import plan_scene
from apo_sym.apo.scenefile import load_scene_file
from apo_sym.apo.tables import table_origin
from apo_sym.errors import InvalidInputError
from apo_sym.viz.plan import plot_key_frame, plot_motions, plot_storyboard

from ..support.paths import ROOT


@pytest.fixture(scope="module")
def two_parts():
    return plan_scene(load_scene_file(ROOT / "examples" / "two_parts.yaml"))


def limits(ax) -> tuple[float, float, float, float]:
    """x0, x1, y0, y1."""
    return (*ax.get_xlim(), *ax.get_ylim())


def span(ax) -> tuple[float, float]:
    x0, x1, y0, y1 = limits(ax)
    return x1 - x0, y1 - y0


def rows(fig, model):
    """The storyboard's axes per part: storage, key frames, assembly."""
    out, k = [], 0
    for task in model.tasks:
        n = 2 + len(task.frames)
        out.append(fig.axes[k : k + n])
        k += n
    return out


def test_every_panel_at_the_work_table_shows_the_same_square(two_parts):
    fig = plot_storyboard(two_parts)
    for task, (storage, *frames, assembly) in zip(
        two_parts.tasks, rows(fig, two_parts), strict=True
    ):
        assert assembly.get_title() == f"{task.part.name}: assembly"
        shown = {limits(ax) for ax in (*frames, assembly)}
        assert len(shown) == 1, shown
        x0, x1, y0, y1 = shown.pop()
        assert x1 - x0 == pytest.approx(y1 - y0)  # square, equal aspect
        assert span(storage) == pytest.approx(span(assembly))  # same scale at storage
        assert {ax.get_aspect() for ax in (storage, *frames, assembly)} == {1.0}


def test_the_key_frames_are_drawn_in_the_robot_frame(two_parts):
    # the work table's origin is (20, 2): the final part is drawn where plot_motions draws it
    fig = plot_storyboard(two_parts)
    block_a = rows(fig, two_parts)[0]
    final, assembly = block_a[-2], block_a[-1]
    ox, oy = table_origin(two_parts.scene.work_table)
    world = [(float(x) + ox, float(y) + oy) for x, y in two_parts.tasks[0].final.part.world]
    flat = [v for p in world for v in p]
    drawn = [p for p in final.patches if isinstance(p, matplotlib.patches.Polygon)]
    assert any(p.get_xy()[:-1].ravel().tolist() == pytest.approx(flat) for p in drawn)
    x0, x1, _, _ = limits(assembly)
    assert all(x0 < x < x1 for x, _ in world)


def test_a_key_frame_in_table_coordinates_by_default(two_parts):
    table = plot_key_frame(two_parts, 0, -1)
    robot = plot_key_frame(two_parts, 0, -1, coordinates="robot")
    ox, oy = table_origin(two_parts.scene.work_table)
    a0, a1, b0, b1 = limits(table)
    assert limits(robot) == pytest.approx((a0 + ox, a1 + ox, b0 + oy, b1 + oy))
    with pytest.raises(InvalidInputError, match="coordinates must be 'table' or 'robot'"):
        plot_key_frame(two_parts, 0, -1, coordinates="world")


def test_a_given_window_is_shown(two_parts):
    square = (25.0, 4.0, 3.0)
    ax = plot_key_frame(two_parts, 1, 0, coordinates="robot", window=square)
    assert limits(ax) == pytest.approx((22, 28, 1, 7))
    ax = plot_motions(two_parts, 1, zoom="assembly", window=square)
    assert limits(ax) == pytest.approx((22, 28, 1, 7))
