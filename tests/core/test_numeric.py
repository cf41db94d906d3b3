"""The numeric batch classifier: agreement with the exact one, tolerances, errors."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from apo_sym import InvalidContactError, InvalidInputError, classify, classify_batch
from apo_sym.core import (
    DEFAULT_TOLERANCE,
    STATE_CODES,
    classify_batch_codes,
    decide_batch,
    decide_exactly,
)

from ..support.cases import WITNESSES
from ..support.strategies import any_configuration


def as_arrays(configs, m=None):
    """Pad configurations of floats with NaN contacts into (N, m, 2) arrays."""
    m = max((len(c) for c in configs), default=0) if m is None else m
    points = np.full((len(configs), m, 2), np.nan)
    normals = np.full((len(configs), m, 2), np.nan)
    for k, config in enumerate(configs):
        for j, (p, n) in enumerate(config):
            points[k, j], normals[k, j] = [float(x) for x in p], [float(x) for x in n]
    return points, normals


def exact_of_floats(points, normals):
    """Exact decision of each configuration's floats (Fraction(float) is exact)."""
    out = []
    for p, n in zip(points, normals, strict=True):
        here = ~np.isnan(p).any(axis=1)
        out.append(decide_exactly(p[here], n[here]).state.value)
    return np.array(out)


# --- (a) exact configurations of all states, converted to floats --------------------------


# The per-state test of (a) shares its generated configurations with the cdd check:
# see tests/test_decision.py::test_every_state_exactly_by_cdd_and_as_floats.


@settings(max_examples=15)
@given(st.lists(any_configuration, min_size=1, max_size=6))
def test_a_padded_batch_classifies_each_configuration(configs):
    names = classify_batch(*as_arrays(configs, m=9 if max(map(len, configs)) <= 9 else None))
    assert names.tolist() == [classify(c).name for c in configs]


def test_hand_witnesses_as_floats():
    names = [name for name, c in WITNESSES.items()]
    got = classify_batch(*as_arrays(list(WITNESSES.values())))
    assert got.tolist() == names


# --- (b) random float configurations against the exact classification of the same floats ---


@pytest.mark.parametrize("m", range(1, 7))
def test_random_generic_floats_agree_with_exact(m):
    rng = np.random.default_rng(100 + m)
    points = rng.normal(scale=3.0, size=(600, m, 2))
    normals = rng.normal(size=(600, m, 2))
    assert (classify_batch(points, normals) == exact_of_floats(points, normals)).all()


