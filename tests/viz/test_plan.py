"""Pictures of a plan: what each panel shows, errors, and byte-identical files."""

from __future__ import annotations

import copy

import matplotlib
import pytest

from apo_sym.apo.plan import plan_scene
from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE, load_scene_file, scene_from_data
from apo_sym.errors import InvalidInputError
from apo_sym.viz.plan import (
    plot_correction,
    plot_key_frame,
    plot_motions,
    plot_storyboard,
    write_plan_figures,
)

from ..support.paths import ROOT


@pytest.fixture(scope="module")
def model():
    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    data["observations"][0]["frames"] = [
        {"x": 2, "y": 2, "theta": 0},
        {"x": 2.001, "y": 1.004, "theta": 0.1},  # a little off the base
    ]
    return plan_scene(scene_from_data(data))


def test_key_frame_shows_contacts_and_state(model):
    ax = plot_key_frame(model, "block", -1)
    assert ax.get_title() == "block: observation 1 (A1)"
    assert len(ax.lines) == 2  # two contact points
    assert "2 contacts · work_table" in [t.get_text() for t in ax.texts]
    assert plot_key_frame(model, 0, "storage").get_title() == "block: storage (A1)"
    with pytest.raises(InvalidInputError, match=r"key frames .storage. and 0\.\.1, not 5"):
        plot_key_frame(model, 0, 5)
    with pytest.raises(InvalidInputError, match="no part 'gear'"):
        plot_key_frame(model, "gear")


def test_correction_states_its_magnification(model):
    title = plot_correction(model, 0, 1).get_title()
    assert title.startswith("block: observation 1, correction ×10\n")
    assert "largest vertex move 0.0" in title
    assert "no correction" in plot_correction(model, 0, 0).get_title()


def test_motions_and_storyboard(model):
    ax = plot_motions(model)
    assert ax.get_title() == "planned motions"
    assert plot_motions(model, 0, zoom="assembly").get_title() == "block: assembly"
    with pytest.raises(InvalidInputError, match="zoom must be"):
        plot_motions(model, zoom="table")
    fig = plot_storyboard(model)
    titles = [a.get_title() for a in fig.axes]
    assert titles == [
        "block: storage (A1)",
        "block: observation 0 (S)",
        "block: observation 1 (A1)",
        "block: assembly",
        "planned motions",
    ]


def test_rotations_are_drawn_as_arcs_about_their_centres():
    model = plan_scene(load_scene_file(ROOT / "examples" / "latch_rotation_about_contact.yaml"))
    ax = plot_motions(model, "latch", zoom="assembly")
    arcs = [p for p in ax.patches if isinstance(p, matplotlib.patches.Arc)]
    (arc,) = arcs
    rotation = model.tasks[0].steps[-1].motion
    assert arc.center == pytest.approx(rotation.centre)
    assert arc.theta2 - arc.theta1 == pytest.approx(15, abs=1e-6)


def test_files_are_deterministic(model, tmp_path):
    first = write_plan_figures(model, tmp_path / "a")
    second = write_plan_figures(model, tmp_path / "b")
    assert [p.name for p in first] == [p.name for p in second]
    assert sorted(p.name for p in first) == sorted(
        f"{s}.{e}"
        for s in ("storyboard", "motions", "block-key-frames", "block-localisation")
        for e in ("png", "svg")
    )
    for a, b in zip(first, second, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name
    assert b"<dc:date>" not in first[1].read_bytes()
    assert not [p for p in (tmp_path / "a").iterdir() if p.name.startswith(".")]


def test_a_mm_scene_is_drawn_with_mm_ticks_and_one_contact_is_singular():
    mm = plan_scene(load_scene_file(ROOT / "examples" / "peg_in_slot_mm.yaml"))
    ax = plot_key_frame(mm, "peg", -1)
    assert ax.get_xlabel() == "mm"
    ticks = [t.get_text() for t in ax.get_xticklabels()]
    assert "100" in ticks and all(float(t) % 50 == 0 for t in ticks if t)  # 50 mm steps
    assert "2 contacts · work_table" in [t.get_text() for t in ax.texts]
    assert plot_motions(mm).get_xlabel() == "mm"
    tile = plan_scene(load_scene_file(ROOT / "examples" / "tile_into_pocket.yaml"))
    corner = plot_key_frame(tile, "tile", 1)  # resting on one corner: state A
    assert corner.get_title() == "tile: observation 1 (A)" and corner.get_xlabel() == "inch"
    assert "1 contact · work_table" in [t.get_text() for t in corner.texts]


def test_key_frames_name_the_parts_vertices_and_edges_as_scene_files_do(model):
    ax = plot_key_frame(model, "block", "storage")
    marks = {t.get_text(): t for t in ax.texts if t.get_text()[:1] in "ve"}
    assert set(marks) == {"v0", "v1", "v2", "v3", "e0", "e1", "e2", "e3"}
    world = [tuple(map(float, p)) for p in model.tasks[0].storage.part.world]
    assert min(world, key=lambda p: (p[1], p[0])) == pytest.approx(marks["v0"].xy)  # lower left
    bottom = ((world[0][0] + world[1][0]) / 2, (world[0][1] + world[1][1]) / 2)
    assert marks["e0"].xy == pytest.approx(bottom)  # the edge from v0 to v1: the bottom
    assert marks["e0"].xyann[1] < 0 and marks["v0"].xyann[0] < 0  # both outside the part


def test_the_storyboard_has_a_legend_of_its_colours_and_marks(model):
    (legend,) = plot_storyboard(model).legends
    labels = [t.get_text() for t in legend.get_texts()]
    assert labels[:2] == ["part, localised", "part, observed"]
    assert {"fixtures", "contact, normal", "rotation CCW", "rotation CW"} <= set(labels)
