"""freedom: rotation-centre regions and translation fans, checked against finite motions."""

import math
from fractions import Fraction

import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from shapely import affinity
from shapely.geometry import box

from apo_sym import (
    Contact,
    InexactInputError,
    InvalidContactError,
    InvalidInputError,
    State,
    classify,
    freedom_of,
)
from apo_sym.core import (
    Sense,
    default_window,
    rotation_centre_halfplanes,
    rotation_centre_region,
    rotation_twist,
)
from apo_sym.viz import region_geometry, region_polygon

from ..support.cases import WITNESSES
from ..support.geometry import cross2, dot, rational_rotation
from ..support.strategies import any_configuration, nonzero2, vec2

#: Relative area by which the float (shapely) clipping may differ from the exact one.
FLOAT_AREA_TOLERANCE = 1e-9


def sample_points(window, n=7):
    """An exact n×n grid over the window, plus points just off its lines."""
    xmin, ymin, xmax, ymax = window
    return [
        (xmin + (xmax - xmin) * Fraction(i, n - 1), ymin + (ymax - ymin) * Fraction(j, n - 1))
        for i in range(n)
        for j in range(n)
    ]


def finite_rotation_penetrates(contacts, centre, sense):
    """Rotate every contact vertex about *centre* by a small exact angle of *sense*.

    The angle is chosen so that the first-order term decides the sign at every contact
    with a non-zero first-order term; returns (penetrates, detaches_all) or None if some
    contact has a zero first-order term (undecided at this order).
    """
    rx, ry = centre
    h, d = [], []
    for (px, py), n in contacts:
        lever = (Fraction(px) - rx, Fraction(py) - ry)
        h.append(cross2(n, (-lever[0], -lever[1])))  # n × (r − p): CCW first-order term
        d.append(abs(dot(n, lever)))
    if any(v == 0 for v in h):
        return None
    t = min([Fraction(1, 4)] + [abs(v) / (2 * (dv + 1)) for v, dv in zip(h, d, strict=True)])
    c, s = rational_rotation(t if sense is Sense.CCW else -t)
    moves = []
    for (px, py), n in contacts:
        x, y = Fraction(px) - rx, Fraction(py) - ry
        moved = (c * x - s * y + rx, s * x + c * y + ry)
        moves.append(dot(n, (moved[0] - Fraction(px), moved[1] - Fraction(py))))
    return any(m < 0 for m in moves)


# --- the paper's single-contact picture (Figure 9) ---------------------------------------


normals = st.composite(lambda draw: nonzero2(draw))()


@given(p=vec2, n=normals, r=vec2)
def test_single_contact_left_of_normal_is_ccw_right_is_cw(p, n, r):
    f = freedom_of([(p, n)])
    side = cross2(n, (r[0] - p[0], r[1] - p[1]))  # > 0: left of the normal line
    assert f.ccw.contains(r) is (side >= 0)
    assert f.cw.contains(r) is (side <= 0)
    assert f.ccw.dim == f.cw.dim == 2 and f.ccw.kind == "unbounded"
    if side == 0:  # on the normal line: the rotation keeps the contact (it slides)
        for sense in Sense:
            assert dot(Contact(p, n).row, rotation_twist(r, sense)) == 0


def test_single_contact_regions_are_the_two_half_planes():
    f = freedom_of([((0, 0), (0, 1))])
    assert f.ccw.contains((-5, 7)) and not f.ccw.contains((1, 0))
    assert f.cw.contains((5, -7)) and not f.cw.contains((-1, 0))
    assert region_geometry(f.ccw).bounds == (-1.0, -1.0, 0.0, 1.0)
    assert region_geometry(f.cw).bounds == (0.0, -1.0, 1.0, 1.0)


# --- agreement with the cone and with finite motions ------------------------------------


@pytest.mark.parametrize("name", list(WITNESSES))
def test_every_sampled_centre_agrees_with_the_cone(name):
    contacts = WITNESSES[name]
    f = freedom_of(contacts)
    for sense in Sense:
        region = f.region(sense)
        for r in sample_points(f.window):
            assert region.contains(r) is f.classification.astar.contains(rotation_twist(r, sense))


@given(contacts=any_configuration, data=st.data())
def test_region_membership_matches_the_cone_and_finite_rotations(contacts, data):
    f = freedom_of(contacts)
    r = data.draw(vec2)
    for sense in Sense:
        inside = f.region(sense).contains(r)
        assert inside is f.classification.astar.contains(rotation_twist(r, sense))
        penetrates = finite_rotation_penetrates(contacts, r, sense)
        if penetrates is not None:
            assert penetrates is not inside


