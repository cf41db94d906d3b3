"""The batch classifier on Dask arrays, on a local dask.distributed cluster."""

import numpy as np
import pytest

from apo_sym import InvalidInputError, classify_batch
from apo_sym.core import classify_batch_codes

da = pytest.importorskip("dask.array")
distributed = pytest.importorskip("distributed")


def sample(count, m, seed=0):
    rng = np.random.default_rng(seed)
    points = rng.integers(-3, 4, size=(count, m, 2)) / 2.0
    normals = rng.integers(-1, 2, size=(count, m, 2)).astype(float)
    normals[(normals == 0).all(axis=2)] = (0.0, 1.0)
    points[rng.random(size=(count, m)) < 0.1] = np.nan
    normals[np.isnan(points)] = np.nan
    return points, normals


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
    points, normals = sample(5000, 4)
    reference = classify_batch(points, normals)
    lazy = classify_batch(da.from_array(points, chunks=(700, 4, 2)), da.from_array(normals))
    assert isinstance(lazy, da.Array)
    assert lazy.chunks[0] == (700,) * 7 + (100,)
    assert np.array_equal(lazy.compute(), reference)
    codes = classify_batch_codes(da.from_array(points, chunks=(1000, 2, 1)), normals)
    assert codes.dtype == np.int8
    assert np.array_equal(client.compute(codes).result(), classify_batch_codes(points, normals))


def test_dask_input_is_validated():
    points, normals = sample(10, 3)
    with pytest.raises(InvalidInputError, match="tol must be"):
        classify_batch(da.from_array(points), normals, tol="big")
    with pytest.raises(InvalidInputError, match="shape"):
        classify_batch(da.from_array(points[:, :, :1]), normals[:, :, :1])
