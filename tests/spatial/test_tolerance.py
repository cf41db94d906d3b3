"""The spatial tolerance model: measured (float) configurations read as their exact states.

Every expected answer is the exact classifier's on the unperturbed configuration (or
the planar classifier's, through ``planar_to_spatial``), never a literal state name.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import apo_sym
from apo_sym import State
from apo_sym.errors import InvalidInputError
from apo_sym.spatial import (
    DEFAULT_SPATIAL_TOLERANCE,
    SPATIAL_BAND,
    classify,
    decide_batch,
    decide_configuration,
    planar_to_spatial,
    unit_plucker_rows,
)

from ..support.spatial_floats import (
    answer,
    arrays,
    embed,
    exact_answer,
    measured,
    pairs,
    permuted,
    planar_witnesses,
    rotation,
    witness_lines,
    witnesses,
)
from ..support.spatial_strategies import embedded_planar

INDICES = [i for i, w in enumerate(witnesses()) if w]  # every state but S (no contact)
WITNESSES = [witnesses()[i] for i in INDICES]
LINES = [witness_lines()[i] for i in INDICES]
SCALES = [1.0, 25.4, 0.001, 0.1, 1e-6, 1e6]


def _exact_value(contacts) -> list:
    """The same contacts with the floats' exact binary values."""
    return [(tuple(map(Fraction, p)), tuple(map(Fraction, n))) for p, n in contacts]


# ---------------------------------------------------------------- the four cases


@pytest.mark.parametrize("index", range(len(WITNESSES)))
def test_a_witness_with_1e9_noise_keeps_its_state(index):
    rng = np.random.default_rng(index)
    for _ in range(3):
        contacts, perm = measured(WITNESSES[index], rng)
        sig, closed, closed_t = exact_answer(WITNESSES[index])
        assert answer(classify(contacts)) == (sig, permuted(closed, perm), permuted(closed_t, perm))


@pytest.mark.parametrize("index", range(len(WITNESSES)))
def test_a_witness_in_decimetres_keeps_its_state(index):
    contacts = [(tuple(0.1 * x for x in p), tuple(0.1 * x for x in n)) for p, n in WITNESSES[index]]
    assert answer(classify(contacts)) == exact_answer(WITNESSES[index])


def test_the_planar_a1_pair_embedded_at_z0_is_planar_a1():
    planar = [((0.0, 0.0), (0.0, 1.0)), ((3.0, 0.0), (1e-12, 1.0))]
    assert apo_sym.classify(planar).state is State.A1
    assert classify(embed(planar)).signature == planar_to_spatial("A1").signature


def test_a_box_with_normals_1e9_off_vertical_is_the_exact_box():
    box = [((0, 0, 0), (0, 0, 1)), ((2, 0, 0), (0, 0, 1)), ((0, 2, 0), (0, 0, 1))]
    measured_box = [
        ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
        ((2.0, 0.0, 0.0), (1e-9, 0.0, 1.0)),
        ((0.0, 2.0, 0.0), (0.0, 1e-9, 1.0)),
    ]
    assert answer(classify(measured_box)) == exact_answer(tuple(box))
    assert classify(measured_box, tol=0).signature != classify(box).signature


# ---------------------------------------------------------------- property tests


@given(
    index=st.integers(0, len(WITNESSES) - 1),
    seed=st.integers(0, 2**32 - 1),
    scale=st.sampled_from(SCALES) | st.floats(1e-6, 1e6),
    lines=st.booleans(),
)
def test_witnesses_rotated_rescaled_and_noisy_keep_their_state(index, seed, scale, lines):
    exact = LINES[index] if lines else WITNESSES[index]
    contacts, perm = measured(exact, np.random.default_rng(seed), scale=scale)
    sig, closed, closed_t = exact_answer(exact)
    assert answer(classify(contacts)) == (sig, permuted(closed, perm), permuted(closed_t, perm))


@pytest.mark.parametrize(("name", "planar"), planar_witnesses())
def test_planar_witnesses_embedded_agree_with_the_planar_classifier(name, planar):
    rng = np.random.default_rng(len(planar))
    expected = planar_to_spatial(apo_sym.classify(planar).name).signature
    assert apo_sym.classify(planar).name == name
    assert classify(embed(planar)).signature == expected
    for _ in range(5):  # anywhere in space, perturbed well within the tolerance of both
        rot = rotation(rng)
        size = max((abs(x) for p, _ in planar for x in p), default=0.0)
        noisy = [
            (tuple(x + 1e-11 * (abs(x) + size) * rng.standard_normal() for x in p), n)
            for p, n in planar
        ]
        assert apo_sym.classify(noisy).name == name
        assert classify(embed(noisy, rot)).signature == expected


@given(state=st.sampled_from(list(State)).flatmap(embedded_planar))
def test_embedded_planar_configurations_as_floats_agree_with_the_planar_classifier(state):
    floats = [(tuple(map(float, p)), tuple(map(float, n))) for p, n in state]
    planar = [((p[0], p[1]), (n[0], n[1])) for p, n in floats]
    names = {apo_sym.classify(planar, tol=t).name for t in (1e-8, 1e-6, 1e-4)}
    # the two models measure a near-degeneracy by different (equivalent) quantities, so
    # they are compared where no planar test is within a factor 100 of the tolerance
    assume(len(names) == 1)
    expected = planar_to_spatial(names.pop()).signature
    p, n = arrays(floats)
    if decide_batch(p[None], n[None], tol=1e-6).exactly_decided.size:  # undecided by floats
        expected = classify(floats, tol=0).signature
    assert classify(floats, tol=1e-6).signature == expected


