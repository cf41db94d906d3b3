"""Storyboards of a spatial scene: each part's key frames drawn in 3-D (mplot3d).

One storyboard per part (:func:`plot_spatial_storyboard`): a panel for its storage pose
on the parts table, then one per observed key frame at the work table, each drawn in
that table's own frame.  The part is highlighted at its recognised exact pose, the
fixtures and the parts placed before it are shaded, the table's top is light.  The
contact points are marked, a colour per body touched, and the bodies are listed with
their numbers of contacts in the panel's corner; the title gives the spatial state and
the number of contacts.  Every panel of a storyboard has the same view and the same
axis limits (a box around the part's poses and the bodies it touches, one scale on
every axis, ticks in the scene's length unit), so that a motion reads from panel to
panel.  Faces are clipped to that box, so a long table or fence does not crowd the
picture.

Examples
--------
>>> import tempfile
>>> from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE, recognise_spatial, spatial_scene_from_data
>>> spec = spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE)
>>> paths = plot_spatial_storyboard(spec, recognise_spatial(spec), tempfile.mkdtemp())
>>> [p.name for p in paths]
['block-storyboard.png']
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib
import matplotlib.colors
import matplotlib.ticker
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from apo_sym._io import AtomicOutputs
from apo_sym.apo.scene_schema import LENGTH_UNITS
from apo_sym.apo3d.spatial_recognition import SpatialKeyFrame
from apo_sym.apo3d.spatial_spec import SpatialSceneSpec
from apo_sym.errors import InvalidInputError
from apo_sym.solids import Solid
from apo_sym.viz.output import RC_DETERMINISTIC, save_figure

__all__ = [
    "SPATIAL_CONTACT_COLOURS",
    "SPATIAL_FIXTURE_COLOUR",
    "SPATIAL_PART_COLOUR",
    "SPATIAL_PATH_COLOUR",
    "SPATIAL_PLACED_COLOUR",
    "SPATIAL_TABLE_COLOUR",
    "SPATIAL_VIEW",
    "clipped_polyline",
    "plot_spatial_storyboard",
    "spatial_storyboard_figure",
]

#: Fill of the moving part at its recognised pose.
SPATIAL_PART_COLOUR = "#56B4E9"
#: Fill of the fixtures.
SPATIAL_FIXTURE_COLOUR = "#B0B0B0"
#: Fill of the parts placed (stored or assembled) before this one.
SPATIAL_PLACED_COLOUR = "#F0E442"
#: Fill of the table's top.
SPATIAL_TABLE_COLOUR = "#EDEDED"
#: Contact points and their labels: a colour per body touched in a storyboard, the
#: bodies in name order.
SPATIAL_CONTACT_COLOURS = ("#C0392B", "#7D3C98", "#D68910", "#117A65", "#1F618D")
#: A planned motion's polyline.
SPATIAL_PATH_COLOUR = "#009E73"
#: The view of every panel: elevation and azimuth (degrees), as mplot3d takes them.
SPATIAL_VIEW = (24.0, -60.0)
#: Margin around the drawn poses, as a share of their largest extent.
_PAD = 0.18
_CREATOR = "apo-sym validate"


# --- geometry to drawable polygons ---------------------------------------------------------


def _faces(solid: Solid, scale: float) -> list[np.ndarray]:
    """Every face of every piece as an ordered polygon (scene units)."""
    out = []
    for piece in solid.pieces:
        verts = np.array([[float(c) for c in v] for v in piece.vertices]) * scale
        out += [verts[list(f.vertices)] for f in piece.faces]
    return out


def _clip(poly: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """A convex polygon clipped to the box ``lo ≤ x ≤ hi`` (Sutherland–Hodgman)."""
    for axis in range(3):
        for bound, sign in ((lo[axis], 1.0), (hi[axis], -1.0)):
            if len(poly) == 0:
                return poly
            inside = sign * (poly[:, axis] - bound) >= 0
            kept = []
            for i in range(len(poly)):
                a, b = poly[i - 1], poly[i]
                ina, inb = inside[i - 1], inside[i]
                if ina != inb:
                    t = (bound - a[axis]) / (b[axis] - a[axis])
                    kept.append(a + t * (b - a))
                if inb:
                    kept.append(b)
            poly = np.array(kept).reshape(-1, 3)
    return poly


def _clip_segment(a: np.ndarray, b: np.ndarray, lo, hi) -> np.ndarray | None:
    """The part of the segment ``a b`` inside the box ``lo ≤ x ≤ hi`` (Liang–Barsky),
    or None."""
    d = b - a
    t0, t1 = 0.0, 1.0
    for k in range(3):
        if d[k] == 0:
            if not lo[k] <= a[k] <= hi[k]:
                return None
            continue
        u, v = sorted(((lo[k] - a[k]) / d[k], (hi[k] - a[k]) / d[k]))
        t0, t1 = max(t0, u), min(t1, v)
    return None if t0 > t1 else np.array([a + t0 * d, a + t1 * d])


def clipped_polyline(points: np.ndarray, lo, hi) -> np.ndarray:
    """A polyline clipped to the box, its pieces separated by NaN rows (mplot3d's own
    clipping hides every segment with an end outside, so a path that leaves the panel
    would vanish)."""
    rows: list[np.ndarray] = []
    for a, b in itertools.pairwise(points):
        seg = _clip_segment(a, b, lo, hi)
        if seg is None:
            continue
        if rows and np.allclose(rows[-1], seg[0]):
            rows.append(seg[1])
        else:
            rows += [np.full(3, np.nan)] * bool(rows) + [seg[0], seg[1]]
    return np.array(rows).reshape(-1, 3)


def _top_faces(solid: Solid, scale: float) -> list[np.ndarray]:
    """The upward faces of a table: its top is what a panel shows of it."""
    out = []
    for piece in solid.pieces:
        verts = np.array([[float(c) for c in v] for v in piece.vertices]) * scale
        out += [verts[list(f.vertices)] for f in piece.faces if f.normal[2] > 0]
    return out


# --- what one storyboard shows -------------------------------------------------------------


class _Board:
    """The frames of one part and the bodies around each, in scene units."""

    def __init__(self, spec: SpatialSceneSpec, frames: Sequence[SpatialKeyFrame], part: str):
        self.spec, self.part = spec, part
        self.scale = float(1 / LENGTH_UNITS[spec.units[0]])  # inch -> scene unit
        self.unit = spec.units[0]
        self.frames: list[tuple[SpatialKeyFrame, dict[str, Solid], list[str]]] = []
        self._collect(frames)
        if not self.frames:
            raise InvalidInputError(f"no recognised key frame of a part {part!r} to draw")
        touched = sorted({n for f, _, _ in self.frames for n, _ in f.contacts})
        palette = SPATIAL_CONTACT_COLOURS
        self.colours = {n: palette[i % len(palette)] for i, n in enumerate(touched)}

    def _collect(self, frames: Sequence[SpatialKeyFrame]) -> None:
        """Each of the part's frames with the bodies it was recognised among: a table's
        own bodies and the parts stored (or assembled) there before, in order."""
        bodies = {
            "storage": dict(self.spec.parts_table.bodies()),
            "work": dict(self.spec.work_table.bodies()),
        }
        placed: dict[str, list[str]] = {"storage": [], "work": []}
        for f in frames:
            table = "storage" if f.label == "storage" else "work"
            if f.part == self.part:
                self.frames.append((f, dict(bodies[table]), list(placed[table])))
            if table == "storage" or self._is_final(f):
                bodies[table][f.part] = self.spec.part(f.part).solid.transformed(f.pose)
                placed[table].append(f.part)

    def _is_final(self, f: SpatialKeyFrame) -> bool:
        obs = next(o for o in self.spec.observations if o.part == f.part)
        return f.label == f"frames[{len(obs.frames) - 1}]"

    def placed(self, frame: SpatialKeyFrame) -> Solid:
        return self.spec.part(self.part).solid.transformed(frame.pose)

    def limits(self) -> tuple[np.ndarray, np.ndarray]:
        """One box for every panel: the part's poses and the bodies it touches (not the
        table), padded."""
        pts = []
        for f, bodies, _ in self.frames:
            pts += [v for face in _faces(self.placed(f), self.scale) for v in face]
            for name in {n for n, _ in f.contacts} - {"table"}:
                pts += [v for face in _faces(bodies[name], self.scale) for v in face]
        arr = np.array(pts)
        lo, hi = arr.min(axis=0), arr.max(axis=0)
        pad = _PAD * float(max(hi - lo))
        return lo - pad, hi + pad


# --- drawing -----------------------------------------------------------------------------


def _solid_collection(polys_colours, lo, hi, *, shade: bool) -> Poly3DCollection:
    """One collection for every face, so that mplot3d sorts all of them by depth."""
    polys, faces, edges = [], [], []
    for poly, face, edge in polys_colours:
        clipped = _clip(poly, lo, hi)
        if len(clipped) >= 3:
            polys.append(clipped)
            faces.append(face)
            edges.append(edge)
    return Poly3DCollection(
        polys, facecolors=faces, edgecolors=edges, linewidths=0.4, shade=shade and bool(polys)
    )


def _panel(ax: Any, board: _Board, index: int, lo, hi, paths) -> None:
    f, bodies, parts = board.frames[index]
    s = board.scale
    table: list[tuple[np.ndarray, Any, str]] = []
    shapes: list[tuple[np.ndarray, Any, str]] = []
    for name, body in bodies.items():
        if name == "table":
            table += [(p, SPATIAL_TABLE_COLOUR, "#BBBBBB") for p in _top_faces(body, s)]
            continue
        colour = SPATIAL_PLACED_COLOUR if name in parts else SPATIAL_FIXTURE_COLOUR
        rgba = (*matplotlib.colors.to_rgb(colour), 0.6)
        shapes += [(p, rgba, "#555555") for p in _faces(body, s)]
    part = (*matplotlib.colors.to_rgb(SPATIAL_PART_COLOUR), 0.9)
    shapes += [(p, part, "#1B4F72") for p in _faces(board.placed(f), s)]
    # the table's top lies under everything, so it is drawn first, never sorted in front
    for z, polys in ((0, table), (1, shapes)):
        collection = _solid_collection(polys, lo, hi, shade=z == 1)  # solids lit, not the top
        collection.set_zorder(z)
        ax.add_collection3d(collection, autolim=False)  # the limits are set
    if paths is not None and f.label != "storage":
        pts = np.array([[float(c) for c in p] for p in paths]) * s
        style = {"color": SPATIAL_PATH_COLOUR, "linewidth": 1.2, "linestyle": "--", "zorder": 4}
        ax.plot(*clipped_polyline(pts, lo, hi).T, **style)  # clipped to the panel like the faces
    _contacts(ax, f, s, board.colours)
    where = "storage, parts table" if f.label == "storage" else f"frame {f.label[7:-1]}, work table"
    n = len(f.contacts)
    ax.set_title(f"{where}\n{f.state_name} · {n} contact{'s' * (n != 1)}", fontsize=7)
    _axes(ax, board, lo, hi)


def _contacts(ax: Any, f: SpatialKeyFrame, s: float, colours: Mapping[str, str]) -> None:
    """The contact points, a colour per touched body, and a list of the bodies (with
    their numbers of contacts) in the panel's corner, where no label covers a point."""
    groups: dict[str, list] = {}
    for name, d in f.contacts:
        groups.setdefault(name, []).append(d.contact)
    for i, (name, contacts) in enumerate(sorted(groups.items())):
        colour = colours[name]
        arr = np.array([[float(c) * s for c in k.point] for k in contacts])
        ax.scatter(*arr.T, color=colour, s=7, depthshade=False, zorder=5)
        ax.text2D(
            0.02,
            0.97 - 0.065 * i,
            f"● {name} ({len(contacts)})",
            transform=ax.transAxes,
            color=colour,
            fontsize=6,
            va="top",
        )


