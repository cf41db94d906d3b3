"""The numeric classifier at any magnitude, near coincidences, with many contacts.

Generic checks: exact configurations of every state are scaled, moved and rounded,
and the numeric state must be the exact state of the unrounded configuration
(degeneracies survive rounding) or, where the floats are exact, the exact state
of the floats.
"""

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from apo_sym import InvalidInputError, classify, classify_batch
from apo_sym.core import (
    BLOCK_BYTES,
    MIN_TOLERANCE,
    QUADRUPLE_LIMIT,
    block_size,
    decide_batch,
    decide_exactly,
    decide_rows,
    decide_rows_lp,
    integer_row_function,
)
from apo_sym.core import decision as decision_module

from ..support.cases import WITNESSES
from ..support.strategies import any_configuration
from .test_numeric import as_arrays, exact_of_floats


def grid_batch(rng, count, m):
    """Float configurations on a coarse binary grid: exact floats, degenerate often."""
    points = rng.integers(-4, 5, size=(count, m, 2)) / 4.0
    normals = rng.integers(-2, 3, size=(count, m, 2)).astype(float)
    normals[(normals == 0).all(axis=2)] = (0.0, 1.0)
    return points, normals


# --- magnitude: the cases, then every state at every exponent ----------------------


def test_the_reported_magnitudes():
    assert classify([((0.0, 0.0), (0.0, 1.0)), ((1e200, 0.0), (0.0, 1.0))]).name == "A1"
    assert classify([((0.0, 0.0), (0.0, 1.0)), ((2.0**512, 0.0), (0.0, 1.0))]).name == "A1"
    assert classify([((1e-200, 0.0), (0.0, 1.0)), ((3e-200, 0.0), (0.0, 1.0))]).name == "A1"
    tiny = [((0.0, 0.0), (1e-200, 0.0)), ((1.0, 0.0), (-1e-200, 0.0))]
    assert classify(tiny).name == "C"
    near_max = [((1.7e308, 0.0), (0.0, 1.0)), ((-1.7e308, 0.0), (0.0, 1.0))]
    assert classify(near_max).name == "A1"


@pytest.mark.parametrize("exponent", [-1070, -900, -600, -300, -60, 0, 60, 300, 600, 900, 1020])
def test_power_of_two_scaling_changes_nothing(exponent):
    # grid coordinates times 2**k stay exact (up to subnormal underflow at the
    # smallest exponents, excluded by keeping the grid coarse): the same floats'
    # exact state at every exponent
    rng = np.random.default_rng(exponent + 2000)
    points, normals = grid_batch(rng, 3000, 4)
    base = classify_batch(points, normals)
    scale = 2.0**exponent
    assert (classify_batch(points * scale, normals) == base).all()
    assert (classify_batch(points, normals * scale) == base).all()
    assert (classify_batch(points * scale, normals * scale) == base).all()


@pytest.mark.parametrize("scale", [1e-300, 1e-200, 1e-160, 1e160, 1e200, 1e300, 1.5e307])
def test_decimal_scales_keep_every_state(scale):
    # scaling by a power of ten rounds every coordinate; the degenerate states of
    # the witnesses must survive
    configs = [[((px * 1.0, py * 1.0), n) for (px, py), n in c] for c in WITNESSES.values()]
    points, normals = as_arrays(configs)
    with np.errstate(all="raise"):  # no overflow or underflow warning either
        got = classify_batch(points * scale, normals * scale)
    assert got.tolist() == list(WITNESSES)


@settings(max_examples=60, deadline=None)
@given(contacts=any_configuration, exponent=st.integers(-1000, 1000), noise=st.integers(0, 2))
def test_any_state_at_any_magnitude(contacts, exponent, noise):
    exact = classify(contacts).name
    points, normals = as_arrays([contacts])
    scale = 2.0**exponent
    if noise:  # non-power-of-two factors: every coordinate rounds
        scale *= (1.0 + 0.1 * noise) / 3.0
    assert classify_batch(points * scale, normals * scale).tolist() == [exact]


# --- coincidences up to rounding --------------------------------------------------------------


