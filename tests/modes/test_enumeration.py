"""Mode enumeration from rows: brute force, decoupled products, the face lattice, witnesses."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym.errors import InvalidInputError
from apo_sym.linalg import integer_row
from apo_sym.modes import (
    contact_modes,
    enumerate_modes,
)
from apo_sym.modes.reference import brute_force_modes

from ..support.modes import (
    BOX,
    all_separating_feasible,
    exact_check,
    keys,
    small_rows,
)


@given(small_rows, st.data())
def test_agrees_with_brute_force_on_small_cases(case, data):
    d, rows, k = case
    tangents = data.draw(
        st.lists(
            st.lists(st.integers(-2, 2), min_size=d, max_size=d),
            min_size=len(rows) * k,
            max_size=len(rows) * k,
        )
    )
    ms = enumerate_modes(rows, tangents if k else None, feasible="ge")
    reference = brute_force_modes(rows, tangents, k)
    assert keys(ms) == set(reference)
    assert len(ms) == len(keys(ms))  # no duplicates
    exact_check(ms)


def test_le_convention_is_the_negated_ge():
    rows = [[0, 1, 0], [0, 1, 1], [1, 0, 2]]
    tangents = [[1, 0, 0], [1, 0, 0], [0, 1, -1]]
    le = enumerate_modes([[-v for v in r] for r in rows], tangents, feasible="le")
    ge = enumerate_modes(rows, tangents, feasible="ge")
    assert keys(le) == keys(ge)


@given(small_rows)
def test_zero_and_all_separating_present_exactly_when_feasible(case):
    _d, rows, _ = case
    ms = enumerate_modes(rows, feasible="ge")
    cs = {m.contacts for m in ms}
    assert "0" * len(rows) in cs
    assert ("-" * len(rows) in cs) == all_separating_feasible(rows)
    without = enumerate_modes(rows, feasible="ge", include_zero=False, include_separating=False)
    assert {m.contacts for m in without} == cs - {"0" * len(rows), "-" * len(rows)}


@given(small_rows, small_rows)
def test_two_decoupled_bodies_give_the_product(a, b):
    (d1, r1, _k1), (d2, r2, _) = a, b
    rows = [[*r, *[0] * d2] for r in r1] + [[*[0] * d1, *r] for r in r2]
    ms = enumerate_modes(rows, feasible="ge")
    m1, m2 = enumerate_modes(r1, feasible="ge"), enumerate_modes(r2, feasible="ge")
    assert keys(ms) == {(x.contacts + y.contacts, x.tangents + y.tangents) for x in m1 for y in m2}
    dims = {m.key: m.dim for m in ms}
    for x in m1:
        for y in m2:
            assert dims[(x.contacts + y.contacts, x.tangents + y.tangents)] == x.dim + y.dim


def test_graph_is_the_face_lattice():
    ms = contact_modes(BOX)
    g = ms.graph
    name = {i: ms[i].contacts for i in g.nodes}
    assert {(name[a], name[b]) for a, b in g.edges} == {
        ("00", "0-"),
        ("00", "-0"),
        ("0-", "--"),
        ("-0", "--"),
    }
    friction = contact_modes(BOX, friction=True)
    letters = friction.letters()
    edges = {(letters[a], letters[b]) for a, b in friction.graph.edges}
    assert ("ff", "rr") in edges and ("fs", "rs") in edges and ("rr", "ss") not in edges
    assert friction.adjacency().number_of_edges() == friction.graph.number_of_edges()


def test_graph_of_decoupled_bodies_is_the_product_lattice():
    from apo_sym.modes.modeset import _hasse_edges

    box = contact_modes(BOX, friction=True)
    rows = [[*r, 0, 0, 0] for r in box.rows] + [[0, 0, 0, *r] for r in box.rows]
    tangents = [[*t, 0, 0, 0] for t in box.tangent_rows] + [[0, 0, 0, *t] for t in box.tangent_rows]
    ms = enumerate_modes(rows, tangents, feasible="ge")
    assert len(ms) == 100 and len(ms._product.blocks) == 2
    assert set(ms.graph.edges) == set(_hasse_edges(ms.modes, 1))
    partial = enumerate_modes(rows, tangents, feasible="ge", include_zero=False)
    assert set(partial.graph.edges) == set(_hasse_edges(partial.modes, 1))


def test_a_wrong_witness_is_refused():
    from dataclasses import replace

    import numpy as np

    from apo_sym.errors import VerificationError
    from apo_sym.modes._blocks import Block
    from apo_sym.modes._witnesses import check_block

    ms = contact_modes(BOX, friction=True)
    rows = [integer_row(r) for r in ms.rows]
    tangents = [integer_row(t) for t in ms.tangent_rows]
    kept = np.array([[c == "0" for c in m.contacts] for m in ms])
    signs = np.array([[t[0] if t else 0 for t in m.tangents] for m in ms], dtype=np.int8)
    block = Block(kept, signs, np.array([m.dim for m in ms]), np.array([m.witness for m in ms]))
    check_block(block, rows, tangents, 1)
    with pytest.raises(VerificationError, match="realises another mode"):
        y = block.y.copy()
        y[1] = (0, 1, 0)
        check_block(replace(block, y=y), rows, tangents, 1)
    with pytest.raises(VerificationError, match="twice"):
        check_block(block.take(np.array([0, 0])), rows, tangents, 1)
    with pytest.raises(VerificationError, match="infeasible"):
        y = block.y.copy()
        y[0] = (0, -1, 0)
        check_block(replace(block, y=y), rows, tangents, 1)
    with pytest.raises(InvalidInputError, match="include_zero"):
        enumerate_modes([[1, 0]], include_zero=None)
    # a lifted witness is checked again when its mode is built
    broken = replace(ms._product, shift=np.array([0, 1, 0]))
    with pytest.raises(VerificationError, match="does not realise"):
        list(replace(ms, _product=broken))