def _axes(ax: Any, board: _Board, lo, hi) -> None:
    ax.computed_zorder = False  # contacts stay in front of the faces they lie on
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(hi - lo))  # one scale on every axis
    ax.view_init(*SPATIAL_VIEW)
    ax.tick_params(labelsize=5, pad=0)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(matplotlib.ticker.MaxNLocator(4))
        axis.label.set_size(6)
        axis.labelpad = -7
    ax.set_xlabel(f"x ({board.unit})")
    ax.set_ylabel(f"y ({board.unit})")
    # no z label: mplot3d puts it where the next panel covers it; the title says the unit


def _legend() -> list:
    return [
        Patch(facecolor=SPATIAL_PART_COLOUR, edgecolor="#1B4F72", label="part, recognised pose"),
        Patch(facecolor=SPATIAL_PLACED_COLOUR, label="parts placed before"),
        Patch(facecolor=SPATIAL_FIXTURE_COLOUR, label="fixtures"),
        Patch(facecolor=SPATIAL_TABLE_COLOUR, edgecolor="#BBBBBB", label="table top"),
        Line2D(
            [],
            [],
            marker="o",
            color=SPATIAL_CONTACT_COLOURS[0],
            linestyle="none",
            markersize=3,
            label="contact points (a colour per body touched)",
        ),
        Line2D([], [], color=SPATIAL_PATH_COLOUR, linestyle="--", label="planned motion"),
    ]


