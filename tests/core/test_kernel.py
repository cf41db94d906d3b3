"""The compiled kernel: which implementation is active, and identical results to NumPy."""

import numpy as np
import pytest

from apo_sym import InvalidInputError, classify_batch
from apo_sym.core import numeric
from apo_sym.core.numeric import (
    NUMPY_QUADRUPLE_LIMIT,
    QUADRUPLE_LIMIT,
    active_backend,
    decide_batch,
)

from ..support.cases import WITNESSES
from .test_numeric import as_arrays

COMPILED = numeric._kernel is not None
#: The lane counts the kernel runs on this CPU: 4 everywhere, 8 with AVX-512.
LANES = [4] + ([8] if COMPILED and numeric._kernel.LANES == 8 else [])


class _KernelWithLanes:
    """The compiled kernel, with its vector width fixed (to test each width)."""

    def __init__(self, kernel, lanes):
        self._kernel, self._lanes = kernel, lanes

    def __getattr__(self, name):
        return getattr(self._kernel, name)

    def decide(self, *args):
        return self._kernel.decide(*args, self._lanes)


@pytest.fixture(params=LANES, ids=lambda n: f"lanes{n}")
def lanes(request, monkeypatch):
    if COMPILED:
        monkeypatch.setattr(numeric, "_kernel", _KernelWithLanes(numeric._kernel, request.param))
    return request.param


def test_the_active_implementation_is_reported():
    # says which path runs; a build without a compiler is legal and runs NumPy
    assert active_backend() == ("compiled" if COMPILED else "numpy")
    if not COMPILED:
        with pytest.raises(InvalidInputError, match="not built"):
            classify_batch(np.zeros((1, 1, 2)), np.ones((1, 1, 2)), backend="compiled")
    print(f"numeric classifier backend: {active_backend()}")


def inputs(rng, count, m, kind, absent=True):
    """Generated inputs: integer grids, rotated grids, straddling values, magnitudes
    across the whole float range, and (with *absent*) absent slots."""
    points = rng.integers(-3, 4, size=(count, m, 2)) / rng.integers(1, 3, size=(count, m, 2))
    normals = rng.integers(-2, 3, size=(count, m, 2)).astype(float)
    normals[(normals == 0).all(axis=2)] = (0.0, 1.0)
    if kind in ("rotated", "straddling"):
        angle = rng.uniform(0, 2 * np.pi, size=(count, 1))
        cos, sin = np.cos(angle), np.sin(angle)
        for v in (points, normals):
            x, y = v[..., 0].copy(), v[..., 1].copy()
            v[..., 0], v[..., 1] = cos * x - sin * y, sin * x + cos * y
    if kind == "straddling":  # shifts around the default tolerance
        points += rng.choice([-2e-9, -1e-9, 0.0, 1e-9, 2e-9], size=points.shape)
        normals += rng.choice([-1e-9, 0.0, 1e-9], size=normals.shape)
    if kind == "scaled":
        points *= 2.0 ** rng.integers(-900, 900, size=(count, 1, 1))
        normals *= 2.0 ** rng.integers(-900, 900, size=(count, m, 1))
    if kind == "extreme":  # subnormal and near-overflow scales: the kernel's odd lanes
        points *= rng.choice([2.0**-1070, 2.0**-1030, 1.0, 2.0**1020], size=(count, 1, 1))
        normals *= rng.choice([2.0**-1073, 2.0**-1040, 1.0, 2.0**1021], size=(count, m, 1))
    if m and absent:
        gone = rng.random(size=(count, m)) < 0.2
        points[gone] = np.nan
        normals[gone] = np.nan
    return points, normals


def numpy_enumeration(points, normals, tol):
    """The NumPy reference's tolerant enumeration at any m up to QUADRUPLE_LIMIT (the
    kernel's reference; the NumPy backend itself switches to the LP route earlier)."""
    saved = numeric.NUMPY_QUADRUPLE_LIMIT
    numeric.NUMPY_QUADRUPLE_LIMIT = QUADRUPLE_LIMIT
    try:
        return decide_batch(points, normals, tol=tol, backend="numpy")
    finally:
        numeric.NUMPY_QUADRUPLE_LIMIT = saved


def assert_compiled_equals_numpy(points, normals, tol):
    ref = numpy_enumeration(points, normals, tol)
    for workers in (1, 2, 3):
        got = decide_batch(points, normals, tol=tol, backend="compiled", workers=workers)
        assert np.array_equal(got.codes, ref.codes)
        assert np.array_equal(got.maintained, ref.maintained)
        assert np.array_equal(got.maintained_by_translations, ref.maintained_by_translations)
        assert np.array_equal(got.exactly_decided, ref.exactly_decided)


