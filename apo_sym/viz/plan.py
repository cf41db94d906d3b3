"""Pictures of a plan: key frames, localisation corrections, motions, a storyboard.

What the planner understood, drawn from its :class:`~apo_sym.apo.taskmodel.TaskModel`:

* :func:`plot_key_frame` -- one key frame at its table: the fixtures and the parts
  already there, the part at its localised pose, its observed pose (dashed), the
  recognised contacts with their normals, and the contact state;
* :func:`plot_correction` -- the localisation correction of a key frame: each
  vertex's displacement from the observed to the localised pose, magnified by a
  stated factor (the corrections are thousandths of an inch);
* :func:`plot_motions` -- a part's planned motions in the robot frame: translation
  arrows, rotation arcs about their centres (marked), the global path with its
  waypoints around the workspace obstacles;
* :func:`plot_storyboard` -- the whole assembly on one page, a row per part:
  storage, each observed key frame and the planned motions;
* :func:`write_plan_figures` -- all of them as PNG and SVG files (``apo-sym plan
  --plot DIR``).  The files are deterministic (fixed metadata, a fixed SVG hash
  salt, no dates) and written by :func:`~apo_sym.viz.output.save_figure`: checked,
  and renamed into place together once all are complete.

Examples
--------
>>> from apo_sym.apo.scenefile import scene_from_data, EXAMPLE_MINIMAL_SCENE
>>> from apo_sym.apo.plan import plan_scene
>>> model = plan_scene(scene_from_data(EXAMPLE_MINIMAL_SCENE))
>>> fig = plot_storyboard(model)
>>> [ax.get_title() for ax in fig.axes][:2]
['block: storage (A1)', 'block: observation 0 (A1)']
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Arc, FancyArrowPatch, Patch
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.ticker import FuncFormatter, MultipleLocator

from apo_sym._io import AtomicOutputs
from apo_sym.apo.recognition import KeyFrame
from apo_sym.apo.scene_schema import LENGTH_UNITS
from apo_sym.apo.scenefile import TableSpec
from apo_sym.apo.tables import table_origin
from apo_sym.apo.taskmodel import GlobalMove, PartTask, TaskModel
from apo_sym.errors import InvalidInputError
from apo_sym.geometry.poses import Pose, apply_pose, compose
from apo_sym.geometry.simulate import Rotation, Translation
from apo_sym.viz.output import RC_DETERMINISTIC, figure_metadata, save_figure
from apo_sym.viz.plot import (
    CCW_COLOUR,
    CONTACT_COLOUR,
    CW_COLOUR,
    ENVIRONMENT_COLOUR,
    TRANSLATION_COLOUR,
)

__all__ = [
    "CORRECTION_FLOOR",
    "MAX_MAGNIFICATION",
    "OBSERVED_COLOUR",
    "PART_COLOUR",
    "PLACED_COLOUR",
    "PLAN_PNG_METADATA",
    "PLAN_SVG_METADATA",
    "plot_correction",
    "plot_key_frame",
    "plot_motions",
    "plot_storyboard",
    "write_plan_figures",
]

#: Fill of the manipulated part at its localised pose.
PART_COLOUR = "#56B4E9"
#: Outline of the part at its observed pose.
OBSERVED_COLOUR = "#CC79A7"
#: Fill of parts already placed (assembled, or still stored).
PLACED_COLOUR = "#F0E442"
#: A vertex moved less than this (inch) by localisation was only rounded to the exact
#: pose: the correction is drawn as none.
CORRECTION_FLOOR = 1e-9
#: The largest magnification of a drawn correction.
MAX_MAGNIFICATION = 1000.0
_CREATOR = "apo-sym plan"
#: Fixed metadata of the written files (no dates), so that runs are byte-identical.
PLAN_SVG_METADATA = figure_metadata("svg", _CREATOR)
PLAN_PNG_METADATA = figure_metadata("png", _CREATOR)


def _poly(ax: Axes, pts, *, face: str, edge: str = "#444444", **kw) -> None:
    ax.add_patch(
        PolygonPatch(
            [(float(x), float(y)) for x, y in pts],
            closed=True,
            facecolor=face,
            edgecolor=edge,
            **kw,
        )
    )


def _shift(pts, table: TableSpec):
    ox, oy = table_origin(table)
    return [(float(x) + ox, float(y) + oy) for x, y in pts]


def _frames_of(model: TaskModel, index: int) -> tuple[PartTask, list[tuple[str, KeyFrame]]]:
    task = model.tasks[index]
    frames = [("storage", task.storage)]
    frames += [(f"observation {j}", f) for j, f in enumerate(task.frames)]
    return task, frames


def _environment(model: TaskModel, index: int, at_storage: bool) -> tuple[TableSpec, list, list]:
    """The table, its fixtures and the parts lying on it when task ``index`` is done."""
    spec = model.scene
    if at_storage:
        taken = {t.part.name for t in model.tasks[:index]}
        others = [
            [p.storage.apply(v) for v in p.polygon]
            for p in spec.parts
            if p.name not in taken and p.name != model.tasks[index].part.name
        ]
        return spec.parts_table, [f.polygon for f in spec.parts_table.fixtures], others
    others = [t.final.part.world for t in model.tasks[:index]]
    return spec.work_table, [f.polygon for f in spec.work_table.fixtures], others


def _per_inch(model: TaskModel) -> tuple[str, float]:
    """The scene file's length unit and how many of it make an inch."""
    unit = model.scene.units[0]
    return unit, float(1 / LENGTH_UNITS[unit])


