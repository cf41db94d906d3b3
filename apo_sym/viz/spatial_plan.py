"""Pictures of a 3-D plan: storyboards with the planned motion, and each part's motions.

:func:`write_spatial_plan_figures` writes, for every part of a planned spatial scene
(:class:`~apo_sym.apo3d.spatial_taskmodel.SpatialTaskModel`):

* ``<part>-storyboard.png``: its key frames (:mod:`apo_sym.viz.spatial_scene`) with the
  tool centre's planned path drawn in every work-table panel (:func:`planned_path`:
  the grasp point carried along every step -- detaching, the global move, the
  approach and the assembly motions; a screw sampled along its turn);
* ``<part>-motions.png``: a panel per assembly motion (:func:`spatial_motions_figure`),
  the part at its start pose (outlined) and its end pose (filled), the bodies around
  it, the tool centre's path and, for a screw, its axis as a line with the turn and
  the pitch in the title.

Every length is drawn in the scene's unit in the work table's frame; the files are
renamed into place together once all are written.

Examples
--------
>>> import tempfile
>>> from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE, spatial_scene_from_data
>>> from apo_sym.apo3d.spatial_plan import plan_spatial_task_model
>>> model = plan_spatial_task_model(spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE))
>>> [p.name for p in write_spatial_plan_figures(model, tempfile.mkdtemp())]
['block-storyboard.png', 'block-motions.png']
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import matplotlib
import matplotlib.colors
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from apo_sym._io import AtomicOutputs
from apo_sym.apo.scene_schema import LENGTH_UNITS
from apo_sym.apo.taskmodel import Stage
from apo_sym.apo3d.spatial_motions import SpatialMotion, screw_sample
from apo_sym.apo3d.spatial_taskmodel import (
    SpatialGlobalMove,
    SpatialPartTask,
    SpatialStep,
    SpatialTaskModel,
)
from apo_sym.errors import InvalidInputError
from apo_sym.solids import Solid, SpatialPose
from apo_sym.viz.output import RC_DETERMINISTIC, save_figure
from apo_sym.viz.spatial_scene import (
    SPATIAL_FIXTURE_COLOUR,
    SPATIAL_PART_COLOUR,
    SPATIAL_PATH_COLOUR,
    SPATIAL_PLACED_COLOUR,
    SPATIAL_TABLE_COLOUR,
    _axes,
    _faces,
    _solid_collection,
    _top_faces,
    clipped_polyline,
    plot_spatial_storyboard,
)

__all__ = [
    "SCREW_AXIS_COLOUR",
    "SCREW_PATH_SAMPLES",
    "planned_path",
    "spatial_motions_figure",
    "write_spatial_plan_figures",
]

#: The line of a screw's axis.
SCREW_AXIS_COLOUR = "#D55E00"
#: Points along a screw's turn drawn for the tool centre's path (a count; drawing only,
#: the plan's check sweeps the exact motion).
SCREW_PATH_SAMPLES = 24
#: Margin around the drawn poses, as a share of their largest extent.
_PAD = 0.25
_CREATOR = "apo-sym plan"


def _task(model: SpatialTaskModel, part: str) -> SpatialPartTask:
    for task in model.tasks:
        if task.part.name == part:
            return task
    raise InvalidInputError(f"the plan has no part {part!r}")


def _to_table(model: SpatialTaskModel) -> SpatialPose:
    """Robot frame to the work table's frame (the table's origin moved back)."""
    return SpatialPose(translation=tuple(-c for c in model.scene.work_table.origin))


def _motions(step: SpatialStep) -> tuple[SpatialMotion, ...]:
    m = step.motion
    return m.motions if isinstance(m, SpatialGlobalMove) else (m,)


def _poses(motion: SpatialMotion) -> list[SpatialPose]:
    """Poses along *motion* (robot frame): its ends, a screw sampled between."""
    if motion.screw is None:
        return [motion.start, motion.end]
    shares = [k / SCREW_PATH_SAMPLES for k in range(1, SCREW_PATH_SAMPLES)]
    between = [screw_sample(motion.screw, s).compose(motion.start) for s in shares]
    return [motion.start, *between, motion.end]


def _motion_path(model: SpatialTaskModel, grasp, motions) -> list[tuple[float, float, float]]:
    back = _to_table(model)
    out: list[tuple[float, float, float]] = []
    for m in motions:
        pts = [tuple(float(c) for c in back.compose(p).apply(grasp)) for p in _poses(m)]
        out += pts[1:] if out and out[-1] == pts[0] else pts
    return out  # type: ignore[return-value]


def planned_path(model: SpatialTaskModel, part: str) -> list[tuple[float, float, float]]:
    """The tool centre (the part's grasp point) along every planned step of *part*, as
    points ``(x, y, z)`` in the work table's frame (inch, floats for drawing).

    Raises
    ------
    InvalidInputError
        The plan has no such part.
    """
    task = _task(model, part)
    return _motion_path(model, task.grasp, [m for s in task.steps for m in _motions(s)])


# --- the motions picture -----------------------------------------------------------------


def _bodies(model: SpatialTaskModel, task: SpatialPartTask) -> dict[str, Solid]:
    """The work table's bodies and the parts assembled before *task* (table frame)."""
    out = dict(model.scene.work_table.bodies())
    for t in model.tasks:
        if t is task:
            break
        out[t.part.name] = t.part.solid.transformed(t.final.pose)
    return out


def _limits(polys: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    arr = np.concatenate(polys)
    lo, hi = arr.min(axis=0), arr.max(axis=0)
    pad = _PAD * float(max(hi - lo))
    return lo - pad, hi + pad


def _axis_line(motion: SpatialMotion, back: SpatialPose, s: float, lo, hi) -> np.ndarray | None:
    """The screw axis (table frame, scene units) clipped to the panel's box (mplot3d's
    own clipping hides a segment whose ends are outside); None if it misses the box."""
    assert motion.screw is not None
    c = np.array([float(v) for v in back.apply(motion.screw.axis_point)]) * s
    d = np.array(motion.axis_unit())
    t0, t1 = -math.inf, math.inf
    for k in range(3):  # the line's parameter range inside each slab
        if abs(d[k]) < 1e-12:
            if not lo[k] <= c[k] <= hi[k]:
                return None
            continue
        a, b = sorted(((lo[k] - c[k]) / d[k], (hi[k] - c[k]) / d[k]))
        t0, t1 = max(t0, a), min(t1, b)
    return None if t0 >= t1 else np.array([c + t0 * d, c + t1 * d])


def _title(index: int, step: SpatialStep, unit: str) -> str:
    m = step.motion
    assert isinstance(m, SpatialMotion)
    per = float(LENGTH_UNITS[unit])
    head = f"motion {index}: {step.source} → {step.target} ({step.label}, {step.mode})"
    if m.screw is None:
        return f"{head}\ntranslation {m.distance / per:.3g} {unit}"
    advance = m.distance / per
    along = "no advance" if advance == 0 else f"advance {advance:.3g} {unit}"
    return f"{head}\nscrew: turn {m.angle_degrees:.3g}° about the axis, {along}"


def _motion_panel(ax: Any, model, task, index: int, step: SpatialStep, box, scale) -> None:
    lo, hi = box
    back = _to_table(model)
    table, shapes = [], []
    for name, body in _bodies(model, task).items():
        if name == "table":
            table += [(p, SPATIAL_TABLE_COLOUR, "#BBBBBB") for p in _top_faces(body, scale)]
            continue
        placed = name in {t.part.name for t in model.tasks}
        rgba = (
            *matplotlib.colors.to_rgb(SPATIAL_PLACED_COLOUR if placed else SPATIAL_FIXTURE_COLOUR),
            0.5,
        )
        shapes += [(p, rgba, "#555555") for p in _faces(body, scale)]
    solid = task.part.solid
    start = solid.transformed(back.compose(step.start))
    end = solid.transformed(back.compose(step.end))
    shapes += [(p, (1, 1, 1, 0.0), "#1B4F72") for p in _faces(start, scale)]
    part = (*matplotlib.colors.to_rgb(SPATIAL_PART_COLOUR), 0.85)
    shapes += [(p, part, "#1B4F72") for p in _faces(end, scale)]
    for z, polys in ((0, table), (1, shapes)):
        collection = _solid_collection(polys, lo, hi, shade=z == 1)
        collection.set_zorder(z)
        ax.add_collection3d(collection, autolim=False)  # the limits are set
    assert isinstance(step.motion, SpatialMotion)
    path = np.array(_motion_path(model, task.grasp, [step.motion])) * scale
    ax.plot(*clipped_polyline(path, lo, hi).T, color=SPATIAL_PATH_COLOUR, linewidth=1.4, zorder=4)
    ax.scatter(*path[-1], color=SPATIAL_PATH_COLOUR, s=8, depthshade=False, zorder=5)
    if step.motion.screw is not None:
        line = _axis_line(step.motion, back, scale, lo, hi)
        if line is not None:
            style = {"color": SCREW_AXIS_COLOUR, "linewidth": 1.4, "linestyle": "-.", "zorder": 6}
            ax.plot(*line.T, **style)
    ax.set_title(_title(index, step, model.scene.units[0]), fontsize=7)
    _axes(ax, SimpleNamespace(unit=model.scene.units[0]), lo, hi)


def _legend(screws: bool) -> list:
    axis = [Line2D([], [], color=SCREW_AXIS_COLOUR, linestyle="-.", label="screw axis")]
    return [
        Patch(facecolor="white", edgecolor="#1B4F72", label="part, start pose"),
        Patch(facecolor=SPATIAL_PART_COLOUR, edgecolor="#1B4F72", label="part, end pose"),
        Patch(facecolor=SPATIAL_PLACED_COLOUR, label="parts placed before"),
        Patch(facecolor=SPATIAL_FIXTURE_COLOUR, label="fixtures"),
        Line2D([], [], color=SPATIAL_PATH_COLOUR, label="tool centre's path"),
    ] + (axis if screws else [])


def spatial_motions_figure(model: SpatialTaskModel, part: str) -> Figure:
    """A panel per assembly motion of *part* (module text).

    Raises
    ------
    InvalidInputError
        The plan has no such part, or the part has no assembly motion.
    """
    task = _task(model, part)
    steps = [s for s in task.steps if s.stage is Stage.ASSEMBLY]
    if not steps:
        raise InvalidInputError(f"{part} has no assembly motion to draw")
    unit = model.scene.units[0]
    scale = float(1 / LENGTH_UNITS[unit])
    back = _to_table(model)
    poses = [back.compose(p) for s in steps for p in (s.start, s.end)]
    box = _limits([f for p in poses for f in _faces(task.part.solid.transformed(p), scale)])
    n = len(steps)
    cols = min(n, 4)
    rows = -(-n // cols)
    fig = Figure(figsize=(2.8 * cols, 2.8 * rows + 0.7), layout="constrained")
    for i, step in enumerate(steps):
        ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
        _motion_panel(ax, model, task, i + 1, step, box, scale)
    name = Path(model.scene.source).name
    fig.suptitle(f"{part}: assembly motions of {name} (lengths in {unit}, z up)", fontsize=9)
    screws = any(isinstance(s.motion, SpatialMotion) and s.motion.screw for s in steps)
    fig.legend(handles=_legend(screws), loc="outside lower center", ncols=3, fontsize=6)
    return fig


def write_spatial_plan_figures(
    model: SpatialTaskModel, out_dir: str | Path, *, creator: str = _CREATOR
) -> list[Path]:
    """Write every part's storyboard with its planned path and its motions picture into
    *out_dir* (created); returns the paths, renamed into place together at the end."""
    parts = [t.part.name for t in model.tasks]
    frames = [t.storage for t in sorted(model.tasks, key=_storage_order(model))]
    frames += [f for t in model.tasks for f in t.frames]
    paths = {p: planned_path(model, p) for p in parts}
    out = Path(out_dir)
    written: list[Path] = []
    with AtomicOutputs() as outputs:
        staged = outputs.directory(out)
        plot_spatial_storyboard(model.scene, frames, staged, paths=paths, creator=creator)
        with matplotlib.rc_context(RC_DETERMINISTIC):
            for p in parts:
                fig = spatial_motions_figure(model, p)
                save_figure(fig, staged / f"{p}-motions", ("png",), creator=creator)
                written += [out / f"{p}-storyboard.png", out / f"{p}-motions.png"]
        outputs.commit()
    return written


def _storage_order(model: SpatialTaskModel):
    order = [p.name for p in model.scene.parts]
    return lambda t: order.index(t.part.name)
