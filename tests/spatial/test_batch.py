"""The spatial batch classifier: agreement with ``spatial.classify``, the compiled kernel
against the reference, inputs never modified, validation."""

from __future__ import annotations

import numpy as np
import pytest

from apo_sym.errors import InvalidContactError, InvalidInputError
from apo_sym.spatial import (
    DEFAULT_SPATIAL_TOLERANCE,
    SPATIAL_STATE_CODES,
    active_spatial_backend,
    batch,
    classify,
    classify_batch,
    classify_batch_codes,
    decide_batch,
)

from ..support.spatial_floats import answer, exact_answer, rotation, witness_lines, witnesses

COMPILED = active_spatial_backend() == "compiled"
needs_kernel = pytest.mark.skipif(not COMPILED, reason="spatial kernel not built")
FIELDS = (
    "codes",
    "signatures",
    "maintained",
    "maintained_by_translations",
    "exactly_decided",
)


def grid(rng: np.random.Generator, count: int, m: int, absent: float = 0.0):
    """Integer points in [-3, 3]³, normals in {-1, 0, 1}³; some contacts absent (NaN)."""
    p = rng.integers(-3, 4, size=(count, m, 3)).astype(float)
    n = rng.integers(-1, 2, size=(count, m, 3)).astype(float)
    n[(n == 0).all(axis=2)] = (0.0, 0.0, 1.0)
    if absent:
        gone = rng.random((count, m)) < absent
        p[gone], n[gone] = np.nan, np.nan
    return p, n


def rotated(rng: np.random.Generator, p: np.ndarray, n: np.ndarray):
    rot = np.array([rotation(rng) for _ in range(len(p))])
    return np.einsum("kij,kmj->kmi", rot, p), np.einsum("kij,kmj->kmi", rot, n)


def straddling(rng: np.random.Generator, p: np.ndarray, n: np.ndarray, tol: float):
    """Grids moved by multiples of tol around the thresholds (tol, the band's end)."""
    steps = np.array([-8, -4, -2, -1, -0.5, 0, 0.5, 1, 2, 4, 8]) * tol
    size = np.nan_to_num(np.abs(p)).max(axis=(1, 2), initial=0.0)[:, None, None]
    return p + rng.choice(steps, size=p.shape) * size, n + rng.choice(steps, size=n.shape)


def contacts_of(p: np.ndarray, n: np.ndarray) -> list:
    here = ~np.isnan(p).any(axis=1)
    return [(tuple(a), tuple(b)) for a, b in zip(p[here].tolist(), n[here].tolist(), strict=True)]


def slots(mask: np.ndarray, p: np.ndarray) -> frozenset[int]:
    """Indices among the present contacts of the slots set in *mask*."""
    here = np.flatnonzero(~np.isnan(p).any(axis=1))
    return frozenset(int(i) for i, j in enumerate(here) if mask[j])


def assert_agrees_with_classify(p, n, tol):
    d = decide_batch(p, n, tol=tol)
    names = classify_batch(p, n, tol=tol)
    for k in range(len(p)):
        r = classify(contacts_of(p[k], n[k]), tol=tol)
        got = (
            tuple(int(x) for x in d.signatures[k]),
            slots(d.maintained[k], p[k]),
            slots(d.maintained_by_translations[k], p[k]),
        )
        assert (tuple(r.signature), *answer(r)[1:]) == got
        assert names[k] == r.state.name == SPATIAL_STATE_CODES[d.codes[k]].name


# ---------------------------------------------------------------- agreement with classify


@pytest.mark.parametrize("m", [0, 1, 2, 3, 4, 5, 6, 7, 9, 12])
def test_the_batch_agrees_with_classify_on_grids_rotations_and_straddling_values(m):
    rng = np.random.default_rng(100 + m)
    p, n = grid(rng, 40, m, absent=0.2)
    assert_agrees_with_classify(p, n, DEFAULT_SPATIAL_TOLERANCE)
    assert_agrees_with_classify(*rotated(rng, p, n), DEFAULT_SPATIAL_TOLERANCE)
    for tol in (1e-6, 1e-3):
        assert_agrees_with_classify(*straddling(rng, *rotated(rng, p, n), tol), tol)


