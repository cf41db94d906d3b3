"""Pictures of a physics run: both tables, the forces, the failure marked."""

from __future__ import annotations

import numpy as np

from apo_sym.apo.plan import plan_scene
from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE, scene_from_data
from apo_sym.physics import run_physics
from apo_sym.viz.physics import (
    CONTROLLER_COLOURS,
    plot_physics_forces,
    plot_physics_paths,
    plot_physics_run,
    write_physics_figures,
)

PLAN = plan_scene(scene_from_data(EXAMPLE_MINIMAL_SCENE))
REPORT = run_physics(PLAN)


def test_the_work_table_shows_the_path_the_end_and_the_observed_pose():
    ax = plot_physics_paths(REPORT, PLAN, "work_table", pad=1.0)
    (path,) = ax.get_lines()
    xs, ys = path.get_data()
    assert np.nanmin(xs) > 20 and np.nanmax(ys) <= 3.01  # at the work table, lowered to it
    styles = sorted(p.get_linestyle() for p in ax.patches)
    assert styles.count("--") == 1  # the observed pose
    assert ax.get_xlim()[0] > 19.5 and ax.get_xlim()[1] < 25  # padded around the block


def test_the_force_plot_shades_the_guarded_move():
    ax = plot_physics_forces(REPORT)
    shaded = [p for p in ax.patches if p.get_facecolor()[:3] != (1, 1, 1)]
    assert shaded and ax.get_ylabel() == "contact force (N)"
    assert set(CONTROLLER_COLOURS) >= {"guarded move", "compliant slide", "compliant rotation"}


def test_the_page_is_written_as_png_and_svg(tmp_path):
    fig = plot_physics_run(REPORT, PLAN)
    assert "closed loop, nominal start: passed" in fig.texts[0].get_text()
    paths = write_physics_figures(REPORT, PLAN, tmp_path / "out")
    assert [p.name for p in paths] == ["physics.png", "physics.svg"]
    assert all(p.stat().st_size > 1000 for p in paths)