def _scene_units(ax: Axes, model: TaskModel) -> None:
    """Ticks in the scene file's length unit (the drawing is in inches), and the unit
    named under the x axis."""
    unit, k = _per_inch(model)
    if k != 1:
        for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
            step = _nice_step((hi - lo) * k / 5)
            axis.set_major_locator(MultipleLocator(step / k))
            axis.set_major_formatter(FuncFormatter(lambda v, _, k=k: f"{round(v * k, 6):g}"))
    ax.set_xlabel(unit, fontsize=6, labelpad=1)


def _nice_step(span: float) -> float:
    """The 1, 2 or 5 times a power of ten nearest above ``span``."""
    power = 10 ** math.floor(math.log10(span))
    return next(m * power for m in (1, 2, 5, 10) if m * power >= span)


# A square window of a panel: its centre x, y and half its side (inch, the drawing's frame).
_Window = tuple[float, float, float]


def _square(pts: Sequence, pad: float) -> _Window:
    """The square window around ``pts`` with ``pad`` to spare on every side."""
    xs = [float(p[0]) for p in pts]
    ys = [float(p[1]) for p in pts]
    size = max(max(xs) - min(xs), max(ys) - min(ys)) / 2 + pad
    return (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2, size


def _window(
    ax: Axes, pts: Sequence, pad: float, model: TaskModel, square: _Window | None = None
) -> None:
    """Show the square around ``pts`` (or the given ``square``), equal aspect, ticks in the
    scene's unit."""
    cx, cy, size = _square(pts, pad) if square is None else square
    ax.set_xlim(cx - size, cx + size)
    ax.set_ylim(cy - size, cy + size)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=6)
    _scene_units(ax, model)


