"""``apo-sym classify`` on streamed inputs (.npy, Parquet): chunk by chunk, as it goes."""

import numpy as np
import pytest

from apo_sym import classify_batch
from apo_sym.cli.main import main


def sample(count, m, seed=0):
    rng = np.random.default_rng(seed)
    data = np.empty((count, m, 4))
    data[..., :2] = rng.integers(-3, 4, size=(count, m, 2)) / 2.0
    data[..., 2:] = rng.integers(-1, 2, size=(count, m, 2))
    data[(data[..., 2:] == 0).all(axis=2), 3] = 1.0
    data[rng.random(size=(count, m)) < 0.2] = np.nan
    return data


def test_npy_streams_one_line_per_configuration(tmp_path, capsys):
    data = sample(1000, 4)
    np.save(tmp_path / "c.npy", data)
    assert main(["classify", str(tmp_path / "c.npy"), "--chunk", "128"]) == 0
    lines = capsys.readouterr().out.splitlines()
    expected = classify_batch(data[..., :2], data[..., 2:])
    assert lines == [f"{k}\t{s}\tnumeric" for k, s in enumerate(expected)]


def test_npy_to_npy_output_is_complete_or_absent(tmp_path, capsys):
    data = sample(700, 3, seed=1)
    np.save(tmp_path / "c.npy", data)
    out = tmp_path / "states.npy"
    assert main(["classify", str(tmp_path / "c.npy"), "--chunk", "100", "--out", str(out)]) == 0
    got = np.load(out)
    assert got.tolist() == classify_batch(data[..., :2], data[..., 2:]).tolist()
    assert capsys.readouterr().out == ""  # no progress line off a terminal either
    # a failing run (a bad chunk in the middle) leaves the previous output untouched
    data[650, 0] = (0.0, 0.0, 0.0, 0.0)  # a zero normal
    np.save(tmp_path / "c.npy", data)
    assert main(["classify", str(tmp_path / "c.npy"), "--chunk", "100", "--out", str(out)]) == 2
    assert "c.npy: configuration 650, contact 0: the normal is zero" in capsys.readouterr().err
    assert np.load(out).tolist() == got.tolist()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.npy", "states.npy"]


def test_bad_npy_inputs(tmp_path, capsys):
    np.save(tmp_path / "w.npy", np.zeros((3, 2, 3)))
    assert main(["classify", str(tmp_path / "w.npy")]) == 2
    assert "shape (N, m, 4)" in capsys.readouterr().err
    (tmp_path / "x.npy").write_bytes(b"not numpy")
    assert main(["classify", str(tmp_path / "x.npy")]) == 2
    assert "not a readable .npy" in capsys.readouterr().err


def test_parquet_streams_configurations_across_batches(tmp_path, capsys):
    pa = pytest.importorskip("pyarrow")
    pq = pytest.importorskip("pyarrow.parquet")
    data = sample(300, 3, seed=2)
    rows = [
        (f"c{k}", *data[k, j])
        for k in range(len(data))
        for j in range(3)
        if not np.isnan(data[k, j]).any()
    ]
    columns = list(zip(*rows, strict=True))
    table = pa.table(dict(zip(["config", "px", "py", "nx", "ny"], columns, strict=True)))
    pq.write_table(table, tmp_path / "c.parquet", row_group_size=97)
    assert main(["classify", str(tmp_path / "c.parquet"), "--chunk", "64"]) == 0
    lines = capsys.readouterr().out.splitlines()
    present = [k for k in range(len(data)) if not np.isnan(data[k]).all()]
    expected = classify_batch(data[..., :2], data[..., 2:])
    assert lines == [f"c{k}\t{expected[k]}\tnumeric" for k in present]