KINDS = ["grid", "rotated", "straddling", "scaled", "extreme"]


@pytest.mark.skipif(not COMPILED, reason="compiled kernel not built")
@pytest.mark.parametrize("m", [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 20, 32, 40])
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("absent", [True, False], ids=["absent", "full"])
@pytest.mark.parametrize("tol", [1e-9, 0.05, 0.0])
def test_compiled_equals_numpy(m, kind, absent, tol, lanes):
    """Both bodies of the kernel (every contact present, and the general one), the
    unrolled small-m ones and the bit-set quadruples, against the NumPy reference."""
    rng = np.random.default_rng(m * 100 + len(kind) + 7 * absent)
    count = 1200 if m <= 6 else 400 if m <= 8 else 150 if m <= 20 else 30 if m <= 32 else 6
    points, normals = inputs(rng, count, m, kind, absent)
    assert_compiled_equals_numpy(points, normals, tol)


@pytest.mark.skipif(not COMPILED, reason="compiled kernel not built")
@pytest.mark.parametrize("absent", [True, False], ids=["absent", "full"])
def test_compiled_equals_numpy_at_the_quadruple_limit(absent, lanes):
    rng = np.random.default_rng(64 + absent)
    points, normals = inputs(rng, 3, QUADRUPLE_LIMIT, "grid", absent)
    assert_compiled_equals_numpy(points, normals, 1e-9)


@pytest.mark.skipif(not COMPILED, reason="compiled kernel not built")
def test_kernel_refuses_a_lane_count_it_cannot_run():
    args = (np.zeros((1, 1, 2)), np.ones((1, 1, 2)), None, 1e-9, numeric._CODE_TABLE)
    for bad in (2, 16, 8 if numeric._kernel.LANES == 4 else 3):
        with pytest.raises(ValueError, match="lanes"):
            numeric._kernel.decide(*args, False, False, 1, bad)


@pytest.mark.skipif(not COMPILED, reason="compiled kernel not built")
def test_compiled_gives_every_state(lanes):
    points, normals = as_arrays(list(WITNESSES.values()))
    assert classify_batch(points, normals, backend="compiled").tolist() == list(WITNESSES)
    assert classify_batch(points, normals, backend="numpy").tolist() == list(WITNESSES)


@pytest.mark.parametrize("workers", [0, -1, 1.5, True, "2"])
def test_bad_workers_are_refused(workers):
    with pytest.raises(InvalidInputError, match="workers must be"):
        classify_batch(np.zeros((1, 1, 2)), np.ones((1, 1, 2)), workers=workers)


def test_bad_backend_is_refused():
    with pytest.raises(InvalidInputError, match="backend must be"):
        classify_batch(np.zeros((1, 1, 2)), np.ones((1, 1, 2)), backend="gpu")


def test_numpy_path_with_threads_is_the_same():
    rng = np.random.default_rng(3)
    points, normals = inputs(rng, 9000, 4, "rotated")
    one = classify_batch(points, normals, backend="numpy")
    assert np.array_equal(classify_batch(points, normals, backend="numpy", workers=2), one)


# --- the exact decision in 128-bit integers ---------------------------------------------------

from fractions import Fraction  # noqa: E402

from hypothesis import given, settings  # noqa: E402

from apo_sym import classify  # noqa: E402
from apo_sym.core import compiled_decision, decide_rows  # noqa: E402
from apo_sym.core.classification import _integer_rows  # noqa: E402

from ..support.strategies import any_configuration  # noqa: E402


def coordinates(contacts):
    return [
        (Fraction(px), Fraction(py), Fraction(nx), Fraction(ny)) for (px, py), (nx, ny) in contacts
    ]


@pytest.mark.skipif(not COMPILED, reason="compiled kernel not built")
@settings(max_examples=100, deadline=None)
@given(contacts=any_configuration)
def test_compiled_exact_decision_equals_python(contacts):
    c = coordinates(contacts)
    got = compiled_decision(c)  # None where an entry reaches 2**30: Python decides
    if got is not None:
        assert got == decide_rows(_integer_rows(c))


