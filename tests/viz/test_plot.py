"""plot: what each drawing function puts on the axes, in which colour, and its errors."""

import matplotlib
import matplotlib.pyplot as plt
import networkx as nx
import pytest
from matplotlib.colors import to_rgba
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.patches import Wedge
from shapely.geometry import box

from apo_sym import InvalidInputError, freedom_of
from apo_sym.viz.plot import (
    CCW_COLOUR,
    CW_COLOUR,
    R_EDGE_COLOUR,
    T_EDGE_COLOUR,
    plot_centre_region,
    plot_contacts,
    plot_freedom,
    plot_graph,
    plot_polygon,
    plot_translation_fan,
    sense_colour,
)

from ..support.cases import WITNESSES

matplotlib.use("Agg")


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def same_colour(a, b):
    return to_rgba(a)[:3] == to_rgba(b)[:3]


def region_patches(ax):
    return [p for p in ax.patches if isinstance(p, PolygonPatch) and p.get_zorder() == 1]


def test_area_regions_are_filled_in_their_sense_colour():
    f = freedom_of(WITNESSES["B"])
    for region, colour in ((f.ccw, CCW_COLOUR), (f.cw, CW_COLOUR)):
        ax = plot_centre_region(region)
        (patch,) = region_patches(ax)
        assert same_colour(patch.get_facecolor(), colour)
        centre = [ln for ln in ax.lines if ln.get_marker() == "+"]
        assert len(centre) == 1 and (centre[0].get_xdata()[0], centre[0].get_ydata()[0]) == tuple(
            float(v) for v in region.centre()
        )


def test_line_point_and_empty_regions():
    ax = plot_centre_region(freedom_of(WITNESSES["C"]).ccw, mark_centre=False)
    (line,) = ax.lines
    assert line.get_linewidth() > 2 and same_colour(line.get_color(), CCW_COLOUR)
    assert not region_patches(ax)
    ax = plot_centre_region(freedom_of(WITNESSES["E"]).cw, mark_centre=False)
    (ring,) = ax.lines
    assert ring.get_marker() == "o" and same_colour(ring.get_markeredgecolor(), CW_COLOUR)
    ax = plot_centre_region(freedom_of(WITNESSES["F"]).ccw)
    assert not ax.lines and not ax.patches


def test_hatched_regions_have_no_fill():
    ax = plot_centre_region(freedom_of(WITNESSES["A"]).ccw, hatch="//")
    (patch,) = region_patches(ax)
    assert patch.get_hatch() == "//" and patch.get_facecolor()[3] == 0


@pytest.mark.parametrize("name", ["S", "A", "B", "C", "D", "E"])
def test_translation_fan_has_one_sector_per_arc_and_one_arrow_per_spoke(name):
    t = freedom_of(WITNESSES[name]).translations
    ax = plot_translation_fan(t)
    wedges = [p for p in ax.patches if isinstance(p, Wedge)]
    assert len(wedges) == 2 * len(t.arcs())
    for w, (a, b) in zip(wedges[::2], t.arcs(), strict=True):
        assert w.theta1 == pytest.approx(a * 180 / 3.141592653589793)
        assert w.theta2 == pytest.approx(b * 180 / 3.141592653589793)
    assert len(ax.texts) == len(t.spokes())  # annotations are the spoke arrows


def test_contacts_one_dot_and_arrow_each_and_polygons_underneath():
    contacts = WITNESSES["A1"]
    ax = plot_contacts(contacts, objects=[box(0, 0, 1, 1)], environment=[box(-2, -1, 3, 0)])
    dots = [ln for ln in ax.lines if ln.get_marker() == "o"]
    assert [(d.get_xdata()[0], d.get_ydata()[0]) for d in dots] == [(0.0, 0.0), (1.0, 0.0)]
    assert len(ax.texts) == len(contacts)
    assert ax.get_xlim() == (-1.0, 2.0)


def test_given_axes_are_used_and_returned():
    _fig, ax = plt.subplots()
    assert plot_contacts(WITNESSES["A"], ax) is ax
    assert plot_polygon([(0, 0), (1, 0), (0, 1)], ax) is ax
    assert plot_translation_fan(freedom_of([]).translations, ax) is ax
    axes = plt.subplots(1, 3)[1]
    assert list(plot_freedom(WITNESSES["A"], axes)) == list(axes)
    assert axes[0].get_title() == "CCW centres" and axes[1].get_title() == "CW centres"


def test_sense_colours():
    assert sense_colour("CCW") == CCW_COLOUR and sense_colour("cw") == CW_COLOUR
    with pytest.raises(InvalidInputError, match="sense must be 'ccw' or 'cw'"):
        sense_colour("up")


def test_a_region_outside_the_window_draws_nothing():
    region = freedom_of(WITNESSES["A"]).ccw  # x <= 0
    ax = plot_centre_region(region, window=(1, 0, 2, 1))
    assert not ax.patches and not ax.lines and ax.get_xlim() == (1.0, 2.0)


def test_graph_is_levelled_and_edges_styled_by_motion():
    g = nx.DiGraph()
    g.add_edge("S", "A", motion="T", macro="T1")
    g.add_edge("S", "A1", motion="R", macro="R1")
    ax = plot_graph(g, {"S": 0, "A": 1, "A1": 1}, edge_label="macro")
    nodes = {t.get_text(): t.get_position() for t in ax.texts if t.get_text() in g}
    assert nodes["A"][1] == nodes["A1"][1] < nodes["S"][1] == 0
    arrows = {t.get_text(): t for t in ax.texts if t.get_text() in ("T1", "R1")}
    assert same_colour(arrows["T1"].get_color(), T_EDGE_COLOUR)
    assert same_colour(arrows["R1"].get_color(), R_EDGE_COLOUR)


def test_errors():
    with pytest.raises(InvalidInputError, match="3 axes"):
        plot_freedom(WITNESSES["A"], plt.subplots(1, 2)[1])
    with pytest.raises(InvalidInputError, match="non-empty polygon"):
        plot_polygon(box(0, 0, 1, 1).boundary)
    g = nx.DiGraph([("S", "A")])
    with pytest.raises(InvalidInputError, match="nodes without a level"):
        plot_graph(g, {"S": 0})
    with pytest.raises(InvalidInputError, match="motion 'T' or 'R'"):
        plot_graph(g, {"S": 0, "A": 1})


def test_an_edge_is_bent_around_a_node_it_would_cross():
    from apo_sym.viz import plot

    # a, m, z stacked in one column: the straight a -> z edge would run through m.
    g = nx.MultiDiGraph()
    for u, v in [("a", "m"), ("m", "z"), ("a", "z")]:
        g.add_edge(u, v, motion="T")
    levels = {"a": 0, "m": 1, "z": 2}
    pos = plot._levelled_positions(g, list(levels), levels)
    boxes = {n: (p, plot.NODE_CHAR / 2 + 0.2, 0.22) for n, p in pos.items()}
    edges = [(u, v, "T", "T") for u, v in g.edges()]
    rads = plot._edge_bends(edges, boxes)
    straight = dict(zip([e[:2] for e in edges], rads, strict=True))
    assert straight[("a", "m")] == 0.0 and straight[("m", "z")] == 0.0
    assert plot._arc_clearance(pos["a"], pos["z"], 0.0, [boxes["m"]]) < 0  # would cross m
    bent = straight[("a", "z")]
    assert bent != 0.0
    assert plot._arc_clearance(pos["a"], pos["z"], bent, [boxes["m"]]) >= plot.NODE_CLEARANCE
