"""Drawings of contact configurations and their freedom (matplotlib).

Every function takes an optional ``ax`` (a new figure is made when it is
``None``) and returns the axes it drew on.  Colours are module constants and are
the same in every figure: :data:`CCW_COLOUR` for counter-clockwise rotation
centres, :data:`CW_COLOUR` for clockwise ones, :data:`TRANSLATION_COLOUR` for
the feasible translations on the Gaussian circle, and :data:`T_EDGE_COLOUR` /
:data:`R_EDGE_COLOUR` for translation and rotation edges of the graphs.

The rotation-centre panels follow the paper's Figure 9(c): one rectangle (the
window) per rotation sense, the feasible centres shaded.  A line of centres (the
contacts are kept, the object slides) is drawn as a thick line, a single centre
as a dot; the region's centre, the default rotation centre, is marked ``+``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import matplotlib.pyplot as plt
import networkx as nx
from matplotlib.axes import Axes
from matplotlib.patches import Circle, Wedge
from matplotlib.patches import Polygon as PolygonPatch
from shapely.geometry import LineString, Polygon
from shapely.geometry import Point as ShapelyPoint
from shapely.geometry.base import BaseGeometry

from apo_sym.core.contact import Contact, ContactLike, as_contacts
from apo_sym.core.freedom import (
    CentreRegion,
    Freedom,
    Sense,
    TranslationFreedom,
    as_sense,
    freedom_of,
)
from apo_sym.errors import InvalidInputError
from apo_sym.viz.regions import region_geometry

__all__ = [
    "CCW_COLOUR",
    "CONTACT_COLOUR",
    "CW_COLOUR",
    "ENVIRONMENT_COLOUR",
    "OBJECT_COLOUR",
    "R_EDGE_COLOUR",
    "TRANSLATION_COLOUR",
    "T_EDGE_COLOUR",
    "plot_centre_region",
    "plot_contacts",
    "plot_freedom",
    "plot_graph",
    "plot_polygon",
    "plot_translation_fan",
    "sense_colour",
]

#: Okabe–Ito colours (distinguishable with colour-vision deficiencies).
CCW_COLOUR = "#0072B2"
CW_COLOUR = "#D55E00"
TRANSLATION_COLOUR = "#009E73"
CONTACT_COLOUR = "#000000"
OBJECT_COLOUR = "#E8E8E8"
ENVIRONMENT_COLOUR = "#9A9A9A"
T_EDGE_COLOUR = "#0072B2"
R_EDGE_COLOUR = "#D55E00"

#: Opacity of shaded regions and sectors.
REGION_ALPHA = 0.45
#: Marker size of a single rotation centre (a ring), and three times the width of a
#: line of centres: CCW larger than CW, so both show when drawn over each other.
MARK_SIZE = {Sense.CCW: 13.0, Sense.CW: 7.5}
#: Length of a drawn normal arrow and half-width of the environment edge, as a
#: fraction of the window's size.
NORMAL_FRACTION = 0.16
EDGE_FRACTION = 0.09


def sense_colour(sense: Sense | str) -> str:
    """The colour of *sense*'s rotation centres everywhere in the toolkit.

    >>> sense_colour("ccw") == CCW_COLOUR, sense_colour(Sense.CW) == CW_COLOUR
    (True, True)
    """
    return CCW_COLOUR if as_sense(sense) is Sense.CCW else CW_COLOUR


def _axes(ax: Axes | None) -> Axes:
    if ax is None:
        _, ax = plt.subplots()
    return ax


def _float_window(window: Sequence[Any]) -> tuple[float, float, float, float]:
    xmin, ymin, xmax, ymax = (float(v) for v in window)
    return xmin, ymin, xmax, ymax


def _frame(ax: Axes, window: Sequence[Any]) -> None:
    xmin, ymin, xmax, ymax = _float_window(window)
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def plot_polygon(
    polygon: BaseGeometry | Sequence[Sequence[float]],
    ax: Axes | None = None,
    *,
    colour: str = OBJECT_COLOUR,
    edge: str = "#444444",
    alpha: float = 1.0,
    **kwargs: Any,
) -> Axes:
    """Draw a polygon (shapely ``Polygon`` or vertex list), e.g. an object or obstacle."""
    ax = _axes(ax)
    geom = polygon if isinstance(polygon, BaseGeometry) else Polygon(polygon)
    if not isinstance(geom, Polygon) or geom.is_empty:
        raise InvalidInputError(f"plot_polygon needs a non-empty polygon, got {geom.geom_type}")
    ax.add_patch(
        PolygonPatch(
            list(geom.exterior.coords),
            closed=True,
            facecolor=colour,
            edgecolor=edge,
            alpha=alpha,
            **kwargs,
        )
    )
    return ax


def plot_contacts(
    contacts: Iterable[ContactLike],
    ax: Axes | None = None,
    *,
    window: Sequence[Any] | None = None,
    objects: Sequence[BaseGeometry | Sequence[Sequence[float]]] = (),
    environment: Sequence[BaseGeometry | Sequence[Sequence[float]]] = (),
) -> Axes:
    """Draw contact points with their normal arrows and the environment edges they touch.

    Each contact is a dot at its point, an arrow along its normal (pointing into the
    object), and a short hatched segment of the environment edge perpendicular to the
    normal.  Object and environment polygons are drawn underneath when given.

    Parameters
    ----------
    contacts
        Exact or float contacts.
    window
        ``(xmin, ymin, xmax, ymax)``; sets the limits and the arrow length.  Default:
        the contacts' bounding box padded by one unit.
    objects, environment
        Polygons of the manipulated object(s) and the environment.
    """
    ax = _axes(ax)
    validated = as_contacts(contacts)
    if window is None:
        xs = [float(c.point[0]) for c in validated] or [0.0]
        ys = [float(c.point[1]) for c in validated] or [0.0]
        window = (min(xs) - 1, min(ys) - 1, max(xs) + 1, max(ys) + 1)
    xmin, ymin, xmax, ymax = _float_window(window)
    size = max(xmax - xmin, ymax - ymin)
    for poly in environment:
        plot_polygon(poly, ax, colour=ENVIRONMENT_COLOUR, alpha=0.6)
    for poly in objects:
        plot_polygon(poly, ax, colour=OBJECT_COLOUR)
    for contact in validated:
        _draw_contact(ax, contact, size)
    _frame(ax, (xmin, ymin, xmax, ymax))
    return ax


def _draw_contact(ax: Axes, contact: Contact, size: float) -> None:
    px, py = (float(v) for v in contact.point)
    nx_, ny_ = (float(v) for v in contact.normal)
    norm = math.hypot(nx_, ny_)
    ux, uy = nx_ / norm, ny_ / norm
    arrow = NORMAL_FRACTION * size
    half = EDGE_FRACTION * size
    tx, ty = -uy * half, ux * half
    depth = 0.4 * half  # a strip of the environment below the touched edge
    ax.add_patch(
        PolygonPatch(
            [
                (px - tx, py - ty),
                (px + tx, py + ty),
                (px + tx - ux * depth, py + ty - uy * depth),
                (px - tx - ux * depth, py - ty - uy * depth),
            ],
            closed=True,
            facecolor=ENVIRONMENT_COLOUR,
            edgecolor="none",
            alpha=0.8,
            zorder=4,
        )
    )
    ax.plot([px - tx, px + tx], [py - ty, py + ty], color=CONTACT_COLOUR, lw=1.0, zorder=4)
    ax.annotate(
        "",
        xy=(px + ux * arrow, py + uy * arrow),
        xytext=(px, py),
        arrowprops={
            "arrowstyle": "-|>",
            "color": CONTACT_COLOUR,
            "lw": 1.0,
            "shrinkA": 0,
            "shrinkB": 0,
            "mutation_scale": 8,
        },
        zorder=5,
    )
    ax.plot([px], [py], "o", color=CONTACT_COLOUR, ms=3, zorder=6)


def plot_centre_region(
    region: CentreRegion,
    ax: Axes | None = None,
    *,
    window: Sequence[Any] | None = None,
    colour: str | None = None,
    hatch: str | None = None,
    mark_centre: bool = True,
) -> Axes:
    """Shade a rotation-centre region (in its sense's colour) inside *window*.

    An area is filled (or hatched with the matplotlib *hatch* pattern, for overlaying
    both senses), a line or segment of centres is drawn thick, a single centre as a
    ring; an empty region draws nothing.  The region's centre (the default rotation
    centre) is marked ``+``.
    """
    ax = _axes(ax)
    win = region.window if window is None else window
    colour = colour or sense_colour(region.sense)
    geom = region_geometry(region, win)
    _draw_geometry(ax, geom, colour, hatch, MARK_SIZE[region.sense])
    if mark_centre and not geom.is_empty:  # (an unbounded region may miss the window)
        cx, cy = region.centre(win)
        ax.plot([float(cx)], [float(cy)], "+", color="black", ms=7, mew=1.2, zorder=7)
    _frame(ax, win)
    return ax


def _draw_geometry(
    ax: Axes, geom: BaseGeometry, colour: str, hatch: str | None, size: float
) -> None:
    if geom.is_empty:
        return
    if isinstance(geom, Polygon):
        fill = (
            {"facecolor": "none", "hatch": hatch, "lw": 0.0}
            if hatch
            else {"facecolor": colour, "alpha": REGION_ALPHA, "lw": 1.0}
        )
        ax.add_patch(
            PolygonPatch(
                list(geom.exterior.coords), closed=True, edgecolor=colour, zorder=1, **fill
            )
        )
    elif isinstance(geom, LineString):
        xs, ys = geom.xy
        ax.plot(list(xs), list(ys), color=colour, lw=size / 3, solid_capstyle="butt", zorder=2)
    elif isinstance(geom, ShapelyPoint):
        # a ring, drawn over the contacts that usually sit at the single centre
        ax.plot([geom.x], [geom.y], "o", mfc="none", mec=colour, ms=size, mew=2.2, zorder=8)
    else:  # pragma: no cover - convex hulls are polygons, segments or points
        raise InvalidInputError(f"cannot draw a {geom.geom_type}")


def plot_translation_fan(
    translations: TranslationFreedom,
    ax: Axes | None = None,
    *,
    centre: tuple[float, float] = (0.0, 0.0),
    radius: float = 1.0,
    frame: bool = True,
) -> Axes:
    """Draw the feasible translation directions as a fan on a Gaussian circle.

    A 2-D set of directions (plane, half-plane, wedge) is a shaded sector with a
    thick arc; isolated directions (a line or half-line of translations) are arrows.
    With no feasible translation only the empty circle is drawn.
    """
    ax = _axes(ax)
    cx, cy = centre
    ax.add_patch(Circle(centre, radius, fill=False, edgecolor="#555555", lw=0.8, zorder=1))
    for start, end in translations.arcs():
        a, b = math.degrees(start), math.degrees(end)
        ax.add_patch(
            Wedge(
                centre,
                radius,
                a,
                b,
                facecolor=TRANSLATION_COLOUR,
                alpha=REGION_ALPHA,
                edgecolor="none",
                zorder=2,
            )
        )
        ax.add_patch(
            Wedge(
                centre,
                radius,
                a,
                b,
                width=0.08 * radius,
                facecolor=TRANSLATION_COLOUR,
                edgecolor="none",
                zorder=3,
            )
        )
    for angle in translations.spokes():
        ax.annotate(
            "",
            xy=(cx + radius * math.cos(angle), cy + radius * math.sin(angle)),
            xytext=centre,
            arrowprops={
                "arrowstyle": "-|>",
                "color": TRANSLATION_COLOUR,
                "lw": 2.0,
                "shrinkA": 0,
                "shrinkB": 0,
                "mutation_scale": 10,
            },
            zorder=4,
        )
    ax.plot([cx], [cy], "o", color="#555555", ms=2, zorder=5)
    if frame:
        pad = 1.25 * radius
        _frame(ax, (cx - pad, cy - pad, cx + pad, cy + pad))
    return ax


def plot_freedom(
    configuration: Freedom | Iterable[ContactLike],
    axes: Sequence[Axes] | None = None,
    *,
    window: Sequence[Any] | None = None,
    objects: Sequence[BaseGeometry | Sequence[Sequence[float]]] = (),
    environment: Sequence[BaseGeometry | Sequence[Sequence[float]]] = (),
    titles: bool = True,
) -> Sequence[Axes]:
    """The paper's Figure 9(c) picture: CCW centres, CW centres, translation fan.

    Parameters
    ----------
    configuration
        A :class:`~apo_sym.Freedom` or exact contacts.
    axes
        Three axes (CCW panel, CW panel, Gaussian circle); new ones when ``None``.
    window
        Window of the two centre panels (default: the freedom's window).

    Returns
    -------
    The three axes.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> axes = plot_freedom([((0, 0), (0, 1)), ((1, 0), (0, 1))])
    >>> [a.get_title() for a in axes]
    ['CCW centres', 'CW centres', 'translations']
    """
    f = configuration if isinstance(configuration, Freedom) else freedom_of(configuration)
    if axes is None:
        _, axes = plt.subplots(1, 3, figsize=(7.0, 2.4))
    if len(axes) != 3:
        raise InvalidInputError(f"plot_freedom needs 3 axes, got {len(axes)}")
    win = f.window if window is None else window
    for ax, sense in zip(axes[:2], Sense, strict=True):
        plot_centre_region(f.region(sense), ax, window=win)
        plot_contacts(f.contacts, ax, window=win, objects=objects, environment=environment)
        if titles:
            ax.set_title(f"{sense.value.upper()} centres", fontsize=9, color=sense_colour(sense))
    plot_translation_fan(f.translations, axes[2])
    if titles:
        axes[2].set_title("translations", fontsize=9, color=TRANSLATION_COLOUR)
    return axes


def plot_graph(
    graph: nx.DiGraph | nx.MultiDiGraph,
    levels: Mapping[Any, int],
    ax: Axes | None = None,
    *,
    edge_label: str | None = None,
    node_labels: Mapping[Any, str] | None = None,
    level_names: Mapping[int, str] | None = None,
) -> Axes:
    """Draw a state graph levelled by number of contacts (level 0 at the top).

    Nodes of one level sit on one row.  The first row keeps the order of ``levels``;
    each later row is ordered by the mean position of its neighbours in the rows above
    (ties in ``levels`` order), which keeps edges short and crossings few.  Edges are
    coloured and styled by their ``motion`` attribute (``"T"`` solid in
    :data:`T_EDGE_COLOUR`, ``"R"`` dashed in :data:`R_EDGE_COLOUR`); parallel and
    opposite edges, edges within a row and edges that would pass through a node are
    drawn as arcs.  With *edge_label* each edge is labelled with that attribute (e.g.
    ``"macro"``), otherwise with its motion letter.

    Raises
    ------
    InvalidInputError
        If a node has no level or an edge has no ``motion`` ``"T"``/``"R"``.
    """
    ax = _axes(ax)
    missing = [n for n in graph.nodes if n not in levels]
    if missing:
        raise InvalidInputError(f"nodes without a level: {missing!r}")
    edges = []
    for u, v, data in graph.edges(data=True):
        motion = data.get("motion")
        if motion not in ("T", "R"):
            raise InvalidInputError(f"edge {u!r} -> {v!r} needs motion 'T' or 'R', got {motion!r}")
        edges.append((u, v, motion, str(data.get(edge_label, motion)) if edge_label else motion))
    pos = _levelled_positions(graph, [n for n in levels if n in graph.nodes], levels)
    labels = node_labels or {n: str(n) for n in graph.nodes}
    # boxes already taken (centre, half-width, half-height), nodes first
    boxes = {n: (p, NODE_CHAR * len(labels[n]) / 2 + 0.2, 0.22) for n, p in pos.items()}
    taken = list(boxes.values())
    for (u, v, motion, label), rad in zip(edges, _edge_bends(edges, boxes), strict=True):
        _draw_edge(ax, pos[u], pos[v], rad, motion, label, taken)
    for node, (x, y) in pos.items():
        ax.text(
            x,
            y,
            labels[node],
            ha="center",
            va="center",
            fontsize=10,
            zorder=6,
            bbox={
                "boxstyle": "round,pad=0.3",
                "facecolor": "white",
                "edgecolor": "#333333",
                "lw": 1.0,
            },
        )
    xs = [p[0] for p in pos.values()] or [0.0]
    ys = [p[1] for p in pos.values()] or [0.0]
    if level_names:
        for level, name in level_names.items():
            ax.text(
                min(xs) - 1.0,
                -LEVEL_SPACING * level,
                name,
                ha="right",
                va="center",
                fontsize=8,
                color="#555555",
            )
    ax.set_xlim(min(xs) - (2.6 if level_names else 0.8), max(xs) + 0.8)
    ax.set_ylim(min(ys) - 0.6, max(ys) + 0.6)
    ax.set_aspect("equal")  # arcs and their label positions bend in data units
    ax.set_axis_off()
    return ax


#: Horizontal distance between nodes of one row, and vertical distance between rows.
NODE_SPACING = 2.0
LEVEL_SPACING = 1.6
#: Where along an edge (0 = source, 1 = target) its label may sit, in order of
#: preference (past the middle first, so the labels of a node's many outgoing edges do
#: not pile up next to it); the first that overlaps no node or earlier label is used.
LABEL_CANDIDATES = (0.6, 0.45, 0.7, 0.38, 0.52, 0.65, 0.42)
#: Approximate width of one character of an edge label / node name, in data units.
LABEL_CHAR, NODE_CHAR = 0.12, 0.17
#: arc3 ``rad`` between neighbouring parallel edges.
PARALLEL_SPREAD = 0.3
#: How far (data units) an edge must keep off the label box of a node it does not join.
NODE_CLEARANCE = 0.2
#: Bends tried in turn for the edges between two nodes (straight first, then arcs
#: either way, growing); the first whose arcs keep clear of every other node is used.
BEND_CANDIDATES = (0.0, 0.2, -0.2, 0.35, -0.35, 0.5, -0.5, 0.7, -0.7)
#: Points sampled along an arc for the clearance test.
ARC_SAMPLES = 40


def _levelled_positions(
    graph: nx.DiGraph, nodes: Sequence[Any], levels: Mapping[Any, int]
) -> dict[Any, tuple[float, float]]:
    rows: dict[int, list[Any]] = {}
    for n in nodes:
        rows.setdefault(levels[n], []).append(n)
    width = max((len(r) for r in rows.values()), default=1)
    undirected = graph.to_undirected(as_view=True)
    pos: dict[Any, tuple[float, float]] = {}
    for level in sorted(rows):
        row = rows[level]
        placed = [n for n in row if any(m in pos for m in undirected[n])]
        if placed:

            def barycentre(n: Any, row: list[Any] = row) -> tuple[float, int]:
                xs = [pos[m][0] for m in undirected[n] if m in pos]
                return (sum(xs) / len(xs) if xs else math.inf, row.index(n))

            row = sorted(row, key=barycentre)
        offset = (width - len(row)) / 2
        for i, n in enumerate(row):
            pos[n] = (NODE_SPACING * (offset + i), -LEVEL_SPACING * level)
    return pos


def _edge_bends(edges: Sequence[tuple], boxes: Mapping[Any, tuple]) -> list[float]:
    """arc3 ``rad`` per edge: fan out edges between one pair and keep clear of nodes.

    *boxes* maps each node to ``(centre, half_width, half_height)`` of its label.  Each
    pair of nodes takes the first bend of :data:`BEND_CANDIDATES` whose arcs (the
    pair's parallel edges fanned out around it) keep :data:`NODE_CLEARANCE` off every
    other node's box, or failing that the bend that keeps furthest off.
    """
    groups: dict[frozenset, list[int]] = {}
    for i, (u, v, *_rest) in enumerate(edges):
        groups.setdefault(frozenset((u, v)), []).append(i)
    rads = [0.0] * len(edges)
    for members in groups.values():
        u0, v0 = sorted(edges[members[0]][:2], key=str)
        n = len(members)
        spread = [PARALLEL_SPREAD * (k - (n - 1) / 2) for k in range(n)]
        others = [b for node, b in boxes.items() if node not in (u0, v0)]
        a, b = boxes[u0][0], boxes[v0][0]
        clearance = {
            rad: min(_arc_clearance(a, b, rad + d, others) for d in spread)
            for rad in BEND_CANDIDATES
        }
        # the first (least bent) that is clear enough, else the clearest of all
        base = next(
            (rad for rad in BEND_CANDIDATES if clearance[rad] >= NODE_CLEARANCE),
            max(BEND_CANDIDATES, key=clearance.__getitem__),
        )
        for k, i in enumerate(members):
            u, _v = edges[i][:2]
            rad = base + spread[k]
            rads[i] = rad if u == u0 else -rad  # arc3 bends relative to the direction
    return rads


def _arc_point(a: tuple[float, float], b: tuple[float, float], rad: float, t: float):
    """Point *t* of matplotlib's arc3 curve: the quadratic Bézier through its control point."""
    (x0, y0), (x1, y1) = a, b
    cx, cy = (x0 + x1) / 2 + rad * (y1 - y0), (y0 + y1) / 2 - rad * (x1 - x0)
    s = 1 - t
    return (s * s * x0 + 2 * s * t * cx + t * t * x1, s * s * y0 + 2 * s * t * cy + t * t * y1)


def _arc_clearance(a, b, rad: float, boxes: Sequence[tuple]) -> float:
    """Smallest gap (data units, negative inside) between the arc from *a* to *b* and a box."""
    gap = math.inf
    for step in range(1, ARC_SAMPLES):
        x, y = _arc_point(a, b, rad, step / ARC_SAMPLES)
        for (bx, by), hw, hh in boxes:
            gap = min(gap, max(abs(x - bx) - hw, abs(y - by) - hh))
    return gap


def _draw_edge(
    ax: Axes,
    start: tuple[float, float],
    end: tuple[float, float],
    rad: float,
    motion: str,
    label: str,
    taken: list[tuple[tuple[float, float], float, float]],
) -> None:
    (x0, y0), (x1, y1) = start, end
    colour = T_EDGE_COLOUR if motion == "T" else R_EDGE_COLOUR
    ax.annotate(
        "",
        xy=(x1, y1),
        xytext=(x0, y0),
        arrowprops={
            "arrowstyle": "-|>",
            "color": colour,
            "lw": 1.1,
            "linestyle": "-" if motion == "T" else (0, (4, 2)),
            "shrinkA": 12,
            "shrinkB": 12,
            "mutation_scale": 10,
            "connectionstyle": f"arc3,rad={rad}",
        },
        zorder=3,
    )
    # the label sits on the arc, at the first candidate position that overlaps the
    # fewest boxes already taken
    half_w, half_h = LABEL_CHAR * len(label) / 2 + 0.05, 0.13

    def at(t: float) -> tuple[float, float]:
        return _arc_point(start, end, rad, t)

    def overlaps(p: tuple[float, float]) -> int:
        return sum(
            abs(p[0] - q[0]) < half_w + w and abs(p[1] - q[1]) < half_h + h for q, w, h in taken
        )

    lx, ly = min((at(t) for t in LABEL_CANDIDATES), key=overlaps)  # min keeps the first
    taken.append(((lx, ly), half_w, half_h))
    ax.text(
        lx,
        ly,
        label,
        ha="center",
        va="center",
        fontsize=7,
        color=colour,
        zorder=5,
        bbox={
            "boxstyle": "round,pad=0.1",
            "facecolor": "white",
            "edgecolor": "none",
            "alpha": 0.85,
        },
    )