@given(
    m=st.integers(1, 8),
    seed=st.integers(0, 2**32 - 1),
    half=st.booleans(),
)
def test_exact_and_float_input_of_the_same_value_agree_on_grids(m, seed, half):
    rng = np.random.default_rng(seed)
    points = rng.integers(-3, 4, size=(m, 3)) / (2 if half else 1)
    normals = rng.integers(-1, 2, size=(m, 3))
    normals[(normals == 0).all(axis=1)] = (0, 0, 1)
    floats = pairs(points.astype(float), normals.astype(float))
    assert answer(classify(floats)) == answer(classify(_exact_value(floats)))


# ---------------------------------------------------------------- exactness and tol


def test_exact_input_stays_exact_and_ignores_tol():
    exact = WITNESSES[40]
    for tol in (0, 1e-3, 0.5):
        r = classify(exact, tol=tol)
        assert r.exact and answer(r) == exact_answer(exact)
    sympy = pytest.importorskip("sympy")
    as_sympy = [(tuple(sympy.Rational(x) for x in p), n) for p, n in exact]
    assert answer(classify(as_sympy, tol=0.5)) == exact_answer(exact)


def test_tol_zero_is_the_exact_decision_at_the_binary_values():
    rng = np.random.default_rng(7)
    for exact in WITNESSES[::7]:
        contacts, _ = measured(exact, rng)
        r = classify(contacts, tol=0)
        assert not r.exact
        assert answer(r) == answer(classify(_exact_value(contacts)))


@pytest.mark.parametrize("tol", [-1e-9, 1.0, math.nan, "x", 1e-13, True])
def test_an_invalid_tolerance_is_refused(tol):
    with pytest.raises(InvalidInputError):
        classify([((0.0, 0.0, 0.0), (0.0, 0.0, 1.0))], tol=tol)
    with pytest.raises(InvalidInputError):
        classify([((0, 0, 0), (0, 0, 1))], tol=tol)  # validated for exact input too


def test_within_tol_counts_as_degenerate_and_beyond_the_band_as_not():
    tol = 1e-6
    exact = [((0, 0, 0), (0, 0, 1)), ((1, 0, 0), (0, 0, 1))]

    def tilted(angle):
        return [((0.0, 0.0, 0.0), (0.0, 0.0, 1.0)), ((1.0, 0.0, 0.0), (math.sin(angle), 0, 1))]

    assert classify(tilted(0.5 * tol), tol=tol).signature == classify(exact).signature
    far = classify(tilted(2 * SPATIAL_BAND * tol), tol=tol)
    assert far.signature == classify(tilted(2 * SPATIAL_BAND * tol), tol=0).signature
    assert far.signature != classify(exact).signature


def test_a_quantity_in_the_band_is_decided_exactly_never_guessed():
    tol = 1e-6
    angle = 2 * tol  # the sine of the normals' angle lies in (tol, SPATIAL_BAND · tol]
    contacts = [((0.0, 0.0, 0.0), (0.0, 0.0, 1.0)), ((1.0, 0.0, 0.0), (math.sin(angle), 0, 1))]
    p = np.array([[c[0] for c in contacts]])
    n = np.array([[c[1] for c in contacts]])
    assert decide_batch(p, n, tol=tol).exactly_decided.tolist() == [0]
    assert decide_configuration(p[0].tolist(), n[0].tolist(), tol).undecided
    assert answer(classify(contacts, tol=tol)) == answer(classify(_exact_value(contacts)))


def test_the_closed_contacts_of_a_clamp_within_tol():
    # two opposed contacts on one line (a clamp): both closed, even 1e-9 apart
    clamp = [((0.0, 0.0, 0.0), (0.0, 0.0, 1.0)), ((1e-9, 0.0, 5.0), (1e-9, 0.0, -1.0))]
    exact = [((0, 0, 0), (0, 0, 1)), ((0, 0, 5), (0, 0, -1))]
    assert answer(classify(clamp)) == exact_answer(tuple(exact))
    assert classify(clamp).maintained == (0, 1)


# ---------------------------------------------------------------- normalisation


@pytest.mark.parametrize("k", [-1000, -60, -1, 1, 60, 1000])
def test_power_of_two_scalings_give_bit_identical_rows(k):
    rng = np.random.default_rng(k & 0xFFFF)
    p = rng.uniform(-3, 3, size=(5, 3))
    n = rng.uniform(-1, 1, size=(5, 3))
    base = unit_plucker_rows(p.tolist(), n.tolist())
    assert unit_plucker_rows(np.ldexp(p, k).tolist(), np.ldexp(n, -k).tolist()) == base


def test_the_default_tolerance_is_documented_as_not_the_planar_one():
    from apo_sym.core import DEFAULT_TOLERANCE

    assert DEFAULT_SPATIAL_TOLERANCE == 1e-6 != DEFAULT_TOLERANCE


def test_an_exact_coordinate_too_large_for_a_float_is_decided_exactly():
    contacts = [((10**400, 0, 0), (0, 0, 1)), ((0.5, 0.0, 0.0), (0.0, 0.0, 1.0))]
    assert answer(classify(contacts)) == answer(classify(_exact_value(contacts)))