@pytest.mark.skipif(not COMPILED, reason="compiled kernel not built")
def test_compiled_exact_decision_on_grids_and_its_limits():
    rng = np.random.default_rng(8)
    for m in range(0, 11):
        for _ in range(150):
            num = rng.integers(-4, 5, size=(m, 4))
            den = rng.integers(1, 4, size=(m, 4))
            num[(num[:, 2:] == 0).all(axis=1), 3] = 1
            c = [
                tuple(Fraction(int(a), int(b)) for a, b in zip(n, d, strict=True))
                for n, d in zip(num, den, strict=True)
            ]
            assert compiled_decision(c) == decide_rows(_integer_rows(c))
    # entries of 2**30 and more, and more than 10 contacts: the Python integers decide
    big = [(0, 0, 0, 1), (2**40, 0, 0, 1)]
    assert compiled_decision(big) is None
    assert classify([((0, 0), (0, 1)), ((2**40, 0), (0, 1))]).name == "A1"
    assert compiled_decision([(0, 0, 0, 1)] * 11) is None
    assert compiled_decision([(Fraction(1, 2**62), 0, 0, 1)]) is None
    assert compiled_decision([(0, 0, -(2**29), 2**29 - 1)]) is not None


@pytest.mark.skipif(not COMPILED, reason="compiled kernel not built")
def test_compiled_exact_decision_passes_on_only_the_errors_it_does_not_expect():
    class Broken(Fraction):  # a rational whose terms cannot be read
        @property
        def numerator(self):
            raise RuntimeError("numerator unavailable")

    class Lacking:  # no numerator at all: not a ratio, Python decides
        pass

    kernel = numeric._kernel
    assert kernel.decide_exact([(0.5, 0, 0, 1)]) is None
    assert kernel.decide_exact([(Lacking(), 0, 0, 1)]) is None
    with pytest.raises(RuntimeError, match="numerator unavailable"):
        kernel.decide_exact([(Broken(1, 2), 0, 0, 1)])


def test_exact_classifications_are_the_same_objects_either_way():
    from apo_sym.core import Classification, State

    contacts = [((Fraction(1, 2), 0), (0, 1)), ((3, 0), (0, 1))]
    fast = classify(contacts)
    made = Classification(State.A1, True, (), (), None, tuple(coordinates(contacts)))
    assert fast == made and hash(fast) == hash(made) and repr(fast) == repr(made)
    assert classify(iter(contacts)) == fast
    assert fast.astar.face_dims == (1, 2, 3) and fast.maintained == ()
    with pytest.raises(AttributeError):
        fast.state = None


def test_everything_works_without_the_compiled_kernel(monkeypatch):
    # as after an install without a C compiler
    from apo_sym.core import classification

    monkeypatch.setattr(numeric, "_kernel", None)
    monkeypatch.setattr(classification, "_KERNEL", [None])
    assert active_backend() == "numpy"
    points, normals = as_arrays(list(WITNESSES.values()))
    assert classify_batch(points, normals).tolist() == list(WITNESSES)
    assert classify_batch(points, normals, workers=2).tolist() == list(WITNESSES)
    with pytest.raises(InvalidInputError, match="not built"):
        classify_batch(points, normals, backend="compiled")
    assert [classify(c).name for c in WITNESSES.values()] == list(WITNESSES)
    assert compiled_decision([(0, 0, 0, 1)]) is None


def generic(rng, count, m):
    """Random float configurations: no degeneracy within any tolerance (almost surely)."""
    points = rng.uniform(-1, 1, size=(count, m, 2))
    normals = rng.normal(size=(count, m, 2))
    return points, normals


@pytest.mark.skipif(not COMPILED, reason="compiled kernel not built")
@pytest.mark.parametrize("m", [NUMPY_QUADRUPLE_LIMIT + 1, 40, QUADRUPLE_LIMIT, QUADRUPLE_LIMIT + 3])
@pytest.mark.parametrize("kind", ["grid", "scaled", "generic"])
def test_numpy_backend_agrees_with_the_kernel_above_its_enumeration_limit(m, kind):
    """Above NUMPY_QUADRUPLE_LIMIT the NumPy backend takes the exact LP route; wherever
    the tolerance changes no sign (exact degeneracies, or none) it agrees with the kernel."""
    rng = np.random.default_rng(m)
    if kind == "generic":
        points, normals = generic(rng, 8, m)
    else:
        points, normals = inputs(rng, 8, m, kind)
    got = decide_batch(points, normals, backend="numpy")
    ref = decide_batch(points, normals, backend="compiled")
    assert np.array_equal(got.codes, ref.codes)
    assert np.array_equal(got.maintained, ref.maintained)
    assert np.array_equal(got.maintained_by_translations, ref.maintained_by_translations)
    assert got.exactly_decided.tolist() == list(range(8))  # the LP route, every one