def _feature_labels(ax: Axes, world: Sequence[tuple[float, float]]) -> None:
    """Name the part's vertices ``v<i>`` and edges ``e<i>`` just outside them (a thin
    part has no room inside), numbered as the scene file names them (counter-clockwise)."""
    style = {"fontsize": 5, "color": "#333333", "ha": "center", "va": "center", "zorder": 7}
    n = len(world)
    # outward normal of edge i (v<i> -> v<i+1>) of a counter-clockwise polygon
    out = [
        _away((world[(i + 1) % n][1] - y, x - world[(i + 1) % n][0]), 1.0)
        for i, (x, y) in enumerate(world)
    ]
    for i, (x, y) in enumerate(world):
        corner = (out[i - 1][0] + out[i][0], out[i - 1][1] + out[i][1])
        ax.annotate(f"v{i}", (x, y), xytext=_away(corner, 7), textcoords="offset points", **style)
        mx, my = (x + world[(i + 1) % n][0]) / 2, (y + world[(i + 1) % n][1]) / 2
        ax.annotate(f"e{i}", (mx, my), xytext=_away(out[i], 5), textcoords="offset points", **style)


def _away(direction: tuple[float, float], points: float) -> tuple[float, float]:
    """An offset of ``points`` along ``direction`` (none for a zero direction)."""
    n = math.hypot(*direction)
    return (0.0, 0.0) if n == 0 else (points * direction[0] / n, points * direction[1] / n)


def plot_key_frame(
    model: TaskModel,
    part: int | str,
    frame: int | str = -1,
    ax: Axes | None = None,
    *,
    coordinates: str = "table",
    window: tuple[float, float, float] | None = None,
) -> Axes:
    """Draw one key frame of a part: environment, part, contacts, state, and the part's
    vertex and edge numbers (``v<i>``, ``e<i>``, as in scene files).

    Parameters
    ----------
    model
        The task model.
    part
        The part's index in assembly order, or its name.
    frame
        ``"storage"`` or the index of an observed key frame (default the final one).
    ax
        Axes to draw into (a new figure by default).
    coordinates
        ``"table"`` (the key frame's table frame, as the scene file writes it) or
        ``"robot"`` (the robot frame of :func:`plot_motions`).
    window
        The square to show, ``(centre x, centre y, half side)`` in inches in those
        coordinates (by default around the part).

    Raises
    ------
    InvalidInputError
        No such part or key frame, or unknown coordinates.
    """
    if coordinates not in ("table", "robot"):
        raise InvalidInputError(f"coordinates must be 'table' or 'robot', not {coordinates!r}")
    index = _task_index(model, part)
    task = model.tasks[index]
    if frame == "storage":
        label, kf, at_storage = "storage", task.storage, True
    else:
        try:
            j = int(frame)
            kf = task.frames[j]
        except (ValueError, IndexError):
            raise InvalidInputError(
                f"{task.part.name} has key frames 'storage' and 0..{len(task.frames) - 1}, "
                f"not {frame!r}"
            ) from None
        label, at_storage = f"observation {j % len(task.frames)}", False
    ax = ax if ax is not None else Figure(figsize=(4, 4)).subplots()
    table, fixtures, others = _environment(model, index, at_storage)
    ox, oy = table_origin(table) if coordinates == "robot" else (0.0, 0.0)

    def moved(pts) -> list[tuple[float, float]]:
        return [(float(x) + ox, float(y) + oy) for x, y in pts]

    for poly in fixtures:
        _poly(ax, moved(poly), face=ENVIRONMENT_COLOUR, alpha=0.7)
    for poly in others:
        _poly(ax, moved(poly), face=PLACED_COLOUR, alpha=0.8)
    body = [(float(x), float(y)) for x, y in task.part.polygon]
    observed = moved(apply_pose(kf.observed, body))
    world = moved(kf.part.world)
    _poly(ax, world, face=PART_COLOUR, alpha=0.85)
    ax.add_patch(
        PolygonPatch(
            observed,
            closed=True,
            fill=False,
            edgecolor=OBSERVED_COLOUR,
            linestyle="--",
            linewidth=1.0,
        )
    )
    size = max(np.ptp([p[0] for p in world]), np.ptp([p[1] for p in world]))
    for c in kf.contacts:
        px, py = float(c.point[0]) + ox, float(c.point[1]) + oy
        nx, ny = (float(v) for v in c.normal)
        n = math.hypot(nx, ny)
        ax.plot([px], [py], "o", color=CONTACT_COLOUR, markersize=3.5, zorder=5)
        ax.add_patch(
            FancyArrowPatch(
                (px, py),
                (px + 0.35 * size * nx / n, py + 0.35 * size * ny / n),
                arrowstyle="-|>",
                mutation_scale=8,
                color=CONTACT_COLOUR,
                linewidth=1.0,
                zorder=5,
            )
        )
    _feature_labels(ax, world)
    ax.set_title(f"{task.part.name}: {label} ({kf.state.value})", fontsize=8)
    _window(ax, world + observed, pad=_key_frame_pad(task), model=model, square=window)
    count = len(kf.contacts)
    ax.text(
        0.02,
        0.02,
        f"{count} contact{'' if count == 1 else 's'} · {table.name}",
        transform=ax.transAxes,
        fontsize=6,
        va="bottom",
    )
    return ax


