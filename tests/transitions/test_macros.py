"""Motion macros and the procedure graph; the comparison page is current."""

from __future__ import annotations

import pytest

from apo_sym import InvalidInputError, State, classify, transition_graph
from apo_sym.core.freedom import Sense
from apo_sym.geometry.simulate import Rotation, Translation, execute, move
from apo_sym.transitions.macros import (
    macro_for_edge,
    macro_table,
    procedure_graph,
)
from apo_sym.transitions.page import PAPER_FIGURE_22, comparison_page

from ..support.paths import ROOT

COMMITTED_PAGE = ROOT / "proofs" / "TRANSITIONS.md"


@pytest.fixture(scope="module")
def graph():
    return transition_graph(samples=0)


def test_one_macro_per_edge_with_its_parameters(graph):
    ms = macro_table(graph)
    assert [m.label for m in ms] == sorted(
        (d["macro"] for _, _, d in graph.edges(data=True)), key=lambda s: (s[0] == "R", int(s[1:]))
    )
    for m in ms:
        assert m.established, m.label  # assembly makes at least one new contact
        assert graph.has_edge(m.source, m.target, m.kind)
        if m.kind == "T":
            assert isinstance(m.motion, Translation)
            assert max(abs(x) for x in m.direction) == 1 and m.magnitude > 0
            assert "guarded move" in m.force_control
        else:
            assert isinstance(m.motion, Rotation) and m.sense in (Sense.CW, Sense.CCW)
            assert len(m.maintained) <= 1 and 0 < m.magnitude < 0.2
            assert "torque about the centre" in m.force_control


def test_T1_and_R1_are_the_S_to_A_macros(graph):
    t1, r1 = macro_for_edge(graph, State.S, State.A), macro_for_edge(graph, State.S, State.A, "R")
    assert (t1.label, t1.description) == ("T1", "S-to-A, translate to touch")
    assert (r1.label, r1.description) == ("R1", "S-to-A, rotate to touch")


@pytest.mark.parametrize("motion", ["T", "R"])
def test_executing_a_macro_assembles_the_target_state(graph, motion):
    """From the disassembled witness, the macro's motion reaches its target state."""
    for u, v, k, d in graph.edges(keys=True, data=True):
        if k != motion:
            continue
        m = macro_for_edge(graph, u, v, k)
        w = d["witnesses"][0]
        start = move(w.witness.scene, w.finite)
        assert classify(start.contacts()).state is m.source
        if m.kind == "T":
            action = Translation(m.displacement)
        else:
            action = Rotation(m.centre, m.half_tan)
        result = execute(start, action)
        assert not result.penetrates, m.label
        assert classify(result.contacts).state is m.target, m.label
        assert result.scene.obj.pose == m.final_position


def test_procedure_graph_attaches_macros(graph):
    p = procedure_graph(graph)
    assert p.number_of_edges() == graph.number_of_edges()
    assert all(d["procedure"].label == d["macro"] for _, _, d in p.edges(data=True))
    assert not any("procedure" in d for _, _, d in graph.edges(data=True))  # cache untouched


def test_macro_for_a_missing_edge():
    with pytest.raises(InvalidInputError, match="no R edge S -> A1"):
        macro_for_edge(transition_graph(samples=0), State.S, State.A1, "R")


def test_comparison_page_is_current():
    assert COMMITTED_PAGE.read_text(encoding="utf-8") == comparison_page(), (
        "proofs/TRANSITIONS.md is stale: run `apo-sym prove --out proofs`"
    )


def test_comparison_page_states_the_paper_figures():
    page = comparison_page()
    assert f"| transitions | {PAPER_FIGURE_22['transitions']} |" in page
    assert "| rotation edges | 12 |" in page and "| S → E | R |" in page