def test_integer_grids_as_floats_give_the_exact_answers():
    rng = np.random.default_rng(3)
    for m in (1, 2, 4, 6, 8):
        p, n = grid(rng, 60, m, absent=0.1)
        d = decide_batch(p, n)
        assert d.exactly_decided.size == 0  # nothing near a degeneracy: the floats decide
        for k in range(len(p)):
            exact = tuple(
                (tuple(map(int, a)), tuple(map(int, b))) for a, b in contacts_of(p[k], n[k])
            )
            got = (d.signatures[k].tolist(), slots(d.maintained[k], p[k]))
            sig, closed, _ = exact_answer(exact)
            assert got == (list(sig), closed)


def test_the_witnesses_in_one_batch():
    ws = [w for w in witnesses() + witness_lines() if w]
    m = max(len(w) for w in ws)
    p = np.full((len(ws), m, 3), np.nan)
    n = np.full((len(ws), m, 3), np.nan)
    for k, w in enumerate(ws):
        p[k, : len(w)] = [c[0] for c in w]
        n[k, : len(w)] = [c[1] for c in w]
    p, n = rotated(np.random.default_rng(5), p * 0.1, n)
    d = decide_batch(p, n)
    assert [tuple(s) for s in d.signatures.tolist()] == [tuple(exact_answer(w)[0]) for w in ws]


def test_tol_zero_decides_every_configuration_exactly():
    rng = np.random.default_rng(9)
    p, n = rotated(rng, *grid(rng, 12, 4, absent=0.2))
    d = decide_batch(p, n, tol=0)
    assert d.exactly_decided.tolist() == list(range(12))
    for k in range(12):
        signature = answer(classify(contacts_of(p[k], n[k]), tol=0))[0]
        assert tuple(signature) == tuple(d.signatures[k].tolist())


# ---------------------------------------------------------------- kernel and reference


def assert_compiled_equals_reference(p, n, tol, workers=1):
    a = decide_batch(p, n, tol=tol, backend="compiled", workers=workers)
    b = decide_batch(p, n, tol=tol, backend="reference")
    for field in FIELDS:
        assert np.array_equal(getattr(a, field), getattr(b, field)), field


@needs_kernel
@pytest.mark.parametrize("m", [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 20])
def test_the_kernel_equals_the_reference(m):
    rng = np.random.default_rng(m)
    p, n = grid(rng, 30, m, absent=0.25)
    assert_compiled_equals_reference(p, n, 1e-6)
    assert_compiled_equals_reference(*rotated(rng, p, n), 1e-6, workers=3)
    for tol in (1e-9, 1e-6, 0.05):
        assert_compiled_equals_reference(*straddling(rng, p, n, tol), tol, workers=2)