def _task_index(model: TaskModel, part: int | str) -> int:
    names = [t.part.name for t in model.tasks]
    if isinstance(part, str):
        if part not in names:
            raise InvalidInputError(f"no part {part!r} in the plan (parts: {', '.join(names)})")
        return names.index(part)
    if not -len(names) <= part < len(names):
        raise InvalidInputError(f"part index {part} out of range (0..{len(names) - 1})")
    return part % len(names)


def plot_correction(
    model: TaskModel, part: int | str, frame: int | str = -1, ax: Axes | None = None
) -> Axes:
    """Draw a key frame's localisation correction: observed outline (dashed), localised
    part, and each vertex's displacement magnified so that the largest is visible;
    the factor and the largest displacement are in the title."""
    index = _task_index(model, part)
    task = model.tasks[index]
    kf = task.storage if frame == "storage" else task.frames[int(frame)]
    body = [(float(x), float(y)) for x, y in task.part.polygon]
    observed, localised = apply_pose(kf.observed, body), apply_pose(kf.localised, body)
    moved = np.linalg.norm(localised - observed, axis=1)
    size = max(np.ptp(localised[:, 0]), np.ptp(localised[:, 1]))
    worst = float(moved.max())
    if worst <= CORRECTION_FLOOR:
        factor = 1.0
    else:
        factor = 10 ** math.floor(math.log10(0.15 * size / worst))
        factor = min(max(factor, 1.0), MAX_MAGNIFICATION)
    ax = ax if ax is not None else Figure(figsize=(4, 4)).subplots()
    _poly(ax, localised, face=PART_COLOUR, alpha=0.6)
    shown = localised + (observed - localised) * factor
    ax.add_patch(
        PolygonPatch(
            shown, closed=True, fill=False, edgecolor=OBSERVED_COLOUR, linestyle="--", linewidth=1.0
        )
    )
    for a, b in zip(shown, localised, strict=True):
        if math.dist(a, b) > 0:
            ax.add_patch(
                FancyArrowPatch(
                    tuple(a),
                    tuple(b),
                    arrowstyle="-|>",
                    mutation_scale=7,
                    color=OBSERVED_COLOUR,
                    linewidth=0.8,
                )
            )
    name = "storage" if frame == "storage" else f"observation {int(frame) % len(task.frames)}"
    unit, k = _per_inch(model)
    if worst <= CORRECTION_FLOOR:
        title = f"{task.part.name}: {name}\nno correction (below {CORRECTION_FLOOR * k:.2g} {unit})"
    else:
        title = (
            f"{task.part.name}: {name}, correction ×{factor:g}\n"
            f"largest vertex move {worst * k:.2g} {unit}"
        )
    ax.set_title(title, fontsize=7)
    _window(ax, list(map(tuple, localised)) + list(map(tuple, shown)), size * 0.25, model)
    return ax


