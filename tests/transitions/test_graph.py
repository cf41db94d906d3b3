"""The derived transition graph: properties, validation by execution, paths, export."""

from __future__ import annotations

import itertools
import json
from fractions import Fraction

import networkx as nx
import numpy as np
import pytest

from apo_sym import (
    InvalidInputError,
    State,
    VerificationError,
    assembly_path,
    classify,
    transition_graph,
)
from apo_sym.errors import NoPathError
from apo_sym.exact import parse_rational
from apo_sym.geometry.simulate import penetration_area
from apo_sym.transitions import (
    disassembly_path,
    merged_nodes,
    outcomes,
    to_dot,
    validate_graph,
    write_graphml,
    write_transitions_json,
)
from apo_sym.transitions.witnesses import (
    WITNESS_SCENES,
    WitnessScene,
    place_scene,
    sampled_witness_scenes,
)


@pytest.fixture(scope="module")
def graph():
    return transition_graph(samples=0)


def edge_set(g):
    return {(u, v, k) for u, v, k in g.edges(keys=True)}


# --- witness scenes --------------------------------------------------------------------


@pytest.mark.parametrize("state", list(WITNESS_SCENES), ids=lambda s: s.value)
def test_witness_scenes_realise_their_state_minimally_without_penetration(state):
    for w in WITNESS_SCENES[state]:
        contacts = w.scene.contacts()
        assert w.scene.exact and classify(contacts).state is state, w.name
        assert len(contacts) == state.info.min_contacts, w.name  # Figure 21's minimum
        assert penetration_area(w.scene) == 0


def test_every_state_but_F_has_a_witness_and_F_is_excluded():
    assert set(WITNESS_SCENES) == set(State) - {State.F}


def test_sampled_scenes_are_rigidly_moved_copies():
    rng = np.random.default_rng(5)
    samples = sampled_witness_scenes(State.C2, rng, 2)
    assert len(samples) == 2 * len(WITNESS_SCENES[State.C2])
    for w in samples:
        assert w.scene.exact and classify(w.scene.contacts()).state is State.C2
    with pytest.raises(InvalidInputError, match=r"numpy\.random\.Generator"):
        sampled_witness_scenes(State.A, 0)
    with pytest.raises(InvalidInputError, match="no witness scenes for state F"):
        sampled_witness_scenes(State.F, rng)


def test_a_mislabelled_witness_is_refused():
    w = WITNESS_SCENES[State.A][0]
    with pytest.raises(VerificationError, match="realises A, not B"):
        outcomes(WitnessScene("wrong", State.B, w.scene))


# --- graph properties -------------------------------------------------------------------


def test_nodes_are_the_17_states_with_their_levels(graph):
    assert set(graph.nodes) == set(State) - {State.F}
    assert all(graph.nodes[s]["min_contacts"] == s.info.min_contacts for s in graph.nodes)


def test_labels_are_contiguous_and_edges_typed(graph):
    for motion in ("T", "R"):
        labels = sorted(
            int(d["macro"][1:]) for _, _, k, d in graph.edges(keys=True, data=True) if k == motion
        )
        assert labels == list(range(1, len(labels) + 1))
    for _, _, k, d in graph.edges(keys=True, data=True):
        assert d["motion"] == k and d["witnesses"]
        assert all(o.motion == k for o in d["witnesses"])


def test_known_edges_of_the_paper(graph):
    assert graph.edges[State.S, State.A, "T"]["macro"] == "T1"
    assert graph.edges[State.S, State.A, "R"]["macro"] == "R1"
    assert graph.has_edge(State.S, State.A1, "T")  # the L-shaped part
    assert graph.has_edge(State.S, State.E, "R")  # part 3
    assert [s.macro[0] for s in disassembly_path(graph, State.A1, State.S)] == ["T"]


def test_assembly_edges_add_contacts_and_rotations_start_from_A_or_S(graph):
    for u, v, k in graph.edges(keys=True):
        assert u.info.min_contacts < v.info.min_contacts
        if k == "R":
            assert u in (State.A, State.S)


def test_gradual_rule_keeps_the_highest_level_per_state_and_motion(graph):
    kept = {}
    for u, v, k in graph.edges(keys=True):
        kept.setdefault((v, k), set()).add(u.info.min_contacts)
    assert all(len(levels) == 1 for levels in kept.values())
    for o in graph.graph["skipped"]:
        assert o.target.info.min_contacts < next(iter(kept[(o.source, o.motion)]))


