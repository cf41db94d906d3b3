"""enumeration: cone types, the pair invariants and their lemmas, minimum contacts."""

from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym import STATE_TABLE, Contact, InvalidInputError, State, classify
from apo_sym.core import Signature, signature_of, state_from_face_dims
from apo_sym.proofs.enumeration import (
    ConeType,
    PairInvariants,
    astar_type,
    candidate_invariants,
    census,
    cone_type_of_rows,
    cone_types,
    contact_from_row,
    impossibility_lemmas,
    min_generators,
    needs_contact_at_infinity,
    pair_invariants,
    pair_witnesses,
    search_vectors,
    state_min_contacts,
    t_type,
    type_witnesses,
)

from ..support.strategies import configurations

#: Figure 21 as the issue expects it (an expectation to check, not an input of the code).
EXPECTED_MIN_CONTACTS = {
    0: "S",
    1: "A",
    2: "C C3 A1 B",
    3: "E C1 D C2 E3 D3 B1",
    4: "F E1 D1 E2 D2",
}

small = st.integers(-2, 2).map(Fraction)
any_row = st.tuples(small, small, small)
contact_row = any_row.filter(lambda r: r[0] != 0 or r[1] != 0)


def test_cone_types_counts_and_names():
    assert len(cone_types(2)) == 6 and len(cone_types(3)) == 10
    assert {t.name: t.face_dims for t in cone_types(2)} == {
        "S": (2,),
        "A": (1, 2),
        "B": (0, 1, 2),
        "C": (1,),
        "D": (0, 1),
        "E": (0,),
    }
    assert len({t.face_dims for t in cone_types(3)}) == 10


def test_two_d_type_letters_are_the_state_letters():
    """The letter of a planar state is the type of its translations A* ∩ T."""
    by_faces = {t.face_dims: t.name for t in cone_types(2)}
    for state, info in STATE_TABLE.items():
        if state is not State.F:
            assert by_faces[info.t_face_dims] == state.letter


@pytest.mark.parametrize("n", [2, 3])
def test_type_witnesses_have_their_type_and_fewest_rows(n):
    witnesses = type_witnesses(n)
    assert list(witnesses) == list(cone_types(n))
    for t, rows in witnesses.items():
        assert cone_type_of_rows(rows, n) == t
        assert len(rows) == t.min_generators


def test_cone_type_rejects_impossible_dimensions():
    with pytest.raises(InvalidInputError, match="lineality <= dim <= ambient"):
        ConeType(2, 2, 1)
    with pytest.raises(InvalidInputError, match="lineality <= dim <= ambient"):
        ConeType(2, 0, 3)


@pytest.mark.parametrize("n", [0, -1, True, 2.0])
def test_cone_types_rejects_bad_dimension(n):
    with pytest.raises(InvalidInputError, match="positive int"):
        cone_types(n)


def test_min_generators_rejects_lineality_above_span():
    with pytest.raises(InvalidInputError, match="lineality <= span"):
        min_generators(1, 2)


def test_candidate_set_and_its_partition():
    cands = candidate_invariants()
    assert len(cands) == len(set(cands)) == 34
    impossible = [c for c in cands if impossibility_lemmas(c)]
    realisable = [c for c in cands if not impossibility_lemmas(c)]
    at_infinity = [c for c in realisable if needs_contact_at_infinity(c)]
    states = [c.state for c in realisable if not needs_contact_at_infinity(c)]
    assert (len(impossible), len(realisable), len(at_infinity)) == (12, 22, 4)
    assert sorted(s.value for s in states) == sorted(s.value for s in State)
    assert all(c.state is None for c in at_infinity)  # none of them is in Table 1


def test_excluded_pairs_are_the_papers():
    """A* = T; a half-space bounded by T; a half-plane in T; a 2-D sector in T."""
    pairs = {
        (c.astar_face_dims, c.t_face_dims)
        for c in candidate_invariants()
        if not impossibility_lemmas(c) and needs_contact_at_infinity(c)
    }
    assert pairs == {((2,), (2,)), ((2, 3), (2,)), ((1, 2), (1, 2)), ((0, 1, 2), (0, 1, 2))}


