"""No public function taking arrays writes into them, and every layout gives one answer.

Each function is called twice on the same arrays, in every layout (C order, Fortran
order, a non-contiguous slice, read-only, the ``(1, 1, 2)`` shape): the arrays must
be unchanged and both answers equal to the answer on a fresh C-order copy.
"""

import numpy as np
import pytest

from apo_sym import classify, classify_batch, freedom_of, spatial
from apo_sym.core import classify_batch_codes, decide_batch, decide_exactly

nan = np.nan

# configurations with absent (NaN) contacts: the padding must never become a contact
POINTS = np.array([[[0.0, 0.0], [nan, nan], [1.0, 0.0]], [[0.0, 0.0], [3.0, 0.0], [nan, nan]]])
NORMALS = np.array([[[0.0, 1.0], [nan, nan], [0.0, 1.0]], [[0.0, 1.0], [0.0, 1.0], [nan, nan]]])
SINGLE = (np.array([[[0.5, -1.0]]]), np.array([[[0.0, 2.0]]]))


def _c(a):
    return np.ascontiguousarray(a)


def _fortran(a):
    return np.asfortranarray(a)


def _strided(a):
    """A non-contiguous view with the same values: every other element of a bigger array."""
    big = np.full((a.shape[0] * 2, a.shape[1], a.shape[2] * 2), -7, dtype=a.dtype)
    big[::2, :, ::2] = a
    return big[::2, :, ::2]


def _readonly(a):
    out = np.asfortranarray(a).copy(order="F")
    out.flags.writeable = False
    return out


def _readonly_c(a):
    out = a.copy()
    out.flags.writeable = False
    return out


LAYOUTS = {
    "C": _c,
    "F": _fortran,
    "strided": _strided,
    "readonly-F": _readonly,
    "readonly-C": _readonly_c,
}
DATA = {"padded": (POINTS, NORMALS), "1x1x2": SINGLE}


def _batch(fn, **kw):
    return lambda p, n: np.asarray(fn(p, n, **kw))


def _decision(**kw):
    def run(p, n):
        d = decide_batch(p, n, **kw)
        return np.concatenate([d.codes[:, None], d.maintained, d.maintained_by_translations], 1)

    return run


def _per_configuration(fn):
    """A per-configuration function applied to each configuration's present contacts."""

    def run(p, n):
        out = []
        for k in range(p.shape[0]):
            here = ~np.isnan(p[k]).any(axis=1)
            contacts = np.stack([p[k][here], n[k][here]], axis=1)  # (m, 2, 2), a new array
            out.append(fn(p[k][here], n[k][here], contacts))
        return out

    return run


BATCH_FUNCTIONS = {
    "classify_batch-numpy": _batch(classify_batch, backend="numpy"),
    "classify_batch-auto": _batch(classify_batch),
    "classify_batch-tol0": _batch(classify_batch, tol=0, backend="numpy"),
    "classify_batch_codes-numpy": _batch(classify_batch_codes, backend="numpy"),
    "classify_batch_codes-auto": _batch(classify_batch_codes),
    "decide_batch-numpy": _decision(backend="numpy"),
    "decide_batch-auto": _decision(),
    "decide_batch-tol0": _decision(tol=0, backend="numpy"),
    "decide_exactly": _per_configuration(lambda p, n, c: decide_exactly(p, n).state),
}


def _check_unchanged(run, layout, data):
    points, normals = DATA[data]
    p, n = LAYOUTS[layout](points), LAYOUTS[layout](normals)
    before = (p.copy(), n.copy(), p.flags.writeable, n.flags.writeable)
    reference = run(_c(points.copy()), _c(normals.copy()))
    first = run(p, n)
    second = run(p, n)
    np.testing.assert_array_equal(p, before[0])
    np.testing.assert_array_equal(n, before[1])
    assert (p.flags.writeable, n.flags.writeable) == before[2:]
    assert np.array_equal(np.asarray(first), np.asarray(reference))
    assert np.array_equal(np.asarray(second), np.asarray(reference))


