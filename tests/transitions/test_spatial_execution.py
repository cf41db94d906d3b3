"""Rule M5's geometry: the exact interior test against the double description, executions."""

from __future__ import annotations

import json
from fractions import Fraction

import cdd
import cdd.gmp
import numpy as np
import pytest

from apo_sym.linalg import rank
from apo_sym.solids import ConvexPolyhedron, Screw, box, screw_motion_is_free
from apo_sym.spatial.proofs import _scene_from_json
from apo_sym.transitions.spatial_derivation import spatial_outcomes
from apo_sym.transitions.spatial_execution import _bodies, execute_outcome, interiors_meet

from ..support.spatial_cases import COMMITTED, STATES_JSON

SCENES = {e["name"]: e["scene"] for e in STATES_JSON["states"]}


def _intersection_is_solid(a: ConvexPolyhedron, b: ConvexPolyhedron) -> bool:
    """Independent answer: the vertices of a ∩ b (double description) span R³."""
    rows = [[f.offset, *(-x for x in f.normal)] for f in (*a.faces, *b.faces)]
    mat = cdd.gmp.matrix_from_array(rows, rep_type=cdd.RepType.INEQUALITY)
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat)).array
    pts = [tuple(Fraction(x) for x in g[1:]) for g in gen if g[0] == 1]
    return (
        len(pts) >= 4
        and rank([[x - y for x, y in zip(p, pts[0], strict=True)] for p in pts[1:]]) == 3
    )


def _random_polyhedron(rng, centre):
    pts = [
        tuple(int(c + x) for c, x in zip(centre, rng.integers(-3, 4, 3), strict=True))
        for _ in range(7)
    ]
    try:
        return ConvexPolyhedron(pts)
    except Exception:  # flat samples: try again
        return None


def test_interiors_meet_agrees_with_the_double_description_on_random_polyhedra():
    rng = np.random.default_rng(7)
    seen = {True: 0, False: 0}
    for _ in range(120):
        a = _random_polyhedron(rng, (0, 0, 0))
        b = _random_polyhedron(rng, tuple(int(x) for x in rng.integers(-4, 5, 3)))
        if a is None or b is None:
            continue
        want = _intersection_is_solid(a, b)
        assert interiors_meet(a, b) is want
        seen[want] += 1
    assert seen[True] > 10 and seen[False] > 10


@pytest.mark.parametrize(
    ("other", "meet"),
    [
        (box((1, 0, 0), (2, 1, 1)), False),  # face to face
        (box((1, 1, 1), (2, 2, 2)), False),  # corner to corner
        (box((Fraction(1, 2), 0, 0), (2, 1, 1)), True),
        (
            ConvexPolyhedron([(1, 1, 0), (2, 0, 0), (2, 2, 0), (2, 1, 5)]),
            False,
        ),  # an edge on a face
    ],
)
def test_touching_is_not_meeting(other, meet):
    assert interiors_meet(box((0, 0, 0), (1, 1, 1)), other) is meet


def test_an_edge_motion_executes_and_a_tampered_one_is_caught():
    """The witness of A executes to S; pushed into the environment it is blocked."""
    from dataclasses import replace

    scene = _scene_from_json(SCENES["A"])
    outcomes = spatial_outcomes("A", scene)
    o = next(o for o in outcomes if o.kind == "detach")
    run = execute_outcome(o)
    assert not run.blocked and run.state_after is o.target and not run.note
    into = replace(o.motion, translation=tuple(-4 * x for x in o.motion.translation))
    bad = execute_outcome(replace(o, motion=into))
    assert bad.blocked


def test_certificate_records_the_execution():
    cert = json.loads((COMMITTED / "spatial_transitions.json").read_text(encoding="utf-8"))
    assert cert["executed"] is True
    assert all(t["executed"] for t in cert["transitions"])
    assert {t["sweep"] for t in cert["transitions"] if t["motion"] == "T"} == {"exact"}
    assert {t["sweep"] for t in cert["transitions"] if t["motion"] == "R"} == {"certified"}
    c = cert["counts"]
    for k in c.values():  # every derived outcome proved free, blocked or left unproved
        assert k["sweep certified"] + k["sweep unproved"] + k["blocked"] == k["derived"]
        assert k["executed"] == k["derived"] - k["sweep unproved"]
    assert sum(k["sweep unproved"] for k in c.values()) == len(cert["sweep unproved"])