def _arc(ax: Axes, centre, start: Pose, angle: float, point, colour: str) -> None:
    """The arc swept by ``point`` (part frame) rotating about ``centre`` by ``angle``."""
    p = compose(start, Pose(float(point[0]), float(point[1]), 0.0))
    r = math.dist(centre, p[:2])
    a0 = math.degrees(math.atan2(p[1] - centre[1], p[0] - centre[0]))
    a1 = a0 + math.degrees(angle)
    if r > 0:
        ax.add_patch(
            Arc(
                centre,
                2 * r,
                2 * r,
                theta1=min(a0, a1),
                theta2=max(a0, a1),
                color=colour,
                linewidth=1.4,
            )
        )
        end = (
            centre[0] + r * math.cos(math.radians(a1)),
            centre[1] + r * math.sin(math.radians(a1)),
        )
        tangent = math.radians(a1 + (90 if angle > 0 else -90))
        ax.add_patch(
            FancyArrowPatch(
                (end[0] - 0.01 * math.cos(tangent), end[1] - 0.01 * math.sin(tangent)),
                end,
                arrowstyle="-|>",
                mutation_scale=9,
                color=colour,
            )
        )
    ax.plot([centre[0]], [centre[1]], "+", color=colour, markersize=8, markeredgewidth=1.5)


def plot_motions(
    model: TaskModel,
    part: int | str | None = None,
    ax: Axes | None = None,
    *,
    zoom: str = "workspace",
    window: tuple[float, float, float] | None = None,
) -> Axes:
    """Draw planned motions in the robot frame (all parts, or one).

    Drawn: the tables, fixtures and workspace obstacles, each part at storage
    (light) and at its final pose, the grasp point's translation arrows, the arc
    of the part's farthest vertex for a rotation (the centre marked ``+``; blue
    CCW, orange CW), and the
    gripper's global path with its waypoints (squares).

    ``zoom`` is ``"workspace"`` (both tables) or ``"assembly"`` (around the part's
    motions at the work table, the part dotted at the start of each motion); with
    ``"assembly"``, ``window`` is the square to show (see :func:`plot_key_frame`).

    Raises
    ------
    InvalidInputError
        No such part, or an unknown ``zoom``.
    """
    if zoom not in ("workspace", "assembly"):
        raise InvalidInputError(f"zoom must be 'workspace' or 'assembly', not {zoom!r}")
    spec = model.scene
    indices = range(len(model.tasks)) if part is None else [_task_index(model, part)]
    ax = ax if ax is not None else Figure(figsize=(7.5, 4)).subplots()
    everything: list = []
    focus: list = []
    for table in (spec.parts_table, spec.work_table):
        outline = _shift(table.outline, table)
        everything += outline
        _poly(ax, outline, face="#FAFAFA", edge="#BBBBBB")
        for f in table.fixtures:
            _poly(ax, _shift(f.polygon, table), face=ENVIRONMENT_COLOUR, alpha=0.7)
    for o in spec.obstacles:
        _poly(ax, o.polygon, face="#555555", alpha=0.8)
        everything += [(float(x), float(y)) for x, y in o.polygon]
    if zoom == "assembly":
        for t in model.tasks[: indices[0]]:
            _poly(ax, _shift(t.final.part.world, spec.work_table), face=PLACED_COLOUR, alpha=0.8)
    for i in indices:
        task = model.tasks[i]
        g = (float(task.grasp.x), float(task.grasp.y))
        body = [(float(x), float(y)) for x, y in task.part.polygon]
        _poly(ax, _shift(task.storage.part.world, spec.parts_table), face=PART_COLOUR, alpha=0.35)
        _poly(ax, _shift(task.final.part.world, spec.work_table), face=PART_COLOUR, alpha=0.85)
        for step in task.steps:
            m = step.motion
            a = compose(step.start, Pose(*g, 0.0))[:2]
            b = compose(step.end, Pose(*g, 0.0))[:2]
            if step.stage == "assembly":
                start = apply_pose(step.start, body)
                focus += [tuple(p) for p in start] + [tuple(p) for p in apply_pose(step.end, body)]
                if zoom == "assembly":
                    ax.add_patch(
                        PolygonPatch(
                            start, closed=True, fill=False, edgecolor="#444444", linestyle=":"
                        )
                    )
            if isinstance(m, Translation):
                ax.add_patch(
                    FancyArrowPatch(
                        a,
                        b,
                        arrowstyle="-|>",
                        mutation_scale=9,
                        color=TRANSLATION_COLOUR,
                        linewidth=1.4,
                        zorder=6,
                    )
                )
            elif isinstance(m, Rotation):
                centre = tuple(float(v) for v in m.centre)
                far = max(
                    body, key=lambda v: math.dist(compose(step.start, Pose(*v, 0.0))[:2], centre)
                )
                _arc(ax, centre, step.start, m.angle, far, CCW_COLOUR if m.angle > 0 else CW_COLOUR)
                focus.append(centre)
            elif isinstance(m, GlobalMove):
                path = [a, *m.waypoints]
                xs, ys = zip(*path, strict=True)
                ax.plot(xs, ys, "-", color="#777777", linewidth=1.0)
                ax.plot(xs[1:-1], ys[1:-1], "s", color="#777777", markersize=3)
        ax.annotate(
            task.part.name,
            _shift([task.final.part.world[0]], spec.work_table)[0],
            fontsize=6,
            xytext=(2, 2),
            textcoords="offset points",
        )
    name = "" if part is None else f"{model.tasks[indices[0]].part.name}: "
    ax.set_title(name + ("planned motions" if zoom == "workspace" else "assembly"), fontsize=8)
    if zoom == "assembly" and (focus or window is not None):
        _window(ax, focus, pad=0.4, model=model, square=window)
    else:
        _box(ax, everything, pad=0.5, model=model)
    return ax