@pytest.mark.parametrize("m", range(1, 7))
def test_random_grid_floats_agree_with_exact(m):
    # Coarse binary grids: exactly degenerate floats (parallel, opposed, concurrent) are common.
    rng = np.random.default_rng(200 + m)
    points = rng.integers(-4, 5, size=(600, m, 2)) / 4.0
    normals = rng.integers(-2, 3, size=(600, m, 2)) / 2.0
    normals[(normals == 0).all(axis=2)] = (0.0, 1.0)
    points[:, : m // 2] *= 7.0  # mixed scales
    got = classify_batch(points, normals)
    assert (got == exact_of_floats(points, normals)).all()


# --- tolerance --------------------------------------------------------------------------------


@given(contacts=any_configuration, scale=st.sampled_from([1e-6, 1e-3, 1.0, 1e3, 1e6]))
def test_scale_and_translation_do_not_matter(contacts, scale):
    points, normals = as_arrays([contacts])
    before = classify_batch(points, normals)
    moved = points * scale + np.array([1e3, -2e3]) * scale
    assert (classify_batch(moved, normals * scale) == before).all()


def spread_out(contacts):
    """Slide each contact along its normal (same row, same state) so the points spread."""
    return [
        ((px + (j + 1) * nx, py + (j + 1) * ny), (nx, ny))
        for j, ((px, py), (nx, ny)) in enumerate(contacts)
    ]


@pytest.mark.parametrize("name", ["C", "E", "C1", "D", "C2", "C3", "A1", "E1", "D1", "E2", "D3"])
def test_within_tolerance_of_a_degeneracy_is_degenerate(name):
    rng = np.random.default_rng(5)
    assert classify(spread_out(WITNESSES[name])).name == name
    points, normals = as_arrays([spread_out(WITNESSES[name])] * 200)

    def shaken(size):
        return (
            points + rng.uniform(-1, 1, size=points.shape) * size,
            normals + rng.uniform(-1, 1, size=normals.shape) * size,
        )

    assert (classify_batch(*shaken(DEFAULT_TOLERANCE * 1e-2)) == name).all()
    # Far outside the tolerance the same kind of perturbation breaks the degeneracy,
    # and the numeric state is the exact state of the perturbed floats.
    big = shaken(1e-3)
    assert (classify_batch(*big) != name).all()
    assert (classify_batch(*big) == exact_of_floats(*big)).all()


def test_tolerance_is_a_parameter():
    points = np.array([[[0.0, 0.0], [1.0, 1e-6]]])
    normals = np.array([[[0.0, 1.0], [0.0, 1.0]]])  # two table contacts, one 1e-6 high
    assert classify_batch(points, normals, tol=1e-3).tolist() == ["A1"]
    assert classify_batch(points, normals).tolist() == ["A1"]
    tilted = np.array([[[0.0, 1.0], [1e-6, 1.0]]])  # normals 1e-6 rad apart
    assert classify_batch(points, tilted, tol=1e-3).tolist() == ["A1"]
    assert classify_batch(points, tilted).tolist() == ["B"]
    assert classify([((0.0, 0.0), (0.0, 1.0)), ((1.0, 1e-6), (1e-6, 1.0))], tol=1e-3).name == "A1"


def test_undecided_patterns_are_decided_exactly():
    # A large tolerance makes inconsistent sign patterns common; each still gets the
    # exact state of its floats, and all codes are states.
    rng = np.random.default_rng(0)
    points, normals = rng.normal(size=(3000, 3, 2)), rng.normal(size=(3000, 3, 2))
    d = decide_batch(points, normals, tol=0.05)
    assert d.exactly_decided.size > 0
    for k in d.exactly_decided:
        exact = decide_exactly(points[k], normals[k])
        assert STATE_CODES[d.codes[k]] is exact.state
        assert tuple(np.flatnonzero(d.maintained[k])) == exact.maintained
        assert tuple(np.flatnonzero(d.maintained_by_translations[k])) == (
            exact.maintained_by_translations
        )
    assert (classify_batch_codes(points, normals, tol=0.05) == d.codes).all()
    assert decide_batch(points, normals).exactly_decided.size == 0


# --- outputs ----------------------------------------------------------------------------------


def test_codes_and_masks():
    points, normals = as_arrays(list(WITNESSES.values()))
    codes = classify_batch_codes(points, normals)
    assert codes.dtype == np.int8
    assert [STATE_CODES[c].value for c in codes] == list(WITNESSES)
    d = decide_batch(points, normals)
    for k, contacts in enumerate(WITNESSES.values()):
        exact = classify(contacts)
        assert tuple(np.flatnonzero(d.maintained[k])) == exact.maintained
        assert tuple(np.flatnonzero(d.maintained_by_translations[k])) == (
            exact.maintained_by_translations
        )


def test_empty_batches():
    assert classify_batch(np.zeros((0, 3, 2)), np.zeros((0, 3, 2))).shape == (0,)
    assert classify_batch(np.zeros((2, 0, 2)), np.zeros((2, 0, 2))).tolist() == ["S", "S"]
    all_nan = np.full((1, 2, 2), np.nan)
    assert classify_batch(all_nan, all_nan).tolist() == ["S"]


def test_integer_arrays_are_accepted():
    assert classify_batch([[[0, 0], [3, 0]]], [[[0, 1], [0, 1]]]).tolist() == ["A1"]


def test_float_classification_carries_exact_cones_of_the_floats():
    r = classify([((0.0, 0.0), (0.0, 1.0)), ((0.1, 0.0), (0.0, 1.0))])
    assert r.name == "A1" and not r.exact
    assert r.astar.face_dims == (1, 2, 3) and r.translations.face_dims == (1, 2)


# --- errors -----------------------------------------------------------------------------------

GOOD = np.zeros((2, 2, 2)) + np.array([0.0, 1.0])


@pytest.mark.parametrize(
    ("points", "normals", "error", "message"),
    [
        (np.zeros((2, 2)), np.zeros((2, 2)), InvalidInputError, r"shape \(N, m, 2\)"),
        (np.zeros((2, 2, 3)), np.zeros((2, 2, 3)), InvalidInputError, r"shape \(N, m, 2\)"),
        (np.zeros((2, 2, 2)), np.zeros((2, 3, 2)), InvalidInputError, "same shape"),
        (np.zeros((2, 2, 2), dtype=complex), GOOD, InvalidInputError, "real float array"),
        (np.array([[["a", "b"]]]), GOOD[:1, :1], InvalidInputError, "real float array"),
        ([[[0, 0], [1]]], GOOD, InvalidInputError, r"shape \(N, m, 2\)"),
        (GOOD * [1.0, math.nan], GOOD, InvalidContactError, "configuration 0 contact 0: NaN"),
        (GOOD, GOOD * [math.nan, 1.0], InvalidContactError, "NaN in only some"),
        (GOOD + np.array([math.inf, 0]), GOOD, InvalidContactError, "must be finite"),
        (GOOD, GOOD * 0.0, InvalidContactError, "contact 0: normal must be non-zero"),
    ],
)
def test_bad_arrays_get_a_clear_error(points, normals, error, message):
    with pytest.raises(error, match=message):
        classify_batch(points, normals)


@pytest.mark.parametrize("tol", [-1e-9, 1.0, math.nan, "x"])
def test_bad_tolerance_is_refused(tol):
    with pytest.raises(InvalidInputError, match="tol must be"):
        classify_batch(GOOD, GOOD, tol=tol)


def test_classifications_compare_by_input_and_result():
    exact, again = classify([((0, 0), (0, 1))]), classify([((0, 0), (0, 1))])
    assert exact == again and hash(exact) == hash(again)
    assert exact.astar.face_dims == (2, 3)  # computing the cones changes nothing
    assert exact == classify([((0, 0), (0, 1))])
    assert classify([((0.0, 0.0), (0.0, 1.0))]) != exact  # numeric, not exact
