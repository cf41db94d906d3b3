"""Pictures of planar contact modes: each mode drawn as the motion its witness allows.

A panel shows the object (grey), the environment (dark segments), the object
after a small motion along the mode's witness twist (dashed outline: a rotation
about the witness's centre, marked in the sense's colour, or a translation), and
at each contact what it does: a black dot for a kept, sticking contact, an arrow
along the surface for a sliding one, a hollow ring for a separating one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Polygon as PolygonPatch

from apo_sym._io import AtomicOutputs
from apo_sym.modes import Mode, ModeSet, contact_modes
from apo_sym.viz.output import RC_DETERMINISTIC, save_figure
from apo_sym.viz.plot import (
    CCW_COLOUR,
    CONTACT_COLOUR,
    CW_COLOUR,
    ENVIRONMENT_COLOUR,
    OBJECT_COLOUR,
    TRANSLATION_COLOUR,
)

__all__ = [
    "MODE_SCENES",
    "MOTION_LENGTH",
    "WINDOW",
    "ModeScene",
    "mode_figure",
    "plot_mode",
    "write_mode_figures",
]

Point = tuple[float, float]

#: Largest displacement of an object vertex in a drawn motion (object units).
MOTION_LENGTH = 0.45

#: The drawn window ``(xmin, ymin, xmax, ymax)`` of every panel.
WINDOW = (-0.9, -0.5, 2.9, 2.0)


class ModeScene:
    """A planar scene to draw: object polygon, environment segments, contacts."""

    def __init__(
        self,
        name: str,
        title: str,
        polygon: Sequence[Point],
        environment: Sequence[tuple[Point, Point]],
        contacts: Sequence[tuple[Point, Point]],
    ) -> None:
        self.name = name
        self.title = title
        self.polygon = [tuple(map(float, p)) for p in polygon]
        self.environment = [(tuple(map(float, a)), tuple(map(float, b))) for a, b in environment]
        self.contacts = list(contacts)


#: The scenes of :doc:`/modes`: a box on a table, and in a corner of a table and a wall.
MODE_SCENES = (
    ModeScene(
        "modes_table",
        "box on a table",
        [(0, 0), (2, 0), (2, 1), (0, 1)],
        [((-0.8, 0), (2.8, 0))],
        [((0, 0), (0, 1)), ((2, 0), (0, 1))],
    ),
    ModeScene(
        "modes_corner",
        "box in a corner",
        [(0, 0), (2, 0), (2, 1), (0, 1)],
        [((0, 0), (2.8, 0)), ((0, 0), (0, 1.8))],
        [((0, 0), (0, 1)), ((2, 0), (0, 1)), ((0, 0), (1, 0)), ((0, 1), (1, 0))],
    ),
)


def _moved(points: Sequence[Point], twist: Sequence[float], scale: float) -> list[Point]:
    vx, vy, w = twist
    if w == 0:
        return [(x + scale * vx, y + scale * vy) for x, y in points]
    cx, cy = -vy / w, vx / w
    a = scale * w
    c, s = math.cos(a), math.sin(a)
    return [(cx + c * (x - cx) - s * (y - cy), cy + s * (x - cx) + c * (y - cy)) for x, y in points]


def _motion_scale(points: Sequence[Point], twist: Sequence[float]) -> float:
    vx, vy, w = twist
    speed = max(math.hypot(vx - w * y, vy + w * x) for x, y in points)
    return MOTION_LENGTH / speed if speed else 0.0


def plot_mode(scene: ModeScene, mode: Mode, ax: Axes, *, label: str | None = None) -> Axes:
    """Draw one mode of *scene* on *ax* (see the module docstring)."""
    twist = [float(v) for v in mode.witness]
    for a, b in scene.environment:
        ax.plot([a[0], b[0]], [a[1], b[1]], color=ENVIRONMENT_COLOUR, lw=3, solid_capstyle="butt")
    ax.add_patch(
        PolygonPatch(scene.polygon, closed=True, facecolor=OBJECT_COLOUR, edgecolor="#444444")
    )
    scale = _motion_scale(scene.polygon, twist)
    if scale:
        vx, vy, w = twist
        colour = TRANSLATION_COLOUR if w == 0 else (CCW_COLOUR if w > 0 else CW_COLOUR)
        ax.add_patch(
            PolygonPatch(
                _moved(scene.polygon, twist, scale),
                closed=True,
                fill=False,
                edgecolor=colour,
                linestyle="--",
                lw=1.2,
            )
        )
        cx, cy = (-vy / w, vx / w) if w else (math.inf, math.inf)
        if WINDOW[0] <= cx <= WINDOW[2] and WINDOW[1] <= cy <= WINDOW[3]:
            ax.plot([cx], [cy], marker="+", color=colour, ms=9, mew=2)
    for i, ((px, py), (nx, ny)) in enumerate(scene.contacts):
        px, py, nx, ny = float(px), float(py), float(nx), float(ny)
        if mode.contacts[i] == "-":
            ax.plot([px], [py], "o", mfc="white", mec=CONTACT_COLOUR, ms=7, zorder=5)
            continue
        sign = mode.tangents[i][0] if mode.tangents[i] else 0
        if sign == 0:
            ax.plot([px], [py], "o", color=CONTACT_COLOUR, ms=6, zorder=5)
            continue
        norm = math.hypot(nx, ny)
        tx, ty = sign * ny / norm, -sign * nx / norm
        ax.annotate(
            "",
            xy=(px + 0.45 * tx, py + 0.45 * ty),
            xytext=(px, py),
            arrowprops={"arrowstyle": "-|>", "color": CONTACT_COLOUR, "lw": 1.5},
            zorder=5,
        )
    ax.set_xlim(WINDOW[0], WINDOW[2])
    ax.set_ylim(WINDOW[1], WINDOW[3])
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(label if label is not None else mode.string, fontsize=9)
    return ax


def mode_figure(scene: ModeScene, *, friction: bool, columns: int = 5) -> tuple[Figure, ModeSet]:
    """A figure with one panel per mode of *scene* (cs modes, or frictional with *friction*)."""
    ms = contact_modes(scene.contacts, friction=friction)
    labels = ms.letters() if friction else [f"{m.contacts}  ({m.state})" for m in ms]
    rows = math.ceil(len(ms) / columns)
    fig, axes = plt.subplots(
        rows, columns, figsize=(2.1 * columns, 1.6 * rows + 0.4), squeeze=False
    )
    for ax in axes.flat[len(ms) :]:
        ax.axis("off")
    for ax, mode, label in zip(axes.flat, ms, labels, strict=False):
        plot_mode(scene, mode, ax, label=label)
    kind = "frictional modes (s/f/r/l)" if friction else "cs modes (0 kept, - separating; state)"
    fig.suptitle(f"{scene.title}: {len(ms)} {kind}", fontsize=11)
    fig.tight_layout()
    return fig, ms


def write_mode_figures(out: Path | str) -> list[Path]:
    """Write the cs and frictional mode figures of :data:`MODE_SCENES` into *out*.

    Each as PNG and SVG, renamed into place together once all are complete.
    """
    out = Path(out)  # made by the group, and removed with it if the group fails
    written: list[Path] = []
    with matplotlib.rc_context(RC_DETERMINISTIC), AtomicOutputs() as outputs:
        for scene in MODE_SCENES:
            for friction in (False, True):
                fig, _ = mode_figure(scene, friction=friction)
                stem = out / f"{scene.name}_{'friction' if friction else 'cs'}"
                written += save_figure(fig, stem, outputs=outputs)
                plt.close(fig)
    return written