@needs_kernel
@pytest.mark.parametrize("exponent", [-1070, -1022, -900, -300, 0, 300, 900, 1000])
def test_the_kernel_equals_the_reference_at_any_magnitude(exponent):
    rng = np.random.default_rng(exponent & 0xFFFF)
    p, n = rotated(rng, *grid(rng, 25, 5, absent=0.2))
    with np.errstate(over="ignore", under="ignore"):
        p, n = np.ldexp(p, exponent), np.ldexp(n, -exponent // 2)
    assert_compiled_equals_reference(p, n, 1e-6)


@needs_kernel
def test_threads_change_nothing():
    rng = np.random.default_rng(1)
    p, n = rotated(rng, *grid(rng, 2000, 6, absent=0.1))
    one = decide_batch(p, n, workers=1)
    for workers in (2, 3, 7):
        other = decide_batch(p, n, workers=workers)
        assert all(np.array_equal(getattr(one, f), getattr(other, f)) for f in FIELDS)


def test_many_slots_fall_back_to_the_reference():
    rng = np.random.default_rng(2)
    p, n = grid(rng, 2, 6)
    wide_p = np.full((2, 130, 3), np.nan)
    wide_n = np.full((2, 130, 3), np.nan)
    wide_p[:, 100:106], wide_n[:, 100:106] = p, n
    d = decide_batch(wide_p, wide_n)
    assert np.array_equal(d.signatures, decide_batch(p, n).signatures)


# ---------------------------------------------------------------- inputs


def test_inputs_are_never_modified_read_only_and_fortran_order_included():
    rng = np.random.default_rng(4)
    p, n = rotated(rng, *grid(rng, 50, 5, absent=0.3))
    expected = decide_batch(p, n)
    for make in (np.asfortranarray, np.array):
        pp, nn = make(p), make(n)
        pp.setflags(write=False)
        nn.setflags(write=False)
        before = pp.copy(), nn.copy()
        for backend in ("auto", "reference"):
            got = decide_batch(pp, nn, backend=backend)
            assert all(np.array_equal(getattr(got, f), getattr(expected, f)) for f in FIELDS)
        decide_batch(pp, nn, tol=0)  # the exact route reads the same arrays
        assert np.array_equal(pp, before[0], equal_nan=True)
        assert np.array_equal(nn, before[1], equal_nan=True)


def test_integer_and_masked_arrays_are_accepted():
    p = np.array([[[0, 0, 0], [2, 0, 0]]])
    n = np.array([[[0, 0, 1], [0, 0, 1]]])
    names = classify_batch(p, n)
    assert names.tolist() == [classify([((0, 0, 0), (0, 0, 1)), ((2, 0, 0), (0, 0, 1))]).state.name]
    masked_p = np.ma.masked_array(p, mask=[[[0, 0, 0], [1, 1, 1]]])
    masked_n = np.ma.masked_array(n, mask=[[[0, 0, 0], [1, 1, 1]]])
    assert classify_batch(masked_p, masked_n).tolist() == [
        classify([((0, 0, 0), (0, 0, 1))]).state.name
    ]


def test_codes_index_the_states_and_names_follow_them():
    rng = np.random.default_rng(6)
    p, n = grid(rng, 100, 4)
    codes = classify_batch_codes(p, n)
    assert codes.dtype == np.int8
    assert classify_batch(p, n).tolist() == [SPATIAL_STATE_CODES[c].name for c in codes]


def test_empty_batches():
    assert classify_batch(np.zeros((0, 3, 3)), np.zeros((0, 3, 3))).shape == (0,)
    none = classify_batch(np.zeros((2, 0, 3)), np.zeros((2, 0, 3)))
    assert none.tolist() == [classify([]).state.name] * 2


@pytest.mark.parametrize("backend", ["auto", "reference"])
@pytest.mark.parametrize(
    ("where", "value", "message"),
    [
        ((0, 1, 0), np.nan, "NaN in only some"),
        ((0, 1, 2), np.inf, "finite"),
    ],
)
def test_invalid_contacts_are_named(backend, where, value, message):
    p, n = np.zeros((2, 3, 3)), np.ones((2, 3, 3))
    p[where] = value
    with pytest.raises(InvalidContactError, match=f"configuration 0 contact 1: .*{message}"):
        decide_batch(p, n, backend=backend)


@pytest.mark.parametrize("backend", ["auto", "reference"])
def test_a_zero_normal_is_named(backend):
    p, n = np.zeros((2, 3, 3)), np.ones((2, 3, 3))
    n[1, 2] = 0.0
    with pytest.raises(InvalidContactError, match="configuration 1 contact 2: normal"):
        classify_batch(p, n, backend=backend)


@pytest.mark.parametrize(
    ("points", "normals"),
    [
        (np.zeros((2, 3, 2)), np.ones((2, 3, 2))),
        (np.zeros((2, 3, 3)), np.ones((2, 4, 3))),
        (np.zeros((3, 3)), np.ones((3, 3))),
        (np.array([[["a", "b", "c"]]]), np.ones((1, 1, 3))),
        ([[[0, 0, 0]], [[0, 0]]], np.ones((2, 1, 3))),
    ],
)
def test_arrays_of_the_wrong_shape_or_type_are_refused(points, normals):
    with pytest.raises(InvalidInputError):
        classify_batch(points, normals)


@pytest.mark.parametrize(
    "kwargs",
    [{"workers": 0}, {"workers": True}, {"backend": "numpy"}, {"tol": -1.0}, {"tol": "1e-6"}],
)
def test_invalid_options_are_refused(kwargs):
    with pytest.raises(InvalidInputError):
        classify_batch(np.zeros((1, 1, 3)), np.ones((1, 1, 3)), **kwargs)


def test_a_missing_kernel_is_reported_for_backend_compiled(monkeypatch):
    monkeypatch.setattr(batch, "_kernel", None)
    assert active_spatial_backend() == "reference"
    with pytest.raises(InvalidInputError, match="not built"):
        classify_batch(np.zeros((1, 1, 3)), np.ones((1, 1, 3)), backend="compiled")
    assert classify_batch(np.zeros((1, 1, 3)), np.ones((1, 1, 3))).shape == (1,)
