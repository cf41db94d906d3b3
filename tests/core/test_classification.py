"""classify: every state from generated geometry, the laws, and the error paths."""

import math
from fractions import Fraction

import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from apo_sym import Classification, Contact, InexactInputError, InvalidContactError, State, classify
from apo_sym.core import DEFAULT_TOLERANCE
from apo_sym.exact import as_rational

from ..support.cases import WITNESSES
from ..support.geometry import move_contact
from ..support.strategies import any_configuration, configurations, rigid_motions


@pytest.mark.parametrize("name", list(WITNESSES))
def test_hand_witnesses(name):
    result = classify(WITNESSES[name])
    assert result.name == name
    info = result.state.info
    assert (result.rank, result.astar_face_dims, result.t_face_dims) == (
        info.rank,
        info.astar_face_dims,
        info.t_face_dims,
    )


def test_witness_catalogue_covers_every_state():
    assert set(WITNESSES) == {s.value for s in State}


@pytest.mark.parametrize("state", list(State), ids=lambda s: s.value)
@given(data=st.data())
def test_generated_configurations_classify_to_their_state(state, data):
    contacts = data.draw(configurations(state))
    assert classify(contacts).state is state


def test_result_carries_generators_and_maintained_contacts():
    # A block pressed between two parallel plates (C3): rotation one way plus sliding.
    r = classify([((0, 0), (0, 1)), ((1, 1), (0, -1)), ((0, 0), (0, 1))])
    assert isinstance(r, Classification) and r.exact and str(r) == "C3"
    assert r.translations.lines == ((1, 0, 0),)
    assert r.maintained == () and r.maintained_by_translations == (0, 1, 2)
    # Two opposed contacts on one line (C): both are kept by every motion.
    assert classify(WITNESSES["C"]).maintained == (0, 1)


def test_empty_configuration_is_S_with_the_whole_space():
    r = classify(iter([]))
    assert r.state is State.S and r.astar.lineality_dim == 3 and r.translations.dim == 2


def test_sympy_and_fraction_coordinates():
    a = classify([((sp.Rational(1, 2), 0), (0, 1)), ((Fraction(5, 2), 0), (0, sp.Integer(2)))])
    assert a.name == "A1"


# --- laws -------------------------------------------------------------------------------


@given(contacts=any_configuration, motion=rigid_motions(mirror=True))
def test_invariant_under_rigid_motions_and_mirrors(contacts, motion):
    moved = [move_contact(c, *motion) for c in contacts]
    assert classify(moved).state is classify(contacts).state


@given(contacts=any_configuration, data=st.data())
def test_invariant_under_permutation(contacts, data):
    order = data.draw(st.permutations(range(len(contacts))))
    before = classify(contacts)
    after = classify([contacts[i] for i in order])
    assert after.state is before.state
    assert set(after.maintained) == {order.index(i) for i in before.maintained}


@given(contacts=any_configuration)
def test_flipping_every_normal_keeps_the_state(contacts):
    flipped = [(p, (-n[0], -n[1])) for p, n in contacts]
    assert classify(flipped).state is classify(contacts).state


@given(contacts=any_configuration, extra=st.data())
def test_adding_a_contact_never_enlarges_the_cone(contacts, extra):
    more = contacts + extra.draw(configurations(State.A, extras=False))
    old, new = classify(contacts), classify(more)
    for big, small in ((old.astar, new.astar), (old.translations, new.translations)):
        for g in small.lines:
            assert big.contains(g) and big.contains(tuple(-v for v in g))
        for g in small.rays:
            assert big.contains(g)
    assert new.astar.dim <= old.astar.dim and new.translations.dim <= old.translations.dim


# --- errors -----------------------------------------------------------------------------


def test_floats_are_refused_by_the_exact_classifier():
    # Floats never enter exact arithmetic: they go to the numeric classifier, which says so.
    r = classify([((0, 0), (0, 1)), ((0.5, 0), (0, 1))])
    assert r.name == "A1" and not r.exact and r.tol == DEFAULT_TOLERANCE
    assert r.contacts[0].exact and not r.contacts[1].exact  # each contact as validated
    with pytest.raises(InexactInputError, match="float"):
        as_rational(0.5, "coordinate")


@pytest.mark.parametrize(
    ("contacts", "message"),
    [
        ([((0, 0), (0, 0))], "normal must be non-zero"),
        ([((math.nan, 0), (0, 1))], "must be finite"),
        ([((0, 0), (math.inf, 1))], "must be finite"),
        ([((0, 0, 0), (0, 1))], "2 coordinates"),
        ([((0, "x"), (0, 1))], "must be a number"),
        ([(0, 0)], "pair of numbers"),
        (None, "iterable of contacts"),
    ],
)
def test_bad_input_gets_a_clear_error(contacts, message):
    with pytest.raises(InvalidContactError, match=message):
        classify(contacts)


def test_contacts_may_be_contact_objects():
    assert classify([Contact((0, 0), (0, 1))]).name == "A"
