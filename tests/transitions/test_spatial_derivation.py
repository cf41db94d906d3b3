"""The spatial motion model: exact cone faces, finite motions, outcomes, the committed graph."""

from __future__ import annotations

import itertools
import json
import math
from fractions import Fraction

import pytest

from apo_sym.spatial import classify_by_double_description, spatial_state
from apo_sym.spatial.proofs import _scene_from_json
from apo_sym.spatial.witnesses import build_scene
from apo_sym.transitions.spatial_cones import cone_faces
from apo_sym.transitions.spatial_derivation import spatial_outcomes
from apo_sym.transitions.spatial_graph import spatial_level
from apo_sym.transitions.spatial_isolated import motion_census
from apo_sym.transitions.spatial_motion import (
    SceneContact,
    SceneGeometry,
    SpatialMotion,
    exit_time,
    second_order,
)

from ..support.spatial_cases import COMMITTED, STATES_JSON

CERT = json.loads((COMMITTED / "spatial_transitions.json").read_text(encoding="utf-8"))
SCENES = {e["name"]: e["scene"] for e in STATES_JSON["states"]}
F = Fraction


def _brute_faces(rows, dim, box=3):
    """Tight sets of the integer points of a box inside the cone: every face shows up."""
    seen = set()
    for x in itertools.product(range(-box, box + 1), repeat=dim):
        values = [sum(a * b for a, b in zip(r, x, strict=True)) for r in rows]
        if all(v >= 0 for v in values):
            seen.add(frozenset(i for i, v in enumerate(values) if v == 0))
    return seen


@pytest.mark.parametrize(
    "rows",
    [
        [(1, 0, 0), (0, 1, 0), (0, 0, 1)],
        [(1, 0, 0), (-1, 0, 0), (0, 1, 0)],
        [(1, 0, 0), (0, 1, 0), (1, 1, 0), (0, 0, 1)],
        [(1, 1, 0), (1, -1, 0), (-1, 1, 1)],
        [(1, 0, 0), (0, 1, 0), (-1, -1, 0)],
    ],
)
def test_cone_faces_match_brute_force(rows):
    faces = cone_faces(rows, 3)
    assert {f.tight for f in faces} == _brute_faces(rows, 3)
    for f in faces:  # the point is in the face's relative interior: exactly its rows tight
        values = [sum(a * b for a, b in zip(r, f.point, strict=True)) for r in rows]
        assert all(v >= 0 for v in values)
        assert {i for i, v in enumerate(values) if v == 0} == f.tight or not any(f.point)


def test_screw_rotation_is_exact_and_rigid():
    tw = tuple(F(x) for x in (1, -2, 3, 1, 2, -1))
    m = SpatialMotion("screw", tw, (F(0),) * 3, (F(1), F(0), F(2)), F(1, 7))
    r = m.rotation
    for i, j in itertools.product(range(3), repeat=2):
        assert sum(r[i][k] * r[j][k] for k in range(3)) == (i == j)
    det = (
        r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
        - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0])
    )
    assert det == 1
    assert m.rotate(m.omega) == m.omega  # the axis direction is fixed
    x = (F(3), F(-1), F(5, 2))
    assert m.inverse_apply(m.apply(x)) == x


@pytest.mark.parametrize("kind", ["vertex-face", "face-vertex"])
@pytest.mark.parametrize("height", [1, -1])
def test_second_order_sign_agrees_with_a_small_finite_rotation(kind, height):
    """About the x axis at height *height* above a contact at the origin, n = +z."""
    c = SceneContact((F(0),) * 3, (F(0), F(0), F(1)), kind)
    tw = (F(0), F(height), F(0), F(1), F(0), F(0))  # v = c × ω with c = (0, 0, height)
    sign = second_order(c, SpatialMotion("screw", tw, (F(0),) * 3))
    t = 1e-3  # the object's material point at the origin, rotated by t about the axis
    y, z = height * math.sin(t), height * (1 - math.cos(t))
    # face-vertex: the turned face (normal (0, -sin t, cos t)) against the fixed vertex
    gap = z if kind == "vertex-face" else -math.sin(t) * y + math.cos(t) * z
    assert sign == (1 if gap > 0 else -1)


def test_exit_time_of_a_vertex_sliding_on_a_face():
    scene = build_scene([((0, 0, 0), (0, 0, 1))])
    geom = SceneGeometry(scene)
    for d in [(1, 0, 0), (0, -1, 0), (1, 1, 0)]:
        t = exit_time(geom, 0, [F(x) for x in d])
        assert t is not None and t > 0
        c = geom.contacts[0]
        facets = geom.environment_facets[0] if c.kind == "vertex-face" else geom.object_facets
        rate = [F(x) for x in d] if c.kind == "vertex-face" else [-F(x) for x in d]
        at = [p + t * r for p, r in zip(c.point, rate, strict=True)]
        values = [b + sum(a * x for a, x in zip(av, at, strict=True)) for b, av in facets]
        assert min(values) == 0  # on the boundary exactly at the exit time