F = Fraction
# found by hypothesis: opposite half-planes through a vertex of the clipped polygon
# (GEOS overlay returned the unclipped polygon, area 1.58, for a 1-D region)
OPPOSITE_HALFPLANES = [
    ((0, 1), (F(-3, 26), F(-5, 104))),
    ((F(12, 13), F(18, 13)), (F(5, 104), F(-3, 26))),
    ((0, 1), (F(-5, 104), F(3, 26))),
    ((0, 1), (F(3, 208), F(5, 832))),
    ((0, 1), (F(-3, 208), F(-5, 832))),
]


@given(contacts=any_configuration, angle=st.floats(0, 1))
@example(contacts=OPPOSITE_HALFPLANES, angle=0.0)
def test_region_and_fan_laws(contacts, angle):
    """One generated configuration, every law of its regions and fan (shared set-up)."""
    f = freedom_of(contacts)
    astar = f.classification.astar
    rows = [c.row for c in f.contacts]
    can_turn = {
        Sense.CCW: any(g[2] > 0 for g in astar.rays) or any(g[2] != 0 for g in astar.lines),
        Sense.CW: any(g[2] < 0 for g in astar.rays) or any(g[2] != 0 for g in astar.lines),
    }
    floats = [((float(px), float(py)), (float(nx), float(ny))) for (px, py), (nx, ny) in contacts]
    xmin, ymin, xmax, ymax = f.window
    win_area = float((xmax - xmin) * (ymax - ymin))
    for sense in Sense:
        region = f.region(sense)
        # empty exactly when A* has no twist of this sense
        assert region.is_empty is not can_turn[sense]
        # the float (shapely) clipping agrees with the exact region's area part
        approx = region_polygon(rotation_centre_halfplanes(floats, sense), f.window)
        if region.dim == 2:
            diff = region_geometry(region).symmetric_difference(approx).area
            assert diff <= FLOAT_AREA_TOLERANCE * win_area
        else:
            assert approx.area <= FLOAT_AREA_TOLERANCE * win_area
        centre = region.centre()
        if region.is_empty:
            assert centre is None and region.clipped_vertices() == ()
            continue
        # the centre is in the region, strictly inside every contact it does not keep
        assert region.contains(centre)
        for h in region.halfplanes:
            assert (h.value(centre) == 0) is (h.contact in region.maintained)
        # clipped vertices: in the region and the window; maintained contacts stay closed
        verts = region.clipped_vertices()
        assert verts and all(region.contains(v) for v in verts)
        assert all(xmin <= x <= xmax and ymin <= y <= ymax for x, y in verts)
        assert all(region.contains(p) for p in region.points)
        for v in verts:
            for i in region.maintained:
                assert dot(rows[i], rotation_twist(v, sense)) == 0
    # the translation fan: arcs and spokes are feasible directions
    t = f.translations
    for a, b in t.arcs():
        mid = a + (b - a) * angle
        if min(mid - a, b - mid) > 1e-6:  # arcs are closed: float errors only at their ends
            assert t.contains((Fraction(math.cos(mid)), Fraction(math.sin(mid))))
    generators = [*t.rays, *t.lines, *[(-x, -y) for x, y in t.lines]]
    for a in t.spokes():  # each spoke points along a feasible generator
        (g,) = [g for g in generators if abs(math.atan2(g[1], g[0]) % math.tau - a) < 1e-12]
        assert t.contains(g)
    assert len(t.arcs()) == (1 if t.dim == 2 else 0)
    assert len(t.spokes()) == {"line": 2, "half-line": 1}.get(t.kind, 0)


def test_rotating_a_square_on_a_table_agrees_with_its_regions():
    # Unit square resting on the table y <= 0 on two vertices: state A1.
    contacts = [((0, 0), (0, 1)), ((1, 0), (0, 1))]
    f = freedom_of(contacts)
    assert f.classification.name == "A1"
    square, table = box(0, 0, 1, 1), box(-10, -10, 10, 0)
    for r in [(-1, 0.5), (2, 3), (0.5, -1), (0.5, 2), (-3, -2), (4, -2)]:
        exact_r = tuple(Fraction(v) for v in r)
        for sense in Sense:
            moved = affinity.rotate(square, 2 * sense.sign, origin=r)
            penetration = moved.intersection(table).area
            assert (penetration == 0) is f.region(sense).contains(exact_r), (r, sense)


@pytest.mark.parametrize(
    ("name", "ccw", "cw"),
    [
        ("S", "unbounded", "unbounded"),
        ("A", "unbounded", "unbounded"),
        ("C", "line", "line"),
        ("C3", "empty", "unbounded"),
        ("E", "point", "point"),
        ("F", "empty", "empty"),
        ("D", "ray", "ray"),
        ("B", "unbounded", "unbounded"),
    ],
)
def test_region_kinds_of_witnesses(name, ccw, cw):
    f = freedom_of(WITNESSES[name])
    assert (f.ccw.kind, f.cw.kind) == (ccw, cw)


