"""The spatial batch classifier on Dask arrays, on a local dask.distributed cluster."""

from __future__ import annotations

import numpy as np
import pytest

from apo_sym.errors import InvalidContactError, InvalidInputError
from apo_sym.spatial import classify_batch, classify_batch_codes

from .test_batch import grid, rotated

da = pytest.importorskip("dask.array")
distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client():
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as c,
    ):
        yield c


def test_dask_arrays_in_dask_array_out(client):
    rng = np.random.default_rng(0)
    points, normals = rotated(rng, *grid(rng, 3000, 4, absent=0.15))
    before = points.copy(), normals.copy()
    reference = classify_batch(points, normals)
    lazy = classify_batch(da.from_array(points, chunks=(700, 4, 3)), da.from_array(normals))
    assert isinstance(lazy, da.Array)
    assert lazy.chunks[0] == (700,) * 4 + (200,)
    assert np.array_equal(lazy.compute(), reference)
    # chunked along the contacts too (rechunked), one argument a NumPy array
    codes = classify_batch_codes(da.from_array(points, chunks=(1000, 2, 1)), normals)
    assert codes.dtype == np.int8
    assert np.array_equal(client.compute(codes).result(), classify_batch_codes(points, normals))
    assert np.array_equal(points, before[0], equal_nan=True)
    assert np.array_equal(normals, before[1], equal_nan=True)


def test_dask_input_is_validated_at_once_or_when_computed():
    rng = np.random.default_rng(1)
    points, normals = grid(rng, 10, 3)
    with pytest.raises(InvalidInputError, match="tol must be"):
        classify_batch(da.from_array(points), normals, tol="big")
    with pytest.raises(InvalidInputError, match=r"shape \(N, m, 3\)"):
        classify_batch(da.from_array(points[:, :, :2]), normals[:, :, :2])
    with pytest.raises(InvalidInputError, match="workers"):
        classify_batch(da.from_array(points), normals, workers=0)
    with pytest.raises(InvalidInputError, match="backend"):
        classify_batch(da.from_array(points), normals, backend="gpu")
    normals[7, 1] = 0.0  # a zero normal: found when its block is computed
    lazy = classify_batch(da.from_array(points, chunks=5), da.from_array(normals, chunks=5))
    with pytest.raises(InvalidContactError, match="normal must be non-zero"):
        lazy.compute(scheduler="synchronous")