def test_rotation_counts_match_the_paper_after_merging_E_E1_E2(graph):
    groups = merged_nodes(graph)
    assert (State.E, State.E1, State.E2) in groups
    rotations = {(u, v) for u, v, k in graph.edges(keys=True) if k == "R"}
    merged = {(u, State.E if v in (State.E1, State.E2) else v) for u, v in rotations}
    assert len(merged) == 12
    # one rotation edge per state reached by rotation, from A where a contact can stay
    for s in graph.nodes:
        sources = [u for u, _, k in graph.in_edges(s, keys=True) if k == "R"]
        assert len(sources) <= 1
    # C1 and D1 have no rotation at all: their A* lies in T
    assert not any(k == "R" for _, _, k in graph.in_edges([State.C1, State.D1], keys=True))


def test_sampled_witnesses_give_the_same_edges():
    assert edge_set(transition_graph(samples=1)) == edge_set(transition_graph(samples=0))


def test_rigid_motion_of_a_witness_keeps_its_outcomes():
    from apo_sym.geometry.scene import Pose

    w = WITNESS_SCENES[State.D][0]
    pose = Pose(Fraction(3), Fraction(-1, 2), 0, Fraction(5, 13), Fraction(12, 13))
    moved = WitnessScene("moved", State.D, place_scene(w.scene, pose))

    def summary(ws):
        return sorted({(o.motion, o.kind, o.target.value) for o in outcomes(ws)})

    assert summary(moved) == summary(w)


def test_bad_arguments():
    with pytest.raises(InvalidInputError, match="non-negative int"):
        transition_graph(samples=-1)
    with pytest.raises(InvalidInputError, match="seed must be an int"):
        transition_graph(seed=0.5)


# --- validation by execution -------------------------------------------------------------


def test_every_edge_is_validated_by_execution(graph):
    records = validate_graph(graph)
    assert {r.edge for r in records} == edge_set(graph)
    assert all(r.ok for r in records)
    assert all(r.contacts_after <= 1 for r in records if r.edge[2] == "R")


def test_validation_reports_a_wrong_edge(graph):
    data = dict(graph.edges[State.S, State.A, "T"])
    bad = nx.MultiDiGraph()
    bad.add_edge(State.S, State.A, key="T", **data)
    bad.add_edge(State.S, State.B, key="T", **data)  # claims S -> B from A's witnesses
    with pytest.raises(VerificationError, match="edge executions failed"):
        validate_graph(bad)
    records = validate_graph(bad, strict=False)
    assert {r.edge for r in records if not r.ok} == {(State.S, State.B, "T")}
    assert all(r.ok for r in records if r.edge[1] is State.A)


# --- paths ------------------------------------------------------------------------------


def test_assembly_path_prefers_translations(graph):
    (step,) = assembly_path(graph, "S", "A")
    assert (step.motion, step.macro) == ("T", "T1")
    path = assembly_path(graph, State.S, State.D1)
    assert path[0].source is State.S and path[-1].target is State.D1
    assert all(graph.has_edge(s.source, s.target, s.motion) for s in path)
    for a, b in itertools.pairwise(path):
        assert a.target is b.source


def test_path_to_a_rotation_only_state(graph):
    assert [s.macro for s in assembly_path(graph, State.S, State.E)] == [
        graph.edges[State.S, State.E, "R"]["macro"]
    ]


def test_path_errors(graph):
    with pytest.raises(NoPathError, match="no assembly path from A to S"):
        assembly_path(graph, State.A, State.S)
    with pytest.raises(InvalidInputError, match="must be a state name"):
        assembly_path(graph, "Q", "S")
    with pytest.raises(NoPathError, match="F is not in the transition graph"):
        assembly_path(graph, State.S, State.F)


# --- export -----------------------------------------------------------------------------


def test_transitions_json_format(graph, tmp_path):
    path = write_transitions_json(tmp_path / "out", graph)
    assert path == tmp_path / "out" / "transitions.json"
    records = json.loads(path.read_text())
    assert len(records) == graph.number_of_edges()
    for r in records:
        assert {"source", "target", "motion", "macro", "witness"} <= set(r)
        assert (
            graph.edges[State(r["source"]), State(r["target"]), r["motion"]]["macro"] == r["macro"]
        )
        contacts = [((parse_rational(a), parse_rational(b)), (parse_rational(c), parse_rational(d)))
                    for a, b, c, d in r["witness"]]  # fmt: skip
        assert classify(contacts).name == r["target"]
        after = [
            ((parse_rational(a), parse_rational(b)), (parse_rational(c), parse_rational(d)))
            for a, b, c, d in r["witness_after"]
        ]
        assert classify(after).name == r["source"]
    motions = [r["motion"] for r in records]
    assert motions == sorted(motions, key=lambda m: m == "R")  # T edges first
    again = write_transitions_json(tmp_path / "again", graph)
    assert again.read_bytes() == path.read_bytes()


