"""Storyboards of spatial scenes: a panel per key frame, shared limits, contacts, files."""

from __future__ import annotations

import matplotlib.image
import numpy as np
import pytest

from apo_sym.apo3d import (
    EXAMPLE_SPATIAL_SCENE,
    load_spatial_scene_file,
    recognise_spatial,
    spatial_scene_from_data,
)
from apo_sym.errors import InvalidInputError
from apo_sym.viz.spatial_scene import (
    SPATIAL_PART_COLOUR,
    _clip,
    plot_spatial_storyboard,
    spatial_storyboard_figure,
)

from ..support.paths import ROOT


@pytest.fixture(scope="module")
def tipped():
    spec = load_spatial_scene_file(ROOT / "examples" / "spatial" / "tip_over_edge_3d.yaml")
    return spec, recognise_spatial(spec)


def test_a_panel_per_key_frame_titled_with_state_and_contacts(tipped):
    spec, frames = tipped
    fig = spatial_storyboard_figure(spec, frames, "block")
    axes = fig.axes
    assert [ax.get_title() for ax in axes] == [
        "storage, parts table\nA2 · 4 contacts",
        "frame 0, work table\nS · 0 contacts",
        "frame 1, work table\nA2 · 4 contacts",
        "frame 2, work table\nA1 · 2 contacts",
        "frame 3, work table\nA2 · 4 contacts",
    ]
    assert {(ax.get_xlim(), ax.get_ylim(), ax.get_zlim()) for ax in axes} == {
        (axes[0].get_xlim(), axes[0].get_ylim(), axes[0].get_zlim())
    }
    assert {(ax.elev, ax.azim) for ax in axes} == {(axes[0].elev, axes[0].azim)}
    assert axes[0].get_xlabel() == "x (mm)" and axes[0].get_ylabel() == "y (mm)"
    assert fig.get_suptitle() == "block: key frames of tip_over_edge_3d.yaml (lengths in mm, z up)"
    lo, hi = axes[0].get_zlim()
    assert lo < 0 < 60 < hi  # the table's top and the block standing 60 mm tall
    labels = [t.get_text() for t in axes[3].texts]
    assert labels == ["● table (2)"]
    assert [len(c.get_offsets()) for c in axes[3].collections[2:]] == [2]  # two points
    assert fig.legends[0].get_texts()[0].get_text() == "part, recognised pose"


def test_a_planned_path_is_drawn_in_the_work_table_panels(tipped):
    spec, frames = tipped
    path = [(5.9, 5.9, 2), (5.9, 5.9, 0.5), (5.9, 5.9, 0)]
    fig = spatial_storyboard_figure(spec, frames, "block", path=path)
    assert [len(ax.lines) for ax in fig.axes] == [0, 1, 1, 1, 1]
    zs = fig.axes[1].lines[0].get_data_3d()[2]
    assert list(zs) == pytest.approx([50.8, 12.7, 0])  # inches drawn in mm


def test_storyboards_are_written_one_per_part_and_show_the_part(tmp_path, tipped):
    spec, frames = tipped
    written = plot_spatial_storyboard(spec, frames, tmp_path / "out")
    assert [p.name for p in written] == ["block-storyboard.png"]
    image = matplotlib.image.imread(written[0])[..., :3]
    assert image.shape[1] > 1000 and image.std() > 0.05  # a real picture, not a blank
    blue = np.array(matplotlib.colors.to_rgb(SPATIAL_PART_COLOUR))
    near = np.abs(image - blue).max(axis=-1) < 0.2  # the highlighted part, lit or not
    assert near.mean() > 0.002
    assert not list((tmp_path / "out").glob(".staging-*"))


def test_every_part_gets_a_storyboard_and_earlier_parts_are_shaded(tmp_path):
    spec = load_spatial_scene_file(ROOT / "examples" / "spatial" / "box_into_corner_3d.yaml")
    frames = recognise_spatial(spec)
    written = plot_spatial_storyboard(spec, frames, tmp_path)
    assert [p.name for p in written] == ["box-storyboard.png", "second_box-storyboard.png"]
    fig = spatial_storyboard_figure(spec, frames, "second_box")
    last = fig.axes[-1]
    assert [t.get_text() for t in last.texts] == ["● back_wall (4)", "● box (4)", "● table (4)"]
    colour = {t.get_text(): t.get_color() for ax in fig.axes for t in ax.texts}
    assert len(set(colour.values())) == 3  # one colour per body, the same in every panel
    assert fig.axes[-2].texts[1].get_color() == colour["● table (4)"]


def test_bad_requests_are_refused(tmp_path, tipped):
    spec, frames = tipped
    with pytest.raises(InvalidInputError, match="paths for unknown parts: lid"):
        plot_spatial_storyboard(spec, frames, tmp_path, paths={"lid": [(0, 0, 0)]})
    other = spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE)
    with pytest.raises(InvalidInputError, match="no recognised key frame of a part 'block'"):
        spatial_storyboard_figure(other, [], "block")
    assert not list(tmp_path.iterdir())


def test_faces_are_clipped_to_the_drawn_box():
    square = np.array([[-1.0, -1, 0], [3, -1, 0], [3, 3, 0], [-1, 3, 0]])
    clipped = _clip(square, np.zeros(3) - 0.5, np.ones(3) * 2)
    assert clipped.min(axis=0) == pytest.approx([-0.5, -0.5, 0])
    assert clipped.max(axis=0) == pytest.approx([2, 2, 0])
    assert len(_clip(square, np.ones(3) * 5, np.ones(3) * 6)) == 0