def test_line_of_centres_keeps_both_contacts_and_has_a_midpoint_centre():
    f = freedom_of(WITNESSES["C"])  # opposed normals at the origin: centres on the y axis
    assert f.ccw.dim == 1 and f.ccw.maintained == (0, 1)
    assert f.ccw.lines == ((0, 1),)
    assert f.ccw.centre() == (0, 0)


def test_bounded_centre_is_the_exact_area_centroid():
    # Three contacts whose normal lines bound the triangle (0,0), (4,0), (0,4) of centres.
    contacts = [((1, 0), (1, 0)), ((0, 1), (0, -1)), ((2, 2), (-1, 1))]
    f = freedom_of(contacts)
    region = f.ccw
    assert region.kind == "polygon" and f.cw.kind == "empty"
    assert set(region.points) == {(0, 0), (4, 0), (0, 4)}
    assert region.centre() == (Fraction(4, 3), Fraction(4, 3))
    assert region.centre(window=(100, 100, 101, 101)) == region.centre()  # window-free


def test_unbounded_centre_uses_the_window():
    r = rotation_centre_region([((0, 0), (0, 1))], "cw", window=(0, 0, 2, 6))
    assert r.centre() == (1, 3)
    assert r.centre(window=(-1, 0, 1, 2)) == (Fraction(1, 2), 1)
    with pytest.raises(InvalidInputError, match="does not meet the window"):
        r.centre(window=(-3, 0, -1, 2))


def test_translation_fans_follow_the_state_letter():
    kinds = {
        "S": "plane",
        "A": "half-plane",
        "B": "wedge",
        "C": "line",
        "D": "half-line",
        "E": "none",
        "F": "none",
    }
    for name, contacts in WITNESSES.items():
        t = freedom_of(contacts).translations
        assert t.kind == kinds[State(name).letter], name
        assert t.dim == classify(contacts).translations.dim


# --- float drawing path ------------------------------------------------------------------


def test_region_polygon_far_half_planes():
    far_left = rotation_centre_halfplanes([((-50, 0), (0, 1))], "cw")  # x >= -50
    assert region_polygon(far_left, (0, 0, 1, 1)).area == 1
    far_right = rotation_centre_halfplanes([((50, 0), (0, 1))], "cw")  # x >= 50
    assert region_polygon(far_right, (0, 0, 1, 1)).is_empty


# --- default window and errors -----------------------------------------------------------


def test_default_window_contains_contacts_and_region_vertices():
    contacts = WITNESSES["E3"]
    xmin, ymin, xmax, ymax = default_window(contacts)
    assert xmax - xmin == ymax - ymin
    f = freedom_of(contacts)
    for p in [c.point for c in f.contacts] + list(f.ccw.points) + list(f.cw.points):
        assert xmin < p[0] < xmax and ymin < p[1] < ymax
    assert default_window([]) == (-1, -1, 1, 1)


def test_errors():
    with pytest.raises(InexactInputError, match="contact 0 has float coordinates"):
        freedom_of([((0.5, 0), (0, 1))])
    with pytest.raises(InexactInputError, match="float"):
        rotation_centre_region([((0, 0), (0, 1))], "ccw", window=(0.5, 0, 1, 1))
    with pytest.raises(InvalidContactError, match="normal must be non-zero"):
        freedom_of([((0, 0), (0, 0))])
    with pytest.raises(InvalidInputError, match="sense must be 'ccw' or 'cw'"):
        rotation_centre_halfplanes([((0, 0), (0, 1))], "up")
    with pytest.raises(InvalidInputError, match="4 numbers"):
        freedom_of([], window=(0, 0, 1))
    with pytest.raises(InvalidInputError, match="xmin < xmax"):
        freedom_of([], window=(1, 0, 0, 1))
    with pytest.raises(InvalidInputError, match=r"window must be \(xmin"):
        freedom_of([], window="0 0 1 1")
    with pytest.raises(InvalidInputError, match="finite"):
        region_polygon((), (0, 0, float("inf"), 1))
    with pytest.raises(InvalidInputError, match="must be numbers"):
        region_polygon((), (0, 0, "a", 1))
    with pytest.raises(InvalidInputError, match="pair of numbers"):
        rotation_twist(3, "ccw")
    with pytest.raises(InvalidInputError, match="2 coordinates"):
        freedom_of([]).ccw.contains((1, 2, 3))
    with pytest.raises(InexactInputError):
        freedom_of([]).translations.contains((0.5, 1))


def test_rotation_twist_convention():
    # CCW about (1, 0) moves the origin point down: (vx, vy) = (0, -1).
    assert rotation_twist((1, 0), Sense.CCW) == (0, -1, 1)
    assert rotation_twist((1, 0), "CW") == (0, 1, -1)
