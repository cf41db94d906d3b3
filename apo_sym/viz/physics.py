"""Pictures of a physics run: where the parts went, and the forces on the way.

Drawn from a :class:`~apo_sym.physics.report.PhysicsReport` (its sampled
trajectory and verdicts) and the plan it ran; nothing here runs a simulation.

* :func:`plot_physics_paths` -- one table: its fixtures, every part's path while
  on that table (the part frame's origin, sampled), the parts where the run started
  (dotted) and left them (filled), and where they were observed (dashed);
* :func:`plot_physics_forces` -- the contact force on the held part against
  simulated time, with the span of every guarded or compliant command shaded and
  a failing command marked;
* :func:`plot_physics_run` -- both tables and the force on one page;
* :func:`write_physics_figures` -- that page as ``physics.png`` and ``physics.svg``
  (``apo-sym plan --physics --plot DIR``), through
  :func:`~apo_sym.viz.output.save_figure`.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.path import Path as OutlinePath

from apo_sym.apo.tables import table_origin, table_to_robot
from apo_sym.apo.taskmodel import TaskModel
from apo_sym.errors import InvalidInputError
from apo_sym.geometry.poses import Pose, apply_pose
from apo_sym.viz.output import RC_DETERMINISTIC, save_figure
from apo_sym.viz.plot import ENVIRONMENT_COLOUR

if TYPE_CHECKING:
    from apo_sym.physics.report import PhysicsReport

__all__ = [
    "CONTROLLER_COLOURS",
    "PATH_COLOURS",
    "plot_physics_forces",
    "plot_physics_paths",
    "plot_physics_run",
    "write_physics_figures",
]

#: Shading of the commands run by each feedback controller in the force plot.
CONTROLLER_COLOURS = {
    "guarded move": "#E69F00",
    "compliant slide": "#56B4E9",
    "compliant rotation": "#009E73",
}
#: One colour per part, in assembly order (repeated when there are more parts).
PATH_COLOURS = ("#0072B2", "#D55E00", "#CC79A7", "#009E73", "#E69F00", "#56B4E9")
_CREATOR = "apo-sym plan"


def _table(plan: TaskModel, name: str):
    for table in (plan.scene.parts_table, plan.scene.work_table):
        if table.name == name:
            return table
    raise InvalidInputError(f"no table {name!r} (parts_table, work_table)")


def _patch(ax: Axes, points, **style) -> None:
    ax.add_patch(PolygonPatch([(float(x), float(y)) for x, y in points], closed=True, **style))


def _window(ax: Axes, outline: list, seen: list, pad: float | None) -> None:
    """The whole table, or (``pad`` inches given) the drawn parts with that margin."""
    points = np.asarray(seen if pad is not None and seen else outline, dtype=float)
    margin = 0.5 if pad is None or not seen else pad
    (x0, y0), (x1, y1) = points.min(axis=0) - margin, points.max(axis=0) + margin
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)


def plot_physics_paths(
    report: PhysicsReport,
    plan: TaskModel,
    table: str = "work_table",
    ax: Axes | None = None,
    *,
    pad: float | None = None,
) -> Axes:
    """Draw one table of a run (see the module docstring) on ``ax`` (a new figure's by
    default); the window is the table's outline, or with ``pad`` (inch) the parts drawn
    and that margin around them."""
    if ax is None:
        ax = Figure(figsize=(5, 4), layout="constrained").subplots()
    spec = _table(plan, table)
    ox, oy = table_origin(spec)
    outline = [(float(x) + ox, float(y) + oy) for x, y in spec.outline]
    _patch(ax, outline, facecolor="none", edgecolor="#999999", linewidth=0.8)
    for fixture in spec.fixtures:
        pts = [(float(x) + ox, float(y) + oy) for x, y in fixture.polygon]
        _patch(ax, pts, facecolor=ENVIRONMENT_COLOUR, edgecolor="#444444", linewidth=0.6)
    arrays = report.trajectory.arrays()
    inside = OutlinePath(outline)
    seen: list = []  # every drawn point of a part, for the window
    for i, task in enumerate(plan.tasks):
        name = task.part.name
        colour = PATH_COLOURS[i % len(PATH_COLOURS)]
        states = arrays[f"part:{name}"]
        on = inside.contains_points(states[:, :2]) & (states[:, 2] < 0.5)
        if on.any():
            xy = np.where(on[:, None], states[:, :2], np.nan)
            ax.plot(xy[:, 0], xy[:, 1], color=colour, linewidth=1.0, label=name)
            seen += list(states[on, :2])
        x, y, _, theta = states[0]
        if inside.contains_point((x, y)):  # where the run started it (dotted)
            start = apply_pose(Pose(float(x), float(y), float(theta) or 0.0), task.part.polygon)
            _patch(ax, start, facecolor="none", edgecolor=colour, linestyle=":", linewidth=0.8)
            seen += list(start)
        x, y, _, theta = states[-1]
        if inside.contains_point((x, y)):
            placed = apply_pose(Pose(float(x), float(y), float(theta) or 0.0), task.part.polygon)
            _patch(ax, placed, facecolor=colour, edgecolor="#222222", alpha=0.45, linewidth=0.6)
            seen += list(placed)
        if table == "work_table":
            observed = apply_pose(table_to_robot(task.final.localised, spec), task.part.polygon)
            _patch(ax, observed, facecolor="none", edgecolor=colour, linestyle="--", linewidth=0.8)
            seen += list(observed)  # fmt: skip
    _window(ax, outline, seen, pad)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=6)
    ax.set_title(table, fontsize=7)
    ax.legend(fontsize=6, loc="upper right")
    return ax


def plot_physics_forces(report: PhysicsReport, ax: Axes | None = None) -> Axes:
    """Draw the contact force on the held part against time on ``ax``."""
    if ax is None:
        ax = Figure(figsize=(7.5, 2.2), layout="constrained").subplots()
    arrays = report.trajectory.arrays()
    time, force, command = arrays["time"], arrays["force"], arrays["command"]
    for step in report.steps:
        colour = CONTROLLER_COLOURS.get(step.controller)
        span = time[command == step.number]
        if len(span) and (colour or not step.ok):
            ax.axvspan(span[0], span[-1], color=colour or "#CC0000", alpha=0.25, linewidth=0)
    ax.plot(time, force, color="#222222", linewidth=0.8)
    limit = report.parameters["force_limit"]
    ax.axhline(limit, color="#CC0000", linewidth=0.6, linestyle=":")
    ax.set_xlabel("simulated time (s)", fontsize=7)
    ax.set_ylabel("contact force (N)", fontsize=7)
    ax.tick_params(labelsize=6)
    handles = [Patch(color=c, alpha=0.4, label=n)
               for n, c in CONTROLLER_COLOURS.items()]  # fmt: skip
    if not report.ok:
        handles.append(Patch(color="#CC0000", alpha=0.4, label="failed"))
    ax.legend(handles=handles, fontsize=6, loc="upper left")
    ax.set_ylim(0, max(limit * 1.1, float(force.max(initial=0.0)) * 1.1))
    return ax


def plot_physics_run(report: PhysicsReport, plan: TaskModel, fig: Figure | None = None) -> Figure:
    """Both tables and the force on one page (``fig``, or a new 7.5 × 6 inch figure).

    Examples
    --------
    >>> from apo_sym.apo.plan import plan_scene
    >>> from apo_sym.apo.scenefile import scene_from_data, EXAMPLE_MINIMAL_SCENE
    >>> from apo_sym.physics import run_physics
    >>> plan = plan_scene(scene_from_data(EXAMPLE_MINIMAL_SCENE))
    >>> fig = plot_physics_run(run_physics(plan), plan)
    >>> [ax.get_title() for ax in fig.axes[:2]], fig.axes[2].get_ylabel()
    (['parts_table', 'work_table'], 'contact force (N)')
    """
    fig = Figure(figsize=(7.5, 6), layout="constrained") if fig is None else fig
    grid = fig.add_gridspec(2, 2, height_ratios=(2.2, 1))
    plot_physics_paths(report, plan, "parts_table", fig.add_subplot(grid[0, 0]), pad=1.0)
    plot_physics_paths(report, plan, "work_table", fig.add_subplot(grid[0, 1]), pad=1.0)
    plot_physics_forces(report, fig.add_subplot(grid[1, :]))
    mode = "closed loop" if report.feedback else "open loop"
    verdict = "passed" if report.ok else f"failed at command {report.where or '(final)'}"
    start = "perturbed start" if report.perturbation else "nominal start"
    fig.suptitle(
        f"MuJoCo {report.mujoco}, {mode}, {start}: {verdict}\n(part paths: lines; start: "
        "dotted; end: filled; observed final pose: dashed)",
        fontsize=8,
    )
    return fig


def write_physics_figures(
    report: PhysicsReport, plan: TaskModel, directory: str | Path
) -> list[Path]:
    """Write :func:`plot_physics_run` as ``physics.png`` and ``physics.svg`` into
    ``directory`` (created); returns the paths."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    with matplotlib.rc_context(RC_DETERMINISTIC):
        return save_figure(plot_physics_run(report, plan), out / "physics", creator=_CREATOR)