def test_graphml_and_dot(graph, tmp_path):
    back = nx.read_graphml(write_graphml(graph, tmp_path / "g.graphml"))
    assert back.number_of_edges() == graph.number_of_edges()
    assert back.number_of_nodes() == 17
    dot = to_dot(graph)
    for _, _, d in graph.edges(data=True):
        assert f'label="{d["macro"]}"' in dot
    assert dot.count("->") == graph.number_of_edges()


# --- the classifier's kinematics on every witness polygon --------------------------------

EPS = Fraction(1, 50)


def _small_motion(twist):
    from apo_sym.geometry.simulate import Rotation, Translation

    vx, vy, w = (Fraction(v) for v in twist)
    if w == 0:
        return Translation((EPS * vx, EPS * vy))
    return Rotation((-vy / w, vx / w), EPS * w / 2)


@pytest.mark.parametrize("state", list(WITNESS_SCENES), ids=lambda s: s.value)
def test_feasible_twists_do_not_penetrate_infeasible_ones_do(state):
    from apo_sym.geometry.simulate import execute

    rng = np.random.default_rng(list(State).index(state))
    w = WITNESS_SCENES[state][0]
    cls = classify(w.scene.contacts())
    rows = [c.row for c in cls.contacts]
    interior = tuple(sum(g[i] for g in cls.astar.rays) for i in range(3))
    twists = [tuple(-x for x in g) for g in cls.astar.rays]  # outside the cone
    twists += [interior] + [tuple(int(x) for x in rng.integers(-2, 3, 3)) for _ in range(12)]
    seen = {"feasible": 0, "infeasible": 0}
    for twist in twists:
        if not any(twist):
            continue
        values = [sum(r[i] * twist[i] for i in range(3)) for r in rows]
        if rows and all(v > 0 for v in values):
            assert not execute(w.scene, _small_motion(twist)).penetrates, twist
            seen["feasible"] += 1
        elif any(v < 0 for v in values):
            assert execute(w.scene, _small_motion(twist)).penetrates, twist
            seen["infeasible"] += 1
    assert seen["infeasible"] >= 1 or state is State.S
    if cls.astar.dim == 3 and rows:  # a solid cone has strictly feasible twists
        assert seen["feasible"] >= 1


# --- the motion model's rules, checked against the simulator -----------------------------


def test_run_off_continues_through_an_edge_on_edge_hand_over():
    from apo_sym.geometry.scene import Part, Scene

    block = Part("block", [(0, 0), (2, 0), (2, 1), (0, 1)])
    table = Part("table", [(-1, -1), (3, -1), (3, 0), (-1, 0)])
    tooth = Part("tooth", [(Fraction(3, 2), 1), (2, 2), (1, 2)])
    w = WitnessScene("block on a short table under a tooth", State.C1, Scene(block, (table, tooth)))
    (right,) = [o for o in outcomes(w) if o.kind == "run-off" and o.finite.vector[0] > 0]
    # at x = 1 the bottom contact hands over from the block's corner to the table's corner
    # (still C1); the tooth runs off at x = 3/2 and leaves the block flat on the table
    assert 1 < Fraction(3, 2) < right.finite.vector[0] <= Fraction(3, 2) + 1
    assert right.target is State.A1 and not right.blocked


@pytest.mark.parametrize("state", list(WITNESS_SCENES), ids=lambda s: s.value)
def test_second_order_rule_agrees_with_execution(state):
    """M3's exact second-order test predicts whether a rotation about a contact penetrates."""
    from apo_sym.geometry.simulate import Rotation, execute
    from apo_sym.transitions.derivation import ROTATION_HALF_TAN, _second_order_ok

    checked = 0
    for w in WITNESS_SCENES[state]:
        detected = w.scene.detected()
        cls = classify([d.contact for d in detected])
        rows = [d.contact.row for d in detected]
        for centre in {d.contact.point for d in detected}:
            for sense in (1, -1):
                x = (sense * centre[1], -sense * centre[0], Fraction(sense))
                if not cls.astar.contains(x):
                    continue
                tight = [
                    d
                    for d, r in zip(detected, rows, strict=True)
                    if sum(a * b for a, b in zip(r, x, strict=True)) == 0
                    and d.contact.point != centre
                ]
                predicted_free = all(_second_order_ok(d, centre) for d in tight)
                run = execute(w.scene, Rotation(centre, sense * ROTATION_HALF_TAN))
                assert run.penetrates is not predicted_free, (w.name, centre, sense)
                checked += 1
    assert checked or state in (State.S, State.C1, State.D1, State.E, State.E1, State.E2)


def test_transitions_json_refuses_an_unverified_graph(graph, tmp_path):
    bad = nx.MultiDiGraph()
    bad.add_edge(State.S, State.B, key="T", **dict(graph.edges[State.S, State.A, "T"]))
    with pytest.raises(VerificationError, match="edge executions failed"):
        write_transitions_json(tmp_path, bad)
    assert not (tmp_path / "transitions.json").exists()
