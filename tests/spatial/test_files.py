"""Spatial configuration files: whole-file and chunked classification agree with
``spatial.classify``; memory bounded by the chunk; each classifier refuses the other
dimension; bad contacts named."""

from __future__ import annotations

import json
import tracemalloc

import numpy as np
import pytest

from apo_sym.core import classify_chunks, classify_file, file_dimension
from apo_sym.errors import InputFileError
from apo_sym.spatial import classify, classify_spatial_chunks, classify_spatial_file

from ..support.spatial_floats import answer, measured, witnesses


def sample(count: int, m: int, seed: int = 0, absent: float = 0.2) -> np.ndarray:
    """``(count, m, 6)`` half-integer grid configurations, some contacts absent (NaN)."""
    rng = np.random.default_rng(seed)
    data = np.empty((count, m, 6))
    data[..., :3] = rng.integers(-2, 3, size=(count, m, 3)) / 2.0
    data[..., 3:] = rng.integers(-1, 2, size=(count, m, 3))
    data[(data[..., 3:] == 0).all(axis=2), 5] = 1.0
    data[rng.random(size=(count, m)) < absent] = np.nan
    return data


def present(config: np.ndarray) -> list:
    """The present contacts of one ``(m, 6)`` configuration, as float pairs."""
    here = config[~np.isnan(config).all(axis=1)]
    return [(tuple(c[:3]), tuple(c[3:])) for c in here.tolist()]


def expected(data: np.ndarray) -> list[str]:
    """``spatial.classify`` of each configuration's present contacts."""
    return [classify(present(config)).state.name for config in data]


def test_a_json_file_of_exact_and_measured_witnesses_agrees_with_classify(tmp_path):
    rng = np.random.default_rng(11)
    wits = witnesses()[1::3]
    configs = []
    for k, w in enumerate(wits):
        if k % 2:  # measured: floats, rotated, rescaled, permuted, 1e-9 noise
            w, _ = measured(w, rng, scale=25.4)
        configs.append({"label": f"w{k}", "contacts": [[list(p), list(n)] for p, n in w]})
    path = tmp_path / "w.json"
    path.write_text(json.dumps({"configurations": configs}))
    assert file_dimension(path) == 3
    result = classify_spatial_file(path)
    assert [c.label for c in result] == [f"w{k}" for k in range(len(wits))]
    assert [c.exact for c in result] == [k % 2 == 0 for k in range(len(wits))]
    for c, config in zip(result, configs, strict=True):
        want = classify([tuple(map(tuple, pn)) for pn in config["contacts"]])
        assert c.state == want.state
        assert (c.maintained, c.maintained_by_translations) == (
            want.maintained,
            want.maintained_by_translations,
        )
        assert c.n_contacts == len(config["contacts"])
    assert result.as_dict()["configurations"][0]["state"] == result[0].name


def test_chunks_and_the_whole_file_agree_with_classify_on_absent_contacts(tmp_path):
    data = sample(400, 5, seed=7, absent=0.3)
    data[3] = np.nan  # a configuration with no contact at all
    np.save(tmp_path / "c.npy", data)
    names = [n for c in classify_spatial_chunks(tmp_path / "c.npy", chunk=33) for n in c.names]
    assert names == expected(data)
    whole = classify_spatial_file(tmp_path / "c.npy", chunk=50)
    assert [c.name for c in whole] == names
    assert whole[3].n_contacts == 0
    assert [c.n_contacts for c in whole] == [len(present(c)) for c in data]
    k = next(k for k, c in enumerate(data) if np.isnan(c[0, 0]) and len(present(c)))
    contacts = present(data[k])  # the indices of closed contacts are the file's slots
    slots = np.flatnonzero(~np.isnan(data[k]).all(axis=1))
    got = answer(classify(contacts))
    assert whole[k].maintained == tuple(int(slots[i]) for i in sorted(got[1]))


def test_an_exact_coordinate_too_large_for_a_float_in_a_float_configuration(tmp_path):
    path = tmp_path / "h.csv"
    path.write_text("config,px,py,pz,nx,ny,nz\nh,0.5,0,0,0,0,1\nh,1" + "0" * 400 + ",0,0,0,0,1\n")
    with pytest.raises(InputFileError, match=r"configuration 'h': contact 1: .*too large"):
        classify_spatial_file(path)


def test_streamed_memory_is_bounded_by_the_chunk(tmp_path):
    data = sample(20000, 6, seed=2)
    np.save(tmp_path / "big.npy", data)
    tracemalloc.start()
    try:
        count = 0
        for chunk in classify_spatial_chunks(tmp_path / "big.npy", chunk=500):
            assert len(chunk.names) <= 500
            count += len(chunk.names)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert count == 20000
    assert peak < data.nbytes / 4  # the 5.8 MB file is never held whole


def test_csv_spatial_file_with_empty_configuration_and_comments(tmp_path):
    path = tmp_path / "s.csv"
    path.write_text(
        "# measured on the CMM\nconfig,px,py,pz,nx,ny,nz\n"
        "a,0,0,0,0,0,1\nempty,,,,,,\na,0,0,1.0,0,0,-1\nb,1/2,0,0,1,0,0\n"
    )
    result = classify_spatial_file(path)
    assert [(c.label, c.exact, c.n_contacts) for c in result] == [
        ("a", False, 2),
        ("empty", True, 0),
        ("b", True, 1),
    ]
    assert [c.name for c in result] == [
        classify([((0, 0, 0), (0, 0, 1)), ((0, 0, 1.0), (0, 0, -1))]).state.name,
        classify([]).state.name,
        classify([((0.5, 0, 0), (1, 0, 0))]).state.name,
    ]


def test_each_classifier_refuses_the_other_dimension(tmp_path):
    np.save(tmp_path / "s.npy", sample(4, 2))
    np.save(tmp_path / "p.npy", np.tile([0.0, 0, 0, 1], (4, 2, 1)))
    with pytest.raises(InputFileError, match="spatial configurations"):
        classify_file(tmp_path / "s.npy")
    with pytest.raises(InputFileError, match="spatial configurations"):
        classify_chunks(tmp_path / "s.npy")
    with pytest.raises(InputFileError, match="planar configurations"):
        classify_spatial_chunks(tmp_path / "p.npy")
    (tmp_path / "p.csv").write_text("config,px,py,nx,ny\na,0,0,0,1\n")
    with pytest.raises(InputFileError, match="not a file of spatial configurations"):
        classify_spatial_file(tmp_path / "p.csv")
    assert file_dimension(tmp_path / "p.npy") == file_dimension(tmp_path / "p.csv") == 2