@given(st.lists(any_row, max_size=6))
def test_lemmas_hold_for_arbitrary_rows(rows):
    inv = pair_invariants(rows)
    assert inv in candidate_invariants()
    assert impossibility_lemmas(inv) == ()


@given(st.lists(contact_row, max_size=6))
def test_contact_rows_give_a_state_with_at_least_its_minimum(rows):
    inv = pair_invariants(rows)
    assert not needs_contact_at_infinity(inv)
    assert inv.state is not None
    assert len(rows) >= state_min_contacts(inv.state)


@given(st.lists(any_row, min_size=1, max_size=6))
def test_contact_at_infinity_only_with_a_zero_normal_row(rows):
    if needs_contact_at_infinity(pair_invariants(rows)):
        assert any(r[0] == 0 and r[1] == 0 for r in rows)


@given(st.sampled_from(list(State)).flatmap(configurations))
def test_invariants_agree_with_classify(contacts):
    result = classify(contacts)
    inv = pair_invariants([c.row for c in result.contacts])
    assert inv.state is result.state
    assert inv.rank == result.rank
    assert len(contacts) >= state_min_contacts(result.state)


@given(contact_row)
def test_contact_from_row_realises_the_row(row):
    c = contact_from_row(row)
    assert isinstance(c, Contact) and c.row == row


def test_contact_from_row_rejects_zero_normal():
    with pytest.raises(InvalidInputError, match="zero normal part"):
        contact_from_row((0, 0, 1))


def test_state_minimum_contacts_match_figure_21():
    got: dict[int, list[str]] = {}
    for state in State:
        got.setdefault(state_min_contacts(state), []).append(state.value)
    assert {k: " ".join(v) for k, v in got.items()} == EXPECTED_MIN_CONTACTS


def test_pair_witnesses_are_complete_and_minimal():
    by_inv, by_state = pair_witnesses()
    assert list(by_inv) == [c for c in candidate_invariants() if not impossibility_lemmas(c)]
    for inv, rows in by_inv.items():
        assert pair_invariants(rows) == inv
    assert list(by_state) == list(State)
    for state, rows in by_state.items():
        assert len(rows) == state_min_contacts(state)
        assert classify([contact_from_row(r) for r in rows]).state is state


def test_census_small_corroborates_the_bounds():
    result = census(2)
    vectors = len(search_vectors(3))
    assert result.configurations == 1 + vectors + vectors * (vectors - 1) // 2
    assert all(not impossibility_lemmas(inv) for inv in result.counts)
    assert all(not needs_contact_at_infinity(inv) for inv in result.contact_counts)
    assert set(result.fewest_contacts) == {s for s in State if state_min_contacts(s) <= 2}
    assert all(m == state_min_contacts(s) for s, m in result.fewest_contacts.items())


def test_census_reports_progress():
    calls = []
    census(1, progress=lambda done, total: calls.append((done, total)))
    assert calls == [(27, 27)]


def test_pair_invariants_type_translation():
    inv = PairInvariants(3, 1, 2, 1)
    assert astar_type(inv) == ConeType(3, 0, 2)
    assert t_type(inv).name == "D"
    assert inv.state is State.D2


def test_pair_invariants_are_the_decision_signature():
    """Theorem B's invariants and the decision procedure's signature are one type."""
    assert PairInvariants is Signature
    for inv in candidate_invariants():
        assert inv.astar_face_dims == astar_type(inv).face_dims
        assert inv.t_face_dims == t_type(inv).face_dims
        assert inv.state is state_from_face_dims(inv.astar_face_dims, inv.t_face_dims)
    for state in State:
        assert signature_of(state.info).state is state


def test_core_minimum_contacts_is_the_proved_one():
    """The formula in core.states (used by the transition graph) is Theorem C's bound."""
    assert all(s.info.min_contacts == state_min_contacts(s) for s in State)
