"""Contact detection between touching solids, against brute force and the witness scenes."""

from __future__ import annotations

import itertools
import json
import math
from fractions import Fraction

import cdd
import cdd.gmp
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from apo_sym.errors import InvalidInputError
from apo_sym.linalg import cross3, dot
from apo_sym.solids.contacts import detect_contacts
from apo_sym.solids.polyhedra import ConvexPolyhedron, Solid, box
from apo_sym.solids.poses import SpatialPose
from apo_sym.spatial import classify
from tests.support.paths import ROOT

from .test_polyhedra import clouds, spans_space

STATES = json.loads((ROOT / "proofs/spatial/spatial_states.json").read_text(encoding="utf-8"))
SCENES = [s for s in STATES["states"] if s["scene"]["environment"]]


def _direction(n):
    from math import gcd

    g = gcd(*(int(x) for x in n))
    return tuple(int(x) // g for x in n)


@pytest.mark.parametrize("state", SCENES, ids=[s["name"] for s in SCENES])
def test_witness_scenes_give_their_contacts(state):
    """Every witness scene's detected contacts are its recorded contacts (so the state)."""
    scene = state["scene"]
    obj = Solid("object", (ConvexPolyhedron(scene["object_vertices"]),))
    env = Solid("environment", tuple(ConvexPolyhedron(e) for e in scene["environment"]))
    found = detect_contacts(obj, env)
    got = sorted((tuple(int(x) for x in d.contact.point), _direction(d.contact.normal), d.kind,
                  d.fixed.piece) for d in found)  # fmt: skip
    want = sorted((tuple(p), _direction(n), k, i) for i, ((p, n), k) in
                  enumerate(zip(scene["contacts"], scene["kinds"], strict=True)))  # fmt: skip
    assert got == want


@pytest.mark.parametrize("state", SCENES[::8], ids=[s["name"] for s in SCENES[::8]])
def test_witness_scenes_classify_to_their_state(state):
    scene = state["scene"]
    obj = ConvexPolyhedron(scene["object_vertices"])
    env = Solid("environment", tuple(ConvexPolyhedron(e) for e in scene["environment"]))
    assert classify([d.contact for d in detect_contacts(obj, env)]).name == state["name"]


@pytest.mark.parametrize("state", SCENES[3::20], ids=[s["name"] for s in SCENES[3::20]])
def test_rounded_float_poses_keep_their_contacts_within_a_tolerance(state):
    """The object placed by a float pose (rounded at the edge) still gives its contacts,
    moved by no more than the shift, with a tolerance above it, and none without one.
    (Its exact state may change: the points move, and many witnesses are special
    positions; measured contacts are classified with the spatial tolerance.)"""
    scene = state["scene"]
    env = Solid("environment", tuple(ConvexPolyhedron(e) for e in scene["environment"]))
    # a shift no contact normal (entries -1, 0, 1) is perpendicular to: every contact
    # opens or closes by a few millionths
    pose = SpatialPose.from_float(((1, 0, 0), (0, 1, 0), (0, 0, 1)), (1e-6, 2.7e-6, 4.1e-6))
    obj = ConvexPolyhedron(scene["object_vertices"]).transformed(pose)
    assert detect_contacts(obj, env) == ()
    found = detect_contacts(obj, env, tol=Fraction(1, 10**4))
    got = sorted((_direction(d.contact.normal), [float(x) for x in d.contact.point]) for d in found)
    want = sorted((_direction(n), [float(x) for x in p]) for p, n in scene["contacts"])
    assert [g[0] for g in got] == [w[0] for w in want]
    assert all(math.dist(g[1], w[1]) < 1e-5 for g, w in zip(got, want, strict=True))


def _intersection_vertices(p, q):
    """Vertices of ``p ∩ q`` from cddlib's double description (independent of the detector)."""
    rows = [[f.offset, *(-x for x in f.normal)] for f in (*p.faces, *q.faces)]
    mat = cdd.gmp.matrix_from_array(rows, rep_type=cdd.RepType.INEQUALITY)
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    return {tuple(Fraction(x) for x in r[1:]) for r in gen.array if r[0] == 1}


def _touching_pair(moving, fixed, m):
    """*moving* translated along *m* until its support plane meets *fixed*'s."""
    lo = min(dot(m, v) for v in moving.vertices)
    hi = max(dot(m, w) for w in fixed.vertices)
    s = Fraction(hi - lo) / dot(m, m)
    return moving.transformed(SpatialPose(translation=tuple(s * x for x in m)))


@given(clouds, clouds, st.data())
def test_detection_matches_brute_force(a, b, data):
    assume(spans_space(a) and spans_space(b))
    fixed, moving = ConvexPolyhedron(b), ConvexPolyhedron(a)
    axes = [f.normal for f in fixed.faces] + [tuple(-x for x in f.normal) for f in moving.faces]
    axes += [cross3(moving.edge_vector(i), fixed.edge_vector(j))
             for i in range(len(moving.edges)) for j in range(len(fixed.edges))]  # fmt: skip
    axes = [m for m in axes if any(m)]
    m = data.draw(st.sampled_from(axes))
    moving = _touching_pair(moving, fixed, m)
    found = detect_contacts(moving, fixed)
    assert {d.contact.point for d in found} == _intersection_vertices(moving, fixed)
    for d in found:
        n = d.contact.normal
        # the normal separates the bodies and points into the moving one
        assert min(dot(n, v) for v in moving.vertices) == dot(n, d.contact.point)
        assert max(dot(n, w) for w in fixed.vertices) == dot(n, d.contact.point)
    keys = [(*d.key, d.contact.normal) for d in found]
    assert len(keys) == len(set(keys))


def _brute_force_feature_points(p, q):
    """Vertices of either piece lying in the other, and crossing points of edge pairs."""
    pts = {v for v in p.vertices if q.contains(v)} | {w for w in q.vertices if p.contains(w)}
    for i in range(len(p.edges)):
        a, e = p.vertices[p.edges[i][0]], p.edge_vector(i)
        for j in range(len(q.edges)):
            b, f = q.vertices[q.edges[j][0]], q.edge_vector(j)
            n = cross3(e, f)
            ab = tuple(y - x for x, y in zip(a, b, strict=True))
            if not any(n) or dot(ab, n) != 0:
                continue  # parallel, or skew: no single crossing point
            s = dot(cross3(ab, f), n) / dot(n, n)  # a + s e = b + t f
            t = dot(cross3(ab, e), n) / dot(n, n)
            if 0 <= s <= 1 and 0 <= t <= 1:
                pts.add(tuple(x + s * y for x, y in zip(a, e, strict=True)))
    return pts


@given(clouds, clouds, st.data())
def test_detection_matches_a_pairwise_feature_check(a, b, data):
    assume(spans_space(a) and spans_space(b))
    fixed, moving = ConvexPolyhedron(b), ConvexPolyhedron(a)
    m = data.draw(st.sampled_from([f.normal for f in fixed.faces] +
                                  [tuple(-x for x in f.normal) for f in moving.faces]))  # fmt: skip
    moving = _touching_pair(moving, fixed, m)
    found = detect_contacts(moving, fixed)
    assert {d.contact.point for d in found} == _brute_force_feature_points(moving, fixed)


def _add(*vs):
    return tuple(sum(c) for c in zip(*vs, strict=True))


def _scale(k, v):
    return tuple(k * x for x in v)


@given(clouds, st.data())
def test_constructed_face_face_and_edge_edge_contacts(b, data):
    """Pieces built to touch face to face (a random polygon on a face's plane) or edge
    across edge (a tetrahedron whose edge crosses an edge of the other in a plane that
    supports it there only)."""
    assume(spans_space(b))
    fixed = ConvexPolyhedron(b)
    if data.draw(st.booleans()):
        f = data.draw(st.sampled_from(fixed.faces))
        v0, v1, v2 = (fixed.vertices[i] for i in f.vertices[:3])
        ij = data.draw(st.lists(st.tuples(st.integers(-2, 2), st.integers(-2, 2)), min_size=3,
                                max_size=5, unique=True))  # fmt: skip
        flat = [_add(v0, _scale(i, _add(v1, _scale(-1, v0))), _scale(j, _add(v2, _scale(-1, v0))))
                for i, j in ij]  # fmt: skip
        apex = _add(v0, _scale(data.draw(st.integers(1, 3)), f.normal))  # outside the face
        assume(spans_space([*flat, apex]))
        moving = ConvexPolyhedron([*flat, apex])
        found = detect_contacts(moving, fixed)
        assert {d.contact.point for d in found} == _brute_force_feature_points(moving, fixed)
        if len({d.contact.point for d in found}) >= 3:  # a polygon: only its plane holds it
            assert {d.kind for d in found} == {"face-face"}
    else:
        k = data.draw(st.integers(0, len(fixed.edges) - 1))
        i, j = fixed.edges[k]
        a, c = fixed.vertices[i], fixed.vertices[j]
        n1, n2 = (fc.normal for fc in fixed.faces if {i, j} <= set(fc.vertices))
        m = _add(_scale(-1, n1), _scale(-1, n2))  # supports the fixed piece along the edge only
        e = _add(c, _scale(-1, a))
        t = cross3(m, e)
        mid = tuple(Fraction(x + y, 2) for x, y in zip(a, c, strict=True))
        up = _add(mid, _scale(-1, m))
        moving = ConvexPolyhedron(
            [_add(mid, t), _add(mid, _scale(-1, t)), _add(up, e), _add(up, _scale(-1, e))]
        )
        (only,) = detect_contacts(moving, fixed)
        assert only.kind == "edge-edge" and only.contact.point == mid
        assert not any(cross3(only.contact.normal, m)) and dot(only.contact.normal, m) < 0


def test_face_face_edge_face_and_corners():
    table = box((-5, -5, -1), (5, 5, 0))
    cube = box((0, 0, 0), (1, 1, 1))
    assert {d.kind for d in detect_contacts(cube, table)} == {"face-face"}
    # a wedge on its edge: the two ends of the contact segment
    wedge = ConvexPolyhedron([(0, 0, 0), (0, 2, 0), (1, 0, 1), (1, 2, 1), (-1, 0, 1), (-1, 2, 1)])
    found = detect_contacts(wedge, table)
    assert [d.kind for d in found] == ["edge-face", "edge-face"]
    assert {d.contact.point for d in found} == {(0, 0, 0), (0, 2, 0)}
    assert {d.moving.kind for d in found} == {"vertex"}
    # an upside-down pyramid on its tip: one vertex-face contact
    tip = ConvexPolyhedron([(0, 0, 0), (1, 1, 1), (-1, 1, 1), (1, -1, 1), (-1, -1, 1)])
    (only,) = detect_contacts(tip, table)
    assert only.kind == "vertex-face" and only.contact.normal == (0, 0, 1)
    # a box in a corner of two walls and the floor: the four corners of each of three faces
    walls = Solid("walls", (table, box((-5, -5, 0), (0, 5, 5)), box((-5, -5, 0), (5, 0, 5))))
    found = detect_contacts(box((0, 0, 0), (1, 1, 1)), walls)
    want = set()
    for k in range(3):
        n = tuple(int(i == k) for i in range(3))
        want |= {(tuple(Fraction(x) for x in p), n)
                 for p in itertools.product((0, 1), repeat=3) if p[k] == 0}  # fmt: skip
    assert {(d.contact.point, d.contact.normal) for d in found} == want
    assert classify([d.contact for d in found]).t_face_dims == (0, 1, 2, 3)  # an octant


def test_unions_of_pieces_merge_shared_contacts():
    table = box((-5, -5, -1), (5, 5, 0))
    ell = Solid("ell", (box((0, 0, 0), (2, 1, 1)), box((0, 1, 0), (1, 2, 1))))
    found = detect_contacts(ell, table)
    # the corner (0, 1, 0) is a corner of both pieces: merged (8 corners, 7 contacts)
    assert len(found) == 7 and len({d.contact.point for d in found}) == 7
    assert {d.moving.piece for d in found} == {0, 1}
    # several fixed solids: each contact names its own
    wall = Solid("wall", (box((-5, -5, 0), (0, 5, 5)),))
    table_solid = Solid("table", (table,))
    named = detect_contacts(ell, [table_solid, wall])
    assert {d.fixed.solid for d in named} == {"table", "wall"}
    assert len(named) == 7 + 6  # the faces x = 0 of the pieces: 8 corners, 2 shared


def test_tolerance_accepts_a_small_gap():
    table = box((-5, -5, -1), (5, 5, 0))
    lifted = box((0, 0, Fraction(1, 1000)), (1, 1, 1))
    assert detect_contacts(lifted, table) == ()
    near = detect_contacts(lifted, table, tol=Fraction(1, 100))
    assert len(near) == 4 and {d.contact.point[2] for d in near} == {Fraction(1, 2000)}
    with pytest.raises(InvalidInputError, match="non-negative"):
        detect_contacts(lifted, table, tol=-1)
    with pytest.raises(InvalidInputError, match="Solid"):
        detect_contacts("box", table)


def test_a_tolerance_larger_than_the_moving_solid_is_refused():
    """Beyond the part's own size every feature pair would touch (no information, and
    quadratic exact work): one clear error, at once."""
    from apo_sym.errors import InvalidInputError
    from apo_sym.solids import box, detect_contacts

    cube, table = box((0, 0, 0), (1, 1, 1)), box((-5, -5, -1), (5, 5, 0))
    assert len(detect_contacts(cube, table, 1)) == 4  # as large as the part: still read
    with pytest.raises(InvalidInputError, match=r"larger than the moving solid itself \(1 "):
        detect_contacts(cube, table, Fraction(10**13))