def test_an_unproved_sweep_is_no_edge():
    """M5 refuses what it cannot prove: a screw whose sweep is only sampled is no edge,
    and M4 chooses among the proved outcomes."""
    from apo_sym.transitions.spatial_graph import Execution, spatial_transition_graph

    scene = _scene_from_json(SCENES["B"])

    def unproved_screws(o):
        if o.motion.motion == "R":
            return Execution(False, None, 0, "the screw's sweep is not proved free", "unproved")
        return execute_outcome(o)

    graph = spatial_transition_graph([("B", scene)], execute=unproved_screws)
    assert graph.edges and all(e.motion == "T" for e in graph.edges)
    screws = [o for o in graph.outcomes if o.motion.motion == "R"]
    assert screws and [o for o, _ in graph.unproved] == screws
    c = graph.counts()["screw"]
    assert c["sweep unproved"] == len(screws) and c["executed"] == 0 and c["skipped"] == 0


def test_benchmark_quick_mode_agrees_with_the_certificate(capsys):
    import importlib.util

    from ..support.paths import ROOT

    spec = importlib.util.spec_from_file_location(
        "bench_spatial_transitions", ROOT / "benchmarks" / "spatial_transitions.py"
    )
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    assert bench.main(["--quick"]) == 0
    assert "all executed: True; certificate edges among them: True" in capsys.readouterr().out


def _penetrates_at_dense_poses(obj, env, screw: Screw, count: int = 12) -> bool:
    """Exact poses at count + 1 Cayley parameters of the executed path (the advance in
    proportion to the parameter): does the object penetrate an environment body?"""
    for k in range(1, count + 1):
        f = Fraction(k, count)
        moved = Screw(screw.axis_point, screw.axis_direction, f * screw.half_turn,
                      f * screw.advance)  # fmt: skip
        if any(interiors_meet(obj.transformed(moved.pose()), e) for e in env):
            return True
    return False


def _executed_screw(o) -> Screw:
    m = o.motion
    return Screw(m.axis_point, m.omega, m.cayley, 2 * m.pitch * m.cayley, "cayley")


def test_an_edge_contact_left_by_turning_is_proved_by_the_turning_plane(monkeypatch):
    """D's witness screw to B (a B edge in the assembly direction) was only sampled: no
    plane fixed in the world or to the body separates throughout.  The plane turning
    with an edge pair proves it, and no dense exact pose of it penetrates."""
    from apo_sym.solids import sweep

    o = next(o for o in spatial_outcomes("D", _scene_from_json(SCENES["D"]))
             if o.motion.motion == "R" and o.target.name == "B")  # fmt: skip
    obj, env = _bodies(o.scene)
    screw = _executed_screw(o)
    assert screw_motion_is_free(obj, list(env), screw)
    assert not _penetrates_at_dense_poses(obj, env, screw)
    monkeypatch.setattr(sweep, "turning_plane_separates", lambda *args: False)
    assert not screw_motion_is_free(obj, list(env), screw)


@pytest.mark.parametrize("name", ["B", "D7"])
def test_screws_that_keep_contacts_are_proved_and_free_at_dense_poses(name):
    """Screws of B's and D7's witnesses that keep a contact closed or open it at second
    order (one of D7's with pitch) were only sampled before the exact gap bound; they are
    proved now, and no dense exact pose of a proved motion penetrates."""
    outcomes = [o for o in spatial_outcomes(name, _scene_from_json(SCENES[name]))
                if o.motion.motion == "R"]  # fmt: skip
    proved = []
    for o in outcomes:
        obj, env = _bodies(o.scene)
        screw = _executed_screw(o)
        if screw_motion_is_free(obj, list(env), screw):
            assert not _penetrates_at_dense_poses(obj, env, screw)
            proved.append(o)
    kept = [o for o in proved if o.after]
    assert len(proved) >= {"B": 3, "D7": 4}[name] and kept
    assert name != "D7" or any(o.motion.pitch for o in proved)