def spatial_storyboard_figure(
    spec: SpatialSceneSpec,
    frames: Sequence[SpatialKeyFrame],
    part: str,
    *,
    path: Sequence[Sequence[Any]] | None = None,
) -> Figure:
    """The storyboard of *part*: a panel per key frame (module text).

    *frames* are the scene's recognised key frames (:func:`apo_sym.apo3d.recognise_spatial`);
    *path* is a planned motion of the part, points ``(x, y, z)`` in the work table's frame
    (inch, as poses are), drawn as a polyline in every work-table panel.

    Raises
    ------
    InvalidInputError
        No frame of *part* among *frames*.
    """
    board = _Board(spec, frames, part)
    lo, hi = board.limits()
    n = len(board.frames)
    cols = n if n <= 5 else -(-n // 2)
    rows = -(-n // cols)
    fig = Figure(figsize=(2.4 * cols, 2.5 * rows + 0.7), layout="constrained")
    for i in range(n):
        ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
        _panel(ax, board, i, lo, hi, path)
    title = f"{part}: key frames of {Path(spec.source).name} (lengths in {board.unit}, z up)"
    fig.suptitle(title, fontsize=9)
    fig.legend(handles=_legend(), loc="outside lower center", ncols=3, fontsize=6)
    return fig


def plot_spatial_storyboard(
    spec: SpatialSceneSpec,
    frames: Sequence[SpatialKeyFrame],
    out_dir: str | Path,
    *,
    paths: Mapping[str, Sequence[Sequence[Any]]] | None = None,
    creator: str = _CREATOR,
) -> list[Path]:
    """Write one storyboard per part, ``<part>-storyboard.png``, into *out_dir* (created);
    returns the paths.  The files are renamed into place together once all are written.

    *paths* maps a part's name to the points of a planned motion (see
    :func:`spatial_storyboard_figure`); *creator* is the program named in the files'
    metadata.

    Raises
    ------
    InvalidInputError
        *paths* names a part the scene does not have.
    """
    paths = dict(paths or {})
    names = [p.name for p in spec.parts]
    unknown = sorted(set(paths) - set(names))
    if unknown:
        raise InvalidInputError(f"paths for unknown parts: {', '.join(unknown)}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    with matplotlib.rc_context(RC_DETERMINISTIC), AtomicOutputs() as outputs:
        for name in names:
            fig = spatial_storyboard_figure(spec, frames, name, path=paths.get(name))
            stem = out / f"{name}-storyboard"
            written += save_figure(fig, stem, ("png",), creator=creator, outputs=outputs)
    return written