@pytest.mark.parametrize("data", DATA)
@pytest.mark.parametrize("layout", LAYOUTS)
@pytest.mark.parametrize("name", BATCH_FUNCTIONS)
def test_batch_functions_leave_inputs_unchanged(name, layout, data):
    _check_unchanged(BATCH_FUNCTIONS[name], layout, data)


def test_the_reported_case_gives_one_answer_twice():
    p, n = np.asfortranarray(POINTS[:, :2]), np.asfortranarray(NORMALS[:, :2])
    p[1, 1], n[1, 1] = (3.0, 0.0), (0.0, 1.0)
    p[0, 1], n[0, 1] = (nan, nan), (nan, nan)
    first = classify_batch(p, n, backend="numpy")
    assert list(first) == ["A", "A1"]
    assert list(classify_batch(p, n, backend="numpy")) == ["A", "A1"]


def _contact_arrays(layout):
    """(m, 2, 2) planar and (m, 2, 3) spatial contact arrays in *layout*."""
    planar = np.array([[[0.0, 0.0], [0.0, 1.0]], [[1.0, 0.0], [0.0, 1.0]], [[0.0, 1.0], [1.0, 0]]])
    spatial_ = np.array([[[0, 0, 0], [0, 0, 1]], [[1, 0, 0], [0, 0, 1]], [[0, 0, 1], [1, 0, 0]]])
    return LAYOUTS[layout](planar), LAYOUTS[layout](spatial_.astype(float))


@pytest.mark.parametrize("layout", LAYOUTS)
def test_contact_array_functions_leave_inputs_unchanged(layout):
    planar, spatial_ = _contact_arrays(layout)
    copies = planar.copy(), spatial_.copy()
    integer = np.rint(planar).astype(np.int64)
    integer = LAYOUTS[layout](integer)
    runs = [
        (lambda: classify(planar).state, planar),
        (lambda: classify(integer).state, integer),
        (lambda: freedom_of(integer).classification.state, integer),
        (lambda: spatial.classify(spatial_).state.name, spatial_),
        (lambda: spatial.classify_by_double_description(spatial_).state.name, spatial_),
    ]
    for run, array in runs:
        before = array.copy()
        assert run() == run()
        np.testing.assert_array_equal(array, before)
    np.testing.assert_array_equal(planar, copies[0])
    np.testing.assert_array_equal(spatial_, copies[1])
    assert classify(planar).state == classify(_c(copies[0])).state
    assert spatial.classify(spatial_).state == spatial.classify(_c(copies[1])).state


@pytest.mark.parametrize("layout", LAYOUTS)
def test_masked_arrays_are_left_unchanged(layout):
    p, n = LAYOUTS[layout](POINTS), LAYOUTS[layout](NORMALS)
    mp = np.ma.masked_invalid(p)
    mn = np.ma.masked_invalid(n)
    data, mask = mp.data.copy(), np.ma.getmaskarray(mp).copy()
    out = classify_batch(mp, mn, backend="numpy")
    assert list(out) == list(classify_batch(POINTS, NORMALS, backend="numpy"))
    np.testing.assert_array_equal(mp.data, data)
    np.testing.assert_array_equal(np.ma.getmaskarray(mp), mask)


@pytest.mark.parametrize("layout", ["F", "strided", "readonly-F"])
def test_dask_paths_leave_inputs_unchanged(layout):
    da = pytest.importorskip("dask.array")
    p, n = LAYOUTS[layout](POINTS), LAYOUTS[layout](NORMALS)
    before = p.copy(), n.copy()
    reference = classify_batch(_c(POINTS), _c(NORMALS), backend="numpy")
    for backend in ("numpy", "auto"):
        lazy = classify_batch(da.from_array(p, chunks=(1, 3, 2)), da.from_array(n), backend=backend)
        codes = classify_batch_codes(da.from_array(p, chunks=(1, 3, 2)), n, backend=backend)
        assert np.array_equal(lazy.compute(scheduler="synchronous"), reference)
        expected = classify_batch_codes(_c(POINTS), _c(NORMALS), backend="numpy")
        assert np.array_equal(codes.compute(scheduler="synchronous"), expected)
    np.testing.assert_array_equal(p, before[0])
    np.testing.assert_array_equal(n, before[1])