def test_the_reported_coincidence():
    point = 0.1 + 0.2  # 0.30000000000000004
    witness = [((0.3, 0.0), (1.0, 0.0)), ((0.3, 0.0), (0.0, 1.0)), ((point, 0.0), (-1.0, -1.0))]
    assert classify(witness).name == "E"
    # the floats themselves are not concurrent: tol = 0 decides them exactly
    assert (
        classify(witness, tol=0).name
        == decide_exactly([c[0] for c in witness], [c[1] for c in witness]).state.value
    )


@pytest.mark.parametrize("size", [1e-6, 1e-3, 1.0, 1e3, 1e6])
def test_witnesses_moved_by_rounded_motions(size):
    # every witness, rotated and moved by float arithmetic: its coincidences hold
    # only up to rounding, and the tolerant state is the witness's state
    rng = np.random.default_rng(int(-math.log10(size)) + 10)
    configs = [c for c in WITNESSES.values() if c]
    names = [n for n, c in WITNESSES.items() if c]
    points, normals = as_arrays(configs)
    for _ in range(20):
        angle = rng.uniform(0, 2 * np.pi)
        rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
        shift = rng.uniform(-3, 3, size=2) * size
        moved = (points * size) @ rot.T + shift
        turned = normals @ rot.T
        noise = rng.uniform(-1, 1, size=moved.shape) * size * 1e-13
        assert classify_batch(moved + noise, turned).tolist() == names


# --- the tolerance: validated, and 0 means exact ------------------------------------------


@pytest.mark.parametrize(
    "tol", [10**400, "1e-9", b"0", True, None, 1e-13, -0.0 - 1e-300, math.inf, Fraction(3, 2)]
)
def test_bad_tolerances_are_refused_everywhere(tol):
    points, normals = np.zeros((1, 1, 2)), np.array([[[0.0, 1.0]]])
    with pytest.raises(InvalidInputError, match="tol must be"):
        classify_batch(points, normals, tol=tol)
    if tol is not None:
        with pytest.raises(InvalidInputError, match="tol must be"):
            classify([((0.0, 0.0), (0.0, 1.0))], tol=tol)
        with pytest.raises(InvalidInputError, match="tol must be"):
            classify([((0, 0), (0, 1))], tol=tol)


def test_exact_numbers_are_good_tolerances():
    config = [((0.0, 0.0), (0.0, 1.0)), ((1.0, 1e-6), (0.0, 1.0))]
    assert classify(config, tol=Fraction(1, 1000)).name == "A1"
    assert classify(config, tol=np.float32(1e-3)).name == "A1"


def test_tol_zero_is_the_exact_state_of_the_floats():
    rng = np.random.default_rng(7)
    points, normals = grid_batch(rng, 1500, 3)
    # values straddling every tolerance: a shift by one unit in the last place
    points[::2, 0, 0] = np.nextafter(points[::2, 0, 0], 1.0)
    got = classify_batch(points, normals, tol=0)
    assert (got == exact_of_floats(points, normals)).all()
    assert (decide_batch(points, normals, tol=0).exactly_decided.size) > 0


def test_the_tolerance_is_an_angle_and_a_distance():
    # a contact's line of action runs through its point along its normal; ℓ is the
    # largest distance of a point from the origin
    for size in (1e-3, 1.0, 1e5):
        for tol in (1e-9, 1e-6, 1e-3):
            inside, outside = 0.25 * tol, 4.0 * tol
            # an angle: two table contacts, the second's normal tilted
            tilt = [((0.0, 0.0), (0.0, 1.0)), ((size, 0.0), (math.sin(inside), 1.0))]
            assert classify(tilt, tol=tol).name == "A1"
            tilt = [((0.0, 0.0), (0.0, 1.0)), ((size, 0.0), (math.sin(outside), 1.0))]
            assert classify(tilt, tol=tol).name == "B"
            # a distance: two parallel lines of action a gap apart, same or opposed
            for gap, same, opposed in ((inside, "A", "C"), (outside, "A1", "C3")):
                pair = [((0.0, 0.0), (0.0, 1.0)), ((gap * size, size), (0.0, 1.0))]
                assert classify(pair, tol=tol).name == same
                pair = [((0.0, 0.0), (0.0, 1.0)), ((gap * size, size), (0.0, -1.0))]
                assert classify(pair, tol=tol).name == opposed
            # a distance: three lines of action, the third missing the crossing of
            # the other two (y = 0 and x = 0) by a gap (E: concurrent, E3: not)
            for gap, name in ((inside, "E"), (outside, "E3")):
                shift = gap * size * math.sqrt(2.0) * 1.5
                lines = [
                    ((size, 0.0), (1.0, 0.0)),
                    ((0.0, size), (0.0, 1.0)),
                    ((-size / 2, -size / 2 - shift), (-1.0, -1.0)),
                ]
                assert classify(lines, tol=tol).name == name, (size, tol, gap)


