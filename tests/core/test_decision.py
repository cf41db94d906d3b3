"""The compiled exact decision agrees with cddlib's face structure, on every state.

The per-state test also checks the same configurations as floats (numeric path).
"""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym import (
    STATE_TABLE,
    ApoSymError,
    InvalidContactError,
    State,
    classify,
    classify_batch,
)
from apo_sym.core import (
    SIGNATURES,
    decide_rows,
    integer_row_function,
    state_from_signature,
    twist_cones,
)

from ..support.strategies import configurations, rationals


def cdd_signature(contacts):
    """``(R, L, P, Λ)`` read off the exact double description of both cones."""
    astar, trans = twist_cones(contacts)
    sig = (3 - astar.lineality_dim, 3 - astar.dim, 2 - trans.lineality_dim, 2 - trans.dim)
    return sig, tuple(sorted(astar.implicit_equalities)), tuple(sorted(trans.implicit_equalities))


def check_against_cdd(contacts):
    result = classify(contacts)
    signature, maintained, by_translations = cdd_signature(result.contacts)
    assert SIGNATURES[signature] is result.state
    assert result.maintained == maintained
    assert result.maintained_by_translations == by_translations
    assert (result.astar_face_dims, result.t_face_dims) == (
        result.astar.face_dims,
        result.translations.face_dims,
    )


@pytest.mark.parametrize("state", list(State), ids=lambda s: s.value)
@given(data=st.data())
def test_every_state_exactly_by_cdd_and_as_floats(state, data):
    contacts = data.draw(configurations(state))
    check_against_cdd(contacts)
    exact = classify(contacts)
    assert exact.state is state and exact.exact
    # (a) of the numeric agreement: the same configuration converted to floats.
    floats = [((float(px), float(py)), (float(nx), float(ny))) for (px, py), (nx, ny) in contacts]
    numeric = classify(floats)
    assert numeric.state is state and numeric.exact == (not floats)
    assert numeric.maintained == exact.maintained
    assert numeric.maintained_by_translations == exact.maintained_by_translations
    points = np.array([p for p, _ in floats]).reshape(1, -1, 2)
    normals = np.array([n for _, n in floats]).reshape(1, -1, 2)
    assert classify_batch(points, normals).tolist() == [state.value]


def test_decision_matches_cdd_on_random_grid_configurations():
    # Small integer coordinates: most configurations are degenerate in some way.
    rng = np.random.default_rng(7)
    seen = set()
    for _ in range(300):
        m = int(rng.integers(0, 7))
        points = rng.integers(-2, 3, size=(m, 2)).tolist()
        normals = rng.integers(-2, 3, size=(m, 2)).tolist()
        contacts = [(p, n) for p, n in zip(points, normals, strict=True) if any(n)]
        check_against_cdd(contacts)
        seen.add(classify(contacts).state)
    assert len(seen) >= 12


def test_signatures_are_the_18_states_one_to_one():
    assert len(SIGNATURES) == len(STATE_TABLE) == 18
    assert set(SIGNATURES.values()) == set(State)
    for signature, state in SIGNATURES.items():
        r, lin, p, lin_n = signature
        assert 0 <= lin <= r <= 3 and 0 <= lin_n <= p <= min(r, 2)
        assert state_from_signature(signature) is state


def test_unrealisable_signature_is_refused():
    # Rows spanning exactly T's complement: would need a contact at infinity.
    with pytest.raises(ApoSymError, match=r"signature \(1, 0, 0, 0\) belongs to no"):
        state_from_signature((1, 0, 0, 0))


@given(st.tuples(rationals, rationals, rationals, rationals))
def test_integer_row_is_a_positive_multiple_of_the_row(values):
    px, py, nx, ny = values
    exact = (nx, ny, px * ny - py * nx)
    parts = [v for x in values for v in (x.numerator, x.denominator)]
    ints = integer_row_function()(*parts)
    assert all(isinstance(v, int) for v in ints)
    factor = Fraction(px.denominator * py.denominator * nx.denominator * ny.denominator)
    assert tuple(Fraction(v) for v in ints) == tuple(factor * e for e in exact)


def test_decide_rows_reports_circuits():
    # Three concurrent normals positively spanning the plane (E): all kept closed.
    d = decide_rows([(1, 0, 0), (0, 1, 0), (-1, -1, 0)])
    assert d.state is State.E and d.maintained == (0, 1, 2)
    # A fourth contact off the centre: E1, the rotation is only one way.
    d = decide_rows([(1, 0, 0), (0, 1, 0), (-1, -1, 0), (1, 0, 1)])
    assert d.state is State.E1 and d.signature == (3, 2, 2, 2)


@pytest.mark.parametrize("row", [(0, 0, 1), (0, 0, 0), (0, 0, -5)])
def test_many_row_route_refuses_rows_without_a_normal(row):
    """The LP route (used above the quadruple limit) guards like decide_rows."""
    from apo_sym.core.decision import EXACT_QUADRUPLE_LIMIT, decide_rows_lp

    rows = [(0, 1, k) for k in range(EXACT_QUADRUPLE_LIMIT + 1)] + [row]
    with pytest.raises(InvalidContactError, match="zero normal part"):
        decide_rows_lp([row])
    with pytest.raises(InvalidContactError, match="zero normal part"):
        decide_rows(rows)