@pytest.mark.parametrize("name", ["A", "C", "B", "A1", "D"])
def test_outcomes_of_a_few_witnesses_are_in_the_certificate(name):
    """Re-derived outcomes agree with the certificate's edges for these sources."""
    scene = _scene_from_json(SCENES[name])
    outcomes = spatial_outcomes(name, scene)
    derived = {(o.target.name, o.source.name, o.motion.motion) for o in outcomes}
    mine = {
        (t["source"], t["target"], t["motion"])
        for t in CERT["transitions"]
        if t["witness_scene"] == name  # the edges shown on this witness, not on extra scenes
    }
    assert mine <= derived
    for o in outcomes:
        assert o.source is spatial_state(name)
        assert o.target is not o.source


def test_every_edge_witness_by_an_independent_classification():
    """Both witnesses of every edge, by cddlib's double description of the two cones."""
    for t in CERT["transitions"]:
        before = [((F(c[0]), F(c[1]), F(c[2])), (F(c[3]), F(c[4]), F(c[5]))) for c in t["witness"]]
        after = [
            ((F(c[0]), F(c[1]), F(c[2])), (F(c[3]), F(c[4]), F(c[5]))) for c in t["witness_after"]
        ]
        assert classify_by_double_description(before).name == t["target"]
        assert classify_by_double_description(after).name == t["source"]


def test_gradual_decrease_in_the_certificate():
    """M4: per state and motion letter, every edge reaches the same, highest level."""
    levels = {}
    for t in CERT["transitions"]:
        levels.setdefault((t["target"], t["motion"]), set()).add(
            spatial_level(spatial_state(t["source"]))
        )
    assert all(len(v) == 1 for v in levels.values())
    for s in CERT["skipped"]:
        best = levels.get((s["from"], s["motion"]))
        if best is not None:
            assert spatial_level(spatial_state(s["to"])) < min(best)


def test_counts_add_up():
    c = CERT["counts"]
    edges = len(CERT["transitions"])
    assert sum(k["skipped"] for k in c.values()) == len(CERT["skipped"])
    assert sum(k["derived"] - k["skipped"] - k["blocked"] for k in c.values()) >= edges


def test_a_full_dimensional_pointed_cone_has_motion_and_a_zero_cone_none():
    """dim A* = 6 − lineality: rank 6 with lineality 0 is a pointed A* of full dimension
    (G3's witness moves), lineality 6 is A* = {0} (K12's does not)."""
    g3, k12 = spatial_state("G3").signature, spatial_state("K12").signature
    assert (g3.rank, g3.lineality, k12.lineality) == (6, 0, 6)
    assert spatial_outcomes("G3", _scene_from_json(SCENES["G3"]))
    assert spatial_outcomes("K12", _scene_from_json(SCENES["K12"])) == []


def test_the_states_in_no_edge_are_listed_with_their_reasons():
    used = {t["source"] for t in CERT["transitions"]} | {t["target"] for t in CERT["transitions"]}
    alone = [e["name"] for e in STATES_JSON["states"] if e["name"] not in used]
    rows = CERT["states without edges"]
    assert [r["state"] for r in rows] == alone
    for r in rows:
        immobile = spatial_state(r["state"]).signature.lineality == 6
        assert r["why"].startswith("A* = {0}") == immobile
        assert r["outcomes from it"] == 0 and r["outcomes into it"] == 0
        if not immobile:  # the reason is the witness's census (the motions M1–M3 try)
            c = motion_census(_scene_from_json(SCENES[r["state"]]))
            assert c["screws kept"] + c["translations"] == 0 or "keeping the state" in r["why"]
            assert f"{c['screws']} candidate screw" in r["why"]


def test_a_spatial_macro_reads_in_the_assembly_direction():
    from apo_sym.transitions.spatial_graph import SpatialTransition
    from apo_sym.transitions.spatial_macros import spatial_macro

    scene = _scene_from_json(SCENES["A"])
    o = next(o for o in spatial_outcomes("A", scene) if o.kind == "detach")
    edge = SpatialTransition(o.target, o.source, "T", "T1", o, None, 1)
    m = spatial_macro(edge)
    assert m.description == "S-to-A, translate to touch"
    d = tuple(-x for x in o.motion.twist[:3])
    assert m.force_control.startswith(f"guarded move along ({', '.join(str(x) for x in d)})")
    assert "stop on a reaction force along n=" in m.force_control