# --- many contacts ------------------------------------------------------------------------------


@settings(max_examples=80, deadline=None)
@given(contacts=any_configuration, copies=st.integers(1, 5))
def test_the_lp_route_is_the_subset_route(contacts, copies):
    row = integer_row_function()
    rows = []
    for (px, py), (nx, ny) in contacts:
        values = [Fraction(v) for v in (px, py, nx, ny)]
        rows.append(row(*(x for v in values for x in (v.numerator, v.denominator))))
    small = rows[: decision_module.EXACT_QUADRUPLE_LIMIT]
    assert decide_rows_lp(small) == decide_rows(small)
    many = rows * copies
    reference = decide_rows_lp(many)
    assert reference.signature == decide_rows(small * 1).signature or len(rows) > len(small)
    # repeating contacts changes no state; the circuits are the repeated circuits
    assert reference.state == decide_rows_lp(rows).state


def test_many_contacts_exact_and_float():
    rng = np.random.default_rng(11)
    m = 1000
    points = rng.integers(-50, 51, size=(m, 2))
    normals = rng.integers(-3, 4, size=(m, 2))
    normals[(normals == 0).all(axis=1)] = (0, 1)
    pairs = zip(points.tolist(), normals.tolist(), strict=True)
    exact = [((a, b), (c, d)) for (a, b), (c, d) in pairs]
    assert classify(exact).name == "F"
    floats = [((a * 0.25, b * 0.25), (c * 1.0, d * 1.0)) for (a, b), (c, d) in exact]
    assert classify(floats).name == "F"
    table = [((k, 0), (0, 1)) for k in range(m)] + [((3, 0), (1, 0))]
    assert classify(table).name == "B1"
    assert classify([((k * 0.5, 0.0), (0.0, 1.0)) for k in range(m)]).name == "A1"
    guided = [((k, 0), (0, 1)) for k in range(m // 2)] + [((k, 1), (0, -1)) for k in range(m // 2)]
    r = classify(guided)
    # each contact meets an opposed one on its vertical line of action: slide along x
    assert r.name == "C1"
    assert r.maintained == r.maintained_by_translations == tuple(range(m))
    from apo_sym.core import state_from_face_dims

    assert state_from_face_dims(r.astar.face_dims, r.translations.face_dims) is r.state
    assert sorted(r.astar.implicit_equalities) == list(range(m))


def test_large_batches_above_the_limit_agree_with_cdd_reference():
    rng = np.random.default_rng(13)
    m = QUADRUPLE_LIMIT + 4
    points, normals = grid_batch(rng, 12, m)
    got = classify_batch(points, normals)
    for k in range(12):
        contacts = [
            ((Fraction(p[0]), Fraction(p[1])), (int(n[0]), int(n[1])))
            for p, n in zip(points[k], normals[k], strict=True)
        ]
        r = classify(contacts)
        a, t = r.astar, r.translations  # the exact cones, by cddlib
        from apo_sym.core import state_from_face_dims

        assert state_from_face_dims(a.face_dims, t.face_dims).value == got[k] == r.name


@pytest.mark.parametrize("m", [1, 4, 8, 16, 24, 32, 48, 64, 200])
def test_block_size_bounds_the_memory(m):
    assert 1 <= block_size(m) <= 4096
    if 16 <= m <= 48:  # the NumPy reference, at the sizes a test can afford
        import tracemalloc

        rng = np.random.default_rng(m)
        points, normals = grid_batch(rng, block_size(m), m)
        tracemalloc.start()
        decide_batch(points, normals, backend="numpy")
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        assert peak <= BLOCK_BYTES


def test_min_tolerance_is_above_the_rounding_error():
    assert MIN_TOLERANCE >= 1000 * np.finfo(float).eps