def _box(ax: Axes, pts: Sequence, pad: float, model: TaskModel) -> None:
    xs = [float(p[0]) for p in pts]
    ys = [float(p[1]) for p in pts]
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(ys) - pad, max(ys) + pad)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=6)
    _scene_units(ax, model)


def _key_frame_pad(task: PartTask) -> float:
    """The margin (inch) around a part in its key-frame panels: room for the contact
    normals and the vertex and edge labels."""
    xs, ys = zip(*((float(x), float(y)) for x, y in task.part.polygon), strict=True)
    return max(max(max(xs) - min(xs), max(ys) - min(ys)) * 0.6, 0.5)


def _row_windows(model: TaskModel, index: int) -> tuple[_Window, _Window]:
    """The squares of a part's storyboard row, in the robot frame: one for every panel at
    the work table (each observed key frame, observed and localised, and every assembly
    motion with its rotation centres), and one of the same size about the storage pose."""
    task, spec = model.tasks[index], model.scene
    body = [(float(x), float(y)) for x, y in task.part.polygon]
    pts = [p for f in task.frames for p in _shift(f.part.world, spec.work_table)]
    pts += [p for f in task.frames for p in _shift(apply_pose(f.observed, body), spec.work_table)]
    for step in task.steps:
        if step.stage == "assembly":
            pts += [tuple(p) for pose in (step.start, step.end) for p in apply_pose(pose, body)]
            if isinstance(step.motion, Rotation):
                pts.append(tuple(float(v) for v in step.motion.centre))
    work = _square(pts, _key_frame_pad(task))
    stored = _square(_shift(task.storage.part.world, spec.parts_table), 0.0)
    return work, (stored[0], stored[1], max(work[2], stored[2] + _key_frame_pad(task)))


def plot_storyboard(model: TaskModel, fig: Figure | None = None) -> Figure:
    """The whole assembly on one page: a row per part (storage, each key frame, its
    assembly motions at the work table) and a last row with every part's motions
    across the workspace.  Drawn into ``fig`` (resized, constrained layout) when
    given, e.g. a ``pyplot`` figure, else into a new one.

    Every panel is in the robot frame at one scale per row: the key frames at the
    work table and the assembly motions share one window, and the storage panel has
    a window of the same size about the storage pose, so that they compare."""
    rows = len(model.tasks)
    cols = 1 + max(len(t.frames) for t in model.tasks) + 1
    size = (2.1 * cols, 2.2 * rows + 2.6)
    if fig is None:
        fig = Figure(figsize=size, layout="constrained")
    else:
        fig.set_size_inches(*size)
        fig.set_layout_engine("constrained")
    grid = fig.add_gridspec(rows + 1, cols, height_ratios=[1] * rows + [1.1])
    for i, task in enumerate(model.tasks):
        work, storage = _row_windows(model, i)
        draw = functools.partial(plot_key_frame, model, i, coordinates="robot")
        draw("storage", fig.add_subplot(grid[i, 0]), window=storage)
        for j in range(len(task.frames)):
            draw(j, fig.add_subplot(grid[i, 1 + j]), window=work)
        plot_motions(model, i, fig.add_subplot(grid[i, cols - 1]), zoom="assembly", window=work)
    plot_motions(model, None, fig.add_subplot(grid[rows, :]))
    fig.suptitle(f"Assembly plan of {Path(model.scene.source).name}", fontsize=9)
    fig.legend(handles=_legend_handles(), loc="outside lower center", ncols=4, fontsize=6)
    return fig


def _legend_handles() -> list:
    """What the panels' colours and marks mean."""
    return [
        Patch(facecolor=PART_COLOUR, label="part, localised"),
        Patch(facecolor="none", edgecolor=OBSERVED_COLOUR, linestyle="--", label="part, observed"),
        Patch(facecolor=ENVIRONMENT_COLOUR, label="fixtures"),
        Patch(facecolor=PLACED_COLOUR, label="parts placed or stored"),
        Line2D([], [], marker="o", color=CONTACT_COLOUR, markersize=3.5, label="contact, normal"),
        Line2D([], [], color=TRANSLATION_COLOUR, label="translation"),
        Line2D([], [], color=CCW_COLOUR, label="rotation CCW"),
        Line2D([], [], color=CW_COLOUR, label="rotation CW"),
    ]


def write_plan_figures(
    model: TaskModel, directory: str | Path, program: object | None = None
) -> list[Path]:
    """Write the pictures of a plan into ``directory`` (created); returns the paths.

    Files: ``storyboard``, ``motions``, and per part ``<part>-key-frames`` (every
    key frame with its contacts) and ``<part>-localisation`` (every key frame's
    correction), each as ``.png`` and ``.svg``.  ``program`` is accepted for
    symmetry with the command line and not drawn.
    """
    del program
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    outputs = AtomicOutputs()

    def save(fig: Figure, stem: str) -> None:
        written.extend(save_figure(fig, out / stem, creator=_CREATOR, outputs=outputs))

    with matplotlib.rc_context(RC_DETERMINISTIC), outputs:
        save(plot_storyboard(model), "storyboard")
        fig = Figure(figsize=(7.5, 4), layout="constrained")
        plot_motions(model, None, fig.subplots())
        save(fig, "motions")
        for i, task in enumerate(model.tasks):
            n = 1 + len(task.frames)
            for stem, draw in (("key-frames", plot_key_frame), ("localisation", plot_correction)):
                fig = Figure(figsize=(2.4 * n, 2.6), layout="constrained")
                axes = fig.subplots(1, n, squeeze=False)[0]
                draw(model, i, "storage", axes[0])
                for j in range(len(task.frames)):
                    draw(model, i, j, axes[1 + j])
                save(fig, f"{task.part.name}-{stem}")
    return written
